#include "fluid/flow_solver.hpp"

#include <algorithm>
#include <cmath>
#include <utility>

#include "core/error.hpp"
#include "core/stop.hpp"
#include "core/timer.hpp"
#include "fluid/energy.hpp"
#include "fluid/face_drag.hpp"
#include "fluid/momentum.hpp"
#include "fluid/network.hpp"
#include "fluid/power_shape.hpp"

namespace pebsim::fluid {

namespace {

/// Contract of the settings (the case reader, io/flow_config.cpp, tells the user which key).
void check_settings(const FluidSettings& s) {
  const auto& f = s.flow;
  const CoolantState in = s.coolant.at(f.inlet_temperature);
  const bool coolant_ok =
      in.density > 0.0 && in.viscosity > 0.0 && in.specific_heat > 0.0 && in.conductivity > 0.0;
  if (!(f.mass_flow_rate > 0.0 && f.inlet_temperature > 0.0 && s.pebble.diameter > 0.0 &&
        coolant_ok && s.solver.relaxation > 0.0 && s.solver.relaxation <= 1.0 &&
        f.effective_viscosity >= 0.0))
    fail(
        "coolant solver: invalid settings: mass flow {} kg/s and inlet temperature {} K must be "
        "> 0, pebble diameter {} m > 0, coolant properties at the inlet > 0 (density {}, "
        "viscosity {}, specific heat {}, conductivity {}), relaxation {} in (0, 1], effective "
        "viscosity {} Pa s >= 0",
        f.mass_flow_rate, f.inlet_temperature, s.pebble.diameter, in.density, in.viscosity,
        in.specific_heat, in.conductivity, s.solver.relaxation, f.effective_viscosity);
}

/// Initial state: uniform flow (set by set_porosity), hydrostatic pressure from the outlet plane,
/// inlet temperature.
Fields initial_fields(const Grid& g, const FluidSettings& s) {
  const int nc = g.cell_count();
  const auto& f = s.flow;
  Fields fields;
  fields.porosity.assign(nc, 0.39);
  fields.pebble_velocity_r.assign(nc, 0.0);
  fields.pebble_velocity_z.assign(nc, 0.0);
  fields.pressure.assign(nc, 0.0);
  fields.velocity_r.assign(g.radial_face_count(), 0.0);
  fields.velocity_z.assign(g.axial_face_count(), 0.0);
  fields.fluid_temperature.assign(nc, f.inlet_temperature);
  fields.solid_temperature.assign(nc, f.inlet_temperature);
  for (auto* v : {&fields.power, &fields.cell_velocity_r, &fields.cell_velocity_z,
                  &fields.pressure_gradient_r, &fields.pressure_gradient_z,
                  &fields.drag_coefficient, &fields.heat_transfer_coefficient})
    v->assign(nc, 0.0);
  const double rho_in = s.coolant.at(f.inlet_temperature).density;
  const bool up = f.direction == FlowDirection::up;
  for (int j = 0; j < g.nz(); ++j)
    for (int i = 0; i < g.nr(); ++i)
      fields.pressure[g.cell(i, j)] =
          f.outlet_pressure +
          rho_in * f.gravity * (up ? g.z_max() - g.z_centre(j) : g.z_min() - g.z_centre(j));
  return fields;
}

/// The flow-energy (Picard) rounds of a solve with temperature-dependent properties
/// (docs/flow.md, "Gas coolant").
constexpr int kMaxCouplingRounds = 200;

/// max |T_new - T_before| over both phases' cells (NaN: no solid there, skipped).
double largest_change(const Fields& f, const std::vector<double>& tf_before,
                      const std::vector<double>& ts_before) {
  double m = 0.0;
  for (std::size_t c = 0; c < tf_before.size(); ++c) {
    m = std::max(m, std::abs(f.fluid_temperature[c] - tf_before[c]));
    const double ds = std::abs(f.solid_temperature[c] - ts_before[c]);
    if (std::isfinite(ds)) m = std::max(m, ds);
  }
  return m;
}

/// The temperature change below which a flow-energy round changes nothing the flow can resolve:
/// the flow is converged to the relative velocity `tolerance`, which moves the temperatures by
/// about that share of the coolant's rise (max T_f - T_in); never below `energy_tolerance`.
double coupling_tolerance(const Problem& p, const Fields& f) {
  double rise = 0.0;
  for (double t : f.fluid_temperature) rise = std::max(rise, t - p.settings.flow.inlet_temperature);
  return std::max(p.settings.solver.energy_tolerance, p.settings.solver.tolerance * rise);
}

[[noreturn]] void fail_convergence(const SolverSettings& s, const Residuals& r,
                                   SolveFailure::Stage stage) {
  const char* what = stage == SolveFailure::Stage::flow     ? "coolant flow"
                     : stage == SolveFailure::Stage::energy ? "energy equations"
                                                            : "flow-temperature coupling";
  throw SolveFailure(
      stage, fmt::format("coolant solver: the {} did not converge in {} iterations; last "
                         "residuals: velocity change {:.3e} (tolerance {:.1e}), mass imbalance "
                         "{:.3e}, temperature change {:.3e} K (tolerance {:.1e} K)",
                         what, s.max_iterations, r.velocity_change, s.tolerance, r.mass_imbalance,
                         r.temperature_change, s.energy_tolerance));
}

/// The network with each cell's drag law ([fluid.drag_regions]).
Network with_drag_laws(Network n, const Grid& g, const FluidSettings& s) {
  n.drag_law = cell_drag_laws(g, s.flow);
  return n;
}

}  // namespace

struct FlowSolver::Impl {
  Network network;
  MomentumSolver momentum;
  EnergySolver energy;
  PowerShape power;
  TimeLevel old;                              ///< previous time level (transient steps)
  std::vector<double> next_old_solid_energy;  ///< set_old_solid_energy's, for the next step
  SolidStore* next_solid_store = nullptr;     ///< set_solid_store's, for the next step
  std::vector<double> next_old_porosity, next_old_solid_fraction;  ///< set_old_porosity's
  double last_dt = 0.0;  ///< of the last solve (0: steady)

  Impl(const Grid& g, const FluidSettings& s)
      : network(with_drag_laws(build_network(g, s.flow.direction), g, s)),
        momentum(Problem{g, s, network}),
        power(g, s.power) {}

  /// Flow iterations to the velocity tolerance.
  void converge_flow(const Problem& p, Fields& f, double dt, SolveReport& report, Residuals& r,
                     int& flow_its);
  /// Iterates flow then energy to convergence; `dt` = 0 for steady.
  SolveReport converge(const Problem& p, Fields& f, double dt);
};

void FlowSolver::Impl::converge_flow(const Problem& p, Fields& f, double dt, SolveReport& report,
                                     Residuals& r, int& flow_its) {
  const auto& s = p.settings.solver;
  for (;;) {
    throw_if_stopped();  // SIGINT/SIGTERM: leave the solve (the fields are mid-iteration)
    Timer flow_timer;
    const Residuals fr = momentum.iterate(p, f, dt, old);
    report.flow_time_s += flow_timer.seconds();
    ++flow_its;
    ++report.flow_iterations;
    r.iteration = report.flow_iterations;
    r.velocity_change = fr.velocity_change;
    r.mass_imbalance = fr.mass_imbalance;
    report.history.push_back(r);
    if (fr.velocity_change < s.tolerance) break;
    if (report.flow_iterations >= s.max_iterations)
      fail_convergence(s, r, SolveFailure::Stage::flow);
  }
}

SolveReport FlowSolver::Impl::converge(const Problem& p, Fields& f, double dt) {
  Timer timer;
  SolveReport report;
  const auto& s = p.settings.solver;
  const bool coupled = p.settings.coolant.temperature_dependent();  // flow depends on T
  const int factorizations_before = momentum.factorizations() + energy.factorizations();
  Residuals r;
  std::vector<double> tf_before, ts_before;
  for (int outer = 0; outer < kMaxCouplingRounds; ++outer) {
    int flow_its = 0, energy_its = 0;
    converge_flow(p, f, dt, report, r, flow_its);
    double round_change = 0.0;  // the largest temperature change of the round's energy solve
    if (p.settings.heat.enabled) {
      if (coupled) tf_before = f.fluid_temperature, ts_before = f.solid_temperature;
      Timer energy_timer;
      SolverSettings limits = s;
      limits.max_iterations = std::max(s.max_iterations - report.energy_iterations, 1);
      energy.solve(p, f, momentum.mass_flux(), dt, old, limits, energy_its, r);
      report.energy_iterations += energy_its;
      report.energy_time_s += energy_timer.seconds();
      if (!(r.temperature_change < s.energy_tolerance))
        fail_convergence(s, r, SolveFailure::Stage::energy);
      if (coupled) round_change = largest_change(f, tf_before, ts_before);
    }
    if (!coupled || (flow_its == 1 && round_change < coupling_tolerance(p, f))) break;
    if (outer + 1 == kMaxCouplingRounds) fail_convergence(s, r, SolveFailure::Stage::coupling);
  }
  momentum.update_derived(p, f);
  report.factorizations =
      momentum.factorizations() + energy.factorizations() - factorizations_before;
  report.converged = true;
  report.last = r;
  report.wall_time_s = timer.seconds();
  return report;
}

FlowSolver::~FlowSolver() = default;
FlowSolver::FlowSolver(FlowSolver&&) noexcept = default;
FlowSolver& FlowSolver::operator=(FlowSolver&&) noexcept = default;

FlowSolver::FlowSolver(Grid grid, FluidSettings settings)
    : grid_(std::move(grid)), settings_(std::move(settings)) {
  check_settings(settings_);
  impl_ = std::make_unique<Impl>(grid_, settings_);
  fields_ = initial_fields(grid_, settings_);
  set_porosity(fields_.porosity);
}

void FlowSolver::set_porosity(std::vector<double> porosity, std::vector<double> solid_fraction) {
  if (static_cast<int>(porosity.size()) != grid_.cell_count())
    fail("set_porosity: {} values for {} cells", porosity.size(), grid_.cell_count());
  if (!solid_fraction.empty() && solid_fraction.size() != porosity.size())
    fail("set_porosity: {} solid fractions for {} cells", solid_fraction.size(), porosity.size());
  for (const double s : solid_fraction)
    if (!(s >= 0.0 && std::isfinite(s)))
      fail("set_porosity: solid fraction {} is negative or not finite", s);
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
  // Initial guess of the face velocities where none is set yet: U_in / eps along the flow.
  const double sign = settings_.flow.direction == FlowDirection::up ? 1.0 : -1.0;
  const double u_in =
      sign * settings_.flow.mass_flow_rate /
      (settings_.coolant.at(settings_.flow.inlet_temperature).density * impl_->network.inlet_area);
  bool any = false;
  for (double u : fields_.velocity_z) any |= u != 0.0;
  if (!any)
    for (const Link& l : impl_->network.links)
      if (l.axial) {
        const int c = link_cell(l);
        fields_.velocity_z[l.face] = u_in / fields_.porosity[c];
      }
  fields_.solid_fraction = std::move(solid_fraction);
  fields_.power = impl_->power.distribute(fields_.porosity, fields_.solid_fraction);
}

void FlowSolver::set_power(std::vector<double> power) {
  if (static_cast<int>(power.size()) != grid_.cell_count())
    fail("set_power: {} values for {} cells", power.size(), grid_.cell_count());
  for (int c = 0; c < grid_.cell_count(); ++c)
    if (!(power[c] >= 0.0 && std::isfinite(power[c])) || (!grid_.active(c) && power[c] != 0.0))
      fail("set_power: power {} W in cell {} (must be finite, >= 0, and 0 in inactive cells)",
           power[c], c);
  fields_.power = std::move(power);
}

void FlowSolver::set_pebble_velocity(std::vector<double> vr, std::vector<double> vz) {
  if (static_cast<int>(vr.size()) != grid_.cell_count() || vr.size() != vz.size())
    fail("set_pebble_velocity: {} / {} values for {} cells", vr.size(), vz.size(),
         grid_.cell_count());
  fields_.pebble_velocity_r = std::move(vr);
  fields_.pebble_velocity_z = std::move(vz);
}

void FlowSolver::set_pebble_diameter(std::vector<double> diameter) {
  if (!diameter.empty() && static_cast<int>(diameter.size()) != grid_.cell_count())
    fail("set_pebble_diameter: {} values for {} cells", diameter.size(), grid_.cell_count());
  for (const double d : diameter)
    if (!(d > 0.0 && std::isfinite(d))) fail("set_pebble_diameter: diameter {} m is not > 0", d);
  fields_.pebble_diameter = std::move(diameter);
}

SolveReport FlowSolver::solve_steady() {
  SolveReport r = impl_->converge(Problem{grid_, settings_, impl_->network}, fields_, 0.0);
  impl_->old.porosity = fields_.porosity;  // the level a following step starts from
  impl_->old.solid_fraction = fields_.solid_fraction;
  impl_->last_dt = 0.0;
  return r;
}

void FlowSolver::set_old_porosity(std::vector<double> porosity,
                                  std::vector<double> solid_fraction) {
  if (static_cast<int>(porosity.size()) != grid_.cell_count() ||
      (!solid_fraction.empty() && solid_fraction.size() != porosity.size()))
    fail("set_old_porosity: {} / {} values for {} cells", porosity.size(), solid_fraction.size(),
         grid_.cell_count());
  for (int c = 0; c < grid_.cell_count(); ++c)
    if (!(porosity[c] > 0.0 && porosity[c] <= 1.0))
      fail("set_old_porosity: porosity {} in cell {} is outside (0, 1]", porosity[c], c);
  impl_->next_old_porosity = std::move(porosity);
  impl_->next_old_solid_fraction = std::move(solid_fraction);
}

void FlowSolver::set_old_solid_energy(std::vector<double> energy) {
  if (static_cast<int>(energy.size()) != grid_.cell_count())
    fail("set_old_solid_energy: {} values for {} cells", energy.size(), grid_.cell_count());
  impl_->next_old_solid_energy = std::move(energy);
}

void FlowSolver::set_solid_store(SolidStore* store) {
  impl_->next_solid_store = store;
}

StoredHeat FlowSolver::stored_heat() const {
  // After a step with a solid store, the solid heat is the store's (its fields are these).
  SolidStore* store = impl_->last_dt > 0.0 ? impl_->old.solid_store : nullptr;
  return fluid::stored_heat(Problem{grid_, settings_, impl_->network}, fields_, fields_.porosity,
                            fields_.solid_fraction, store);
}

SolveReport FlowSolver::step(double dt) {
  if (!(dt > 0.0)) fail("coolant solver: time step dt = {} s must be > 0", dt);
  TimeLevel& old = impl_->old;
  old.velocity_r = fields_.velocity_r;
  old.velocity_z = fields_.velocity_z;
  old.fluid_temperature = fields_.fluid_temperature;
  old.solid_temperature = fields_.solid_temperature;
  if (old.porosity.empty())
    old.porosity = fields_.porosity, old.solid_fraction = fields_.solid_fraction;
  if (!impl_->next_old_porosity.empty()) {  // set_old_porosity's, for this step only
    old.porosity = std::exchange(impl_->next_old_porosity, {});
    old.solid_fraction = std::exchange(impl_->next_old_solid_fraction, {});
  }
  old.density.resize(grid_.cell_count());
  for (int c = 0; c < grid_.cell_count(); ++c)
    old.density[c] = settings_.coolant.at(fields_.fluid_temperature[c]).density;
  const Problem p{grid_, settings_, impl_->network};
  // The old level's books (its porosity and solid presence, the old T_s).
  old.solid_store = nullptr;
  StoredHeat h = fluid::stored_heat(p, fields_, old.porosity, old.solid_fraction);
  old.solid_store = std::exchange(impl_->next_solid_store, nullptr);
  old.fluid_energy = std::move(h.fluid);
  old.solid_energy = impl_->next_old_solid_energy.empty()
                         ? std::move(h.solid)
                         : std::exchange(impl_->next_old_solid_energy, {});
  SolveReport r = impl_->converge(p, fields_, dt);
  old.porosity = fields_.porosity;
  old.solid_fraction = fields_.solid_fraction;
  impl_->last_dt = dt;
  return r;
}

FlowSummary FlowSolver::summary() const {
  const Problem p{grid_, settings_, impl_->network};
  if (!(impl_->last_dt > 0.0)) return summarize(p, fields_, impl_->momentum.mass_flux());
  return summarize(p, fields_, impl_->momentum.mass_flux(), StepBooks{impl_->last_dt, &impl_->old});
}

}  // namespace pebsim::fluid
