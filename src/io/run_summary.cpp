#include "io/run_summary.hpp"

#include <algorithm>

#include "dem/bed_statistics.hpp"
#include "io/pebble_writers.hpp"

namespace pebsim::io {

const char* name(RunKind kind) {
  switch (kind) {
    case RunKind::dem:
      return "dem";
    case RunKind::flow:
      return "flow";
    case RunKind::coupled:
      return "coupled";
  }
  return "?";
}

const char* name(RunStatus status) {
  switch (status) {
    case RunStatus::running:
      return "running";
    case RunStatus::completed:
      return "completed";
    case RunStatus::interrupted:
      return "interrupted";
    case RunStatus::not_converged:
      return "not_converged";
    case RunStatus::failed:
      return "failed";
  }
  return "?";
}

BedSummary bed_summary(const dem::DemSystem& sys, const geometry::Cavity& cavity,
                       double pebble_radius, double wall_time_s,
                       const std::vector<std::string>& kind_names) {
  const dem::ParticleSet& P = sys.particles();
  const auto st = sys.contact_stats();
  BedSummary b;
  b.pebbles = static_cast<std::int64_t>(P.size());
  b.dem_steps = sys.steps();
  b.time_step_s = sys.time_step();
  b.rayleigh_time_step_s = sys.rayleigh_step();
  b.particle_steps_per_second = wall_time_s > 0 ? static_cast<double>(P.size()) *
                                                      static_cast<double>(sys.steps()) / wall_time_s
                                                : 0.0;
  b.bulk_margin_m = std::min(6.0 * pebble_radius, 0.25 * cavity.side().r_max());
  b.bulk_packing_fraction = dem::bulk_packing_fraction(P, cavity, b.bulk_margin_m);
  b.max_overlap_over_radius = st.max_overlap_over_radius;
  b.mean_coordination_number = st.mean_coordination;
  b.contact_friction_min = st.min_friction;
  b.contact_friction_mean = st.mean_friction;
  b.contact_friction_max = st.max_friction;
  b.kinetic_energy_per_pebble_j =
      sys.energy().kinetic() / static_cast<double>(std::max<std::size_t>(1, P.size()));
  b.pebbles_outside_cavity = static_cast<std::int64_t>(dem::pebbles_outside(P, cavity));
  b.pebble_radius_m = pebble_radius;
  const dem::WallLoads loads = sys.wall_loads();
  b.floor_load_z_n = loads.floor.z;
  b.ceiling_load_z_n = loads.ceiling.z;
  b.side_load_z_n = loads.side.z;
  b.floor_contacts = loads.floor_contacts;
  b.ceiling_contacts = loads.ceiling_contacts;
  b.side_contacts = loads.side_contacts;
  if (!kind_names.empty()) {
    for (const std::string& k : kind_names) b.pebbles_per_kind[k] = 0;  // absent kinds: 0
    for (const std::uint8_t k : P.kind) ++b.pebbles_per_kind[kind_names.at(k)];
  }
  if (P.size() > 0) {
    double top = -1e300, bottom = 1e300;
    for (std::size_t i = 0; i < P.size(); ++i) {
      top = std::max(top, P.position[i].z + P.radius[i]);
      bottom = std::min(bottom, P.position[i].z - P.radius[i]);
    }
    b.bed_top_z_m = top;
    b.bed_bottom_z_m = bottom;
  }
  return b;
}

CavitySummary cavity_summary(const geometry::Cavity& cavity) {
  CavitySummary c;
  c.floor_z_m = cavity.z_bottom();
  c.top_z_m = cavity.z_top();
  for (const auto& pt : cavity.side().points()) c.wall_profile_r_z_m.emplace_back(pt.r, pt.z);
  return c;
}

CoolantSummary coolant_summary(const fluid::FlowSolver& solver, const fluid::SolveReport& report) {
  const fluid::Grid& g = solver.grid();
  const fluid::Fields& f = solver.fields();
  CoolantSummary c;
  c.flow = solver.summary();
  c.solve = report;
  c.solve.history.clear();
  c.grid_radial_cells = g.nr();
  c.grid_axial_cells = g.nz();
  c.grid_dr_m = g.dr();
  c.grid_dz_m = g.dz();
  // The surface maxima over the cells with a solid phase (fields.hpp has_solid: T_s is a
  // placeholder elsewhere); the packing of the true solid fraction.
  double ts = 0.0, dts = -1e300, solid = 0.0, volume = 0.0;
  for (int cell = 0; cell < g.cell_count(); ++cell) {
    if (!g.active(cell)) continue;
    solid += fluid::true_solid_fraction(f, cell) * g.volume(cell);
    volume += g.volume(cell);
    if (!fluid::has_solid(f, cell)) continue;
    ts = std::max(ts, f.solid_temperature[cell]);
    dts = std::max(dts, f.solid_temperature[cell] - f.fluid_temperature[cell]);
  }
  c.max_pebble_surface_temperature_k = ts;
  c.max_surface_minus_fluid_k = dts > -1e300 ? dts : 0.0;
  c.mean_packing_fraction = volume > 0.0 ? solid / volume : 0.0;
  return c;
}

namespace {

void put_bed(nlohmann::json& j, const BedSummary& b) {
  j["pebbles"] = b.pebbles;
  j["dem_steps"] = b.dem_steps;
  j["time_step_s"] = b.time_step_s;
  j["rayleigh_time_step_s"] = b.rayleigh_time_step_s;
  j["particle_steps_per_second"] = b.particle_steps_per_second;
  j["bulk_packing_fraction"] = b.bulk_packing_fraction;
  j["bulk_packing_margin_m"] = b.bulk_margin_m;
  j["max_overlap_over_radius"] = b.max_overlap_over_radius;
  j["mean_coordination_number"] = b.mean_coordination_number;
  j["contact_friction_min"] = b.contact_friction_min;
  j["contact_friction_mean"] = b.contact_friction_mean;
  j["contact_friction_max"] = b.contact_friction_max;
  j["kinetic_energy_per_pebble_j"] = b.kinetic_energy_per_pebble_j;
  j["pebbles_outside_cavity"] = b.pebbles_outside_cavity;
  j["pebble_radius_m"] = b.pebble_radius_m;
  if (b.bed_top_z_m) j["bed_top_z_m"] = *b.bed_top_z_m;
  if (b.bed_bottom_z_m) j["bed_bottom_z_m"] = *b.bed_bottom_z_m;
  if (b.settled) j["settled"] = *b.settled;
  if (b.memory_bytes_per_pebble) j["memory_bytes_per_pebble"] = *b.memory_bytes_per_pebble;
  j["wall_loads"] = {{"floor_z_n", b.floor_load_z_n},
                     {"ceiling_z_n", b.ceiling_load_z_n},
                     {"side_z_n", b.side_load_z_n},
                     {"floor_contacts", b.floor_contacts},
                     {"ceiling_contacts", b.ceiling_contacts},
                     {"side_contacts", b.side_contacts}};
  if (!b.pebbles_per_kind.empty()) j["pebbles_per_kind"] = b.pebbles_per_kind;
}

void put_cavity(nlohmann::json& j, const CavitySummary& c) {
  j["floor_z_m"] = c.floor_z_m;
  j["cavity_top_z_m"] = c.top_z_m;
  j["top_z_m"] = c.top_z_m;  // deprecated alias of cavity_top_z_m
  nlohmann::json profile = nlohmann::json::array();
  for (const auto& [r, z] : c.wall_profile_r_z_m) profile.push_back({r, z});
  j["wall_profile_r_z_m"] = profile;
}

void put_coolant(nlohmann::json& j, const CoolantSummary& c) {
  const fluid::FlowSummary& s = c.flow;
  j["mass_flow_kg_s"] = s.mass_flow_kg_s;
  j["bypass_mass_flow_kg_s"] = s.bypass_mass_flow_kg_s;
  j["pressure_drop_pa"] = s.pressure_drop_pa;
  j["frictional_pressure_drop_pa"] = s.frictional_pressure_drop_pa;
  j["hydrostatic_pressure_drop_pa"] = s.hydrostatic_pressure_drop_pa;
  j["active_core_frictional_pressure_drop_pa"] = s.active_core_frictional_pressure_drop_pa;
  j["power_w"] = s.power_w;
  j["wall_heat_loss_w"] = s.wall_heat_loss_w;
  j["inlet_temperature_k"] = s.inlet_temperature_k;
  j["bed_outlet_temperature_k"] = s.bed_outlet_temperature_k;
  j["outlet_mixed_temperature_k"] = s.outlet_mixed_temperature_k;
  j["energy_balance_relative_error"] = s.energy_balance_relative_error;
  if (s.time_step_s > 0.0) {  // the last transient step's books (docs/outputs.md)
    j["energy_balance_time_step_s"] = s.time_step_s;
    j["outlet_heat_flow_w"] = s.outlet_heat_flow_w;
    j["stored_heat_rate_w"] = s.stored_heat_rate_w;
  }
  j["max_pebble_surface_temperature_k"] = c.max_pebble_surface_temperature_k;
  j["max_solid_temperature_k"] = c.max_pebble_surface_temperature_k;  // alias (SPEC name)
  j["max_fluid_temperature_k"] = s.max_fluid_temperature_k;
  j["max_surface_minus_fluid_k"] = c.max_surface_minus_fluid_k;
  j["max_solid_minus_fluid_k"] = c.max_surface_minus_fluid_k;  // alias (SPEC name)
  j["max_cell_mass_imbalance"] = s.max_cell_mass_imbalance;
  j["coolant_density_min_kg_m3"] = s.min_coolant_density_kg_m3;
  j["coolant_density_max_kg_m3"] = s.max_coolant_density_kg_m3;
  j["mean_packing_fraction"] = c.mean_packing_fraction;
  j["grid_radial_cells"] = c.grid_radial_cells;
  j["grid_axial_cells"] = c.grid_axial_cells;
  j["grid_dr_m"] = c.grid_dr_m;
  j["grid_dz_m"] = c.grid_dz_m;
  j["solver_converged"] = c.solve.converged;
  j["solver_flow_iterations"] = c.solve.flow_iterations;
  j["solver_energy_iterations"] = c.solve.energy_iterations;
  j["solver_velocity_residual"] = c.solve.last.velocity_change;
  j["solver_mass_residual"] = c.solve.last.mass_imbalance;
  j["solver_temperature_residual_k"] = c.solve.last.temperature_change;
  nlohmann::json ranges = nlohmann::json::array();
  for (const fluid::RangeExcursion& e : s.closure_ranges)
    ranges.push_back({{"closure", e.closure},
                      {"quantity", e.quantity},
                      {"region", e.region},
                      {"side", e.side},
                      {"cells", e.cells},
                      {"extreme", e.extreme},
                      {"min", e.min},
                      {"max", e.max}});
  j["closure_ranges"] = ranges;
}

void put_coupling(nlohmann::json& j, const CouplingSummary& c) {
  nlohmann::json cj;
  cj["mode"] = c.mode;
  cj["exchange_interval_steps"] = c.exchange_interval_steps;
  cj["exchanges"] = c.exchanges;
  cj["converged"] = c.converged;
  cj["converged_exchanges_required"] = c.converged_exchanges_required;
  cj["window_exchanges"] = c.window_exchanges;
  cj["convergence_window_s"] = c.convergence_window_s;
  if (c.window_porosity_drift) {
    cj["window_porosity_drift"] = *c.window_porosity_drift;
    cj["window_solid_temperature_drift_k"] = *c.window_solid_temperature_drift_k;
    cj["window_pressure_drop_drift"] = *c.window_pressure_drop_drift;
    cj["window_max_kinetic_energy_per_pebble_j"] = *c.window_max_kinetic_energy_per_pebble_j;
  }
  cj["kinetic_energy_tolerance_j"] = c.kinetic_energy_tolerance_j;
  cj["porosity_tolerance"] = c.porosity_tolerance;
  cj["temperature_tolerance_k"] = c.temperature_tolerance_k;
  cj["pressure_tolerance"] = c.pressure_tolerance;
  cj["last_max_porosity_change"] = c.last_max_porosity_change;
  cj["last_max_solid_temperature_change_k"] = c.last_max_solid_temperature_change_k;
  cj["last_pressure_drop_change"] = c.last_pressure_drop_change;
  cj["solid_volume_relative_error"] = c.solid_volume_relative_error;
  cj["clamped_cells"] = c.clamped_cells;
  cj["force_interpolation"] = "exact-volume weights (cell_map)";
  if (c.min_drag_relaxation_time_s) {
    cj["min_drag_relaxation_time_s"] = *c.min_drag_relaxation_time_s;
    cj["exchange_interval_over_drag_relaxation_time"] =
        *c.exchange_interval_over_drag_relaxation_time;
    cj["time_step_over_drag_relaxation_time"] = *c.time_step_over_drag_relaxation_time;
  }
  if (c.end_time_s) cj["end_time_s"] = *c.end_time_s;
  j["coupling"] = cj;
  j["max_interpolated_pebble_surface_temperature_k"] =
      c.max_interpolated_pebble_surface_temperature_k;
  j["max_pebble_temperature_k"] = c.max_interpolated_pebble_surface_temperature_k;  // alias
  j["dem_wall_time_s"] = c.dem_wall_time_s;
  j["exchange_wall_time_s"] = c.exchange_wall_time_s;
  j["insertion_wall_time_s"] = c.insertion_wall_time_s;
  j["output_wall_time_s"] = c.output_wall_time_s;
  j["restarted_from"] = c.restarted_from;
}

void put_hottest(nlohmann::json& j, const std::string& key, const HottestPebble& h) {
  j[key + "_k"] = h.temperature_k;
  j[key + "_pebble_id"] = h.pebble_id;
  j[key + "_position_m"] = {h.x_m, h.y_m, h.z_m};
}

/// summary.json's per_kind: each kind's count, maxima with their pebbles and powers.
nlohmann::json per_kind_json(const std::map<std::string, KindFuelSummary>& kinds) {
  nlohmann::json out = nlohmann::json::object();
  for (const auto& [name, k] : kinds) {
    nlohmann::json o;
    o["pebbles"] = k.pebbles;
    const auto put = [&](const std::string& key, const HottestPebble& h) {
      o[key + "_k"] = h.temperature_k;
      o[key + "_pebble_id"] = h.pebble_id;
    };
    put("max_surface_temperature", k.max_surface);
    put("max_centre_temperature", k.max_centre);
    if (k.has_fuel) {  // a graphite kind has neither
      put("max_fuel_temperature", k.max_fuel);
      put("max_kernel_temperature", k.max_kernel);
    }
    o["max_power_w"] = k.max_power_w;
    o["mean_power_w"] = k.mean_power_w;
    out[name] = o;
  }
  return out;
}

void put_fuel(nlohmann::json& j, const FuelSummary& f) {
  j["fuel_profiles"] = f.profiles;
  j["fuel_nodes"] = f.nodes;
  j["fuel_zone_outer_radius_m"] = f.fuel_zone_outer_radius_m;
  put_hottest(j, "max_fuel_temperature", f.max_fuel);
  put_hottest(j, "max_kernel_temperature", f.max_kernel);
  // The hottest surface's value is max_interpolated_pebble_surface_temperature_k (coupling part).
  j["max_interpolated_pebble_surface_temperature_pebble_id"] = f.max_surface.pebble_id;
  j["max_interpolated_pebble_surface_temperature_position_m"] = {
      f.max_surface.x_m, f.max_surface.y_m, f.max_surface.z_m};
  j["max_pebble_centre_temperature_k"] = f.max_pebble_centre_temperature_k;
  j["pebble_power_w"] = f.pebble_power_w;
  j["max_pebble_power_w"] = f.max_pebble_power_w;
  j["unassigned_power_w"] = f.unassigned_power_w;
  j["pebbles_per_kind"] = f.pebbles_per_kind;
  j["per_kind"] = per_kind_json(f.per_kind);
}

}  // namespace

nlohmann::json to_json(const RunSummary& s) {
  nlohmann::json j;
  j["kind"] = name(s.kind);
  j["status"] = name(s.status);
  if (!s.error.empty()) j["error"] = s.error;
  if (!s.failed_in_phase.empty()) j["failed_in_phase"] = s.failed_in_phase;
  if (!s.interrupted_in_phase.empty()) j["interrupted_in_phase"] = s.interrupted_in_phase;
  if (!s.interrupted_in.empty()) j["interrupted_in"] = s.interrupted_in;
  if (!s.case_name.empty()) j["case"] = s.case_name;
  j["case_file"] = s.case_file;
  j["threads"] = s.threads;
  if (!s.simd.empty()) j["simd"] = s.simd;
  j["simulated_time_s"] = s.simulated_time_s;
  j["wall_time_s"] = s.wall_time_s;
  if (s.bed) put_bed(j, *s.bed);
  if (s.cavity) put_cavity(j, *s.cavity);
  if (s.dense_phase) {
    j["dense_phase_steps"] = s.dense_phase->steps;
    j["dense_phase_wall_time_s"] = s.dense_phase->wall_time_s;
    j["dense_phase_particle_steps_per_second"] = s.dense_phase->particle_steps_per_second;
  }
  if (s.coolant) put_coolant(j, *s.coolant);
  if (s.coupling) put_coupling(j, *s.coupling);
  if (s.fuel) put_fuel(j, *s.fuel);
  return j;
}

void write_summary(const std::string& path, const RunSummary& s) {
  write_json(path, to_json(s));
}

}  // namespace pebsim::io
