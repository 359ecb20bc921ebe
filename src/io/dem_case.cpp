#include "io/dem_case.hpp"

#include <cmath>

#include "core/constants.hpp"
#include "core/error.hpp"
#include "io/geometry_config.hpp"
#include "io/pebble_writers.hpp"

namespace pebsim::io {

namespace {
dem::ContactSettings read_contact(const Table& t, const dem::ContactSettings& fallback) {
  dem::ContactSettings c;
  c.damping = dem::damping_model_from_name(t.choice(
      "damping", fallback.damping == dem::DampingModel::liggghts ? "liggghts" : "restitution",
      dem::damping_model_names()));
  c.tangential = dem::tangential_model_from_name(
      t.choice("tangential",
               fallback.tangential == dem::TangentialModel::mindlin ? "mindlin" : "stiffness_ratio",
               dem::tangential_model_names()));
  c.restitution = t.number("restitution", fallback.restitution, Range{0.0, 1.0, false, true});
  c.friction = t.number("friction", fallback.friction, Range::non_negative());
  c.stiffness_ratio = t.number("stiffness_ratio", fallback.stiffness_ratio, Range::positive());
  return c;
}

dem::Material read_material(const Table& t, const dem::Material& fallback) {
  dem::Material m;
  m.youngs_modulus = t.number("youngs_modulus", fallback.youngs_modulus, Range::positive());
  m.poisson_ratio =
      t.number("poisson_ratio", fallback.poisson_ratio, Range{-1.0, 0.5, false, false});
  return m;
}
}  // namespace

DemCase read_dem_case(const CaseFile& file) {
  const Table root = file.root();
  DemCase c;
  c.path = file.path();
  const Table info = root.table("case");
  c.name = info.string("name", "pebsim case");
  c.description = info.string("description", "");
  c.cavity = read_cavity(root);

  const Table pebbles = root.table("pebbles");
  const bool from_file = root.table("dem").table("insertion").string("method", "random") == "file";
  c.pebble_count = from_file ? pebbles.integer("count", 0, Range::non_negative())
                             : pebbles.required_integer("count", Range::at_least(1));
  c.pebble.radius = pebbles.number("radius", 0.03, Range::positive());
  c.pebble.radius_spread = pebbles.number("radius_spread", 0.0, Range{0.0, 0.5, true, false});
  c.pebble.density = pebbles.number("density", 1857.0, Range::positive());
  c.dem.pebble_material = read_material(pebbles, dem::Material{});
  c.dem.wall_material = read_material(root.table("walls"), c.dem.pebble_material);

  const Table d = root.table("dem");
  const auto g = d.numbers("gravity", {0.0, 0.0, -standard_gravity});
  if (g.size() != 3) d.fail_key("gravity", "must have 3 components [gx, gy, gz] in m/s^2");
  c.dem.gravity = {g[0], g[1], g[2]};
  c.dem.skin = d.number("skin", 0.0, Range::non_negative());
  c.dem.sort_interval = static_cast<int>(d.integer("sort_interval", 20, Range::non_negative()));
  const double r_min = c.pebble.radius * (1.0 - c.pebble.radius_spread);
  const double rho = c.pebble.density;
  const double rayleigh = dem::rayleigh_time_step(r_min, rho, c.dem.pebble_material);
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

  const Table ins = d.table("insertion");
  c.insertion.method = ins.choice("method", "random", {"random", "lattice", "file"});
  if (from_file) {
    c.insertion.file = ins.existing_file("file");
    c.initial_pebbles = read_pebbles_csv(c.insertion.file, c.pebble.density);
    const auto rows = static_cast<std::int64_t>(c.initial_pebbles.size());
    if (c.pebble_count != 0 && c.pebble_count != rows)
      pebbles.fail_key("count", fmt::format("differs from the {} pebbles in '{}'; leave count out",
                                            rows, c.insertion.file));
    c.pebble_count = rows;
  }
  const double z_lo_default = c.cavity.z_bottom() + c.pebble.radius * 1.5;
  c.insertion.region.z_min = ins.number("z_min", z_lo_default);
  c.insertion.region.z_max = ins.number("z_max", c.cavity.z_top() - c.pebble.radius * 1.5);
  if (c.insertion.region.z_max <= c.insertion.region.z_min)
    ins.fail_key("z_max", fmt::format("must be above z_min = {} m", c.insertion.region.z_min));
  if (c.insertion.region.z_min < c.cavity.z_bottom() || c.insertion.region.z_max > c.cavity.z_top())
    ins.fail_key("z_min",
                 fmt::format("the insertion region [z_min, z_max] must lie inside the cavity "
                             "[{}, {}] m",
                             c.cavity.z_bottom(), c.cavity.z_top()));
  c.insertion.region.max_speed = ins.number("initial_speed", 0.0, Range::non_negative());
  c.insertion.seed = static_cast<std::uint64_t>(ins.integer("seed", 12345, Range::non_negative()));
  c.insertion.batch_interval = ins.number("batch_interval", 0.2, Range::positive());

  const Table s = d.table("settle");
  c.settle.kinetic_energy_per_pebble =
      s.number("kinetic_energy_per_pebble", 1e-6, Range::positive());
  c.settle.check_interval = s.integer("check_interval", 2000, Range::at_least(1));
  c.settle.max_time = s.number("max_time", 10.0, Range::positive());
  c.settle.dense_phase_steps = s.integer("dense_phase_steps", 0, Range::non_negative());

  const Table b = root.table("buoyancy");
  c.buoyancy.enabled = b.boolean("enabled", false);
  c.buoyancy.fluid_density = b.number("fluid_density", 1950.0, Range::positive());

  const Table o = root.table("output");
  c.output.vtk_interval = o.number("vtk_interval", 0.0, Range::non_negative());
  c.output.log_interval = o.integer("log_interval", 1000, Range::at_least(1));
  c.output.figures = o.boolean("figures", true);
  c.output.porosity_bin = o.number("porosity_bin", 0.005, Range::positive());
  c.output.vtk_format = vtk_format_from_name(o.choice("vtk_format", "binary", vtk_format_names()));
  {
    // Default: four heights through the main cylinder (paper Fig. 3 shows several heights).
    std::vector<double> fallback;
    const auto& a = c.cavity.active_core();
    double lo = std::max(a.z_bottom, c.cavity.z_bottom()), hi = std::min(a.z_top, c.cavity.z_top());
    if (hi <= lo) lo = c.cavity.z_bottom(), hi = c.cavity.z_top();
    for (int k = 1; k <= 4; ++k) fallback.push_back(lo + k * (hi - lo) / 5.0);
    c.output.porosity_heights = o.numbers("porosity_heights", fallback);
    for (double z : c.output.porosity_heights)
      if (z <= c.cavity.z_bottom() || z >= c.cavity.z_top())
        o.fail_key("porosity_heights",
                   fmt::format("every height must lie inside the cavity ({}, {}) m",
                               c.cavity.z_bottom(), c.cavity.z_top()));
  }

  // The wall model treats each pebble-wall contact as one point: the cavity must be at least a
  // pebble diameter wide in radius everywhere, or a pebble could touch opposite walls at once.
  const double r_largest = c.pebble.radius * (1.0 + c.pebble.radius_spread);
  if (c.cavity.side().r_min() < 2.0 * r_largest)
    fail(
        "{}: [geometry] wall_profile: the narrowest wall radius {} m is narrower than one pebble "
        "diameter ({} m); widen the chute",
        file.path(), c.cavity.side().r_min(), 2.0 * r_largest);

  // The bed must fit: solid volume over a dense random packing (0.64) against the cavity.
  const double solid = static_cast<double>(c.pebble_count) * sphere_volume(c.pebble.radius);
  const double cavity_volume = c.cavity.volume();
  if (solid / 0.64 > cavity_volume)
    pebbles.fail_key("count",
                     fmt::format("{} pebbles need at least {:.3f} m^3 of bed (packing 0.64) "
                                 "but the cavity holds {:.3f} m^3; use fewer pebbles",
                                 c.pebble_count, solid / 0.64, cavity_volume));
  return c;
}

}  // namespace pebsim::io

namespace pebsim::io {

namespace {
const char* damping_name(dem::DampingModel m) {
  return m == dem::DampingModel::liggghts ? "liggghts" : "restitution";
}
const char* tangential_name(dem::TangentialModel m) {
  return m == dem::TangentialModel::mindlin ? "mindlin" : "stiffness_ratio";
}
std::string contact_toml(const char* table, const dem::ContactSettings& s) {
  return fmt::format(
      "\n[{}]\ndamping = \"{}\"\ntangential = \"{}\"\nrestitution = {}\nfriction = {}\n"
      "stiffness_ratio = {}\n",
      table, damping_name(s.damping), tangential_name(s.tangential), s.restitution, s.friction,
      s.stiffness_ratio);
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
  o += fmt::format("\n[walls]\nyoungs_modulus = {}\npoisson_ratio = {}\n",
                   c.dem.wall_material.youngs_modulus, c.dem.wall_material.poisson_ratio);
  o += fmt::format(
      "\n[dem]\ntime_step = {:.6g}\ngravity = [{}, {}, {}]\nskin = {}\nsort_interval = {}\n",
      c.dem.time_step, c.dem.gravity.x, c.dem.gravity.y, c.dem.gravity.z,
      c.dem.skin > 0 ? c.dem.skin : 0.2 * c.pebble.radius * (1 - c.pebble.radius_spread),
      c.dem.sort_interval);
  o += contact_toml("dem.contact", c.dem.pebble_contact);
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
      "porosity_bin = {}\n",
      c.output.vtk_interval, vtk_format_name(c.output.vtk_format), c.output.log_interval,
      c.output.figures, c.output.porosity_bin);
  o += "porosity_heights = [";
  for (std::size_t k = 0; k < c.output.porosity_heights.size(); ++k)
    o += fmt::format("{}{}", k ? ", " : "", c.output.porosity_heights[k]);
  o += "]\n";

  // Derived numbers.
  const double r_min = c.pebble.radius * (1.0 - c.pebble.radius_spread);
  const double rayleigh = dem::rayleigh_time_step(r_min, c.pebble.density, c.dem.pebble_material);
  const double mass = c.pebble.density * sphere_volume(c.pebble.radius);
  const double solid = static_cast<double>(c.pebble_count) * sphere_volume(c.pebble.radius);
  o += "\n# --- derived ---\n";
  o += fmt::format("# Rayleigh time step           {:.4g} s (stable limit 0.3x = {:.4g} s)\n",
                   rayleigh, dem::max_time_step_fraction * rayleigh);
  o += fmt::format("# time step / Rayleigh         {:.3f}\n", c.dem.time_step / rayleigh);
  o += fmt::format("# pebble mass                  {:.4g} kg\n", mass);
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
