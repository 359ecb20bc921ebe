#include "io/coupled_case.hpp"

#include <fmt/format.h>

#include <cmath>

namespace pebsim::io {

namespace {

/// Whether the case's [pebbles.kindN] have more than one radius.
bool distinct_kind_radii(const DemCase& c) {
  for (const auto& q : c.pebble.kinds)
    if (q.radius != c.pebble.kinds[0].radius) return true;
  return false;
}

/// The mix's Sauter mean diameter, 2 sum f r^3 / sum f r^2 (number fractions f) [m].
double mix_sauter_diameter(const DemCase& c) {
  double v = 0.0, a = 0.0;
  for (std::size_t q = 0; q < c.pebble.kinds.size(); ++q) {
    const double r = c.pebble.kinds[q].radius;
    v += c.pebble.fractions[q] * r * r * r;
    a += c.pebble.fractions[q] * r * r;
  }
  return 2.0 * v / a;
}

/// The coolant's power is the file's (docs/fuel.md): a fuel pebble left out would carry none.
void check_every_fuel_pebble_listed(const Table& root, const CoupledCase& k) {
  const auto& pp = k.fuel.pebble_power;
  if (pp.empty() || !k.fuel.enabled) return;
  const auto& fs = k.fuel.settings;
  std::vector<char> listed(static_cast<std::size_t>(k.dem.pebble_count), 0);
  for (std::int64_t id : pp.id)
    if (id >= 0 && id < k.dem.pebble_count) listed[static_cast<std::size_t>(id)] = 1;
  std::int64_t missing = 0, first = -1;
  for (std::int64_t id = 0; id < k.dem.pebble_count; ++id)
    if (!listed[static_cast<std::size_t>(id)] &&
        fs.kinds[fuel::kind_of(id, fs.seed, fs.fractions, fs.counts)].has_fuel())
      missing += 1, first = first < 0 ? id : first;
  if (missing > 0)
    root.table("fuel").fail_key(
        "pebble_power",
        fmt::format("'{}' leaves out {} fuel pebble(s), the first id {}: the file is the power "
                    "of the bed (the coolant's too), list every fuel pebble (0 W where none)",
                    pp.source, missing, first));
}

/// One radius: [fluid] pebble_diameter is twice it. Kinds of different radii: the closures take
/// each cell's Sauter diameter (docs/coupling.md); pebble_diameter (default: the mix's Sauter
/// diameter) is that of cells without pebbles.
void check_pebble_diameter(const Table& root, const CoupledCase& k) {
  const auto& c = k.dem;
  if (distinct_kind_radii(c)) return;
  const bool kinds = !c.kind_names.empty();
  const double d = 2.0 * (kinds ? c.pebble.kinds[0].radius : c.pebble.radius);
  if (std::abs(k.fluid.pebble.diameter - d) > 1e-9 * d)
    root.table("fluid").fail_key(
        "pebble_diameter",
        fmt::format("must equal twice {} radius = {} m in a coupled case",
                    kinds ? "the kinds' (one) [pebbles.kindN]" : "[pebbles]", d));
}

/// [properties.pebble] density is the solid's in the coolant's heat storage: the pebbles' one
/// density. Kinds of different densities: steady runs only (no storage there).
void check_pebble_density(const Table& root, const CoupledCase& k) {
  const auto& c = k.dem;
  double rho = c.pebble.density;
  if (!c.kind_names.empty()) {
    rho = c.pebble.kinds[0].density;
    for (std::size_t q = 1; q < c.pebble.kinds.size(); ++q) {
      if (c.pebble.kinds[q].density == rho) continue;
      if (k.coupling.settings.mode == coupling::CouplingSettings::Mode::transient)
        root.table("pebbles")
            .table(fmt::format("kind{}", q + 1))
            .fail_key("density",
                      fmt::format("= {} kg/m^3 differs from kind1's {} kg/m^3: a transient coupled "
                                  "run stores the solid's heat at one density ([properties.pebble] "
                                  "density); give the kinds one density, or run mode = \"steady\"",
                                  c.pebble.kinds[q].density, rho));
      return;  // steady: the coolant stores no solid heat
    }
  }
  if (std::abs(k.fluid.pebble.density - rho) > 1e-9 * rho)
    root.table("properties")
        .table("pebble")
        .fail_key("density", fmt::format("must equal {} density = {} kg/m^3 in a coupled case",
                                         c.kind_names.empty() ? "[pebbles]" : "the kinds'", rho));
}

void validate(const Table& root, const CoupledCase& k) {
  const auto& c = k.dem;
  if (root.has("buoyancy"))
    root.table("buoyancy")
        .fail_key("enabled",
                  "a coupled case takes the buoyancy from the coolant pressure (-V_p grad p "
                  "includes the hydrostatic head); remove the [buoyancy] table");
  if (c.insertion.method == "file")
    root.table("dem")
        .table("insertion")
        .fail_key("method",
                  "a coupled run fills with \"random\", \"saturated\" or \"lattice\" insertion");
  check_power_table_covers(root, k.fluid.power, c.cavity);
  for (std::int64_t id : k.fuel.pebble_power.id)
    if (id >= c.pebble_count)
      root.table("fuel").fail_key(
          "pebble_power",
          fmt::format("'{}': id {} is not a pebble of this bed (its ids are 0 to {})",
                      k.fuel.pebble_power.source, id, c.pebble_count - 1));
  check_every_fuel_pebble_listed(root, k);
  if (!k.fuel.enabled && !k.fuel.pebble_power.empty())
    root.table("fuel").fail_key("pebble_power", "is for [fuel] enabled = true; remove it");
  check_pebble_diameter(root, k);
  check_pebble_density(root, k);
  const Vec3 g = c.dem.gravity;
  if (std::abs(g.x) > 0.0 || std::abs(g.y) > 0.0 ||
      std::abs(-g.z - k.fluid.flow.gravity) > 1e-9 * k.fluid.flow.gravity)
    root.table("dem").fail_key(
        "gravity", fmt::format("must be [0, 0, -{}] (the [fluid] gravity) in a coupled case",
                               k.fluid.flow.gravity));
  if (k.coupling.settings.mode == coupling::CouplingSettings::Mode::transient &&
      k.coupling.settings.end_time > c.settle.max_time)
    root.table("coupling")
        .fail_key("end_time", fmt::format("exceeds dem.settle.max_time = {} s", c.settle.max_time));
}

}  // namespace

bool is_coupled_case(const CaseFile& file) {
  return file.root().has("coupling");
}

CoupledCase read_coupled_case(const CaseFile& file) {
  CoupledCase k{read_dem_case(file),
                read_fluid_settings(file.root()),
                read_coupling_config(file.root()),
                file.path(),
                {}};
  k.fuel = read_fuel_config(file.root(), k.dem.pebble.radius, k.fluid.pebble, &k.dem);
  if (distinct_kind_radii(k.dem)) {  // the closures take each cell's d_32 (docs/coupling.md)
    k.coupling.settings.cell_sauter_diameter = true;
    if (!file.root().table("fluid").has("pebble_diameter"))
      k.fluid.pebble.diameter = mix_sauter_diameter(k.dem);
  }
  file.reject_unknown_keys();
  validate(file.root(), k);
  k.dem.dem.added_mass_density =  // C_a rho_f at the inlet temperature (docs/coupling.md)
      k.coupling.settings.added_mass_coefficient *
      k.fluid.coolant.at(k.fluid.flow.inlet_temperature).density;
  return k;
}

}  // namespace pebsim::io
