// The physics fingerprint of a coupled case (checkpoint.hpp, docs/reliability.md "Checkpoints").
#include <fmt/format.h>

#include <string>
#include <vector>

#include "dem/contact_law.hpp"
#include "fluid/models.hpp"
#include "simulation/checkpoint.hpp"

namespace pebsim::simulation {

namespace {

template <typename Names, typename Enum>
std::string name_of(const Names& names, Enum e) {
  const auto k = static_cast<std::size_t>(e);
  return k < names.size() ? names[k] : std::to_string(k);
}

void add_contact(nlohmann::json& f, const std::string& table, const dem::ContactSettings& c) {
  f[table + ".damping"] = name_of(dem::damping_model_names(), c.damping);
  f[table + ".tangential"] = name_of(dem::tangential_model_names(), c.tangential);
  f[table + ".restitution"] = c.restitution;
  f[table + ".friction"] = c.friction;
  f[table + ".stiffness_ratio"] = c.stiffness_ratio;
}

/// [pebbles.kindN] (only with kinds: fingerprints of cases without them unchanged): the seed of
/// the draw, the pair rule and the given pair values, each kind's fraction (or count), radius,
/// density, material and coefficients.
void add_dem_kinds(nlohmann::json& f, const io::DemCase& c) {
  if (c.kind_names.empty()) return;
  f["pebbles.kind_seed"] = c.pebble.kind_seed;
  f["dem.contact.kind_pair_rule"] = dem::kind_pair_rules().name(c.dem.kind_pair_rule);
  // The case's own pair values (only where given: fingerprints without them unchanged).
  const auto pairs = [&](const char* key, const std::vector<dem::KindPairValue>& given) {
    if (given.empty()) return;
    nlohmann::json rows = nlohmann::json::array();
    for (const dem::KindPairValue& v : given)
      rows.push_back({c.kind_names.at(v.a), c.kind_names.at(v.b), v.value});
    f[key] = rows;
  };
  pairs("dem.contact.restitution_pairs", c.dem.restitution_pairs);
  pairs("dem.contact.friction_pairs", c.dem.friction_pairs);
  for (std::size_t k = 0; k < c.kind_names.size(); ++k) {
    const std::string key = fmt::format("pebbles.kind{}.", k + 1);
    f[key + "name"] = c.kind_names[k];
    if (c.pebble.counts.empty())  // fraction mixes: fingerprints as before counts existed
      f[key + "fraction"] = c.pebble.fractions[k];
    else
      f[key + "count"] = c.pebble.counts[k];
    f[key + "radius"] = c.pebble.kinds[k].radius;
    f[key + "density"] = c.pebble.kinds[k].density;
    f[key + "youngs_modulus"] = c.dem.kind_materials[k].youngs_modulus;
    f[key + "poisson_ratio"] = c.dem.kind_materials[k].poisson_ratio;
    f[key + "restitution"] = c.dem.kind_contacts[k].restitution;
    f[key + "friction"] = c.dem.kind_contacts[k].friction;
    f[key + "wall_restitution"] = c.dem.kind_contacts[k].wall_restitution;
    f[key + "wall_friction"] = c.dem.kind_contacts[k].wall_friction;
  }
}

/// The geometry, pebbles, walls, contact and insertion of the fingerprint.
void add_dem_part(nlohmann::json& f, const io::DemCase& c) {
  // Geometry: the cavity as built (presets resolved).
  nlohmann::json profile = nlohmann::json::array();
  for (const auto& pt : c.cavity.side().points()) profile.push_back({pt.r, pt.z});
  f["geometry.wall_profile"] = profile;
  f["geometry.floor_z"] = c.cavity.floor().z;
  f["geometry.ceiling_z"] =
      c.cavity.ceiling() ? nlohmann::json(c.cavity.ceiling()->z) : nlohmann::json(nullptr);
  f["geometry.active_core.radius"] = c.cavity.active_core().radius;
  f["geometry.active_core.z_bottom"] = c.cavity.active_core().z_bottom;
  f["geometry.active_core.z_top"] = c.cavity.active_core().z_top;
  // Pebbles, walls and the DEM.
  f["pebbles.count"] = c.pebble_count;
  f["pebbles.radius"] = c.pebble.radius;
  f["pebbles.radius_spread"] = c.pebble.radius_spread;
  f["pebbles.density"] = c.pebble.density;
  f["pebbles.youngs_modulus"] = c.dem.pebble_material.youngs_modulus;
  f["pebbles.poisson_ratio"] = c.dem.pebble_material.poisson_ratio;
  f["walls.youngs_modulus"] = c.dem.wall_material.youngs_modulus;
  f["walls.poisson_ratio"] = c.dem.wall_material.poisson_ratio;
  f["dem.time_step"] = c.dem.time_step;
  f["dem.gravity"] = {c.dem.gravity.x, c.dem.gravity.y, c.dem.gravity.z};
  f["dem.skin"] = c.dem.skin;
  f["dem.sort_interval"] = c.dem.sort_interval;
  add_contact(f, "dem.contact", c.dem.pebble_contact);
  add_contact(f, "dem.wall_contact", c.dem.wall_contact);
  f["dem.insertion.method"] = c.insertion.method;
  f["dem.insertion.z_min"] = c.insertion.region.z_min;
  f["dem.insertion.z_max"] = c.insertion.region.z_max;
  f["dem.insertion.initial_speed"] = c.insertion.region.max_speed;
  f["dem.insertion.seed"] = c.insertion.seed;
  f["dem.insertion.batch_interval"] = c.insertion.batch_interval;
  add_dem_kinds(f, c);
}

/// The exchange and the coolant grid.
void add_coupling_part(nlohmann::json& f, const io::CouplingConfig& cc) {
  // The exchange.
  const auto& cs = cc.settings;
  f["coupling.mode"] =
      cs.mode == coupling::CouplingSettings::Mode::transient ? "transient" : "steady";
  f["coupling.exchange_interval"] = cs.exchange_interval;
  f["coupling.min_porosity"] = cs.min_porosity;
  f["coupling.max_porosity"] = cs.max_porosity;
  if (!cs.heat_during_fill) f["coupling.heat_during_fill"] = false;  // absent: true (older runs)
  f["fluid.grid.dr"] = cc.grid.dr;
  f["fluid.grid.dz"] = cc.grid.dz;
  f["fluid.grid.outer_radius"] = cc.grid.outer_radius;
}

/// The coolant flow and solver.
void add_flow_part(nlohmann::json& f, const fluid::FluidSettings& fl) {
  // The coolant: flow, solver (the fields, hence the forces, depend on its tolerances), heat,
  // power, properties.
  // The case's total flow (the bed's share plus the bypass).
  f["fluid.mass_flow_rate"] = fl.flow.mass_flow_rate + fl.flow.bypass_mass_flow_rate();
  if (fl.flow.bypass_fraction > 0.0) f["fluid.bypass_fraction"] = fl.flow.bypass_fraction;
  f["fluid.inlet_temperature"] = fl.flow.inlet_temperature;
  f["fluid.outlet_pressure"] = fl.flow.outlet_pressure;
  f["fluid.gravity"] = fl.flow.gravity;
  f["fluid.drag"] = name_of(fluid::drag_law_names(), fl.flow.drag);
  // Only the regions a case names: fingerprints of cases without [fluid.drag_regions] unchanged.
  const auto& rd = fl.flow.drag_regions;
  for (const auto& [key, law] : {std::pair{"fluid.drag_regions.active_core", rd.active_core},
                                 std::pair{"fluid.drag_regions.cone", rd.cone},
                                 std::pair{"fluid.drag_regions.chute", rd.chute}})
    if (law) f[key] = name_of(fluid::drag_law_names(), *law);
  // Downward flow and the gas pressure only when used: fingerprints of salt cases unchanged.
  if (fl.flow.direction != fluid::FlowDirection::up) f["fluid.flow_direction"] = "down";
  f["fluid.inertia"] = fl.flow.inertia;
  f["fluid.effective_viscosity"] = fl.flow.effective_viscosity;
  f["fluid.pebble_diameter"] = fl.pebble.diameter;
  f["fluid.solver.max_iterations"] = fl.solver.max_iterations;
  f["fluid.solver.tolerance"] = fl.solver.tolerance;
  f["fluid.solver.energy_tolerance"] = fl.solver.energy_tolerance;
  f["fluid.solver.relaxation"] = fl.solver.relaxation;
}

/// Heat, power and properties.
void add_heat_part(nlohmann::json& f, const fluid::FluidSettings& fl) {
  const auto& h = fl.heat;
  f["heat.enabled"] = h.enabled;
  f["heat.nusselt"] = name_of(fluid::nusselt_law_names(), h.nusselt);
  f["heat.bed_conductivity"] = name_of(fluid::bed_conductivity_law_names(), h.bed_conductivity);
  f["heat.dispersion"] = name_of(fluid::dispersion_law_names(), h.dispersion);
  f["heat.conductivity"] = h.constant_bed_conductivity;
  f["heat.emissivity"] = h.zehner_schlunder.emissivity;
  f["heat.solid_conduction"] = name_of(fluid::solid_conduction_names(), h.solid_conduction);
  f["heat.scheme"] = name_of(fluid::convection_scheme_names(), h.scheme);
  f["heat.wall_heat_loss"] = h.wall_heat_loss;
  f["heat.reflector_thickness"] = h.reflector_thickness;
  f["heat.reflector_conductivity"] = h.reflector_conductivity;
  f["heat.ambient_temperature"] = h.ambient_temperature;
  f["power.total"] = fl.power.total_power;
  f["power.axial_shape"] = name_of(fluid::axial_power_shape_names(), fl.power.shape);
  f["power.extrapolation_length"] = fl.power.extrapolation_length;
  if (fl.power.shape == fluid::AxialPowerShape::table) {  // the table's values, not its name
    std::uint64_t h = 1469598103934665603ull;             // FNV-1a over the mesh and densities
    for (const auto* v : {&fl.power.table.r, &fl.power.table.z, &fl.power.table.density})
      for (double x : *v)
        for (std::size_t b = 0; b < sizeof x; ++b)
          h = (h ^ reinterpret_cast<const unsigned char*>(&x)[b]) * 1099511628211ull;
    f["power.table_hash"] = h;
    f["power.normalise"] = fl.power.normalise;
  }
  f["properties.coolant_model"] = name_of(fluid::coolant_law_names(), fl.coolant.law);
  if (fl.coolant.law == fluid::CoolantLaw::helium) f["properties.pressure"] = fl.coolant.pressure;
  f["properties.coolant.density"] = fl.coolant.constants.density;
  f["properties.coolant.viscosity"] = fl.coolant.constants.viscosity;
  f["properties.coolant.specific_heat"] = fl.coolant.constants.specific_heat;
  f["properties.coolant.conductivity"] = fl.coolant.constants.conductivity;
  f["properties.pebble_model"] = name_of(fluid::pebble_law_names(), fl.pebble.law);
  f["properties.pebble.density"] = fl.pebble.density;
  f["properties.pebble.specific_heat"] = fl.pebble.specific_heat;
  f["properties.pebble.conductivity"] = fl.pebble.conductivity;
}

}  // namespace

nlohmann::json physics_fingerprint(const io::DemCase& c, const fluid::FluidSettings& fl,
                                   const io::CouplingConfig& cc) {
  nlohmann::json f = nlohmann::json::object();
  add_dem_part(f, c);
  add_coupling_part(f, cc);
  add_flow_part(f, fl);
  add_heat_part(f, fl);
  // Through text, as it is stored: compares equal to a fingerprint read back from the file.
  return nlohmann::json::parse(f.dump());
}

void add_pebble_power(nlohmann::json& fingerprint, const std::vector<double>& power_by_id) {
  if (power_by_id.empty()) return;
  std::uint64_t h = 1469598103934665603ull;  // FNV-1a, as the power table's
  for (double x : power_by_id)
    for (std::size_t b = 0; b < sizeof x; ++b)
      h = (h ^ reinterpret_cast<const unsigned char*>(&x)[b]) * 1099511628211ull;
  fingerprint["fuel.pebble_power_hash"] = h;
  // Through text, as it is stored (the fingerprint is compared with one read back).
  fingerprint = nlohmann::json::parse(fingerprint.dump());
}

void add_fuel_kinds(nlohmann::json& fingerprint, const fuel::FuelSettings& fuel) {
  if (!fuel.dem_kinds) return;
  for (std::size_t k = 0; k < fuel.kinds.size(); ++k) {
    const std::string key = fmt::format("pebbles.kind{}.", k + 1);
    double core = 0.0, fuel_radius = 0.0;
    for (std::size_t z = 0; z < fuel.kinds[k].zones.size(); ++z)
      if (fuel.kinds[k].zones[z].role == fuel::ZoneRole::fuel) {
        fuel_radius = fuel.kinds[k].zones[z].outer_radius;
        core = fuel.kinds[k].inner_radius(z);
      }
    fingerprint[key + "fuel_radius"] = fuel_radius;
    fingerprint[key + "core_radius"] = core;
    fingerprint[key + "power_share"] = fuel.power_shares.empty() ? 1.0 : fuel.power_shares[k];
  }
  fingerprint = nlohmann::json::parse(fingerprint.dump());  // through text, as stored
}

std::string fingerprint_differences(const nlohmann::json& checkpoint, const nlohmann::json& now) {
  std::vector<std::string> keys;
  for (const auto& [key, value] : checkpoint.items()) keys.push_back(key);
  for (const auto& [key, value] : now.items())
    if (!checkpoint.contains(key)) keys.push_back(key);
  std::string out;
  for (const auto& key : keys) {
    const auto a = checkpoint.find(key);
    const auto b = now.find(key);
    const std::string va = a == checkpoint.end() ? "(absent)" : a->dump();
    const std::string vb = b == now.end() ? "(absent)" : b->dump();
    if (a != checkpoint.end() && b != now.end() && *a == *b) continue;
    out += fmt::format("{}{}: checkpoint {}, case {}", out.empty() ? "" : "; ", key, va, vb);
  }
  return out;
}

}  // namespace pebsim::simulation
