#include "fluid/flow_summary.hpp"

#include <algorithm>
#include <cmath>

#include "fluid/energy.hpp"
#include "fluid/face_drag.hpp"
#include "fluid/heat_coefficients.hpp"

namespace pebsim::fluid {

namespace {

/// Inlet pressure (area-averaged, extrapolated from the first cells by the face momentum balance)
/// and the total pressure drops.
void pressures(const Problem& p, const Fields& f, const std::vector<CoolantState>& props,
               FlowSummary& s) {
  const Grid& g = p.grid;
  const FlowSettings& fs = p.settings.flow;
  double p_in = 0.0;
  for (const Link& l : p.network.links)
    if (l.kind == LinkKind::inlet) {
      const FaceDrag d = face_drag(l, f, props, p.settings, &p.network.drag_law);
      // dp/dz = -(beta slip / eps + rho g) from the cell centre to the inlet face.
      const double p_face =
          f.pressure[link_cell(l)] +
          inward(l) * l.dn * (d.drag.beta * d.slip_normal / d.eps + d.rho * fs.gravity);
      p_in += p_face * l.area / p.network.inlet_area;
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
    if (vol > 0.0) s.hydrostatic_pressure_drop_pa += fs.gravity * g.dz() * mass / vol;
  }
  // Downward flow: the weight of the column pushes the coolant from the inlet to the outlet.
  if (p.network.direction == FlowDirection::down) s.hydrostatic_pressure_drop_pa *= -1.0;
  s.frictional_pressure_drop_pa = s.pressure_drop_pa - s.hydrostatic_pressure_drop_pa;
}

/// Frictional drop over the active core: row means of pressure and density, interpolated to the
/// active core's ends.
double active_core_frictional_drop(const Problem& p, const Fields& f,
                                   const std::vector<CoolantState>& props) {
  const Grid& g = p.grid;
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
  // Row pressures interpolated linearly between the row centres, and extrapolated from the two
  // end rows beyond the first and last centre (a core that fills the grid ends half a cell beyond
  // them; clamping there dropped that half cell's friction but not its head).
  auto pressure_at = [&](double z) {
    if (g.nz() < 2) return p_row[0];
    const double x = (z - g.z_min()) / g.dz() - 0.5;
    const int j0 = std::clamp(static_cast<int>(std::floor(x)), 0, g.nz() - 2);
    return p_row[j0] + (x - j0) * (p_row[j0 + 1] - p_row[j0]);
  };
  const auto& core = g.cavity().active_core();
  // The head of the coolant in the core: each row's density over its overlap with the core.
  double head = 0.0;
  for (int j = 0; j < g.nz(); ++j) {
    const double lo = std::max(core.z_bottom, g.z_min() + j * g.dz()),
                 hi = std::min(core.z_top, g.z_min() + (j + 1) * g.dz());
    if (hi > lo) head += rho_row[j] * p.settings.flow.gravity * (hi - lo);
  }
  const double up_drop = pressure_at(core.z_bottom) - pressure_at(core.z_top) - head;
  return p.network.direction == FlowDirection::down ? -up_drop : up_drop;  // inlet side - outlet
}

/// Heat carried through the side wall and the reflector to the ambient [W].
double wall_heat_loss(const Problem& p, const Fields& f, const std::vector<CoolantState>& props) {
  const auto& h = p.settings.heat;
  if (!(h.enabled && h.wall_heat_loss)) return 0.0;
  const EnergyCoefficients e = energy_coefficients(p.grid, p.settings, f, props);
  double loss = 0.0;
  for (const WallPatch& w : p.grid.wall_patches()) {
    const WallConductance k = wall_conductance(h, w, e.kappa_f[w.cell], e.kappa_s[w.cell]);
    const double tf = f.fluid_temperature[w.cell], ts = f.solid_temperature[w.cell];
    if (std::isinf(k.reflector)) {
      loss += k.fluid * (tf - h.ambient_temperature) + k.solid * (ts - h.ambient_temperature);
    } else {
      const double tw = (k.fluid * tf + k.solid * ts + k.reflector * h.ambient_temperature) /
                        (k.fluid + k.solid + k.reflector);
      loss += k.reflector * (tw - h.ambient_temperature);
    }
  }
  return loss;
}

/// Mixed outlet temperature and the relative error of P = outflow - inflow + wall loss.
void heat_balance(const Problem& p, const Fields& f, const std::vector<double>& mass_flux,
                  const std::vector<CoolantState>& props, FlowSummary& s) {
  const FlowSettings& fs = p.settings.flow;
  double out_enthalpy = 0.0, out_capacity = 0.0, in_enthalpy = 0.0;
  for (std::size_t k = 0; k < p.network.links.size(); ++k) {
    const Link& l = p.network.links[k];
    if (l.kind == LinkKind::inlet) {
      in_enthalpy += inward(l) * mass_flux[k] *
                     p.settings.coolant.at(fs.inlet_temperature).specific_heat *
                     fs.inlet_temperature;
    } else if (l.kind == LinkKind::outlet) {
      const int cell = link_cell(l);
      const double c = props[cell].specific_heat, out = -inward(l) * mass_flux[k];
      out_enthalpy += out * c * f.fluid_temperature[cell];
      out_capacity += out * c;
    }
  }
  for (int c = 0; c < p.grid.cell_count(); ++c) s.power_w += f.power[c];
  s.wall_heat_loss_w = wall_heat_loss(p, f, props);
  s.bed_outlet_temperature_k = out_capacity > 0.0 ? out_enthalpy / out_capacity : 0.0;
  // The bypass rejoins the bed's outflow at the inlet temperature (docs/flow.md, "Bypass").
  const double c_in = p.settings.coolant.at(fs.inlet_temperature).specific_heat;
  const double bypass = fs.bypass_mass_flow_rate() * c_in;
  s.outlet_mixed_temperature_k =
      out_capacity > 0.0 ? (out_enthalpy + bypass * fs.inlet_temperature) / (out_capacity + bypass)
                         : 0.0;
  const double carried = out_enthalpy - in_enthalpy + s.wall_heat_loss_w;
  s.energy_balance_relative_error =
      std::abs(s.power_w - carried) / std::max(s.power_w, std::abs(carried) + 1.0);
}

/// Temperature extremes over the active cells (T_s over those with solid) and the largest cell
/// mass imbalance.
void extremes(const Problem& p, const Fields& f, const std::vector<double>& mass_flux,
              const std::vector<CoolantState>& props, FlowSummary& s) {
  const Grid& g = p.grid;
  bool first = true, first_fluid = true;
  for (int c = 0; c < g.cell_count(); ++c) {
    if (!g.active(c)) continue;
    const double tf = f.fluid_temperature[c], ts = f.solid_temperature[c], rho = props[c].density;
    if (first_fluid || rho < s.min_coolant_density_kg_m3) s.min_coolant_density_kg_m3 = rho;
    if (first_fluid || rho > s.max_coolant_density_kg_m3) s.max_coolant_density_kg_m3 = rho;
    if (first_fluid || tf > s.max_fluid_temperature_k) s.max_fluid_temperature_k = tf;
    first_fluid = false;
    if (!has_solid(f, c)) continue;  // T_s is absent where there is no solid
    if (first || ts > s.max_solid_temperature_k) s.max_solid_temperature_k = ts;
    if (first || ts - tf > s.max_solid_minus_fluid_k) s.max_solid_minus_fluid_k = ts - tf;
    first = false;
  }
  std::vector<double> net(g.cell_count(), 0.0);
  for (std::size_t k = 0; k < p.network.links.size(); ++k) {
    const Link& l = p.network.links[k];
    if (l.p >= 0) net[l.p] += mass_flux[k];
    if (l.n >= 0) net[l.n] -= mass_flux[k];
  }
  for (double v : net)
    s.max_cell_mass_imbalance = std::max(s.max_cell_mass_imbalance, std::abs(v) / s.mass_flow_kg_s);
}

/// A transient step's books (docs/flow.md, "Transient"): P = outlet heat flow + wall loss +
/// (E_new - E_old) / dt, all heat relative to T_in (the inflow carries none).
void transient_balance(const Problem& p, const Fields& f, const std::vector<double>& mass_flux,
                       const std::vector<CoolantState>& props, const StepBooks& step,
                       FlowSummary& s) {
  const double t_in = p.settings.flow.inlet_temperature;
  s.time_step_s = step.dt;
  s.outlet_heat_flow_w = 0.0;
  for (std::size_t k = 0; k < p.network.links.size(); ++k) {
    const Link& l = p.network.links[k];
    if (l.kind == LinkKind::outlet) {  // the floor's outlet of a downward flow has l.p = -1
      const int cell = link_cell(l);
      s.outlet_heat_flow_w += -inward(l) * mass_flux[k] * props[cell].specific_heat *
                              (f.fluid_temperature[cell] - t_in);
    }
  }
  const StoredHeat now = stored_heat(p, f, f.porosity, f.solid_fraction, step.old->solid_store);
  double change = 0.0;
  for (int c = 0; c < p.grid.cell_count(); ++c) {
    change += now.fluid[c] + now.solid[c];
    if (!step.old->fluid_energy.empty()) change -= step.old->fluid_energy[c];
    if (!step.old->solid_energy.empty()) change -= step.old->solid_energy[c];
  }
  s.stored_heat_rate_w = change / step.dt;
  const double carried = s.outlet_heat_flow_w + s.wall_heat_loss_w + s.stored_heat_rate_w;
  s.energy_balance_relative_error =
      std::abs(s.power_w - carried) / std::max(s.power_w, std::abs(carried) + 1.0);
}

}  // namespace

FlowSummary summarize(const Problem& p, const Fields& f, const std::vector<double>& mass_flux,
                      const StepBooks& step) {
  FlowSummary s;
  const auto props = cell_properties(p.grid, p.settings, f);
  s.mass_flow_kg_s = p.settings.flow.mass_flow_rate;
  s.bypass_mass_flow_kg_s = p.settings.flow.bypass_mass_flow_rate();
  s.inlet_temperature_k = p.settings.flow.inlet_temperature;
  s.outlet_pressure_pa = p.settings.flow.outlet_pressure;
  pressures(p, f, props, s);
  s.active_core_frictional_pressure_drop_pa = active_core_frictional_drop(p, f, props);
  heat_balance(p, f, mass_flux, props, s);
  if (step.dt > 0.0 && step.old != nullptr) transient_balance(p, f, mass_flux, props, step, s);
  extremes(p, f, mass_flux, props, s);
  s.closure_ranges = closure_ranges(p.grid, p.settings, f, props);
  return s;
}

}  // namespace pebsim::fluid
