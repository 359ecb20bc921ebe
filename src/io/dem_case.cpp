#include "io/dem_case.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "core/constants.hpp"
#include "core/error.hpp"
#include "dem/pair_kernel.hpp"
#include "io/bounds.hpp"
#include "io/geometry_config.hpp"
#include "io/kind_pairs.hpp"
#include "io/pebble_writers.hpp"

namespace pebsim::io {

namespace {
dem::ContactSettings read_contact(const Table& t, const dem::ContactSettings& fallback) {
  dem::ContactSettings c;
  c.damping = t.choice("damping", dem::damping_models(), fallback.damping);
  c.tangential = t.choice("tangential", dem::tangential_models(), fallback.tangential);
  c.restitution = t.number("restitution", fallback.restitution, Range{0.0, 1.0, false, true});
  c.friction = t.number("friction", fallback.friction, Range::non_negative());
  c.stiffness_ratio = t.number("stiffness_ratio", fallback.stiffness_ratio, Range::positive());
  c.friction_cap = t.choice("friction_cap", dem::friction_caps(), fallback.friction_cap);
  // A table of its own, or none where the table gives a constant `friction` (a wall contact
  // without either keeps the pebble contact's table).
  if (t.has("friction") && t.has("friction_table"))
    t.fail_key("friction_table",
               "and `friction` are both given: give the constant `friction` or "
               "the table `friction_table`, not both");
  if (t.has("friction_table")) {
    for (const auto& [temperature, mu] : t.pairs("friction_table", {}))
      c.friction_table.push_back({temperature, mu});
    if (c.friction_table.empty())
      t.fail_key("friction_table", "is empty: give at least one [T, mu] point, T in K");
    try {
      dem::FrictionTable check(c.friction_table);
    } catch (const std::invalid_argument& e) {
      t.fail_key(
          "friction_table",
          fmt::format("{}; give [[T1, mu1], [T2, mu2], ...] with T1 < T2 < ... in K", e.what()));
    }
  } else if (!t.has("friction")) {
    c.friction_table = fallback.friction_table;
  }
  return c;
}

dem::Material read_material(const Table& t, const dem::Material& fallback) {
  dem::Material m;
  m.youngs_modulus = t.number("youngs_modulus", fallback.youngs_modulus, bounds::youngs_modulus);
  m.poisson_ratio =
      t.number("poisson_ratio", fallback.poisson_ratio, Range{-1.0, 0.5, false, false});
  return m;
}
/// Human-readable bytes: "1.2 GB".
std::string bytes_text(double b) {
  const char* unit[] = {"B", "kB", "MB", "GB", "TB", "PB", "EB"};
  int k = 0;
  while (b >= 1000.0 && k < 6) b /= 1000.0, ++k;
  return fmt::format("{:.3g} {}", b, unit[k]);
}

/// The smallest radius any pebble can get (the kinds' smallest, times 1 - radius_spread).
double min_pebble_radius(const DemCase& c) {
  double r = c.pebble.radius;
  if (!c.pebble.kinds.empty()) {
    r = c.pebble.kinds[0].radius;
    for (const auto& k : c.pebble.kinds) r = std::min(r, k.radius);
  }
  return r * (1.0 - c.pebble.radius_spread);
}

/// The mean solid volume of a pebble: (4/3) pi r^3 of [pebbles] radius, or the kinds' by their
/// number fractions [m^3].
double mean_pebble_volume(const DemCase& c) {
  if (c.pebble.kinds.empty()) return sphere_volume(c.pebble.radius);
  double v = 0.0;
  for (std::size_t k = 0; k < c.pebble.kinds.size(); ++k)
    v += c.pebble.fractions[k] * sphere_volume(c.pebble.kinds[k].radius);
  return v;
}

/// The Rayleigh step the engine will take (as DemSystem: the smallest radius, the densest kind,
/// the material stiffest in shear: the smallest step) [s].
double case_rayleigh_step(const DemCase& c) {
  double rho = c.pebble.density;
  if (!c.pebble.kinds.empty()) {
    rho = 0.0;
    for (const auto& k : c.pebble.kinds) rho = std::max(rho, k.density);
  }
  const double r = min_pebble_radius(c);
  double rayleigh = dem::rayleigh_time_step(r, rho, c.dem.pebble_material);
  for (const auto& m : c.dem.kind_materials)
    rayleigh = std::min(rayleigh, dem::rayleigh_time_step(r, rho, m));
  return rayleigh;
}

/// Refuses a run whose pebbles or neighbour grid cannot fit in memory, before anything starts.
void check_size(const DemCase& c, const Table& pebbles) {
  const double n = static_cast<double>(c.pebble_count);
  const double pebble_bytes = n * bounds::bytes_per_pebble;
  const double memory = bounds::physical_memory_bytes();
  const std::string machine = fmt::format("this machine's {} of memory", bytes_text(memory));
  if (memory > 0.0 && pebble_bytes > memory)
    pebbles.fail_key(
        "count",
        fmt::format("{} pebbles need about {} ({} B per pebble), more than {}; use "
                    "fewer pebbles",
                    c.pebble_count, bytes_text(pebble_bytes), bounds::bytes_per_pebble, machine));
  // The neighbour list bins the cavity's bounding box (0.1 m margin) into cells of one pebble
  // diameter plus the skin (dem::DemSystem).
  const double r_max = c.pebble.max_radius();
  const double skin = c.dem.skin > 0.0 ? c.dem.skin : 0.2 * min_pebble_radius(c);
  const double cell = 2.0 * r_max + skin;
  const double width = 2.0 * (c.cavity.side().r_max() + 0.1);
  const double height = c.cavity.z_top() - c.cavity.z_bottom() + 0.2;
  const double cells = std::ceil(width / cell) * std::ceil(width / cell) * std::ceil(height / cell);
  if (cells > bounds::max_neighbor_cells)
    pebbles.fail_key(
        "radius", fmt::format("the neighbour grid of the {:.3g} m x {:.3g} m cavity in cells of "
                              "{:.3g} m (a pebble diameter plus the skin) has {:.3g} cells, more "
                              "than the {:.0e} allowed; use larger pebbles or a smaller cavity",
                              width - 0.2, height - 0.2, cell, cells, bounds::max_neighbor_cells));
  const double total = pebble_bytes + cells * bounds::bytes_per_neighbor_cell;
  if (memory > 0.0 && total > memory)
    pebbles.fail_key("count",
                     fmt::format("{} pebbles and a neighbour grid of {:.3g} cells need about {}, "
                                 "more than {}; use fewer pebbles",
                                 c.pebble_count, cells, bytes_text(total), machine));
  if (c.pebble_count > std::int64_t{0xFFFFFFFF})
    pebbles.fail_key("count", "is above 4294967295, the most the 32-bit neighbour list indexes");
}
}  // namespace

namespace {

/// [pebbles] and the materials of [pebbles] and [walls].
void read_pebbles(const Table& root, const Table& pebbles, bool from_file, DemCase& c) {
  c.pebble_count = from_file ? pebbles.integer("count", 0, Range::non_negative())
                             : pebbles.required_integer("count", Range::at_least(1));
  c.pebble.radius = pebbles.number("radius", 0.03, bounds::pebble_radius);
  c.pebble.radius_spread = pebbles.number("radius_spread", 0.0, Range{0.0, 0.5, true, false});
  c.pebble.density = pebbles.number("density", 1857.0, bounds::density);
  c.dem.pebble_material = read_material(pebbles, dem::Material{});
  c.dem.wall_material = read_material(root.table("walls"), c.dem.pebble_material);
}

/// Kind `t`'s restitution and friction, against its own kind and the walls; a constant friction
/// where [dem.contact] / [dem.wall_contact] give a friction_table is refused.
dem::KindContact read_kind_contact(const Table& t, const dem::DemSettings& d) {
  const Range e_range{0.0, 1.0, false, true};
  dem::KindContact k;
  k.restitution = t.number("restitution", d.pebble_contact.restitution, e_range);
  k.friction = t.number("friction", d.pebble_contact.friction, Range::non_negative());
  k.wall_restitution = t.number("wall_restitution", d.wall_contact.restitution, e_range);
  k.wall_friction = t.number("wall_friction", d.wall_contact.friction, Range::non_negative());
  if (t.has("friction") && !d.pebble_contact.friction_table.empty())
    t.fail_key("friction",
               "a kind's constant friction cannot join the [dem.contact] friction_table; leave "
               "one of them out");
  if (t.has("wall_friction") && !d.wall_contact.friction_table.empty())
    t.fail_key("wall_friction",
               "a kind's constant wall friction cannot join the [dem.wall_contact] "
               "friction_table; leave one of them out");
  return k;
}

/// The kinds' contact coefficients, after [dem] (they default to [dem.contact]'s and
/// [dem.wall_contact]'s).
void read_kind_contacts(const Table& pebbles, DemCase& c) {
  for (std::size_t k = 0; k < c.kind_names.size(); ++k)
    c.dem.kind_contacts.push_back(
        read_kind_contact(pebbles.table(fmt::format("kind{}", k + 1)), c.dem));
}

/// Kind `t`'s share of the mix: its number fraction, or its exact count (one of the two, the
/// same for every kind: `by_count` is kind1's choice). Returns the fraction (count / `total` for
/// a count, pushed to c.pebble.counts).
double read_kind_share(const Table& t, int k, bool by_count, std::int64_t total, DemCase& c) {
  if (t.has("fraction") && t.has("count"))
    t.fail_key("count", "give the kind's fraction or its count, not both");
  if (!by_count) {
    if (t.has("count"))
      t.fail_key("count", fmt::format("[pebbles.kind1] gives a fraction: mix every kind by "
                                      "fraction or every kind by count (kind{} too)",
                                      k));
    if (!t.has("fraction"))
      t.fail_key("fraction",
                 "is required: the kind's number fraction in (0, 1] (or give every "
                 "kind a count instead)");
    return t.required_number("fraction", Range{0.0, 1.0, false, true});
  }
  if (t.has("fraction"))
    t.fail_key("fraction", fmt::format("[pebbles.kind1] gives a count: mix every kind by count "
                                       "or every kind by fraction (kind{} too)",
                                       k));
  // At least 1: a kind with no pebbles is left out.
  const std::int64_t n = t.required_integer("count", Range::at_least(1));
  c.pebble.counts.push_back(n);
  return static_cast<double>(n) / static_cast<double>(std::max<std::int64_t>(total, 1));
}

/// The mix's totals: fractions summing to 1, or counts summing to [pebbles] count.
void check_kind_mix(const Table& pebbles, double fraction_sum, const DemCase& c) {
  if (c.pebble.counts.empty()) {
    if (std::abs(fraction_sum - 1.0) > 1e-9)
      pebbles.fail_key("kind1", fmt::format("the kinds' fractions sum to {}, not 1; give number "
                                            "fractions that add up to 1",
                                            fraction_sum));
    return;
  }
  std::int64_t sum = 0;
  for (std::int64_t n : c.pebble.counts) sum += n;
  if (sum != c.pebble_count)
    pebbles.fail_key("count", fmt::format("the kinds' counts ([pebbles.kindN] count) sum to {}, "
                                          "not [pebbles] count = {}; give counts that add up to "
                                          "the pebble count",
                                          sum, c.pebble_count));
}

/// [pebbles.kind1], [pebbles.kind2], ...: kinds with their own DEM radius, density and contact
/// material (docs/dem.md, "Pebble kinds"), mixed by number fraction or by exact count with
/// [pebbles] kind_seed.
void read_kinds(const Table& pebbles, bool from_file, DemCase& c) {
  double sum = 0.0;
  const bool by_count = pebbles.table("kind1").has("count");
  for (int k = 1; pebbles.has(fmt::format("kind{}", k)); ++k) {
    const std::string key = fmt::format("kind{}", k);
    const Table t = pebbles.table(key);
    if (k > 255) pebbles.fail_key(key, "at most 255 kinds");
    const std::string name = t.string("name", key);
    if (name.empty() || name.find_first_of(" \t,\"") != std::string::npos)
      t.fail_key("name",
                 "must be a word without spaces, commas or quotes (it names a column value)");
    for (const std::string& n : c.kind_names)
      if (n == name) t.fail_key("name", fmt::format("'{}' names two kinds; name each once", name));
    const double fraction = read_kind_share(t, k, by_count, c.pebble_count, c);
    c.kind_names.push_back(name);
    c.pebble.kinds.push_back({t.number("radius", c.pebble.radius, bounds::pebble_radius),
                              t.number("density", c.pebble.density, bounds::density)});
    c.pebble.fractions.push_back(fraction);
    c.dem.kind_materials.push_back(read_material(t, c.dem.pebble_material));
    sum += fraction;
  }
  if (c.kind_names.empty()) return;
  if (from_file)
    pebbles.fail_key("kind1",
                     "kinds are drawn at random or lattice insertion; a file insertion takes its "
                     "pebbles as they are (leave the kinds out)");
  check_kind_mix(pebbles, sum, c);
  c.pebble.kind_seed =
      static_cast<std::uint64_t>(pebbles.integer("kind_seed", 1, Range::non_negative()));
  c.dem.kind_fractions = c.pebble.fractions;
  c.dem.kind_counts = c.pebble.counts;
  c.dem.kind_seed = c.pebble.kind_seed;
}

/// [dem]: gravity, skin, sort interval, the time step against the Rayleigh limit, the contacts.
void read_dem(const Table& d, DemCase& c) {
  const auto g = d.numbers("gravity", {0.0, 0.0, -standard_gravity}, bounds::gravity_component);
  if (g.size() != 3) d.fail_key("gravity", "must have 3 components [gx, gy, gz] in m/s^2");
  c.dem.gravity = {g[0], g[1], g[2]};
  c.dem.skin = d.number("skin", 0.0, Range::non_negative());
  c.dem.sort_interval =
      static_cast<int>(d.integer("sort_interval", 20, Range::closed(0, bounds::max_int_count)));
  c.dem.simd = d.choice("simd", dem::simd_targets(), dem::SimdTarget::automatic);
  if (!dem::simd_target_runs(c.dem.simd))
    d.fail_key("simd", fmt::format("'{}' does not run on this CPU (or is not compiled in); valid "
                                   "here: {}",
                                   dem::simd_target_name(c.dem.simd),
                                   fmt::join(dem::runnable_simd_target_names(), ", ")));
  const double rayleigh = case_rayleigh_step(c);
  c.dem.time_step =
      d.number("time_step", dem::default_time_step_fraction * rayleigh, Range::positive());
  if (c.dem.time_step > dem::max_time_step_fraction * rayleigh * (1.0 + 1e-12))
    d.fail_key("time_step", fmt::format("is above the stability limit {:.4g} s (0.3 x the Rayleigh "
                                        "step {:.4g} s of the smallest pebble); use a smaller step "
                                        "or leave it out for the default {:.4g} s",
                                        dem::max_time_step_fraction * rayleigh, rayleigh,
                                        dem::default_time_step_fraction * rayleigh));
  c.dem.pebble_contact = read_contact(d.table("contact"), dem::ContactSettings{});
  c.dem.wall_contact = read_contact(d.table("wall_contact"), c.dem.pebble_contact);
  c.dem.kind_pair_rule =
      d.table("contact").choice("kind_pair_rule", dem::kind_pair_rules(), c.dem.kind_pair_rule);
  const bool tabled =
      !c.dem.pebble_contact.friction_table.empty() || !c.dem.wall_contact.friction_table.empty();
  c.dem.temperature = d.number("temperature", 0.0, Range::positive());
  if (tabled && !d.has("temperature"))
    d.fail_key("temperature",
               "is needed with a friction_table: the pebbles' temperature in K (throughout a "
               "DEM-only run, until the first exchange of a coupled one)");
}

/// [dem.insertion] (with the pebbles of a file insertion).
void read_insertion(const Table& ins, const Table& pebbles, bool from_file, DemCase& c) {
  c.insertion.method = ins.choice("method", "random", {"random", "saturated", "lattice", "file"});
  if (from_file) {
    c.insertion.file = ins.existing_file("file");
    c.initial_pebbles = read_pebbles_csv(c.insertion.file, c.pebble.density);
    const auto rows = static_cast<std::int64_t>(c.initial_pebbles.size());
    if (c.pebble_count != 0 && c.pebble_count != rows)
      pebbles.fail_key("count", fmt::format("differs from the {} pebbles in '{}'; leave count out",
                                            rows, c.insertion.file));
    c.pebble_count = rows;
  }
  const double r = largest_pebble_radius(c);  // [pebbles] radius, or the largest kind's
  c.insertion.region.z_min = ins.number("z_min", c.cavity.z_bottom() + r * 1.5);
  c.insertion.region.z_max = ins.number("z_max", c.cavity.z_top() - r * 1.5);
  // (Non-finite z_min / z_max are refused by number(); the cavity check below bounds them.)
  if (c.insertion.region.z_max <= c.insertion.region.z_min)
    ins.fail_key("z_max", fmt::format("must be above z_min = {} m", c.insertion.region.z_min));
  if (c.insertion.region.z_min < c.cavity.z_bottom() || c.insertion.region.z_max > c.cavity.z_top())
    ins.fail_key("z_min",
                 fmt::format("the insertion region [z_min, z_max] must lie inside the cavity "
                             "[{}, {}] m",
                             c.cavity.z_bottom(), c.cavity.z_top()));
  c.insertion.region.max_speed = ins.number("initial_speed", 0.0, bounds::initial_speed);
  c.insertion.seed = static_cast<std::uint64_t>(ins.integer("seed", 12345, Range::non_negative()));
  c.insertion.batch_interval = ins.number("batch_interval", 0.2, bounds::duration);
}

/// [dem.settle], and the number of DEM steps it asks for.
void read_settle(const Table& d, const Table& s, DemCase& c) {
  c.settle.kinetic_energy_per_pebble =
      s.number("kinetic_energy_per_pebble", 1e-6, Range::positive());
  c.settle.check_interval =
      s.integer("check_interval", 2000, Range::closed(1, bounds::max_int_count));
  c.settle.max_time = s.number("max_time", 10.0, bounds::duration);
  c.settle.dense_phase_steps =
      s.integer("dense_phase_steps", 0, Range::closed(0, bounds::max_int_count));
  const double steps = c.settle.max_time / c.dem.time_step;
  if (steps > bounds::max_dem_steps) {
    const Table& t = d.has("time_step") ? d : s;
    t.fail_key(d.has("time_step") ? "time_step" : "max_time",
               fmt::format("max_time / time_step = {:.3g} s / {:.3g} s = {:.3g} DEM steps, more "
                           "than the {:.0e} allowed; use a larger time_step or a shorter "
                           "[dem.settle] max_time",
                           c.settle.max_time, c.dem.time_step, steps, bounds::max_dem_steps));
  }
}

/// [output] (after [dem.settle]: the frame count depends on max_time).
void read_output(const Table& o, DemCase& c) {
  c.output.vtk_interval = o.number("vtk_interval", 0.0, Range::non_negative());
  if (c.output.vtk_interval > 0.0 &&
      c.settle.max_time / c.output.vtk_interval > bounds::max_vtk_frames)
    o.fail_key("vtk_interval",
               fmt::format("gives {:.3g} VTK frames over max_time = {} s, more than the {:.0e} "
                           "allowed; use a larger interval (0: first and last frame only)",
                           c.settle.max_time / c.output.vtk_interval, c.settle.max_time,
                           bounds::max_vtk_frames));
  c.output.log_interval = o.integer("log_interval", 1000, Range::closed(1, bounds::max_int_count));
  c.output.figures = o.boolean("figures", true);
  c.output.porosity_bin = o.number("porosity_bin", 0.005, Range::positive());
  c.output.vtk_format = o.choice("vtk_format", vtk_formats(), c.output.vtk_format);
  c.output.neutronics_export = o.boolean("neutronics_export", false);
  {
    const double r_wall = c.cavity.side().r_max();
    const double bins = r_wall / c.output.porosity_bin;
    if (bins > bounds::max_porosity_bins)
      o.fail_key(
          "porosity_bin",
          fmt::format("gives {:.3g} radial bins across the {} m wall radius, more than the "
                      "{:.0e} allowed; use porosity_bin >= {:.3g} m",
                      bins, r_wall, bounds::max_porosity_bins, r_wall / bounds::max_porosity_bins));
    if (c.output.porosity_bin > r_wall)
      o.fail_key("porosity_bin",
                 fmt::format("must be at most the largest wall radius, {} m", r_wall));
  }
  {
    // Default: four heights through the main cylinder (paper Fig. 3 shows several heights).
    std::vector<double> fallback;
    const auto& a = c.cavity.active_core();
    double lo = std::max(a.z_bottom, c.cavity.z_bottom()), hi = std::min(a.z_top, c.cavity.z_top());
    if (hi <= lo) lo = c.cavity.z_bottom(), hi = c.cavity.z_top();
    for (int k = 1; k <= 4; ++k) fallback.push_back(lo + k * (hi - lo) / 5.0);
    c.output.porosity_heights = o.numbers("porosity_heights", fallback);
    if (c.output.porosity_heights.size() > 1000)
      o.fail_key("porosity_heights", "has more than 1000 heights");
    for (double z : c.output.porosity_heights)
      if (z <= c.cavity.z_bottom() || z >= c.cavity.z_top())
        o.fail_key("porosity_heights",
                   fmt::format("every height must lie inside the cavity ({}, {}) m",
                               c.cavity.z_bottom(), c.cavity.z_top()));
  }
}

/// The kind of largest radius (0 without kinds).
std::size_t largest_kind(const DemCase& c) {
  std::size_t k = 0;
  for (std::size_t q = 1; q < c.pebble.kinds.size(); ++q)
    if (c.pebble.kinds[q].radius > c.pebble.kinds[k].radius) k = q;
  return k;
}

/// The cavity is wide enough everywhere for the largest pebbles (of the widest kind); checked
/// before the insertion region, whose defaults take that radius.
void check_width(const CaseFile& file, const Table& pebbles, const DemCase& c) {
  // The wall model treats each pebble-wall contact as one point: the cavity must be at least a
  // pebble diameter wide in radius everywhere, or a pebble could touch opposite walls at once.
  const double r_largest = c.pebble.max_radius();
  const double r_wall = c.cavity.side().r_min();
  if (r_wall < 2.0 * r_largest) {
    if (!c.kind_names.empty()) {
      const std::string key = fmt::format("kind{}", largest_kind(c) + 1);
      pebbles.table(key).fail_key(
          "radius", fmt::format("pebbles of kind '{}' (diameter up to {} m) are wider than the "
                                "narrowest wall radius {} m of [geometry] wall_profile (the wall "
                                "contact needs at least one diameter); use a smaller radius or "
                                "widen the chute",
                                c.kind_names[largest_kind(c)], 2.0 * r_largest, r_wall));
    }
    fail(
        "{}: [geometry] wall_profile: the narrowest wall radius {} m is narrower than one pebble "
        "diameter ({} m); widen the chute",
        file.path(), r_wall, 2.0 * r_largest);
  }
}

/// The bed fits the cavity's volume; with kinds, at their mean pebble volume.
void check_volume(const Table& pebbles, const DemCase& c) {
  // The bed must fit: solid volume over a dense random packing (0.64) against the cavity.
  const double solid = static_cast<double>(c.pebble_count) * mean_pebble_volume(c);
  const double cavity_volume = c.cavity.volume();
  if (solid / 0.64 > cavity_volume)
    pebbles.fail_key("count",
                     fmt::format("{} pebbles{} need at least {:.3f} m^3 of bed (packing 0.64) "
                                 "but the cavity holds {:.3f} m^3; use fewer pebbles",
                                 c.pebble_count, c.kind_names.empty() ? "" : " of the kinds' mix",
                                 solid / 0.64, cavity_volume));
}

}  // namespace

double largest_pebble_radius(const DemCase& c) {
  return c.pebble.max_radius() / (1.0 + c.pebble.radius_spread);
}

DemCase read_dem_case(const CaseFile& file) {
  const Table root = file.root();
  DemCase c;
  c.path = file.path();
  const Table info = root.table("case");
  c.name = info.string("name", "pebsim case");
  c.description = info.string("description", "");
  c.cavity = read_cavity(root);
  const Table pebbles = root.table("pebbles"), d = root.table("dem");
  const bool from_file = d.table("insertion").string("method", "random") == "file";
  read_pebbles(root, pebbles, from_file, c);
  read_kinds(pebbles, from_file, c);  // before [dem]'s time step: it takes the kinds' radii
  read_dem(d, c);
  read_kind_contacts(pebbles, c);
  read_kind_pairs(d.table("contact"), c);  // after the kinds' names and [dem.contact]
  check_width(file, pebbles, c);
  read_insertion(d.table("insertion"), pebbles, from_file, c);
  read_settle(d, d.table("settle"), c);
  const Table b = root.table("buoyancy");
  c.buoyancy.enabled = b.boolean("enabled", false);
  c.buoyancy.fluid_density = b.number("fluid_density", 1950.0, bounds::density);

  read_output(root.table("output"), c);
  check_volume(pebbles, c);
  check_size(c, pebbles);
  return c;
}

}  // namespace pebsim::io

namespace pebsim::io {

namespace {
const std::string& damping_name(dem::DampingModel m) {
  return dem::damping_models().name(m);
}
const std::string& tangential_name(dem::TangentialModel m) {
  return dem::tangential_models().name(m);
}
std::string friction_toml(const dem::ContactSettings& s) {
  if (s.friction_table.empty()) return fmt::format("friction = {}\n", s.friction);
  std::string o = "friction_table = [";
  for (std::size_t k = 0; k < s.friction_table.size(); ++k)
    o += fmt::format("{}[{}, {}]", k ? ", " : "", s.friction_table[k][0], s.friction_table[k][1]);
  return o + "]\n";
}
std::string contact_toml(const char* table, const dem::ContactSettings& s) {
  return fmt::format(
      "\n[{}]\ndamping = \"{}\"\ntangential = \"{}\"\nrestitution = {}\n{}"
      "stiffness_ratio = {}\nfriction_cap = \"{}\"\n",
      table, damping_name(s.damping), tangential_name(s.tangential), s.restitution,
      friction_toml(s), s.stiffness_ratio, dem::friction_caps().name(s.friction_cap));
}
/// kind_seed and the [pebbles.kindN] tables (none without kinds).
std::string kinds_toml(const DemCase& c) {
  if (c.kind_names.empty()) return "";
  std::string o = fmt::format("kind_seed = {}\n", c.pebble.kind_seed);
  for (std::size_t k = 0; k < c.kind_names.size(); ++k) {
    const auto& m = c.dem.kind_materials[k];
    const auto& e = c.dem.kind_contacts[k];
    o += fmt::format(
        "\n[pebbles.kind{}]\nname = \"{}\"\n{}radius = {}\ndensity = {}\n"
        "youngs_modulus = {}\npoisson_ratio = {}\nrestitution = {}\nwall_restitution = {}\n",
        k + 1, c.kind_names[k],
        c.pebble.counts.empty() ? fmt::format("fraction = {}\n", c.pebble.fractions[k])
                                : fmt::format("count = {}\n", c.pebble.counts[k]),
        c.pebble.kinds[k].radius, c.pebble.kinds[k].density, m.youngs_modulus, m.poisson_ratio,
        e.restitution, e.wall_restitution);
    if (c.dem.pebble_contact.friction_table.empty())
      o += fmt::format("friction = {}\n", e.friction);
    if (c.dem.wall_contact.friction_table.empty())
      o += fmt::format("wall_friction = {}\n", e.wall_friction);
  }
  return o;
}
}  // namespace

std::string resolved_toml(const DemCase& c) {
  std::string o;
  o += fmt::format("[case]\nname = \"{}\"\ndescription = \"{}\"\n", c.name, c.description);
  o += "\n[geometry]\npreset = \"custom\"\nwall_profile = [";
  for (std::size_t k = 0; k < c.cavity.side().points().size(); ++k) {
    const auto& p = c.cavity.side().points()[k];
    o += fmt::format("{}[{}, {}]", k ? ", " : "", p.r, p.z);
  }
  o += fmt::format("]\nfloor_z = {}\n", c.cavity.z_bottom());
  if (c.cavity.ceiling()) o += fmt::format("ceiling_z = {}\n", c.cavity.ceiling()->z);
  const auto& a = c.cavity.active_core();
  o += fmt::format("\n[geometry.active_core]\nradius = {}\nz_bottom = {}\nz_top = {}\n", a.radius,
                   a.z_bottom, a.z_top);
  o += fmt::format(
      "\n[pebbles]\ncount = {}\nradius = {}\nradius_spread = {}\ndensity = {}\nyoungs_modulus = "
      "{}\npoisson_ratio = {}\n",
      c.pebble_count, c.pebble.radius, c.pebble.radius_spread, c.pebble.density,
      c.dem.pebble_material.youngs_modulus, c.dem.pebble_material.poisson_ratio);
  o += kinds_toml(c);
  o += fmt::format("\n[walls]\nyoungs_modulus = {}\npoisson_ratio = {}\n",
                   c.dem.wall_material.youngs_modulus, c.dem.wall_material.poisson_ratio);
  o += fmt::format(
      "\n[dem]\ntime_step = {:.6g}\ngravity = [{}, {}, {}]\nskin = {}\nsort_interval = {}\nsimd = "
      "\"{}\"\n",
      c.dem.time_step, c.dem.gravity.x, c.dem.gravity.y, c.dem.gravity.z,
      c.dem.skin > 0 ? c.dem.skin : 0.2 * min_pebble_radius(c), c.dem.sort_interval,
      dem::simd_target_name(c.dem.simd));
  if (c.dem.temperature > 0.0) o += fmt::format("temperature = {}\n", c.dem.temperature);
  o += contact_toml("dem.contact", c.dem.pebble_contact);
  if (!c.kind_names.empty())
    o +=
        fmt::format("kind_pair_rule = \"{}\"\n", dem::kind_pair_rules().name(c.dem.kind_pair_rule));
  o += kind_pairs_toml(c);
  o += contact_toml("dem.wall_contact", c.dem.wall_contact);
  o += fmt::format(
      "\n[dem.insertion]\nmethod = \"{}\"\nfile = \"{}\"\nz_min = {}\nz_max = {}\ninitial_speed = "
      "{}\nseed = {}\n"
      "batch_interval = {}\n",
      c.insertion.method, c.insertion.file, c.insertion.region.z_min, c.insertion.region.z_max,
      c.insertion.region.max_speed, c.insertion.seed, c.insertion.batch_interval);
  o += fmt::format(
      "\n[dem.settle]\nkinetic_energy_per_pebble = {}\ncheck_interval = {}\nmax_time = {}\n"
      "dense_phase_steps = {}\n",
      c.settle.kinetic_energy_per_pebble, c.settle.check_interval, c.settle.max_time,
      c.settle.dense_phase_steps);
  o += fmt::format("\n[buoyancy]\nenabled = {}\nfluid_density = {}\n", c.buoyancy.enabled,
                   c.buoyancy.fluid_density);
  o += fmt::format(
      "\n[output]\nvtk_interval = {}\nvtk_format = \"{}\"\nlog_interval = {}\nfigures = {}\n"
      "porosity_bin = {}\nneutronics_export = {}\n",
      c.output.vtk_interval, vtk_format_name(c.output.vtk_format), c.output.log_interval,
      c.output.figures, c.output.porosity_bin, c.output.neutronics_export);
  o += "porosity_heights = [";
  for (std::size_t k = 0; k < c.output.porosity_heights.size(); ++k)
    o += fmt::format("{}{}", k ? ", " : "", c.output.porosity_heights[k]);
  o += "]\n";

  // Derived numbers.
  const double rayleigh = case_rayleigh_step(c);
  const double mass = c.pebble.density * sphere_volume(c.pebble.radius);
  const double solid = static_cast<double>(c.pebble_count) * mean_pebble_volume(c);
  o += "\n# --- derived ---\n";
  o += fmt::format("# Rayleigh time step           {:.4g} s (stable limit 0.3x = {:.4g} s)\n",
                   rayleigh, dem::max_time_step_fraction * rayleigh);
  o += fmt::format("# time step / Rayleigh         {:.3f}\n", c.dem.time_step / rayleigh);
  if (c.kind_names.empty()) o += fmt::format("# pebble mass                  {:.4g} kg\n", mass);
  for (std::size_t k = 0; k < c.kind_names.size(); ++k)
    o += fmt::format("# pebble mass of kind {:<8} {:.4g} kg\n", c.kind_names[k],
                     c.pebble.kinds[k].density * sphere_volume(c.pebble.kinds[k].radius));
  o += fmt::format("# solid volume                 {:.4g} m^3\n", solid);
  o += fmt::format("# bed volume at packing 0.61   {:.4g} m^3 (cavity {:.4g} m^3)\n", solid / 0.61,
                   c.cavity.volume());
  if (c.buoyancy.enabled)
    o += fmt::format("# net buoyant force per pebble {:.4g} N (upward when > 0)\n",
                     (c.buoyancy.fluid_density - c.pebble.density) *
                         sphere_volume(c.pebble.radius) * std::abs(c.dem.gravity.z));
  return o;
}

}  // namespace pebsim::io
