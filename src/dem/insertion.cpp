#include "dem/insertion.hpp"

#include <algorithm>
#include <climits>
#include <cmath>
#include <unordered_map>

#include "core/error.hpp"
#include "core/stop.hpp"

namespace pebsim::dem {

namespace {
// Sparse hash grid of sphere centres for overlap checks during insertion.
class OverlapGrid {
 public:
  explicit OverlapGrid(double cell) : cell_(cell) {}
  void add(const Vec3& p, double r) {
    grid_[key(cell_index(p.x), cell_index(p.y), cell_index(p.z))].push_back(items_.size());
    items_.push_back({p, r});
  }
  bool overlaps(const Vec3& p, double r) const {
    const std::int64_t cx = cell_index(p.x), cy = cell_index(p.y), cz = cell_index(p.z);
    for (std::int64_t dz = -1; dz <= 1; ++dz)
      for (std::int64_t dy = -1; dy <= 1; ++dy)
        for (std::int64_t dx = -1; dx <= 1; ++dx) {
          auto it = grid_.find(key(cx + dx, cy + dy, cz + dz));
          if (it == grid_.end()) continue;
          for (std::size_t k : it->second) {
            const double reach = r + items_[k].second;
            if (norm2(items_[k].first - p) < reach * reach) return true;
          }
        }
    return false;
  }

 private:
  std::int64_t cell_index(double v) const {
    return static_cast<std::int64_t>(std::floor(v / cell_));
  }
  static std::int64_t key(std::int64_t x, std::int64_t y, std::int64_t z) {
    return ((z & 0xFFFFF) << 40) | ((y & 0xFFFFF) << 20) | (x & 0xFFFFF);
  }
  double cell_;
  std::unordered_map<std::int64_t, std::vector<std::size_t>> grid_;
  std::vector<std::pair<Vec3, double>> items_;
};

double draw_radius(double radius, const PebbleSpec& spec, std::mt19937_64& rng) {
  if (spec.radius_spread <= 0.0) return radius;
  std::uniform_real_distribution<double> u(1.0 - spec.radius_spread, 1.0 + spec.radius_spread);
  return radius * u(rng);
}

Vec3 draw_velocity(double max_speed, std::mt19937_64& rng) {
  if (max_speed <= 0.0) return {};
  std::uniform_real_distribution<double> u(-max_speed, max_speed);
  const double x = u(rng), y = u(rng), z = u(rng);
  return {x, y, z};
}
/// Pebble `id`'s kind, radius and density (one kind: 0, spec.radius, spec.density).
struct Drawn {
  std::uint8_t kind = 0;
  double radius = 0.0, density = 0.0;
};
Drawn draw_pebble(std::int64_t id, const PebbleSpec& spec, std::mt19937_64& rng) {
  if (spec.kinds.empty()) return {0, draw_radius(spec.radius, spec, rng), spec.density};
  const int k = draw_kind(id, spec.kind_seed, spec.fractions, spec.counts);
  return {static_cast<std::uint8_t>(k), draw_radius(spec.kinds[k].radius, spec, rng),
          spec.kinds[k].density};
}
}  // namespace

double PebbleSpec::max_radius() const {
  double r = radius;
  if (!kinds.empty()) {
    r = 0.0;
    for (const PebbleKindSpec& k : kinds) r = std::max(r, k.radius);
  }
  return r * (1.0 + std::max(0.0, radius_spread));
}

ParticleSet insert_random(const geometry::Cavity& cavity, const InsertionRegion& region,
                          std::int64_t count, const PebbleSpec& spec, const ParticleSet& existing,
                          std::mt19937_64& rng, std::int64_t first_id) {
  const double r_max = spec.max_radius();
  OverlapGrid grid(2.0 * r_max);
  for (std::size_t i = 0; i < existing.size(); ++i) {
    const Vec3& p = existing.position[i];
    if (p.z > region.z_min - 2 * r_max && p.z < region.z_max + 2 * r_max)
      grid.add(p, existing.radius[i]);
  }
  const double r_wall = cavity.side().r_max();
  std::uniform_real_distribution<double> ux(-r_wall, r_wall), uz(region.z_min, region.z_max);
  ParticleSet out;
  // Give up after many consecutive misses: the region is as full as random insertion gets.
  const std::int64_t max_misses = 20000;
  std::int64_t misses = 0;
  StopPoll poll;  // an absurd count or size must not hold off SIGINT/SIGTERM
  while (static_cast<std::int64_t>(out.size()) < count && misses < max_misses) {
    poll();
    const Drawn d = draw_pebble(first_id + static_cast<std::int64_t>(out.size()), spec, rng);
    const double r = d.radius;
    const double x = ux(rng), y = ux(rng), z = uz(rng);
    const Vec3 p{x, y, z};
    if (!cavity.contains(p, r) || grid.overlaps(p, r)) {
      ++misses;
      continue;
    }
    misses = 0;
    grid.add(p, r);
    out.add(first_id + static_cast<std::int64_t>(out.size()), p, r, d.density,
            draw_velocity(region.max_speed, rng), d.kind);
  }
  return out;
}

ParticleSet insert_lattice(const geometry::Cavity& cavity, const InsertionRegion& region,
                           std::int64_t count, const PebbleSpec& spec, std::mt19937_64& rng,
                           std::int64_t first_id) {
  const double r_max = spec.max_radius();
  const double a = 2.08 * r_max;       // spacing
  const double jitter = 0.02 * r_max;  // a - 2 jitter > d: no overlaps
  std::uniform_real_distribution<double> uj(-jitter, jitter);
  const double r_wall = cavity.side().r_max();
  // Clamped: an absurdly small radius must not overflow the int (the loop is then endless but
  // interruptible).
  const int side = static_cast<int>(std::min(r_wall / a, static_cast<double>(INT_MAX / 4))) + 1;
  ParticleSet out;
  StopPoll poll;  // SIGINT/SIGTERM: throws Interrupted within a few thousand candidates
  for (double z = region.z_min; z <= region.z_max && static_cast<std::int64_t>(out.size()) < count;
       z += a)
    for (int j = -side; j <= side && static_cast<std::int64_t>(out.size()) < count; ++j)
      for (int i = -side; i <= side && static_cast<std::int64_t>(out.size()) < count; ++i) {
        poll();
        const Drawn d = draw_pebble(first_id + static_cast<std::int64_t>(out.size()), spec, rng);
        const double r = d.radius;
        const Vec3 p{(i + 0.5) * a + uj(rng), (j + 0.5) * a + uj(rng), z + uj(rng)};
        if (!cavity.contains(p, r + jitter)) continue;
        out.add(first_id + static_cast<std::int64_t>(out.size()), p, r, d.density,
                draw_velocity(region.max_speed, rng), d.kind);
      }
  if (static_cast<std::int64_t>(out.size()) < count)
    fail(
        "dem.insertion: a lattice between z = {} and {} m holds only {} of the {} pebbles; raise "
        "z_max",
        region.z_min, region.z_max, out.size(), count);
  return out;
}

}  // namespace pebsim::dem
