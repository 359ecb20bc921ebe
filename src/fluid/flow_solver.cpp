#include "fluid/flow_solver.hpp"

#include <Eigen/IterativeLinearSolvers>
#include <Eigen/SparseCholesky>
#include <Eigen/SparseCore>
#include <Eigen/SparseLU>
#include <algorithm>
#include <cmath>
#include <limits>

#include "core/constants.hpp"
#include "core/error.hpp"
#include "core/stop.hpp"
#include "core/timer.hpp"
#include "fluid/closures/ergun_drag.hpp"
#include "fluid/closures/kta_drag.hpp"
#include "fluid/closures/kta_nusselt.hpp"
#include "fluid/closures/wakao_nusselt.hpp"
#include "fluid/closures/zehner_schlunder_bauer.hpp"
#include "fluid/diffusion.hpp"
#include "fluid/iterative.hpp"

namespace pebsim::fluid {

namespace {

using Triplet = Eigen::Triplet<double>;
using SparseMatrix = Eigen::SparseMatrix<double>;

enum class LinkKind { interior, inlet, outlet };

/// One face that carries flow: between cells p and n (normal from p to n), or a boundary face.
struct Link {
  int p = -1, n = -1;  ///< inlet: p = -1; outlet: n = -1
  LinkKind kind = LinkKind::interior;
  bool axial = false;  ///< u_z face (else u_r)
  int face = 0;        ///< index into velocity_z (axial) or velocity_r
  double area = 0.0;   ///< open area [m^2]
  double dn = 0.0;     ///< centre-to-centre (or centre-to-face) distance [m]
};

DragCoefficient drag(DragLaw law, double eps, double slip, double rho, double mu, double d) {
  if (eps >= 1.0) return {};
  switch (law) {
    case DragLaw::kta:
      return KtaDrag::evaluate({}, eps, slip, rho, mu, d);
    case DragLaw::ergun:
      break;
  }
  return ErgunDrag::evaluate({}, eps, slip, rho, mu, d);
}

double nusselt(NusseltLaw law, double re, double pr, double eps) {
  switch (law) {
    case NusseltLaw::kta:
      return KtaNusselt::evaluate({}, re, pr, eps);
    case NusseltLaw::wakao:
      break;
  }
  return WakaoNusselt::evaluate({}, re, pr, eps);
}

/// The Brinkman (effective-viscosity) operator div(grad u) on one momentum face, per unit
/// mu_eff: sum_k coef_k (u_k - u) - diagonal u, where u_k are neighbouring faces of the same
/// component (lagged in the outer iteration) and `diagonal` collects the no-slip wall links and
/// the -u_r / r^2 term of the radial component.
struct ViscousStencil {
  int count = 0;
  int link[4] = {-1, -1, -1, -1};
  double coef[4] = {0.0, 0.0, 0.0, 0.0};
  double diagonal = 0.0;
};

/// Energy systems up to this many unknowns are preconditioned by a complete LU, larger by ILUT.
constexpr int kDirectEnergyUnknowns = 0;  // 0: ILUT everywhere (SparseLU solves cost more)
/// Relative tolerance of the inner BiCGSTAB solve of each energy step (the outer Anderson
/// iteration converges the temperatures to energy_tolerance regardless).
constexpr double kInnerTol = 1e-4;

/// The solver's working state (the Impl of FlowSolver).
struct SolverState {
  std::vector<Link> links;
  std::vector<int> unknown;  ///< cell -> pressure / temperature unknown (-1: dead cell)
  int unknowns = 0;
  double inlet_area = 0.0;
  std::vector<double> coef_d, u_hat, mass_flux, inertia;  ///< per link
  std::vector<double> power_geometry;   ///< integral of the shape over the cell's core part
  std::vector<ViscousStencil> viscous;  ///< per link (empty when effective_viscosity == 0)
  // Factorisations kept between iterations and between solves: a factorisation of a nearby
  // matrix preconditions the next solves (CG for pressure, Anderson-accelerated fixed point for
  // energy) and is refreshed only when it stops being effective.
  Eigen::SimplicialLDLT<SparseMatrix> ldlt;
  Eigen::Index ldlt_pattern = -1;  ///< nonzeros of the analysed pattern (-1: none)
  bool ldlt_valid = false;
  Eigen::SparseLU<SparseMatrix> lu;
  Eigen::IncompleteLUT<double> ilu;
  bool ilu_valid = false;
  Eigen::Index lu_pattern = -1;
  bool lu_valid = false;
  int lu_age = 0;  ///< energy iterations since the last factorisation
  AndersonMixer anderson{12};
  int factorizations = 0;  ///< counted into SolveReport
  // Previous time level (transient).
  std::vector<double> ur_old, uz_old, tf_old, ts_old, eps_old, rho_old;
};

}  // namespace

struct FlowSolver::Impl : SolverState {};

FlowSolver::~FlowSolver() = default;
FlowSolver::FlowSolver(FlowSolver&&) noexcept = default;
FlowSolver& FlowSolver::operator=(FlowSolver&&) noexcept = default;

FlowSolver::FlowSolver(Grid grid, FluidSettings settings)
    : grid_(std::move(grid)), settings_(std::move(settings)), impl_(std::make_unique<Impl>()) {
  const auto& f = settings_.flow;
  if (!(f.mass_flow_rate > 0.0))
    fail(
        "[fluid] mass_flow_rate = {} kg/s: the coolant must enter through the inlet plane; give a "
        "positive mass flow rate",
        f.mass_flow_rate);
  if (!(f.inlet_temperature > 0.0))
    fail("[fluid] inlet_temperature = {} K must be > 0", f.inlet_temperature);
  if (!(settings_.pebble.diameter > 0.0))
    fail("pebble diameter = {} m must be > 0", settings_.pebble.diameter);
  const CoolantState in = settings_.coolant.at(f.inlet_temperature);
  if (!(in.density > 0.0 && in.viscosity > 0.0 && in.specific_heat > 0.0 && in.conductivity > 0.0))
    fail(
        "coolant properties at the inlet temperature {} K must all be > 0 (density {}, viscosity "
        "{}, specific heat {}, conductivity {})",
        f.inlet_temperature, in.density, in.viscosity, in.specific_heat, in.conductivity);
  if (!(settings_.solver.relaxation > 0.0 && settings_.solver.relaxation <= 1.0))
    fail("[fluid.solver] relaxation = {} must be in (0, 1]", settings_.solver.relaxation);

  auto& m = *impl_;
  const int nr = grid_.nr(), nz = grid_.nz(), nc = grid_.cell_count();
  m.unknown.assign(nc, -1);
  for (int c = 0; c < nc; ++c)
    if (grid_.active(c)) m.unknown[c] = m.unknowns++;
  for (int j = 0; j < nz; ++j)
    for (int i = 1; i < nr; ++i) {
      const int face = grid_.radial_face(i, j);
      if (grid_.radial_area(face) > 0.0)
        m.links.push_back({grid_.cell(i - 1, j), grid_.cell(i, j), LinkKind::interior, false, face,
                           grid_.radial_area(face), grid_.dr()});
    }
  for (int j = 0; j <= nz; ++j)
    for (int i = 0; i < nr; ++i) {
      const int face = grid_.axial_face(i, j);
      const double a = grid_.axial_area(face);
      if (a <= 0.0) continue;
      if (j == 0) {
        m.links.push_back({-1, grid_.cell(i, 0), LinkKind::inlet, true, face, a, 0.5 * grid_.dz()});
        m.inlet_area += a;
      } else if (j == nz) {
        m.links.push_back(
            {grid_.cell(i, nz - 1), -1, LinkKind::outlet, true, face, a, 0.5 * grid_.dz()});
      } else {
        m.links.push_back({grid_.cell(i, j - 1), grid_.cell(i, j), LinkKind::interior, true, face,
                           a, grid_.dz()});
      }
    }
  if (m.inlet_area <= 0.0) fail("fluid grid: the inlet plane has no open face (check [geometry])");
  bool has_outlet = false;
  for (const Link& l : m.links) has_outlet |= l.kind == LinkKind::outlet;
  if (!has_outlet) fail("fluid grid: the outlet (top plane) has no open face (check [geometry])");
  const std::size_t nl = m.links.size();
  m.coef_d.assign(nl, 0.0);
  m.u_hat.assign(nl, 0.0);
  m.mass_flux.assign(nl, 0.0);
  m.inertia.assign(nl, 0.0);
  if (!(f.effective_viscosity >= 0.0))
    fail("[fluid] effective_viscosity = {} Pa s must be >= 0 (0: the term is off)",
         f.effective_viscosity);
  if (f.effective_viscosity > 0.0) {
    // Finite-volume Laplacian on each face's staggered control volume (2 pi r dr dz), with the
    // geometric radii (cut cells are not corrected). Side walls and the axis: u = 0 (no slip; for
    // u_r also impermeability); inlet and outlet planes: zero normal gradient.
    std::vector<int> link_of_r(grid_.radial_face_count(), -1),
        link_of_z(grid_.axial_face_count(), -1);
    for (std::size_t k = 0; k < nl; ++k)
      if (m.links[k].kind != LinkKind::inlet)
        (m.links[k].axial ? link_of_z : link_of_r)[m.links[k].face] = static_cast<int>(k);
    const double dr = grid_.dr(), dz = grid_.dz();
    m.viscous.assign(nl, {});
    for (std::size_t k = 0; k < nl; ++k) {
      const Link& l = m.links[k];
      if (l.kind == LinkKind::inlet) continue;
      ViscousStencil& v = m.viscous[k];
      auto add = [&](int neighbour, double coef) {
        if (neighbour >= 0) {
          v.link[v.count] = neighbour;
          v.coef[v.count++] = coef;
        } else {
          v.diagonal += coef;  // no-slip: u = 0 there
        }
      };
      const int i = l.p % nr;
      if (l.axial) {
        const int j = l.kind == LinkKind::outlet ? nz : l.p / nr + 1;
        const double rc = grid_.r_centre(i);
        if (i > 0) add(link_of_z[grid_.axial_face(i - 1, j)], grid_.r_face(i) / (rc * dr * dr));
        const int east = i + 1 < nr ? link_of_z[grid_.axial_face(i + 1, j)] : -1;
        if (east >= 0) {
          add(east, grid_.r_face(i + 1) / (rc * dr * dr));
        } else {  // side wall between this face and the next: at R(z), at least 0.1 dr away
          const double R = std::min(grid_.cavity().radius_at(grid_.z_face(j)), grid_.r_face(i + 1));
          add(-1, R / (rc * dr * std::max(R - rc, 0.1 * dr)));
        }
        if (j + 1 <= nz) add(link_of_z[grid_.axial_face(i, j + 1)], 1.0 / (dz * dz));
        if (j - 1 >= 1) add(link_of_z[grid_.axial_face(i, j - 1)], 1.0 / (dz * dz));
      } else {
        const int j = l.p / nr, ir = i + 1;  // face (ir, j)
        const double rf = grid_.r_face(ir);
        add(ir - 1 >= 1 ? link_of_r[grid_.radial_face(ir - 1, j)] : -1,
            grid_.r_centre(ir - 1) / (rf * dr * dr));
        add(ir + 1 < nr ? link_of_r[grid_.radial_face(ir + 1, j)] : -1,
            grid_.r_centre(ir) / (rf * dr * dr));
        v.diagonal += 1.0 / (rf * rf);
        if (j + 1 < nz) add(link_of_r[grid_.radial_face(ir, j + 1)], 1.0 / (dz * dz));
        if (j - 1 >= 0) add(link_of_r[grid_.radial_face(ir, j - 1)], 1.0 / (dz * dz));
      }
    }
  }

  // Power shape integrated over each cell's part of the active core (Gauss-Legendre in z).
  m.power_geometry.assign(nc, 0.0);
  const auto& core = grid_.cavity().active_core();
  const double he = core.z_top - core.z_bottom + 2.0 * settings_.power.extrapolation_length;
  const double zmid = 0.5 * (core.z_bottom + core.z_top);
  const double gx[3] = {-std::sqrt(0.6), 0.0, std::sqrt(0.6)}, gw[3] = {5.0 / 9, 8.0 / 9, 5.0 / 9};
  for (int j = 0; j < nz; ++j) {
    throw_if_stopped();  // SIGINT/SIGTERM on a huge grid
    const double za = std::max(grid_.z_face(j), core.z_bottom),
                 zb = std::min(grid_.z_face(j + 1), core.z_top);
    if (zb <= za) continue;
    const int sub = 8;
    for (int i = 0; i < nr; ++i) {
      const int c = grid_.cell(i, j);
      if (!grid_.active(c)) continue;
      const double ra = grid_.r_face(i), rb = grid_.r_face(i + 1);
      double sum = 0.0;
      for (int s = 0; s < sub; ++s) {
        const double a = za + (zb - za) * s / sub, b = za + (zb - za) * (s + 1) / sub;
        for (int k = 0; k < 3; ++k) {
          const double z = 0.5 * (a + b) + 0.5 * (b - a) * gx[k];
          const double R = std::min(grid_.cavity().radius_at(z), core.radius);
          const double area = pi * (std::clamp(R * R, ra * ra, rb * rb) - ra * ra);
          const double shape = settings_.power.shape == AxialPowerShape::cosine
                                   ? std::cos(pi * (z - zmid) / he)
                                   : 1.0;
          sum += 0.5 * (b - a) * gw[k] * area * shape;
        }
      }
      m.power_geometry[c] = sum;
    }
  }

  // Initial state: uniform upward flow, hydrostatic pressure, inlet temperature.
  fields_.porosity.assign(nc, 0.39);
  fields_.pebble_velocity_r.assign(nc, 0.0);
  fields_.pebble_velocity_z.assign(nc, 0.0);
  fields_.pressure.assign(nc, 0.0);
  fields_.velocity_r.assign(grid_.radial_face_count(), 0.0);
  fields_.velocity_z.assign(grid_.axial_face_count(), 0.0);
  fields_.fluid_temperature.assign(nc, f.inlet_temperature);
  fields_.solid_temperature.assign(nc, f.inlet_temperature);
  for (auto* v : {&fields_.power, &fields_.cell_velocity_r, &fields_.cell_velocity_z,
                  &fields_.pressure_gradient_r, &fields_.pressure_gradient_z,
                  &fields_.drag_coefficient, &fields_.heat_transfer_coefficient})
    v->assign(nc, 0.0);
  for (int j = 0; j < nz; ++j)
    for (int i = 0; i < nr; ++i)
      fields_.pressure[grid_.cell(i, j)] =
          f.outlet_pressure + in.density * f.gravity * (grid_.z_max() - grid_.z_centre(j));
  set_porosity(fields_.porosity);
}

void FlowSolver::set_porosity(std::vector<double> porosity) {
  if (static_cast<int>(porosity.size()) != grid_.cell_count())
    fail("set_porosity: {} values for {} cells", porosity.size(), grid_.cell_count());
  for (int c = 0; c < grid_.cell_count(); ++c) {
    if (!grid_.active(c)) {
      porosity[c] = 1.0;
      continue;
    }
    if (!(porosity[c] > 0.0 && porosity[c] <= 1.0))
      fail("porosity = {} in cell (i = {}, j = {}) at r = {:.4f} m, z = {:.4f} m is outside (0, 1]",
           porosity[c], c % grid_.nr(), c / grid_.nr(), grid_.r_centre(c % grid_.nr()),
           grid_.z_centre(c / grid_.nr()));
  }
  fields_.porosity = std::move(porosity);
  // Initial guess of the face velocities where none is set yet: U_in / eps.
  const double u_in =
      settings_.flow.mass_flow_rate /
      (settings_.coolant.at(settings_.flow.inlet_temperature).density * impl_->inlet_area);
  bool any = false;
  for (double u : fields_.velocity_z) any |= u != 0.0;
  if (!any)
    for (const Link& l : impl_->links)
      if (l.axial) {
        const int c = l.p >= 0 ? l.p : l.n;
        fields_.velocity_z[l.face] = u_in / fields_.porosity[c];
      }
  // Fission power carried by the pebble volume, normalised to the total.
  double total = 0.0;
  for (int c = 0; c < grid_.cell_count(); ++c)
    total += (1.0 - fields_.porosity[c]) * impl_->power_geometry[c];
  const double P = settings_.power.total_power;
  if (P > 0.0 && !(total > 0.0))
    fail("power: {} W requested but the active core holds no pebbles (porosity 1 there)", P);
  for (int c = 0; c < grid_.cell_count(); ++c)
    fields_.power[c] =
        P > 0.0 ? P * (1.0 - fields_.porosity[c]) * impl_->power_geometry[c] / total : 0.0;
}

void FlowSolver::set_pebble_velocity(std::vector<double> vr, std::vector<double> vz) {
  if (static_cast<int>(vr.size()) != grid_.cell_count() || vr.size() != vz.size())
    fail("set_pebble_velocity: {} / {} values for {} cells", vr.size(), vz.size(),
         grid_.cell_count());
  fields_.pebble_velocity_r = std::move(vr);
  fields_.pebble_velocity_z = std::move(vz);
}

namespace {

/// Everything one outer iteration needs, bundled so the free functions below read plainly.
struct Context {
  const Grid& grid;
  const FluidSettings& s;
  Fields& f;
  const std::vector<Link>& links;
};

/// Interstitial cell-centre velocities from the faces (open-area weighted).
void update_cell_velocities(const Grid& g, Fields& f) {
  for (int j = 0; j < g.nz(); ++j)
    for (int i = 0; i < g.nr(); ++i) {
      const int c = g.cell(i, j);
      const int r0 = g.radial_face(i, j), r1 = g.radial_face(i + 1, j);
      const double a0 = g.radial_area(r0), a1 = g.radial_area(r1);
      f.cell_velocity_r[c] =
          a0 + a1 > 0.0 ? (a0 * f.velocity_r[r0] + a1 * f.velocity_r[r1]) / (a0 + a1) : 0.0;
      const int z0 = g.axial_face(i, j), z1 = g.axial_face(i, j + 1);
      const double b0 = g.axial_area(z0), b1 = g.axial_area(z1);
      f.cell_velocity_z[c] =
          b0 + b1 > 0.0 ? (b0 * f.velocity_z[z0] + b1 * f.velocity_z[z1]) / (b0 + b1) : 0.0;
    }
}

/// Lagged eps rho (u . grad) u on each link, first-order upwind on the staggered faces.
void update_inertia(const Context& x, const std::vector<CoolantState>& props,
                    std::vector<double>& out) {
  const Grid& g = x.grid;
  const auto& ur = x.f.velocity_r;
  const auto& uz = x.f.velocity_z;
  const int nr = g.nr(), nz = g.nz();
  for (std::size_t k = 0; k < x.links.size(); ++k) {
    const Link& l = x.links[k];
    out[k] = 0.0;
    if (l.kind == LinkKind::inlet || !x.s.flow.inertia) continue;
    const int c = l.p;
    const int i = c % nr;
    double conv = 0.0;
    if (l.axial) {
      const int j = l.kind == LinkKind::outlet ? nz : c / nr + 1;
      const double w = uz[l.face];
      double dwdz;
      if (w >= 0.0)
        dwdz = (w - uz[g.axial_face(i, j - 1)]) / g.dz();
      else
        dwdz = ((j < nz ? uz[g.axial_face(i, j + 1)] : w) - w) / g.dz();
      double ur_sum = 0.0;
      int ur_n = 0;
      for (int jj : {j - 1, j})
        if (jj >= 0 && jj < nz)
          for (int ii : {i, i + 1}) ur_sum += ur[g.radial_face(ii, jj)], ++ur_n;
      const double u_r = ur_n ? ur_sum / ur_n : 0.0;
      double w_nb = w;
      if (u_r > 0.0 && i > 0 && g.axial_area(g.axial_face(i - 1, j)) > 0.0)
        w_nb = uz[g.axial_face(i - 1, j)];
      if (u_r < 0.0 && i + 1 < nr && g.axial_area(g.axial_face(i + 1, j)) > 0.0)
        w_nb = uz[g.axial_face(i + 1, j)];
      const double dwdr = u_r >= 0.0 ? (w - w_nb) / g.dr() : (w_nb - w) / g.dr();
      conv = u_r * dwdr + w * dwdz;
    } else {
      const int j = c / nr, ir = i + 1;  // face (ir, j) between cells ir-1 and ir
      const double q = ur[l.face];
      const double dqdr = q >= 0.0 ? (q - ur[g.radial_face(ir - 1, j)]) / g.dr()
                                   : (ur[g.radial_face(ir + 1, j)] - q) / g.dr();
      const double u_z = 0.25 * (uz[g.axial_face(ir - 1, j)] + uz[g.axial_face(ir, j)] +
                                 uz[g.axial_face(ir - 1, j + 1)] + uz[g.axial_face(ir, j + 1)]);
      double q_nb = q;
      if (u_z > 0.0 && j > 0 && g.radial_area(g.radial_face(ir, j - 1)) > 0.0)
        q_nb = ur[g.radial_face(ir, j - 1)];
      if (u_z < 0.0 && j + 1 < nz && g.radial_area(g.radial_face(ir, j + 1)) > 0.0)
        q_nb = ur[g.radial_face(ir, j + 1)];
      const double dqdz = u_z >= 0.0 ? (q - q_nb) / g.dz() : (q_nb - q) / g.dz();
      conv = q * dqdr + u_z * dqdz;
    }
    const double eps = l.n >= 0 ? 0.5 * (x.f.porosity[l.p] + x.f.porosity[l.n]) : x.f.porosity[l.p];
    const double rho =
        l.n >= 0 ? 0.5 * (props[l.p].density + props[l.n].density) : props[l.p].density;
    out[k] = eps * rho * conv;
  }
}

}  // namespace

namespace {

double link_mean(const Link& l, const std::vector<double>& v) {
  if (l.p >= 0 && l.n >= 0) return 0.5 * (v[l.p] + v[l.n]);
  return v[l.p >= 0 ? l.p : l.n];
}

std::vector<CoolantState> cell_properties(const Grid& g, const FluidSettings& s, const Fields& f) {
  std::vector<CoolantState> props(g.cell_count());
  for (int c = 0; c < g.cell_count(); ++c) props[c] = s.coolant.at(f.fluid_temperature[c]);
  return props;
}

/// Drag coefficient beta at a link for the current slip.
struct LinkDrag {
  DragCoefficient drag;
  double eps = 0.0, rho = 0.0, slip_normal = 0.0, slip = 0.0, pebble_normal = 0.0;
};

LinkDrag link_drag(const Context& x, const std::vector<CoolantState>& props, const Link& l) {
  LinkDrag d;
  const int a = l.p >= 0 ? l.p : l.n, b = l.n >= 0 ? l.n : l.p;
  d.eps = link_mean(l, x.f.porosity);
  d.rho = 0.5 * (props[a].density + props[b].density);
  const double mu = 0.5 * (props[a].viscosity + props[b].viscosity);
  const auto& vn = l.axial ? x.f.pebble_velocity_z : x.f.pebble_velocity_r;
  const auto& vt = l.axial ? x.f.pebble_velocity_r : x.f.pebble_velocity_z;
  const auto& ut = l.axial ? x.f.cell_velocity_r : x.f.cell_velocity_z;
  d.pebble_normal = link_mean(l, vn);
  const double u = l.axial ? x.f.velocity_z[l.face] : x.f.velocity_r[l.face];
  d.slip_normal = u - d.pebble_normal;
  const double wt = link_mean(l, ut) - link_mean(l, vt);
  d.slip = std::hypot(d.slip_normal, wt);
  d.drag = drag(x.s.flow.drag, d.eps, d.slip, d.rho, mu, x.s.pebble.diameter);
  return d;
}

/// One Newton/SIMPLE outer iteration of momentum + continuity. dt = 0: steady.
Residuals flow_iteration(const Context& x, SolverState& m, double dt) {
  const Grid& g = x.grid;
  Fields& f = x.f;
  const auto props = cell_properties(g, x.s, f);
  update_cell_velocities(g, f);
  update_inertia(x, props, m.inertia);
  const double rho_in = x.s.coolant.at(x.s.flow.inlet_temperature).density;
  const double u_ref = x.s.flow.mass_flow_rate / (rho_in * m.inlet_area);
  const double alpha = x.s.solver.relaxation;
  const double p_out = x.s.flow.outlet_pressure;

  std::vector<Triplet> t;
  t.reserve(4 * m.links.size());
  Eigen::VectorXd rhs = Eigen::VectorXd::Zero(m.unknowns);
  for (std::size_t k = 0; k < m.links.size(); ++k) {
    const Link& l = m.links[k];
    if (l.kind == LinkKind::inlet) {
      const double mass = x.s.flow.mass_flow_rate * l.area / m.inlet_area;
      m.mass_flux[k] = mass;
      f.velocity_z[l.face] = mass / (rho_in * l.area * f.porosity[l.n]);
      rhs[m.unknown[l.n]] += mass;
      continue;
    }
    const LinkDrag d = link_drag(x, props, l);
    const double u0 = l.axial ? f.velocity_z[l.face] : f.velocity_r[l.face];
    const double beta = d.drag.beta;
    const double jac =
        beta + (d.slip > 0.0 ? d.drag.dbeta_dslip * d.slip_normal * d.slip_normal / d.slip : 0.0);
    const double a_t = dt > 0.0 ? d.eps * d.rho / dt : 0.0;
    // Pseudo-time diagonal (vanishes at convergence): keeps clear-fluid cells (beta = 0) regular.
    const double a_reg = d.eps * d.rho * (std::abs(u0) + 1e-3 * u_ref) / l.dn;
    // Brinkman term eps mu_eff lap(u): own coefficient implicit, neighbours lagged.
    double a_v = 0.0, visc_source = 0.0;
    if (!m.viscous.empty()) {
      const ViscousStencil& v = m.viscous[k];
      const double scale = d.eps * x.s.flow.effective_viscosity;
      a_v = scale * v.diagonal;
      for (int q = 0; q < v.count; ++q) {
        const Link& nb = m.links[v.link[q]];
        a_v += scale * v.coef[q];
        visc_source +=
            scale * v.coef[q] * (nb.axial ? f.velocity_z[nb.face] : f.velocity_r[nb.face]);
      }
    }
    const double a = jac / alpha + a_t + a_v + (beta > 0.0 ? 0.0 : a_reg);
    const double u_old = dt > 0.0 ? (l.axial ? m.uz_old[l.face] : m.ur_old[l.face]) : 0.0;
    const double gravity = l.axial ? -d.eps * d.rho * x.s.flow.gravity : 0.0;
    const double source = gravity + jac * d.pebble_normal + (jac - beta) * d.slip_normal +
                          a_t * u_old + (a - jac - a_t - a_v) * u0 + visc_source - m.inertia[k];
    m.coef_d[k] = d.eps / a;
    m.u_hat[k] = source / a;
    const double coef = d.rho * l.area * d.eps * m.coef_d[k] / l.dn;
    const double flux_hat = d.rho * l.area * d.eps * m.u_hat[k];
    const int up = m.unknown[l.p];
    if (l.kind == LinkKind::outlet) {
      t.emplace_back(up, up, coef);
      rhs[up] += coef * p_out - flux_hat;
    } else {
      const int un = m.unknown[l.n];
      t.emplace_back(up, up, coef);
      t.emplace_back(up, un, -coef);
      t.emplace_back(un, un, coef);
      t.emplace_back(un, up, -coef);
      rhs[up] -= flux_hat;
      rhs[un] += flux_hat;
    }
  }
  if (dt > 0.0)
    for (int c = 0; c < g.cell_count(); ++c)
      if (m.unknown[c] >= 0)
        rhs[m.unknown[c]] -=
            g.volume(c) * (props[c].density * f.porosity[c] - m.rho_old[c] * m.eps_old[c]) / dt;
  SparseMatrix a(m.unknowns, m.unknowns);
  a.setFromTriplets(t.begin(), t.end());
  // Warm-started CG preconditioned by the last factorisation (the matrix changes little between
  // iterations and between solves); re-factorised only when CG needs too many iterations.
  Eigen::VectorXd p(m.unknowns);
  for (int c = 0; c < g.cell_count(); ++c)
    if (m.unknown[c] >= 0) p[m.unknown[c]] = f.pressure[c];
  const double mass_tol = 3e-12 * x.s.flow.mass_flow_rate;  // round-off floor ~1e-12
  auto refactor = [&] {
    if (m.ldlt_pattern != a.nonZeros()) {
      m.ldlt.analyzePattern(a);
      m.ldlt_pattern = a.nonZeros();
    }
    m.ldlt.factorize(a);
    if (m.ldlt.info() != Eigen::Success) fail("coolant solver: the pressure equation is singular");
    m.ldlt_valid = true;
    ++m.factorizations;
  };
  auto precondition = [&](const Eigen::VectorXd& r) -> Eigen::VectorXd { return m.ldlt.solve(r); };
  if (!m.ldlt_valid) refactor();
  const int cg_its = preconditioned_cg(a, rhs, p, precondition, mass_tol, 12);
  if (cg_its < 0) {
    refactor();
    p = m.ldlt.solve(rhs);
    preconditioned_cg(a, rhs, p, precondition, mass_tol, 4);  // polish; the direct answer stands
  }
  for (int c = 0; c < g.cell_count(); ++c)
    if (m.unknown[c] >= 0) f.pressure[c] = p[m.unknown[c]];

  Residuals r;
  for (std::size_t k = 0; k < m.links.size(); ++k) {
    const Link& l = m.links[k];
    if (l.kind == LinkKind::inlet) continue;
    const double pn = l.n >= 0 ? f.pressure[l.n] : p_out;
    const double u = m.coef_d[k] * (f.pressure[l.p] - pn) / l.dn + m.u_hat[k];
    double& slot = l.axial ? f.velocity_z[l.face] : f.velocity_r[l.face];
    if (!std::isfinite(u))
      fail(
          "coolant solver: the flow iteration diverged (non-finite velocity at r = {:.4f} m, z = "
          "{:.4f} m); lower [fluid.solver] relaxation (e.g. 0.5) or set [fluid] inertia = false",
          l.axial ? g.r_centre(l.p % g.nr()) : g.r_face(l.p % g.nr() + 1),
          g.z_centre(l.p / g.nr()));
    r.velocity_change = std::max(r.velocity_change, std::abs(u - slot) / u_ref);
    slot = u;
    const double rho =
        l.n >= 0 ? 0.5 * (props[l.p].density + props[l.n].density) : props[l.p].density;
    m.mass_flux[k] = rho * l.area * link_mean(l, f.porosity) * u;
  }
  // Mass imbalance per cell.
  std::vector<double> net(g.cell_count(), 0.0);
  for (std::size_t k = 0; k < m.links.size(); ++k) {
    const Link& l = m.links[k];
    if (l.p >= 0) net[l.p] += m.mass_flux[k];
    if (l.n >= 0) net[l.n] -= m.mass_flux[k];
  }
  if (dt > 0.0)
    for (int c = 0; c < g.cell_count(); ++c)
      if (m.unknown[c] >= 0)
        net[c] +=
            g.volume(c) * (props[c].density * f.porosity[c] - m.rho_old[c] * m.eps_old[c]) / dt;
  for (int c = 0; c < g.cell_count(); ++c)
    r.mass_imbalance = std::max(r.mass_imbalance, std::abs(net[c]) / x.s.flow.mass_flow_rate);
  return r;
}

/// Wall patch conductances [W/K]: fluid and solid to the wall (half-cell conduction) and the wall
/// through the graphite reflector (cylindrical conduction) to the ambient.
struct WallConductance {
  double fluid = 0.0, solid = 0.0, reflector = 0.0;
};

WallConductance wall_conductance(const HeatSettings& h, const WallPatch& w, double kappa_f,
                                 double kappa_s) {
  WallConductance g;
  g.fluid = w.area * kappa_f / w.distance;
  g.solid = w.area * kappa_s / w.distance;
  const double t = h.reflector_thickness;
  g.reflector =
      t > 0.0 ? w.area * h.reflector_conductivity / (w.radius * std::log((w.radius + t) / w.radius))
              : std::numeric_limits<double>::infinity();
  return g;
}

struct EnergyCoefficients {
  std::vector<double> kappa_f, kappa_s, exchange, hfs;  ///< per cell: conduction, h_fs V, h_fs
};

EnergyCoefficients energy_coefficients(const Grid& g, const FluidSettings& s, const Fields& f,
                                       const std::vector<CoolantState>& props) {
  const auto& h = s.heat;
  const double d = s.pebble.diameter;
  EnergyCoefficients e;
  e.kappa_f.assign(g.cell_count(), 0.0);
  e.kappa_s.assign(g.cell_count(), 0.0);
  e.exchange.assign(g.cell_count(), 0.0);
  e.hfs.assign(g.cell_count(), 0.0);
  for (int c = 0; c < g.cell_count(); ++c) {
    if (!g.active(c)) continue;
    const double eps = f.porosity[c];
    const CoolantState& p = props[c];
    const double u_sup = eps * std::hypot(f.cell_velocity_r[c], f.cell_velocity_z[c]);
    const double re = p.density * u_sup * d / p.viscosity;
    const double pr = p.specific_heat * p.viscosity / p.conductivity;
    const double hfs = 6.0 * (1.0 - eps) / d * p.conductivity * nusselt(h.nusselt, re, pr, eps) / d;
    e.hfs[c] = hfs;
    e.exchange[c] = hfs * g.volume(c);
    const double kbed = h.bed_conductivity == BedConductivityLaw::constant
                            ? h.constant_bed_conductivity
                            : (eps >= 1.0 ? 0.0
                                          : ZehnerSchlunderBauer::evaluate(
                                                h.zehner_schlunder, eps, f.solid_temperature[c],
                                                s.pebble.conductivity_at(f.solid_temperature[c]),
                                                p.conductivity, d));
    e.kappa_s[c] = h.solid_conduction == SolidConduction::paper ? (1.0 - eps) * kbed : kbed;
    e.kappa_f[c] = eps * p.conductivity;
  }
  return e;
}

/// The coupled fluid + solid energy equations linearised at the current temperatures,
/// A theta = b with theta = T - T_in interleaved (fluid 2k, solid 2k + 1); the TVD correction is
/// deferred into b.
struct EnergySystem {
  SparseMatrix a;
  Eigen::VectorXd rhs;
};

EnergySystem assemble_energy(const Context& x, SolverState& m, double dt) {
  const Grid& g = x.grid;
  Fields& f = x.f;
  const auto& h = x.s.heat;
  const double t_ref = x.s.flow.inlet_temperature;  // unknowns are T - T_in (exact zero states)
  const auto props = cell_properties(g, x.s, f);
  update_cell_velocities(g, f);
  const EnergyCoefficients e = energy_coefficients(g, x.s, f, props);
  f.heat_transfer_coefficient = e.hfs;
  const int n = 2 * m.unknowns;
  std::vector<Triplet> t;
  t.reserve(20 * m.unknowns);
  Eigen::VectorXd rhs = Eigen::VectorXd::Zero(n);
  add_diffusion(g, e.kappa_f, m.unknown, 2, 0, t);
  add_diffusion(g, e.kappa_s, m.unknown, 2, 1, t);
  auto fl = [&](int c) { return 2 * m.unknown[c]; };
  auto so = [&](int c) { return 2 * m.unknown[c] + 1; };
  const int nr = g.nr();
  for (std::size_t k = 0; k < m.links.size(); ++k) {
    const Link& l = m.links[k];
    const double mass = m.mass_flux[k];
    if (l.kind == LinkKind::inlet) continue;  // inflow at T_in: zero in T - T_in
    if (l.kind == LinkKind::outlet) {
      t.emplace_back(fl(l.p), fl(l.p), mass * props[l.p].specific_heat);
      continue;
    }
    const int up = mass >= 0.0 ? l.p : l.n, down = mass >= 0.0 ? l.n : l.p;
    const double flow = std::abs(mass) * props[up].specific_heat;
    t.emplace_back(fl(up), fl(up), flow);
    t.emplace_back(fl(down), fl(up), -flow);
    if (h.scheme == ConvectionScheme::tvd) {
      // Far-upwind cell along the link direction.
      const int iu = up % nr, ju = up / nr;
      const int step_i = l.axial ? 0 : (up == l.p ? -1 : 1),
                step_j = l.axial ? (up == l.p ? -1 : 1) : 0;
      const int iuu = iu + step_i, juu = ju + step_j;
      if (iuu >= 0 && iuu < nr && juu >= 0 && juu < g.nz() && g.active(g.cell(iuu, juu))) {
        const int uu = g.cell(iuu, juu);
        // Van Albada face value T_u + 0.5 psi(r) (T_d - T_u), r = (T_u - T_uu) / (T_d - T_u),
        // written as T_u + 0.5 phi (T_u - T_uu) with phi = psi(r) / r lagged: the correction then
        // couples only upstream cells (the matrix keeps the upwind structure that the ILU and
        // the flow ordering like) and only phi, which settles quickly, is iterated. Same converged
        // answer as the deferred correction of psi (phi (T_u - T_uu) = psi (T_d - T_u)).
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
  }
  for (int c = 0; c < g.cell_count(); ++c) {
    if (m.unknown[c] < 0) continue;
    const double ex = e.exchange[c];
    t.emplace_back(fl(c), fl(c), ex);
    t.emplace_back(fl(c), so(c), -ex);
    t.emplace_back(so(c), so(c), ex);
    t.emplace_back(so(c), fl(c), -ex);
    rhs[so(c)] += f.power[c];
    if (dt > 0.0) {
      const double cf =
          f.porosity[c] * props[c].density * props[c].specific_heat * g.volume(c) / dt;
      const double cs = (1.0 - f.porosity[c]) * x.s.pebble.density *
                        x.s.pebble.specific_heat_at(f.solid_temperature[c]) * g.volume(c) / dt;
      t.emplace_back(fl(c), fl(c), cf);
      t.emplace_back(so(c), so(c), cs);
      rhs[fl(c)] += cf * (m.tf_old[c] - t_ref);
      rhs[so(c)] += cs * (m.ts_old[c] - t_ref);
    }
  }
  if (h.wall_heat_loss) {
    const double theta_a = h.ambient_temperature - t_ref;
    for (const WallPatch& w : g.wall_patches()) {
      const WallConductance k = wall_conductance(h, w, e.kappa_f[w.cell], e.kappa_s[w.cell]);
      const int a = fl(w.cell), b = so(w.cell);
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
  EnergySystem sys{SparseMatrix(n, n), std::move(rhs)};
  sys.a.setFromTriplets(t.begin(), t.end());
  sys.a.makeCompressed();
  return sys;
}

/// Solves the energy equations to the energy tolerance: the fixed point theta <- theta +
/// M^-1 (b(theta) - A(theta) theta), M a factorisation of A at some earlier iterate, accelerated
/// by Anderson mixing. With M = A this step is exactly the former Picard iteration (deferred TVD
/// correction, lagged k_eff and properties), so the converged answer is the same; the factorisation
/// is reused while it converges well (only the right-hand side and k_eff change) and refreshed
/// when it does not. Returns the last max |dT| [K]; counts iterations into `iterations`.
double energy_solve(const Context& x, SolverState& m, double dt, const SolverSettings& s,
                    int& iterations, Residuals& r) {
  const Grid& g = x.grid;
  Fields& f = x.f;
  const double t_ref = x.s.flow.inlet_temperature;
  auto fl = [&](int c) { return 2 * m.unknown[c]; };
  auto so = [&](int c) { return 2 * m.unknown[c] + 1; };
  const int n = 2 * m.unknowns;
  Eigen::VectorXd theta(n);
  for (int c = 0; c < g.cell_count(); ++c)
    if (m.unknown[c] >= 0) {
      theta[fl(c)] = f.fluid_temperature[c] - t_ref;
      theta[so(c)] = f.solid_temperature[c] - t_ref;
    }
  auto store = [&](const Eigen::VectorXd& v) {
    for (int c = 0; c < g.cell_count(); ++c)
      if (m.unknown[c] >= 0) {
        f.fluid_temperature[c] = t_ref + v[fl(c)];
        f.solid_temperature[c] = t_ref + v[so(c)];
      }
  };
  m.anderson.reset();
  for (;;) {
    throw_if_stopped();
    EnergySystem sys = assemble_energy(x, m, dt);
    const Eigen::VectorXd residual = sys.rhs - sys.a * theta;
    // delta = A^-1 residual by BiCGSTAB, preconditioned by a factorisation of an earlier A:
    // complete LU on small systems, ILUT on large ones; refreshed when it stops being effective.
    Eigen::VectorXd delta = Eigen::VectorXd::Zero(n);
    const bool incomplete = n > kDirectEnergyUnknowns;
    auto refresh = [&] {
      if (incomplete) {
        m.ilu.setDroptol(1e-3);
        m.ilu.setFillfactor(3);
        m.ilu.compute(sys.a);
        if (m.ilu.info() != Eigen::Success)
          fail("coolant solver: the energy equations are singular");
        m.ilu_valid = true;
      } else {
        if (m.lu_pattern != sys.a.nonZeros()) {
          m.lu.analyzePattern(sys.a);
          m.lu_pattern = sys.a.nonZeros();
        }
        m.lu.factorize(sys.a);
        if (m.lu.info() != Eigen::Success)
          fail("coolant solver: the energy equations are singular");
        m.lu_valid = true;
      }
      m.lu_age = 0;
      ++m.factorizations;
    };
    auto precondition = [&](const Eigen::VectorXd& v) -> Eigen::VectorXd {
      if (incomplete) return m.ilu.solve(v);
      return m.lu.solve(v);
    };
    if (!(incomplete ? m.ilu_valid : m.lu_valid)) refresh();
    int its = preconditioned_bicgstab(sys.a, residual, delta, precondition, kInnerTol, 0.0, 40);
    if (its < 0 || its > 10) {
      refresh();
      delta.setZero();
      its = preconditioned_bicgstab(sys.a, residual, delta, precondition, kInnerTol, 0.0, 200);
      if (its < 0) fail("coolant solver: the linear energy solve did not converge");
    }
    ++m.lu_age;
    const double change = delta.lpNorm<Eigen::Infinity>();
    if (!std::isfinite(change)) fail("coolant solver: the energy iteration diverged");
    ++iterations;
    r.temperature_change = change;
    if (change < s.energy_tolerance) {
      theta += delta;
      store(theta);
      return change;
    }
    theta = m.anderson.next(theta, theta + delta);
    store(theta);
    if (iterations >= s.max_iterations) return change;
  }
}

/// Cell-centre pressure gradient and drag coefficient (outputs and coupling).
void update_derived(const Context& x, const SolverState& m) {
  const Grid& g = x.grid;
  Fields& f = x.f;
  const auto props = cell_properties(g, x.s, f);
  update_cell_velocities(g, f);
  std::vector<double> sum_r(g.cell_count(), 0.0), sum_z(g.cell_count(), 0.0);
  std::vector<int> n_r(g.cell_count(), 0), n_z(g.cell_count(), 0);
  const double p_out = x.s.flow.outlet_pressure;
  for (const Link& l : m.links) {
    auto& sum = l.axial ? sum_z : sum_r;
    auto& cnt = l.axial ? n_z : n_r;
    if (l.kind == LinkKind::inlet) {
      const LinkDrag d = link_drag(x, props, l);
      const double grad = -(d.drag.beta * d.slip_normal) / d.eps - d.rho * x.s.flow.gravity;
      sum[l.n] += grad, ++cnt[l.n];
      continue;
    }
    const double pn = l.n >= 0 ? f.pressure[l.n] : p_out;
    const double grad = (pn - f.pressure[l.p]) / l.dn;
    sum[l.p] += grad, ++cnt[l.p];
    if (l.n >= 0) sum[l.n] += grad, ++cnt[l.n];
  }
  for (int c = 0; c < g.cell_count(); ++c) {
    f.pressure_gradient_r[c] = n_r[c] ? sum_r[c] / n_r[c] : 0.0;
    f.pressure_gradient_z[c] = n_z[c] ? sum_z[c] / n_z[c] : 0.0;
    if (!g.active(c)) {
      f.drag_coefficient[c] = 0.0;
      continue;
    }
    const double slip = std::hypot(f.cell_velocity_r[c] - f.pebble_velocity_r[c],
                                   f.cell_velocity_z[c] - f.pebble_velocity_z[c]);
    f.drag_coefficient[c] = drag(x.s.flow.drag, f.porosity[c], slip, props[c].density,
                                 props[c].viscosity, x.s.pebble.diameter)
                                .beta;
  }
}

[[noreturn]] void fail_convergence(const SolverSettings& s, const Residuals& r, const char* what) {
  fail(
      "coolant solver: the {} did not converge in {} iterations; last residuals: velocity change "
      "{:.3e} (tolerance {:.1e}), mass imbalance {:.3e}, temperature change {:.3e} K (tolerance "
      "{:.1e} K). Raise [fluid.solver] max_iterations, lower [fluid.solver] relaxation, or check "
      "the porosity field and flow rate",
      what, s.max_iterations, r.velocity_change, s.tolerance, r.mass_imbalance,
      r.temperature_change, s.energy_tolerance);
}

/// Iterates flow then energy to convergence; `dt` = 0 for steady.
SolveReport converge(const Context& x, SolverState& m, double dt) {
  Timer timer;
  SolveReport report;
  const auto& s = x.s.solver;
  const bool coupled = x.s.coolant.law == CoolantLaw::flibe;  // flow depends on T
  const int factorizations_before = m.factorizations;
  Residuals r;
  for (int outer = 0; outer < 100; ++outer) {
    int flow_its = 0, energy_its = 0;
    for (;;) {
      throw_if_stopped();  // SIGINT/SIGTERM: leave the solve (the fields are mid-iteration)
      Timer flow_timer;
      const Residuals fr = flow_iteration(x, m, dt);
      report.flow_time_s += flow_timer.seconds();
      ++flow_its;
      ++report.flow_iterations;
      r.iteration = report.flow_iterations;
      r.velocity_change = fr.velocity_change;
      r.mass_imbalance = fr.mass_imbalance;
      report.history.push_back(r);
      if (fr.velocity_change < s.tolerance) break;
      if (report.flow_iterations >= s.max_iterations) fail_convergence(s, r, "coolant flow");
    }
    if (x.s.heat.enabled) {
      Timer energy_timer;
      int budget = s.max_iterations - report.energy_iterations;
      SolverSettings limits = s;
      limits.max_iterations = std::max(budget, 1);
      energy_solve(x, m, dt, limits, energy_its, r);
      report.energy_iterations += energy_its;
      report.energy_time_s += energy_timer.seconds();
      if (!(r.temperature_change < s.energy_tolerance)) fail_convergence(s, r, "energy equations");
    }
    if (!coupled || (flow_its == 1 && energy_its <= 1)) break;
    if (outer == 99) fail_convergence(s, r, "flow-temperature coupling");
  }
  update_derived(x, m);
  report.factorizations = m.factorizations - factorizations_before;
  report.converged = true;
  report.last = r;
  report.wall_time_s = timer.seconds();
  return report;
}

}  // namespace

SolveReport FlowSolver::solve_steady() {
  const Context x{grid_, settings_, fields_, impl_->links};
  return converge(x, *impl_, 0.0);
}

SolveReport FlowSolver::step(double dt) {
  if (!(dt > 0.0)) fail("coolant solver: time step dt = {} s must be > 0", dt);
  auto& m = *impl_;
  m.ur_old = fields_.velocity_r;
  m.uz_old = fields_.velocity_z;
  m.tf_old = fields_.fluid_temperature;
  m.ts_old = fields_.solid_temperature;
  if (m.eps_old.empty()) m.eps_old = fields_.porosity;
  m.rho_old.resize(grid_.cell_count());
  for (int c = 0; c < grid_.cell_count(); ++c)
    m.rho_old[c] = settings_.coolant.at(fields_.fluid_temperature[c]).density;
  const Context x{grid_, settings_, fields_, m.links};
  SolveReport r = converge(x, m, dt);
  m.eps_old = fields_.porosity;
  return r;
}

FlowSummary FlowSolver::summary() const {
  const auto& m = *impl_;
  const Grid& g = grid_;
  const Fields& f = fields_;
  FlowSummary s;
  const auto props = cell_properties(g, settings_, f);
  s.mass_flow_kg_s = settings_.flow.mass_flow_rate;
  s.inlet_temperature_k = settings_.flow.inlet_temperature;
  s.outlet_pressure_pa = settings_.flow.outlet_pressure;
  Fields scratch = f;  // link_drag reads cell velocities; keep summary() free of side effects
  const Context x{g, settings_, scratch, m.links};
  double p_in = 0.0, out_enthalpy = 0.0, out_capacity = 0.0, in_enthalpy = 0.0;
  for (std::size_t k = 0; k < m.links.size(); ++k) {
    const Link& l = m.links[k];
    if (l.kind == LinkKind::inlet) {
      const LinkDrag d = link_drag(x, props, l);
      const double p_face = f.pressure[l.n] + l.dn * (d.drag.beta * d.slip_normal / d.eps +
                                                      d.rho * settings_.flow.gravity);
      p_in += p_face * l.area / m.inlet_area;
      in_enthalpy += m.mass_flux[k] *
                     settings_.coolant.at(settings_.flow.inlet_temperature).specific_heat *
                     settings_.flow.inlet_temperature;
    } else if (l.kind == LinkKind::outlet) {
      const double c = props[l.p].specific_heat;
      out_enthalpy += m.mass_flux[k] * c * f.fluid_temperature[l.p];
      out_capacity += m.mass_flux[k] * c;
    }
  }
  s.inlet_pressure_pa = p_in;
  s.pressure_drop_pa = p_in - s.outlet_pressure_pa;
  for (int j = 0; j < g.nz(); ++j) {
    double mass = 0.0, vol = 0.0;
    for (int i = 0; i < g.nr(); ++i) {
      const int c = g.cell(i, j);
      mass += props[c].density * g.volume(c);
      vol += g.volume(c);
    }
    if (vol > 0.0) s.hydrostatic_pressure_drop_pa += settings_.flow.gravity * g.dz() * mass / vol;
  }
  s.frictional_pressure_drop_pa = s.pressure_drop_pa - s.hydrostatic_pressure_drop_pa;
  {
    // Row means of pressure and density, interpolated to the active core's ends.
    std::vector<double> p_row(g.nz(), 0.0), rho_row(g.nz(), 0.0);
    for (int j = 0; j < g.nz(); ++j) {
      double vol = 0.0;
      for (int i = 0; i < g.nr(); ++i) {
        const int c = g.cell(i, j);
        p_row[j] += f.pressure[c] * g.volume(c);
        rho_row[j] += props[c].density * g.volume(c);
        vol += g.volume(c);
      }
      if (vol > 0.0) p_row[j] /= vol, rho_row[j] /= vol;
    }
    auto at = [&](const std::vector<double>& v, double z) {
      const double x = std::clamp((z - g.z_min()) / g.dz() - 0.5, 0.0, g.nz() - 1.0);
      const int j0 = std::min(static_cast<int>(x), g.nz() - 1), j1 = std::min(j0 + 1, g.nz() - 1);
      return (1.0 - (x - j0)) * v[j0] + (x - j0) * v[j1];
    };
    const auto& core = g.cavity().active_core();
    const double rho = 0.5 * (at(rho_row, core.z_bottom) + at(rho_row, core.z_top));
    s.active_core_frictional_pressure_drop_pa =
        at(p_row, core.z_bottom) - at(p_row, core.z_top) -
        rho * settings_.flow.gravity * (core.z_top - core.z_bottom);
  }
  for (int c = 0; c < g.cell_count(); ++c) s.power_w += f.power[c];
  const auto& h = settings_.heat;
  if (h.enabled && h.wall_heat_loss) {
    const EnergyCoefficients e = energy_coefficients(g, settings_, f, props);
    for (const WallPatch& w : g.wall_patches()) {
      const WallConductance k = wall_conductance(h, w, e.kappa_f[w.cell], e.kappa_s[w.cell]);
      const double tf = f.fluid_temperature[w.cell], ts = f.solid_temperature[w.cell];
      if (std::isinf(k.reflector)) {
        s.wall_heat_loss_w +=
            k.fluid * (tf - h.ambient_temperature) + k.solid * (ts - h.ambient_temperature);
      } else {
        const double tw = (k.fluid * tf + k.solid * ts + k.reflector * h.ambient_temperature) /
                          (k.fluid + k.solid + k.reflector);
        s.wall_heat_loss_w += k.reflector * (tw - h.ambient_temperature);
      }
    }
  }
  s.outlet_mixed_temperature_k = out_capacity > 0.0 ? out_enthalpy / out_capacity : 0.0;
  const double carried = out_enthalpy - in_enthalpy + s.wall_heat_loss_w;
  s.energy_balance_relative_error =
      std::abs(s.power_w - carried) / std::max(s.power_w, std::abs(carried) + 1.0);
  bool first = true;
  for (int c = 0; c < g.cell_count(); ++c) {
    if (!g.active(c)) continue;
    const double tf = f.fluid_temperature[c], ts = f.solid_temperature[c];
    if (first || tf > s.max_fluid_temperature_k) s.max_fluid_temperature_k = tf;
    if (first || ts > s.max_solid_temperature_k) s.max_solid_temperature_k = ts;
    if (first || ts - tf > s.max_solid_minus_fluid_k) s.max_solid_minus_fluid_k = ts - tf;
    first = false;
  }
  std::vector<double> net(g.cell_count(), 0.0);
  for (std::size_t k = 0; k < m.links.size(); ++k) {
    const Link& l = m.links[k];
    if (l.p >= 0) net[l.p] += m.mass_flux[k];
    if (l.n >= 0) net[l.n] -= m.mass_flux[k];
  }
  for (double v : net)
    s.max_cell_mass_imbalance = std::max(s.max_cell_mass_imbalance, std::abs(v) / s.mass_flow_kg_s);
  return s;
}

}  // namespace pebsim::fluid
