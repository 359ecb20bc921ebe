#include "fluid/energy.hpp"

#include <array>
#include <cmath>

#include "core/error.hpp"
#include "core/stop.hpp"
#include "fluid/diffusion.hpp"
#include "fluid/heat_coefficients.hpp"

namespace pebsim::fluid {

namespace {

using Triplet = Eigen::Triplet<double>;

/// Relative tolerance of the inner BiCGSTAB solve of each energy step (the outer Anderson
/// iteration converges the temperatures to energy_tolerance regardless).
constexpr double kInnerTol = 1e-4;

int fluid_row(const Network& net, int c) {
  return 2 * net.unknown[c];
}
int solid_row(const Network& net, int c) {
  return 2 * net.unknown[c] + 1;
}

/// Upwind (and TVD) convection of the fluid temperature by the link mass fluxes.
void add_convection(const Problem& p, const Fields& f, const std::vector<double>& mass_flux,
                    const std::vector<CoolantState>& props, std::vector<Triplet>& t) {
  const Grid& g = p.grid;
  const Network& net = p.network;
  auto fl = [&](int c) { return fluid_row(net, c); };
  const int nr = g.nr();
  for (std::size_t k = 0; k < net.links.size(); ++k) {
    const Link& l = net.links[k];
    const double mass = mass_flux[k];
    if (l.kind == LinkKind::inlet) continue;  // inflow at T_in: zero in T - T_in
    if (l.kind == LinkKind::outlet) {         // outflow at the outlet plane (top or floor)
      const int c = link_cell(l);
      t.emplace_back(fl(c), fl(c), -inward(l) * mass * props[c].specific_heat);
      continue;
    }
    const int up = mass >= 0.0 ? l.p : l.n, down = mass >= 0.0 ? l.n : l.p;
    const double flow = std::abs(mass) * props[up].specific_heat;
    t.emplace_back(fl(up), fl(up), flow);
    t.emplace_back(fl(down), fl(up), -flow);
    if (p.settings.heat.scheme != ConvectionScheme::tvd) continue;
    // Far-upwind cell along the link direction.
    const int iu = up % nr, ju = up / nr;
    const int step_i = l.axial ? 0 : (up == l.p ? -1 : 1),
              step_j = l.axial ? (up == l.p ? -1 : 1) : 0;
    const int iuu = iu + step_i, juu = ju + step_j;
    if (!(iuu >= 0 && iuu < nr && juu >= 0 && juu < g.nz() && g.active(g.cell(iuu, juu)))) continue;
    const int uu = g.cell(iuu, juu);
    // Van Albada face value T_u + 0.5 psi(r) (T_d - T_u), r = (T_u - T_uu) / (T_d - T_u), written
    // as T_u + 0.5 phi (T_u - T_uu) with phi = psi(r) / r lagged: the correction then couples only
    // upstream cells (the matrix keeps the upwind structure that the ILU and the flow ordering
    // like) and only phi, which settles quickly, is iterated. Same converged answer as the
    // deferred correction of psi (phi (T_u - T_uu) = psi (T_d - T_u)).
    const double tu = f.fluid_temperature[up], td = f.fluid_temperature[down];
    const double a = tu - f.fluid_temperature[uu], b = td - tu;
    const double phi = a * b > 0.0 ? b * (a + b) / (a * a + b * b) : 0.0;
    const double w = 0.5 * phi * flow;
    t.emplace_back(fl(up), fl(up), w);
    t.emplace_back(fl(up), fl(uu), -w);
    t.emplace_back(fl(down), fl(up), -w);
    t.emplace_back(fl(down), fl(uu), w);
  }
}

/// Fluid-solid exchange, the power into the solid and, in a transient step, the storage terms.
void add_cell_terms(const Problem& p, const Fields& f, const EnergyCoefficients& e,
                    const std::vector<CoolantState>& props, double dt, const TimeLevel& old,
                    std::vector<Triplet>& t, Eigen::VectorXd& rhs) {
  const Grid& g = p.grid;
  const Network& net = p.network;
  const double t_ref = p.settings.flow.inlet_temperature;
  std::vector<double> store_a, store_b;  // E_s = a + b (T_s - T_in) from outside (solid_store.hpp)
  if (dt > 0.0 && old.solid_store) old.solid_store->linearise(f, store_a, store_b);
  for (int c = 0; c < g.cell_count(); ++c) {
    if (net.unknown[c] < 0) continue;
    const int fl = fluid_row(net, c), so = solid_row(net, c);
    const bool solid = has_solid(f, c);
    if (solid) {
      const double ex = e.exchange[c];
      t.emplace_back(fl, fl, ex);
      t.emplace_back(fl, so, -ex);
      t.emplace_back(so, so, ex);
      t.emplace_back(so, fl, -ex);
      rhs[so] += f.power[c];
    } else {
      // No solid phase: a trivial solid row T_s = T_f that nothing reads back (no exchange or
      // solid conduction here; kappa_s = 0 closes its faces): a finite placeholder, absent (NaN)
      // in the outputs and left out of the summaries. Power given to the cell anyway (a lone
      // pebble's, from a pebble power file) goes to the coolant.
      t.emplace_back(so, so, 1.0);
      t.emplace_back(so, fl, -1.0);
      rhs[fl] += f.power[c];
    }
    if (dt > 0.0) {
      // Conservative storage (docs/flow.md, "Transient"): (E_new - E_old) / dt with the fluid's
      // E = eps rho c theta V (the enthalpy the convection carries) and the solid's
      // E = (1 - eps) rho_s h_s(T_s) V, h_s = int_{T_in}^{T_s} c_s; E_old from the time level
      // (for the solid: the pebbles' heat at their new positions in a coupled run). The solid's
      // h_s is linearised at the iterate T*: h_s(T) ~ h_s(T*) + c_s(T*) (T - T*).
      // A cell without a solid phase stores no solid heat; the solid heat it held at the old
      // level (its solid went below min_solid_fraction) is released to its coolant.
      const double cf =
          f.porosity[c] * props[c].density * props[c].specific_heat * g.volume(c) / dt;
      t.emplace_back(fl, fl, cf);
      rhs[fl] += old.fluid_energy[c] / dt;
      if (!solid) {
        rhs[fl] += old.solid_energy[c] / dt;
        continue;
      }
      if (old.solid_store) {  // the pebbles' own heat after the step, affine in T_s
        t.emplace_back(so, so, store_b[c] / dt);
        rhs[so] += (old.solid_energy[c] - store_a[c]) / dt;
        continue;
      }
      const double ms = (1.0 - f.porosity[c]) * p.settings.pebble.density * g.volume(c) / dt;
      const double ts = f.solid_temperature[c];
      const double cs = ms * p.settings.pebble.specific_heat_at(ts);
      t.emplace_back(so, so, cs);
      rhs[so] += old.solid_energy[c] / dt + cs * (ts - t_ref) -
                 ms * solid_enthalpy(p.settings.pebble, ts, t_ref);
    }
  }
}

/// Wall loss of both phases through the wall patches and the reflector to the ambient.
void add_wall_loss(const Problem& p, const EnergyCoefficients& e, std::vector<Triplet>& t,
                   Eigen::VectorXd& rhs) {
  const auto& h = p.settings.heat;
  const double theta_a = h.ambient_temperature - p.settings.flow.inlet_temperature;
  for (const WallPatch& w : p.grid.wall_patches()) {
    const WallConductance k = wall_conductance(h, w, e.kappa_f[w.cell], e.kappa_s[w.cell]);
    const int a = fluid_row(p.network, w.cell), b = solid_row(p.network, w.cell);
    if (std::isinf(k.reflector)) {  // no reflector: the wall is at the ambient temperature
      t.emplace_back(a, a, k.fluid);
      t.emplace_back(b, b, k.solid);
      rhs[a] += k.fluid * theta_a;
      rhs[b] += k.solid * theta_a;
      continue;
    }
    const double sum = k.fluid + k.solid + k.reflector;
    t.emplace_back(a, a, k.fluid - k.fluid * k.fluid / sum);
    t.emplace_back(a, b, -k.fluid * k.solid / sum);
    t.emplace_back(b, b, k.solid - k.solid * k.solid / sum);
    t.emplace_back(b, a, -k.solid * k.fluid / sum);
    rhs[a] += k.fluid * k.reflector * theta_a / sum;
    rhs[b] += k.solid * k.reflector * theta_a / sum;
  }
}

}  // namespace

double solid_enthalpy(const PebbleMaterial& m, double T, double T_ref) {
  if (m.law != PebbleLaw::graphite) return m.specific_heat * (T - T_ref);
  // 8-point Gauss-Legendre of c_s over [T_ref, T] (Abramowitz & Stegun 25.4.30): the books only
  // need the same h_s everywhere; this one is also within ~1e-12 of the exact integral.
  static constexpr std::array<double, 4> x{0.1834346424956498, 0.5255324099163290,
                                           0.7966664774136267, 0.9602898564975363};
  static constexpr std::array<double, 4> w{0.3626837833783620, 0.3137066458778873,
                                           0.2223810344533745, 0.1012285362903763};
  const double mid = 0.5 * (T + T_ref), half = 0.5 * (T - T_ref);
  double sum = 0.0;
  for (std::size_t k = 0; k < x.size(); ++k)
    sum += w[k] * (m.specific_heat_at(mid - half * x[k]) + m.specific_heat_at(mid + half * x[k]));
  return half * sum;
}

StoredHeat stored_heat(const Problem& p, const Fields& f, const std::vector<double>& porosity,
                       const std::vector<double>& solid_fraction, SolidStore* store) {
  const Grid& g = p.grid;
  const double t_ref = p.settings.flow.inlet_temperature;
  const auto props = cell_properties(g, p.settings, f);
  StoredHeat h{std::vector<double>(g.cell_count(), 0.0), std::vector<double>(g.cell_count(), 0.0)};
  std::vector<double> a, b;
  if (store) store->linearise(f, a, b);
  for (int c = 0; c < g.cell_count(); ++c) {
    if (p.network.unknown[c] < 0) continue;
    h.fluid[c] = porosity[c] * props[c].density * props[c].specific_heat *
                 (f.fluid_temperature[c] - t_ref) * g.volume(c);
    const double s = solid_fraction.empty() ? 1.0 - porosity[c] : solid_fraction[c];
    if (!(s >= min_solid_fraction)) continue;  // no solid phase: no solid heat (T_s a placeholder)
    h.solid[c] = store ? a[c] + b[c] * (f.solid_temperature[c] - t_ref)
                       : (1.0 - porosity[c]) * p.settings.pebble.density * g.volume(c) *
                             solid_enthalpy(p.settings.pebble, f.solid_temperature[c], t_ref);
  }
  return h;
}

EnergySystem assemble_energy(const Problem& p, Fields& f, const std::vector<double>& mass_flux,
                             double dt, const TimeLevel& old) {
  const Grid& g = p.grid;
  const Network& net = p.network;
  const auto props = cell_properties(g, p.settings, f);
  update_cell_velocities(g, f);
  const EnergyCoefficients e = energy_coefficients(g, p.settings, f, props);
  f.heat_transfer_coefficient = e.hfs;
  const int n = 2 * net.unknowns;
  std::vector<Triplet> t;
  t.reserve(20 * net.unknowns);
  Eigen::VectorXd rhs = Eigen::VectorXd::Zero(n);
  add_diffusion(g, e.kappa_f_radial, e.kappa_f_axial, net.unknown, 2, 0, t);
  add_diffusion(g, e.kappa_s, net.unknown, 2, 1, t);
  add_convection(p, f, mass_flux, props, t);
  add_cell_terms(p, f, e, props, dt, old, t, rhs);
  if (p.settings.heat.wall_heat_loss) add_wall_loss(p, e, t, rhs);
  EnergySystem sys{Eigen::SparseMatrix<double>(n, n), std::move(rhs)};
  sys.a.setFromTriplets(t.begin(), t.end());
  sys.a.makeCompressed();
  return sys;
}

void EnergySolver::refresh(const SparseMatrix& a) {
  ilu_.setDroptol(1e-3);
  ilu_.setFillfactor(3);
  ilu_.compute(a);
  if (ilu_.info() != Eigen::Success) fail("coolant solver: the energy equations are singular");
  ilu_valid_ = true;
  ++factorizations_;
}

double EnergySolver::solve(const Problem& p, Fields& f, const std::vector<double>& mass_flux,
                           double dt, const TimeLevel& old, const SolverSettings& limits,
                           int& iterations, Residuals& r) {
  const Grid& g = p.grid;
  const Network& net = p.network;
  const double t_ref = p.settings.flow.inlet_temperature;
  const int n = 2 * net.unknowns;
  Eigen::VectorXd theta(n);
  for (int c = 0; c < g.cell_count(); ++c)
    if (net.unknown[c] >= 0) {
      theta[fluid_row(net, c)] = f.fluid_temperature[c] - t_ref;
      theta[solid_row(net, c)] = f.solid_temperature[c] - t_ref;
    }
  auto store = [&](const Eigen::VectorXd& v) {
    for (int c = 0; c < g.cell_count(); ++c)
      if (net.unknown[c] >= 0) {
        f.fluid_temperature[c] = t_ref + v[fluid_row(net, c)];
        f.solid_temperature[c] = t_ref + v[solid_row(net, c)];
      }
  };
  anderson_.reset();
  for (;;) {
    throw_if_stopped();
    const EnergySystem sys = assemble_energy(p, f, mass_flux, dt, old);
    const Eigen::VectorXd residual = sys.rhs - sys.a * theta;
    // delta = A^-1 residual by BiCGSTAB, preconditioned by an ILUT of an earlier A, refreshed when
    // it needs more than 10 iterations.
    if (!ilu_valid_) refresh(sys.a);
    Eigen::BiCGSTAB<SparseMatrix, KeptFactorization<Eigen::IncompleteLUT<double>>> bicgstab;
    bicgstab.preconditioner().use(ilu_);
    bicgstab.setTolerance(kInnerTol);
    bicgstab.compute(sys.a);
    bicgstab.setMaxIterations(40);
    Eigen::VectorXd delta = bicgstab.solve(residual);
    if (bicgstab.info() != Eigen::Success || bicgstab.iterations() > 10) {
      refresh(sys.a);
      bicgstab.setMaxIterations(200);
      delta = bicgstab.solve(residual);
      if (bicgstab.info() != Eigen::Success)
        fail("coolant solver: the linear energy solve did not converge");
    }
    const double change = delta.lpNorm<Eigen::Infinity>();
    if (!std::isfinite(change)) fail("coolant solver: the energy iteration diverged");
    ++iterations;
    r.temperature_change = change;
    if (change < limits.energy_tolerance) {
      theta += delta;
      store(theta);
      // A solid store linearised away from these T_s (solid_store.hpp): refresh, go on.
      if (!(dt > 0.0 && old.solid_store && old.solid_store->refresh(f))) return change;
      anderson_.reset();
      if (iterations >= limits.max_iterations) return change;
      continue;
    }
    theta = anderson_.next(theta, theta + delta);
    store(theta);
    if (iterations >= limits.max_iterations) return change;
  }
}

}  // namespace pebsim::fluid
