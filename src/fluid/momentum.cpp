#include "fluid/momentum.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/error.hpp"
#include "fluid/iterative.hpp"

namespace pebsim::fluid {

namespace {

using Triplet = Eigen::Triplet<double>;

double& face_velocity(Fields& f, const Link& l) {
  return l.axial ? f.velocity_z[l.face] : f.velocity_r[l.face];
}

}  // namespace

double mass_storage_rate(const Grid& g, int c, const Fields& f,
                         const std::vector<CoolantState>& props, const TimeLevel& old, double dt) {
  return g.volume(c) * (props[c].density * f.porosity[c] - old.density[c] * old.porosity[c]) / dt;
}

MomentumSolver::MomentumSolver(const Problem& p) {
  const std::size_t nl = p.network.links.size();
  coef_d_.assign(nl, 0.0);
  u_hat_.assign(nl, 0.0);
  mass_flux_.assign(nl, 0.0);
  inertia_.assign(nl, 0.0);
  if (p.settings.flow.effective_viscosity > 0.0) viscous_ = viscous_stencils(p.grid, p.network);
}

FaceDrag MomentumSolver::face_equation(std::size_t k, const Problem& p, const Fields& f,
                                       const std::vector<CoolantState>& props, double dt,
                                       const TimeLevel& old, double u_ref) {
  const Link& l = p.network.links[k];
  const FlowSettings& fs = p.settings.flow;
  const FaceDrag d = face_drag(l, f, props, p.settings, &p.network.drag_law);
  const double u0 = l.axial ? f.velocity_z[l.face] : f.velocity_r[l.face];
  const double beta = d.drag.beta;
  const double jac =
      beta + (d.slip > 0.0 ? d.drag.dbeta_dslip * d.slip_normal * d.slip_normal / d.slip : 0.0);
  const double a_t = dt > 0.0 ? d.eps * d.rho / dt : 0.0;
  // Pseudo-time diagonal (vanishes at convergence): keeps clear-fluid cells (beta = 0) regular.
  const double a_reg = d.eps * d.rho * (std::abs(u0) + 1e-3 * u_ref) / l.dn;
  // Brinkman term eps mu_eff lap(u): own coefficient implicit, neighbours lagged.
  double a_v = 0.0, visc_source = 0.0;
  if (!viscous_.empty()) {
    const ViscousStencil& v = viscous_[k];
    const double scale = d.eps * fs.effective_viscosity;
    a_v = scale * v.diagonal;
    for (int q = 0; q < v.count; ++q) {
      const Link& nb = p.network.links[v.link[q]];
      a_v += scale * v.coef[q];
      visc_source += scale * v.coef[q] * (nb.axial ? f.velocity_z[nb.face] : f.velocity_r[nb.face]);
    }
  }
  const double a = jac / p.settings.solver.relaxation + a_t + a_v + (beta > 0.0 ? 0.0 : a_reg);
  const double u_old = dt > 0.0 ? (l.axial ? old.velocity_z[l.face] : old.velocity_r[l.face]) : 0.0;
  const double gravity = l.axial ? -d.eps * d.rho * fs.gravity : 0.0;
  const double source = gravity + jac * d.pebble_normal + (jac - beta) * d.slip_normal +
                        a_t * u_old + (a - jac - a_t - a_v) * u0 + visc_source - inertia_[k];
  coef_d_[k] = d.eps / a;
  u_hat_[k] = source / a;
  return d;
}

MomentumSolver::SparseMatrix MomentumSolver::assemble_pressure(
    const Problem& p, Fields& f, const std::vector<CoolantState>& props, double dt,
    const TimeLevel& old, Eigen::VectorXd& rhs) {
  const Network& net = p.network;
  const FlowSettings& fs = p.settings.flow;
  const double rho_in = p.settings.coolant.at(fs.inlet_temperature).density;
  const double u_ref = fs.mass_flow_rate / (rho_in * net.inlet_area);
  std::vector<Triplet> t;
  t.reserve(4 * net.links.size());
  rhs = Eigen::VectorXd::Zero(net.unknowns);
  for (std::size_t k = 0; k < net.links.size(); ++k) {
    const Link& l = net.links[k];
    if (l.kind == LinkKind::inlet) {  // the inflow, normal to the inlet plane (up or down)
      const double mass = fs.mass_flow_rate * l.area / net.inlet_area;
      const int c = link_cell(l);
      mass_flux_[k] = inward(l) * mass;
      f.velocity_z[l.face] = inward(l) * mass / (rho_in * l.area * f.porosity[c]);
      rhs[net.unknown[c]] += mass;
      continue;
    }
    const FaceDrag d = face_equation(k, p, f, props, dt, old, u_ref);
    const double coef = d.rho * l.area * d.eps * coef_d_[k] / l.dn;
    const double flux_hat = d.rho * l.area * d.eps * u_hat_[k];
    if (l.kind == LinkKind::outlet) {  // p_out on the boundary side of the link
      const int uc = net.unknown[link_cell(l)];
      t.emplace_back(uc, uc, coef);
      rhs[uc] += coef * fs.outlet_pressure + inward(l) * flux_hat;
    } else {
      const int up = net.unknown[l.p];
      const int un = net.unknown[l.n];
      t.emplace_back(up, up, coef);
      t.emplace_back(up, un, -coef);
      t.emplace_back(un, un, coef);
      t.emplace_back(un, up, -coef);
      rhs[up] -= flux_hat;
      rhs[un] += flux_hat;
    }
  }
  if (dt > 0.0)
    for (int c = 0; c < p.grid.cell_count(); ++c)
      if (net.unknown[c] >= 0)
        rhs[net.unknown[c]] -= mass_storage_rate(p.grid, c, f, props, old, dt);
  SparseMatrix a(net.unknowns, net.unknowns);
  a.setFromTriplets(t.begin(), t.end());
  return a;
}

void MomentumSolver::refactor(const SparseMatrix& a) {
  if (ldlt_pattern_ != a.nonZeros()) {
    ldlt_.analyzePattern(a);
    ldlt_pattern_ = a.nonZeros();
  }
  ldlt_.factorize(a);
  if (ldlt_.info() != Eigen::Success) fail("coolant solver: the pressure equation is singular");
  ldlt_valid_ = true;
  ++factorizations_;
}

void MomentumSolver::solve_pressure(const Problem& p, const SparseMatrix& a,
                                    const Eigen::VectorXd& rhs, Fields& f) {
  // Warm-started CG preconditioned by the last factorisation (the matrix changes little between
  // iterations and between solves); re-factorised only when CG needs too many iterations.
  const Network& net = p.network;
  Eigen::VectorXd x(net.unknowns);
  for (int c = 0; c < p.grid.cell_count(); ++c)
    if (net.unknown[c] >= 0) x[net.unknown[c]] = f.pressure[c];
  // Mass residual |r|_2 <= 3e-12 of the inlet flow, so that every cell's is (the round-off floor
  // is ~1e-12); Eigen's criterion is |r|_2 <= tol |b|_2.
  const double mass_tol = 3e-12 * p.settings.flow.mass_flow_rate;
  const double rhs_norm = rhs.norm();
  // Lower: the symmetric product from one triangle, serial (Lower | Upper would multiply by the
  // transpose, which Eigen runs on its OpenMP threads: slower for these small systems).
  Eigen::ConjugateGradient<SparseMatrix, Eigen::Lower,
                           KeptFactorization<Eigen::SimplicialLDLT<SparseMatrix>>>
      cg;
  cg.preconditioner().use(ldlt_);
  cg.setTolerance(rhs_norm > 0.0 ? mass_tol / rhs_norm : 1.0);
  if (!ldlt_valid_) refactor(a);
  cg.compute(a);
  cg.setMaxIterations(12);
  x = cg.solveWithGuess(rhs, x).eval();
  if (cg.info() != Eigen::Success) {
    refactor(a);
    cg.setMaxIterations(4);
    x = cg.solveWithGuess(rhs, ldlt_.solve(rhs)).eval();  // polish; the direct answer stands
  }
  for (int c = 0; c < p.grid.cell_count(); ++c)
    if (net.unknown[c] >= 0) f.pressure[c] = x[net.unknown[c]];
}

double MomentumSolver::correct_velocities(const Problem& p, Fields& f,
                                          const std::vector<CoolantState>& props, double u_ref) {
  const Grid& g = p.grid;
  const double p_out = p.settings.flow.outlet_pressure;
  double change = 0.0;
  for (std::size_t k = 0; k < p.network.links.size(); ++k) {
    const Link& l = p.network.links[k];
    if (l.kind == LinkKind::inlet) continue;
    const double pp = l.p >= 0 ? f.pressure[l.p] : p_out, pn = l.n >= 0 ? f.pressure[l.n] : p_out;
    const double u = coef_d_[k] * (pp - pn) / l.dn + u_hat_[k];
    const int c = link_cell(l);
    double& slot = face_velocity(f, l);
    if (!std::isfinite(u))
      throw SolveFailure(SolveFailure::Stage::divergence,
                         fmt::format("coolant solver: the flow iteration diverged (non-finite "
                                     "velocity at r = {:.4f} m, z = {:.4f} m)",
                                     l.axial ? g.r_centre(c % g.nr()) : g.r_face(c % g.nr() + 1),
                                     g.z_centre(c / g.nr())));
    change = std::max(change, std::abs(u - slot) / u_ref);
    slot = u;
    const double rho =
        l.n >= 0 && l.p >= 0 ? 0.5 * (props[l.p].density + props[l.n].density) : props[c].density;
    mass_flux_[k] = rho * l.area * link_mean(l, f.porosity) * u;
  }
  return change;
}

Residuals MomentumSolver::iterate(const Problem& p, Fields& f, double dt, const TimeLevel& old) {
  const Grid& g = p.grid;
  const Network& net = p.network;
  const auto props = cell_properties(g, p.settings, f);
  update_cell_velocities(g, f);
  lagged_inertia(p, f, props, inertia_);
  Eigen::VectorXd rhs;
  const SparseMatrix a = assemble_pressure(p, f, props, dt, old, rhs);
  solve_pressure(p, a, rhs, f);
  const FlowSettings& fs = p.settings.flow;
  const double rho_in = p.settings.coolant.at(fs.inlet_temperature).density;
  Residuals r;
  r.velocity_change =
      correct_velocities(p, f, props, fs.mass_flow_rate / (rho_in * net.inlet_area));
  // Mass imbalance per cell.
  std::vector<double> net_flux(g.cell_count(), 0.0);
  for (std::size_t k = 0; k < net.links.size(); ++k) {
    const Link& l = net.links[k];
    if (l.p >= 0) net_flux[l.p] += mass_flux_[k];
    if (l.n >= 0) net_flux[l.n] -= mass_flux_[k];
  }
  if (dt > 0.0)
    for (int c = 0; c < g.cell_count(); ++c)
      if (net.unknown[c] >= 0) net_flux[c] += mass_storage_rate(g, c, f, props, old, dt);
  for (int c = 0; c < g.cell_count(); ++c)
    r.mass_imbalance = std::max(r.mass_imbalance, std::abs(net_flux[c]) / fs.mass_flow_rate);
  return r;
}

namespace {

/// The pressure on link l's face [Pa]. An interior face splits the drop p_p - p_n between its two
/// half-cells as the face momentum equation eps (p_p - p_n) / dn = beta slip + eps rho g + ...
/// makes it: the drag part dn beta slip / eps by the halves' series resistances (FaceDrag
/// share_p), the hydrostatic part by each half's own density, the rest (inertia, Brinkman,
/// storage) evenly. The inlet face extrapolates its cell's own drag and head; the outlet is p_out.
double face_pressure(const Problem& p, const Link& l, const Fields& f,
                     const std::vector<CoolantState>& props) {
  const double g = l.axial ? p.settings.flow.gravity : 0.0;
  const double p_out = p.settings.flow.outlet_pressure;
  if (l.kind == LinkKind::outlet) return p_out;
  const FaceDrag d = face_drag(l, f, props, p.settings, &p.network.drag_law);
  if (l.kind == LinkKind::inlet) {
    const int c = link_cell(l);
    const double grad = -(d.drag.beta * d.slip_normal) / d.eps - d.rho * g;
    return f.pressure[c] + grad * (l.p < 0 ? -l.dn : l.dn);  // the face below or above its cell
  }
  const double total = f.pressure[l.p] - f.pressure[l.n];
  const double friction = d.eps > 0.0 ? l.dn * d.drag.beta * d.slip_normal / d.eps : 0.0;
  const double head_p = 0.5 * l.dn * props[l.p].density * g;
  const double head_n = 0.5 * l.dn * props[l.n].density * g;
  const double rest = total - friction - head_p - head_n;
  return f.pressure[l.p] - (d.share_p * friction + head_p + 0.5 * rest);
}

}  // namespace

void MomentumSolver::update_derived(const Problem& p, Fields& f) const {
  // The cell-centre pressure gradient handed to the pebbles: the difference of the pressures on
  // the cell's two faces over its width, so that across a porosity step each cell carries its own
  // bed's gradient and the pebbles of a column receive its frictional drop times its area
  // (docs/coupling.md). A cell with one open face in a direction (the axis, a wall): the half-cell
  // gradient from its centre to that face. Uniform cells: the mean of the two face gradients.
  const Grid& g = p.grid;
  const int nc = g.cell_count();
  const auto props = cell_properties(g, p.settings, f);
  update_cell_velocities(g, f);
  constexpr double none = std::numeric_limits<double>::quiet_NaN();
  std::vector<double> lo_r(nc, none), hi_r(nc, none), lo_z(nc, none), hi_z(nc, none);
  for (const Link& l : p.network.links) {
    const double pf = face_pressure(p, l, f, props);
    if (l.p >= 0) (l.axial ? hi_z : hi_r)[l.p] = pf;
    if (l.n >= 0) (l.axial ? lo_z : lo_r)[l.n] = pf;
  }
  auto gradient = [&](double lo, double hi, double centre, double width) {
    const bool has_lo = !std::isnan(lo), has_hi = !std::isnan(hi);
    if (has_lo && has_hi) return (hi - lo) / width;
    if (has_hi) return (hi - centre) / (0.5 * width);
    if (has_lo) return (centre - lo) / (0.5 * width);
    return 0.0;
  };
  for (int c = 0; c < nc; ++c) {
    f.pressure_gradient_r[c] = gradient(lo_r[c], hi_r[c], f.pressure[c], g.dr());
    f.pressure_gradient_z[c] = gradient(lo_z[c], hi_z[c], f.pressure[c], g.dz());
    f.drag_coefficient[c] =
        g.active(c) ? cell_drag_coefficient(c, f, props, p.settings, &p.network.drag_law) : 0.0;
  }
}

}  // namespace pebsim::fluid
