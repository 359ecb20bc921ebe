#include "io/geometry_config.hpp"

#include <fmt/format.h>

#include <cmath>

#include "core/error.hpp"
#include "io/bounds.hpp"

namespace pebsim::io {

namespace {
/// The wall profile's points, checked here so that every problem names the key: at least two
/// points, 0 < r <= 100 m, |z| <= 1000 m, z non-decreasing, at most two points (one horizontal
/// step) at one z, no two equal points.
std::vector<geometry::RZ> check_profile(const Table& g,
                                        const std::vector<std::pair<double, double>>& profile) {
  const char* key = "wall_profile";
  if (profile.size() < 2)
    g.fail_key(key, fmt::format("needs at least 2 [r, z] points from bottom to top, got {}; e.g. "
                                "[[0.9, 0.0], [0.9, 1.8]]",
                                profile.size()));
  std::vector<geometry::RZ> points;
  for (std::size_t i = 0; i < profile.size(); ++i) {
    const auto [r, z] = profile[i];
    if (!(r > 0.0 && r <= bounds::max_radius))
      g.fail_key(key, fmt::format("point {} has r = {} m; every wall radius must be in (0, {}] m",
                                  i, r, bounds::max_radius));
    if (!(std::abs(z) <= bounds::max_abs_z))
      g.fail_key(key, fmt::format("point {} has z = {} m; every height must be in [-{}, {}] m", i,
                                  z, bounds::max_abs_z, bounds::max_abs_z));
    if (i > 0) {
      const auto [r0, z0] = profile[i - 1];
      if (z < z0)
        g.fail_key(key, fmt::format("z must not decrease (the profile runs from bottom to top "
                                    "and may not fold back), but point {} has z = {} m after "
                                    "z = {} m",
                                    i, z, z0));
      if (z == z0 && r == r0)
        g.fail_key(key,
                   fmt::format("points {} and {} coincide at (r, z) = ({}, {}) m", i - 1, i, r, z));
      if (i > 1 && z == z0 && z == profile[i - 2].second)
        g.fail_key(key, fmt::format("points {}, {} and {} share z = {} m; a horizontal step has "
                                    "exactly two points",
                                    i - 2, i - 1, i, z));
    }
    points.push_back({r, z});
  }
  return points;
}
}  // namespace

geometry::Cavity read_cavity(const Table& root) {
  const Table g = root.table("geometry");
  const std::string preset =
      g.choice("preset", "htr10-flipped", {"htr10-flipped", "htr10-upright", "custom"});
  geometry::Cavity base = preset == "htr10-upright" ? geometry::Cavity::htr10_upright()
                                                    : geometry::Cavity::htr10_flipped();
  std::vector<std::pair<double, double>> fallback;
  for (const auto& p : base.side().points()) fallback.emplace_back(p.r, p.z);
  if (preset == "custom" && !g.has("wall_profile"))
    g.fail_key("wall_profile", "is required with preset = \"custom\": [[r, z], ...] in metres");
  const auto profile = g.pairs("wall_profile", fallback);
  const std::vector<geometry::RZ> points = check_profile(g, profile);

  const Range height = Range::closed(-bounds::max_abs_z, bounds::max_abs_z);
  const double floor_z =
      g.number("floor_z", preset == "custom" ? points.front().z : base.floor().z, height);
  std::optional<geometry::HorizontalPlane> ceiling;
  if (preset != "custom" || g.has("ceiling_z"))
    ceiling = geometry::HorizontalPlane{g.number("ceiling_z", base.ceiling()->z, height), false};

  const Table a = g.table("active_core");
  geometry::ActiveCore active;
  active.radius =
      a.number("radius", base.active_core().radius, Range{0.0, bounds::max_radius, false, true});
  active.z_bottom = a.number("z_bottom", base.active_core().z_bottom, height);
  active.z_top = a.number("z_top", base.active_core().z_top, height);
  try {
    return geometry::Cavity(geometry::WallProfile(std::move(points)),
                            geometry::HorizontalPlane{floor_z, true}, ceiling, active);
  } catch (const Error& e) {
    fail("{}: [geometry] {}", root.file_path(), e.what());
  }
}

}  // namespace pebsim::io
