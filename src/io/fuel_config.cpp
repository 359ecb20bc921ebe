#include "io/fuel_config.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <set>
#include <sstream>

#include "core/error.hpp"
#include "io/csv_rows.hpp"

namespace pebsim::io {

namespace {

/// `key` (a constant), `key`_table or `key`_law (a named correlation; `fast_fluence` [n/m^2] is
/// [fuel] fast_fluence, for the fluence-dependent one).
fuel::Conductivity read_conductivity(const Table& t, const std::string& key, double fallback,
                                     double fast_fluence) {
  const std::string table_key = key + "_table", law_key = key + "_law";
  if (t.has(law_key)) {  // a named correlation (docs/fuel.md, "Materials")
    for (const std::string& other : {key, table_key})
      if (t.has(other))
        t.fail_key(other, fmt::format("give one of {}, {} or {}", key, table_key, law_key));
    const auto law = t.choice(law_key, fuel::graphite_correlations(),
                              fuel::GraphiteCorrelation::gontard_nabielek);
    return law == fuel::GraphiteCorrelation::thermix_htr10
               ? fuel::Conductivity::thermix_htr10(fast_fluence)
               : fuel::Conductivity::gontard_nabielek();
  }
  if (t.has(table_key)) {
    if (t.has(key)) t.fail_key(key, fmt::format("give either {} or {}, not both", key, table_key));
    const auto points = t.pairs(table_key, {});
    std::vector<double> T, k;
    for (const auto& [a, b] : points) {
      if (!(b > 0.0))
        t.fail_key(table_key, fmt::format("conductivity {} W/(m K) at {} K must be > 0", b, a));
      if (!T.empty() && !(a > T.back()))
        t.fail_key(table_key, "temperatures must increase: [[T_K, k_W_per_m_K], ...]");
      T.push_back(a), k.push_back(b);
    }
    if (T.empty()) t.fail_key(table_key, "needs at least one [T_K, k_W_per_m_K] point");
    return fuel::Conductivity::table(std::move(T), std::move(k));
  }
  return fuel::Conductivity::constant(t.number(key, fallback, Range::positive()));
}

fuel::TrisoParticle read_particle(const Table& root) {
  const Table p = root.table("fuel").table("particle");
  fuel::TrisoParticle d;
  d.kernel_radius = p.number("kernel_radius", d.kernel_radius, Range::open(0.0, 0.01));
  d.kernel_conductivity = p.number("kernel_conductivity", d.kernel_conductivity, Range::positive());
  std::vector<double> radii, ks;
  for (const auto& l : d.layers) radii.push_back(l.outer_radius), ks.push_back(l.conductivity);
  radii = p.numbers("layer_radii", radii, Range::positive());
  ks = p.numbers("layer_conductivities", ks, Range::positive());
  if (radii.size() != ks.size())
    p.fail_key(
        "layer_conductivities",
        fmt::format("has {} values for {} layer_radii: one per layer", ks.size(), radii.size()));
  d.layers.clear();
  double inner = d.kernel_radius;
  for (std::size_t k = 0; k < radii.size(); ++k) {
    if (!(radii[k] > inner))
      p.fail_key("layer_radii", fmt::format("outer radii must increase from kernel_radius = {} m",
                                            d.kernel_radius));
    d.layers.push_back({radii[k], ks[k]});
    inner = radii[k];
  }
  d.packing_fraction = p.number("packing_fraction", d.packing_fraction, Range::open(0.0, 0.64));
  return d;
}

}  // namespace

PebblePowerFile read_pebble_power_csv(const std::string& path) {
  PebblePowerFile f;
  f.source = path;
  std::set<std::int64_t> seen;
  for_each_csv_row(path, "pebble power file", "id,power_w", [&](std::istream& row, int n) {
    std::int64_t id = 0;
    double P = 0.0;
    std::string extra;
    if (!(row >> id >> P) || (row >> extra))
      fail("pebble power file '{}' line {}: expected an integer id and a number power_w", path, n);
    if (id < 0) fail("pebble power file '{}' line {}: id {} must be >= 0", path, n, id);
    if (!(P >= 0.0) || !std::isfinite(P))
      fail("pebble power file '{}' line {}: power {} W must be finite and >= 0", path, n, P);
    if (!seen.insert(id).second)
      fail("pebble power file '{}' line {}: id {} is listed twice", path, n, id);
    f.id.push_back(id), f.power.push_back(P);
  });
  if (f.id.empty()) fail("pebble power file '{}' has no rows (id,power_w)", path);
  return f;
}

namespace {

/// [fuel]'s rule for a pebble of radius R: the zones' radii and materials.
struct FuelRule {
  double radius = 0.0, fuel_radius = 0.0, core_radius = 0.0;
  fuel::Material graphite, fuel;
  bool graphite_density_given = false, fuel_density_given = false;
};

fuel::PebbleStructure zoned_pebble(std::string name, double R, double core, double fuel_radius,
                                   const fuel::Material& graphite, const fuel::Material& fz) {
  fuel::PebbleStructure kind;
  kind.name = std::move(name);
  if (core > 0.0) kind.zones.push_back({core, fuel::ZoneRole::graphite, graphite});
  if (fuel_radius > 0.0) kind.zones.push_back({fuel_radius, fuel::ZoneRole::fuel, fz});
  if (fuel_radius < R) kind.zones.push_back({R, fuel::ZoneRole::graphite, graphite});
  return kind;
}

/// The materials of [fuel] (graphite, fuel zone mixed or given) and its zone radii.
FuelRule read_rule(const Table& f, double R, const fluid::PebbleMaterial& pebble,
                   const fuel::TrisoParticle& particle) {
  FuelRule r;
  r.radius = R;
  // The standard pebble: fuel zone 2.5 cm in a 3 cm pebble (HTR-10), scaled to the radius.
  r.fuel_radius = f.number("fuel_radius", R * 2.5 / 3.0, Range::closed(0.0, R));
  r.core_radius = f.number("core_radius", 0.0, Range::non_negative());
  if (r.core_radius > 0.0 && !(r.core_radius < r.fuel_radius))
    f.fail_key("core_radius", fmt::format("must be below fuel_radius = {} m", r.fuel_radius));
  fuel::Material& graphite = r.graphite;
  // [fuel] fast_fluence [n/m^2]: the fast fluence of graphite_conductivity_law = "thermix-htr10".
  const double fluence = f.number("fast_fluence", 0.0, Range::closed(0.0, 1e27));
  graphite.conductivity =
      read_conductivity(f, "graphite_conductivity", pebble.conductivity, fluence);
  r.graphite_density_given = f.has("graphite_density");
  graphite.density = f.number("graphite_density", pebble.density, Range::closed(1.0, 1e5));
  graphite.heat_capacity.law =
      f.choice("heat_capacity", fuel::heat_capacity_laws(),
               pebble.law == fluid::PebbleLaw::graphite ? fuel::HeatCapacityLaw::butland_maddison
                                                        : fuel::HeatCapacityLaw::constant);
  graphite.heat_capacity.value = f.number("specific_heat", pebble.specific_heat, Range::positive());
  if (f.has("specific_heat") && graphite.heat_capacity.law != fuel::HeatCapacityLaw::constant)
    f.fail_key("specific_heat", "is for heat_capacity = \"constant\" only (it would be ignored)");
  fuel::Material& fz = r.fuel;
  fz = graphite;
  r.fuel_density_given = f.has("fuel_density");
  fz.density = f.number("fuel_density", pebble.density, Range::closed(1.0, 1e5));
  const auto rule = f.choice("mixing", fuel::mixing_rules(), fuel::MixingRule::given);
  const bool given = f.has("fuel_conductivity") || f.has("fuel_conductivity_table") ||
                     f.has("fuel_conductivity_law");
  if (rule == fuel::MixingRule::given) {
    fz.conductivity =
        given ? read_conductivity(f, "fuel_conductivity", 1.0, fluence) : graphite.conductivity;
  } else {
    if (given)
      f.fail_key(f.has("fuel_conductivity")         ? "fuel_conductivity"
                 : f.has("fuel_conductivity_table") ? "fuel_conductivity_table"
                                                    : "fuel_conductivity_law",
                 "is mixed from the graphite and the particles with mixing = \"maxwell-eucken\" "
                 "or \"chiew-glandt\"; remove it or set mixing = \"given\"");
    fz.conductivity = fuel::mixed_conductivity(
        rule, graphite.conductivity, particle.effective_conductivity(), particle.packing_fraction);
  }
  const std::string& fluence_law =
      fuel::graphite_correlations().name(fuel::GraphiteCorrelation::thermix_htr10);
  if (f.has("fast_fluence") && f.string("graphite_conductivity_law", "") != fluence_law &&
      f.string("fuel_conductivity_law", "") != fluence_law)
    f.fail_key("fast_fluence",
               fmt::format("only graphite_conductivity_law (or fuel_conductivity_law) = \"{}\" "
                           "depends on the fluence; give that law or remove fast_fluence",
                           fluence_law));
  return r;
}

/// Without [pebbles.kindN]: the kind of [fuel], and solid graphite (moderator) pebbles mixed in
/// by number (graphite_pebble_fraction), drawn per pebble id with mix_seed.
void fuel_kinds_of_fuel_table(const Table& f, const FuelRule& r, fuel::FuelSettings& s) {
  s.kinds = {zoned_pebble(r.fuel_radius > 0.0 ? "fuel" : "graphite", r.radius, r.core_radius,
                          r.fuel_radius, r.graphite, r.fuel)};
  s.fractions = {1.0};
  const double g = f.number("graphite_pebble_fraction", 0.0, Range{0.0, 1.0, true, false});
  s.seed = static_cast<std::uint64_t>(f.integer("mix_seed", 1, Range::non_negative()));
  if (g > 0.0) {
    if (r.fuel_radius <= 0.0)
      f.fail_key("graphite_pebble_fraction", "needs fuel pebbles (fuel_radius > 0) to mix with");
    s.kinds.push_back(fuel::standard_pebble(r.radius, 0.0, r.graphite, r.graphite));
    s.fractions = {1.0 - g, g};
  }
}

/// With [pebbles.kind1] ...: one list of kinds. Each kind's zones (fuel_radius, core_radius,
/// defaulting to [fuel]'s scaled to the kind's radius) and power_share; the materials of [fuel]
/// with the kind's density where [fuel] gives none; the DEM's fractions (or counts) and
/// kind_seed.
void fuel_kinds_of_dem_kinds(const Table& root, const DemCase& c, const FuelRule& r,
                             fuel::FuelSettings& s) {
  const Table f = root.table("fuel");
  for (const char* key : {"graphite_pebble_fraction", "mix_seed"})
    if (f.has(key))
      f.fail_key(key, fmt::format("mixes the kinds of [fuel]; this case has [pebbles.kind1] ..., "
                                  "one list of kinds mixed by their fractions or counts and "
                                  "[pebbles] kind_seed: remove {} (a graphite kind is a "
                                  "[pebbles.kindN] "
                                  "with fuel_radius = 0)",
                                  key));
  s.kinds.clear();
  s.power_shares.clear();
  for (std::size_t k = 0; k < c.kind_names.size(); ++k) {
    const Table t = root.table("pebbles").table(fmt::format("kind{}", k + 1));
    const double R = c.pebble.kinds[k].radius, scale = R / r.radius;
    const double fr =
        t.number("fuel_radius", std::min(R, r.fuel_radius * scale), Range::closed(0.0, R));
    if (fr <= 0.0 && (t.has("core_radius") || t.has("power_share")))
      t.fail_key(t.has("core_radius") ? "core_radius" : "power_share",
                 "needs a fuel zone (fuel_radius > 0); a solid graphite kind has neither");
    const double core =
        fr > 0.0 ? t.number("core_radius", r.core_radius * scale, Range::non_negative()) : 0.0;
    if (core > 0.0 && !(core < fr))
      t.fail_key("core_radius",
                 fmt::format("= {} m (default: [fuel] core_radius scaled to the kind's radius) "
                             "must be below fuel_radius = {} m",
                             core, fr));
    fuel::Material graphite = r.graphite, fz = r.fuel;
    if (!r.graphite_density_given) graphite.density = c.pebble.kinds[k].density;
    if (!r.fuel_density_given) fz.density = c.pebble.kinds[k].density;
    if (t.has("specific_heat")) {  // the kind's own constant c_p, of all its zones
      const double cp = t.number("specific_heat", 0.0, Range::positive());
      for (fuel::Material* m : {&graphite, &fz})
        m->heat_capacity = {fuel::HeatCapacityLaw::constant, cp};
    }
    s.kinds.push_back(zoned_pebble(c.kind_names[k], R, core, fr, graphite, fz));
    s.power_shares.push_back(fr > 0.0 ? t.number("power_share", 1.0, Range::positive()) : 0.0);
  }
  s.fractions = c.pebble.fractions;
  s.counts = c.pebble.counts;
  s.seed = c.pebble.kind_seed;
  s.dem_kinds = true;
}

}  // namespace

FuelConfig read_fuel_config(const Table& root, double R, const fluid::PebbleMaterial& pebble,
                            const DemCase* dem) {
  const Table f = root.table("fuel");
  FuelConfig c;
  c.enabled = f.boolean("enabled", true);
  auto& s = c.settings;
  s.nodes = static_cast<int>(f.integer("nodes", s.nodes, Range::closed(5, 2000)));
  s.particle = read_particle(root);
  const FuelRule rule = read_rule(f, R, pebble, s.particle);
  if (dem && !dem->kind_names.empty())
    fuel_kinds_of_dem_kinds(root, *dem, rule, s);
  else
    fuel_kinds_of_fuel_table(f, rule, s);
  if (f.has("pebble_power")) {
    const std::string path = f.existing_file("pebble_power");
    try {
      c.pebble_power = read_pebble_power_csv(path);
    } catch (const Error& e) {
      f.fail_key("pebble_power", e.what());
    }
  }
  c.pebble_power.normalise = f.boolean("normalise_pebble_power", true);
  return c;
}

}  // namespace pebsim::io
