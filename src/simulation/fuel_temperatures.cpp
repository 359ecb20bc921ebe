#include "simulation/fuel_temperatures.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <fstream>

#include "core/error.hpp"
#include "coupling/fluid_force.hpp"

namespace pebsim::simulation {

std::vector<double> pebble_powers(const coupling::CellMap& m, const fluid::Fields& f,
                                  const std::vector<double>& weight) {
  const std::size_t n = m.offset.size() - 1;
  auto w = [&](std::size_t i) { return weight.empty() ? 1.0 : weight[i]; };
  std::vector<double> fuel_volume(f.power.size(), 0.0), power(n, 0.0);
  for (std::size_t i = 0; i < n; ++i)
    for (auto k = m.offset[i]; k < m.offset[i + 1]; ++k)
      fuel_volume[m.cell[k]] += w(i) * m.volume[k];
  for (std::size_t i = 0; i < n; ++i)
    for (auto k = m.offset[i]; k < m.offset[i + 1]; ++k) {
      const int c = m.cell[k];
      // The solver's power density per unit solid volume uses the clamped porosity; carried to
      // the real pebble volume by solid_fraction / (1 - eps_clamped) (1 where not clamped).
      const double clamp = m.solid_fraction[c] / std::max(1.0 - f.porosity[c], 1e-300);
      if (fuel_volume[c] > 0.0)
        power[i] += w(i) * m.volume[k] * f.power[c] * clamp / fuel_volume[c];
    }
  return power;
}

FuelTemperatures::FuelTemperatures(const fuel::FuelSettings& settings, bool transient,
                                   const io::PebblePowerFile& powers, double total_power)
    : bed_(settings), transient_(transient), dem_kinds_(settings.dem_kinds) {
  if (powers.empty()) return;
  double sum = 0.0;
  for (std::size_t k = 0; k < powers.id.size(); ++k) {
    if (powers.power[k] > 0.0 && !bed_.is_fuel(powers.id[k]))
      fail(
          "pebble power file '{}': pebble {} is a {} pebble (no fuel) but is given {} W; give it "
          "0 or leave it out",
          powers.source, powers.id[k], bed_.model(bed_.kind(powers.id[k])).structure().name,
          powers.power[k]);
    sum += powers.power[k];
  }
  if (powers.normalise && !(sum > 0.0))
    fail("pebble power file '{}': the powers sum to {} W, nothing to normalise to {} W",
         powers.source, sum, total_power);
  const double scale = powers.normalise ? total_power / sum : 1.0;
  for (std::size_t k = 0; k < powers.id.size(); ++k)
    listed_[powers.id[k]] = scale * powers.power[k];
}

std::vector<double> FuelTemperatures::listed_power_by_id(std::int64_t count) const {
  if (listed_.empty()) return {};
  std::vector<double> by_id(static_cast<std::size_t>(std::max<std::int64_t>(count, 0)), 0.0);
  for (const auto& [id, P] : listed_)
    if (id >= 0 && id < count) by_id[static_cast<std::size_t>(id)] = P;
  return by_id;
}

void FuelTemperatures::update(const dem::ParticleSet& p, const coupling::CellMap& m,
                              const fluid::Fields& f, coupling::FieldUpdate how, double dt) {
  const std::vector<double> surface = coupling::pebble_temperatures(m, f);
  const std::vector<double> power = powers(p, m, f);
  if (how == coupling::FieldUpdate::advance && dt > 0.0)
    bed_.step(p.id, surface, power, dt);
  else
    bed_.solve_steady(p.id, surface, power, how != coupling::FieldUpdate::steady);
}

std::vector<double> FuelTemperatures::powers(const dem::ParticleSet& p, const coupling::CellMap& m,
                                             const fluid::Fields& f) {
  std::vector<double> weight(p.size());
  for (std::size_t i = 0; i < p.size(); ++i) {
    // One list of kinds: the fuel's kind of a pebble is its DEM kind (the same draw).
    if (dem_kinds_ && bed_.kind(p.id[i]) != p.kind[i])
      fail("pebble {}: fuel kind {} differs from its DEM kind {} (the kinds' draws disagree)",
           p.id[i], bed_.kind(p.id[i]), static_cast<int>(p.kind[i]));
    weight[i] = bed_.power_weight(p.id[i]);
  }
  std::vector<double> power = pebble_powers(m, f, weight);
  if (!listed_.empty())  // [fuel] pebble_power: the file's power replaces the cell share
    for (std::size_t i = 0; i < p.size(); ++i)
      if (const auto it = listed_.find(p.id[i]); it != listed_.end()) power[i] = it->second;
  return power;
}

io::PebbleFuelColumns FuelTemperatures::columns(const dem::ParticleSet& p) const {
  io::PebbleFuelColumns c;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const fuel::PebbleTemperatures t = bed_.temperatures(p.id[i]);
    c.surface_temperature.push_back(t.surface);
    c.centre_temperature.push_back(t.centre);
    c.max_fuel_temperature.push_back(t.max_fuel);
    c.max_kernel_temperature.push_back(t.max_kernel);
    c.power.push_back(t.power);
    const int kind = bed_.kind(p.id[i]);
    c.kind.push_back(bed_.model(kind).structure().name);
    c.kind_index.push_back(kind);
  }
  return c;
}

namespace {
void keep_max(io::HottestPebble& h, double T, const dem::ParticleSet& p, std::size_t i) {
  if (h.pebble_id >= 0 && !(T > h.temperature_k)) return;
  h = {T, p.id[i], p.position[i].x, p.position[i].y, p.position[i].z};
}

/// Pebble i of temperatures t into its kind's maxima and power sum (the mean is made at the end).
void add_to_kind(io::KindFuelSummary& k, const fuel::PebbleTemperatures& t, bool fuel,
                 const dem::ParticleSet& p, std::size_t i) {
  ++k.pebbles;
  k.has_fuel = fuel;
  keep_max(k.max_surface, t.surface, p, i);
  keep_max(k.max_centre, t.centre, p, i);
  if (fuel) {
    keep_max(k.max_fuel, t.max_fuel, p, i);
    keep_max(k.max_kernel, t.max_kernel, p, i);
  }
  k.max_power_w = std::max(k.max_power_w, t.power);
  k.mean_power_w += t.power;
}
}  // namespace

io::FuelSummary FuelTemperatures::summary(const dem::ParticleSet& p, const fluid::Fields& f) const {
  io::FuelSummary s;
  s.profiles = transient_ ? "transient" : "steady";
  s.nodes = bed_.model().nodes();
  for (const auto& z : bed_.model().structure().zones)
    if (z.role == fuel::ZoneRole::fuel) s.fuel_zone_outer_radius_m = z.outer_radius;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const fuel::PebbleTemperatures t = bed_.temperatures(p.id[i]);
    const std::string& kind = bed_.model(bed_.kind(p.id[i])).structure().name;
    ++s.pebbles_per_kind[kind];
    add_to_kind(s.per_kind[kind], t, bed_.is_fuel(p.id[i]), p, i);
    if (bed_.is_fuel(p.id[i])) {
      keep_max(s.max_fuel, t.max_fuel, p, i);
      keep_max(s.max_kernel, t.max_kernel, p, i);
    }
    keep_max(s.max_surface, t.surface, p, i);
    s.max_pebble_centre_temperature_k = std::max(s.max_pebble_centre_temperature_k, t.centre);
    s.pebble_power_w += t.power;
    s.max_pebble_power_w = std::max(s.max_pebble_power_w, t.power);
  }
  for (auto& [name, k] : s.per_kind) k.mean_power_w /= static_cast<double>(k.pebbles);
  double total = 0.0;
  for (double q : f.power) total += q;
  s.unassigned_power_w = total - s.pebble_power_w;
  return s;
}

void FuelTemperatures::write_profile_csv(const std::string& path, const dem::ParticleSet& p) const {
  std::int64_t hottest = -1;
  double T_max = -1e300;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const double T = bed_.temperatures(p.id[i]).max_fuel;
    if (bed_.is_fuel(p.id[i]) && T > T_max) T_max = T, hottest = p.id[i];
  }
  std::ofstream os(path);
  if (!os) fail("cannot write '{}' (is the output folder writable?)", path);
  os << "pebble_id,r_m,temperature_k,zone\n";
  if (hottest < 0) return;
  const auto& model = bed_.model(bed_.kind(hottest));
  const auto T = bed_.profile(hottest);
  const auto& zones = model.structure().zones;
  for (int k = 0; k < model.nodes(); ++k) {
    const double r = model.radii()[k];
    std::size_t z = 0;
    while (z + 1 < zones.size() && r > zones[z].outer_radius * (1 + 1e-12)) ++z;
    os << fmt::format("{},{:.9g},{:.6f},{}\n", hottest, r, T[k],
                      zones[z].role == fuel::ZoneRole::fuel ? "fuel" : "graphite");
  }
}

}  // namespace pebsim::simulation
