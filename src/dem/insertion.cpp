#include "dem/insertion.hpp"

#include <algorithm>
#include <climits>
#include <cmath>

#include "core/error.hpp"
#include "core/stop.hpp"

namespace pebsim::dem {

namespace {
/// Dense grid of sphere centres over a box, for the overlap checks of an insertion. A cell is at
/// least one largest diameter wide, so a sphere can only touch spheres of its own and the 26
/// neighbouring cells; each cell lists its spheres through `next_` (a linked list in arrays).
class OverlapGrid {
 public:
  /// The box [lo, hi] holds every centre added or tested (the grid pads it by one cell);
  /// `reach`: the largest sum of two radii.
  OverlapGrid(const Vec3& lo, const Vec3& hi, double reach) : lo_(lo) {
    // At most ~4 M cells (an absurd pebble size in a big cavity widens the cells instead).
    const double volume =
        (hi.x - lo.x + 2 * reach) * (hi.y - lo.y + 2 * reach) * (hi.z - lo.z + 2 * reach);
    cell_ = std::max(reach, std::cbrt(volume / max_cells));
    lo_ = lo - Vec3{cell_, cell_, cell_};
    nx_ = extent(hi.x - lo_.x), ny_ = extent(hi.y - lo_.y), nz_ = extent(hi.z - lo_.z);
    head_.assign(static_cast<std::size_t>(nx_) * ny_ * nz_, -1);
  }
  /// Adds a sphere; one whose centre lies outside the box is not kept (no test reaches it).
  void add(const Vec3& p, double r) {
    const std::int64_t cx = index(p.x - lo_.x), cy = index(p.y - lo_.y), cz = index(p.z - lo_.z);
    if (cx < 0 || cy < 0 || cz < 0 || cx >= nx_ || cy >= ny_ || cz >= nz_) return;
    const std::size_t c = cell(cx, cy, cz);
    next_.push_back(head_[c]);
    head_[c] = static_cast<std::int64_t>(items_.size());
    items_.push_back({p, r});
  }
  /// Whether a sphere at p (inside the box) of radius r overlaps one added. Its own cell first:
  /// in a bed, most candidates overlap a sphere there.
  bool overlaps(const Vec3& p, double r) const {
    const std::int64_t cx = index(p.x - lo_.x), cy = index(p.y - lo_.y), cz = index(p.z - lo_.z);
    if (overlaps_in(cell(cx, cy, cz), p, r)) return true;
    for (std::int64_t z = std::max<std::int64_t>(cz - 1, 0); z <= std::min(cz + 1, nz_ - 1); ++z)
      for (std::int64_t y = std::max<std::int64_t>(cy - 1, 0); y <= std::min(cy + 1, ny_ - 1); ++y)
        for (std::int64_t x = std::max<std::int64_t>(cx - 1, 0); x <= std::min(cx + 1, nx_ - 1);
             ++x)
          if ((x != cx || y != cy || z != cz) && overlaps_in(cell(x, y, z), p, r)) return true;
    return false;
  }
  /// Whether one sphere added blocks every centre within `spread` of c for a pebble of radius
  /// r: |c - p_j| + spread < r + r_j. Such a sphere lies within one cell width of c (when
  /// r + r_j <= the cell's reach), so c's own and neighbouring cells hold it if it exists.
  bool blocks_ball(const Vec3& c, double spread, double r) const {
    const std::int64_t cx = index(c.x - lo_.x), cy = index(c.y - lo_.y), cz = index(c.z - lo_.z);
    for (std::int64_t z = std::max<std::int64_t>(cz - 1, 0); z <= std::min(cz + 1, nz_ - 1); ++z)
      for (std::int64_t y = std::max<std::int64_t>(cy - 1, 0); y <= std::min(cy + 1, ny_ - 1); ++y)
        for (std::int64_t x = std::max<std::int64_t>(cx - 1, 0); x <= std::min(cx + 1, nx_ - 1);
             ++x)
          for (std::int64_t k = head_[cell(x, y, z)]; k >= 0; k = next_[k]) {
            const double reach = r + items_[k].second - spread;
            if (reach > 0.0 && norm2(items_[k].first - c) < reach * reach) return true;
          }
    return false;
  }

 private:
  static constexpr double max_cells = 4.0e6;
  bool overlaps_in(std::size_t c, const Vec3& p, double r) const {
    for (std::int64_t k = head_[c]; k >= 0; k = next_[k]) {
      const double reach = r + items_[k].second;
      if (norm2(items_[k].first - p) < reach * reach) return true;
    }
    return false;
  }
  std::int64_t index(double offset) const {
    return static_cast<std::int64_t>(std::floor(offset / cell_));
  }
  std::int64_t extent(double length) const { return std::max<std::int64_t>(1, index(length) + 2); }
  std::size_t cell(std::int64_t x, std::int64_t y, std::int64_t z) const {
    return static_cast<std::size_t>((z * ny_ + y) * nx_ + x);
  }
  Vec3 lo_;
  double cell_ = 0.0;
  std::int64_t nx_ = 0, ny_ = 0, nz_ = 0;
  std::vector<std::int64_t> head_;  // per cell: its last sphere, -1 when empty
  std::vector<std::int64_t> next_;  // per sphere: the cell's sphere added before it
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

namespace {
/// The overlap grid over the region's box, holding the pebbles of `existing` that can touch a
/// pebble inserted in it.
OverlapGrid region_grid(const geometry::Cavity& cavity, const InsertionRegion& region,
                        const PebbleSpec& spec, const ParticleSet& existing) {
  const double r_max = spec.max_radius();
  const double r_wall = cavity.side().r_max();
  OverlapGrid grid({-r_wall, -r_wall, region.z_min}, {r_wall, r_wall, region.z_max}, 2.0 * r_max);
  for (std::size_t i = 0; i < existing.size(); ++i) {
    const Vec3& p = existing.position[i];
    if (p.z > region.z_min - 2 * r_max && p.z < region.z_max + 2 * r_max)
      grid.add(p, existing.radius[i]);
  }
  return grid;
}

/// Adds pebble `d` at p to `out` (ids on from first_id) and to the grid when it fits: its centre
/// in [z_min, z_max], inside the cavity with its radius, overlapping no pebble of the grid.
bool place(const Vec3& p, const Drawn& d, const geometry::Cavity& cavity,
           const InsertionRegion& region, OverlapGrid& grid, std::mt19937_64& rng,
           std::int64_t first_id, ParticleSet& out) {
  if (p.z < region.z_min || p.z > region.z_max || !cavity.contains(p, d.radius) ||
      grid.overlaps(p, d.radius))
    return false;
  grid.add(p, d.radius);
  out.add(first_id + static_cast<std::int64_t>(out.size()), p, d.radius, d.density,
          draw_velocity(region.max_speed, rng), d.kind);
  return true;
}
}  // namespace

ParticleSet insert_random(const geometry::Cavity& cavity, const InsertionRegion& region,
                          std::int64_t count, const PebbleSpec& spec, const ParticleSet& existing,
                          std::mt19937_64& rng, std::int64_t first_id) {
  OverlapGrid grid = region_grid(cavity, region, spec, existing);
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
    const double x = ux(rng), y = ux(rng), z = uz(rng);
    misses = place({x, y, z}, d, cavity, region, grid, rng, first_id, out) ? 0 : misses + 1;
  }
  return out;
}

double PebbleSpec::min_radius() const {
  double r = radius;
  if (!kinds.empty()) {
    r = kinds.front().radius;
    for (const PebbleKindSpec& k : kinds) r = std::min(r, k.radius);
  }
  return r * (1.0 - std::clamp(radius_spread, 0.0, 1.0));
}

namespace {
/// The cubes of a saturated insertion that may still hold the centre of a pebble of radius
/// `r_min`: all of one side at a time.
class FreeCubes {
 public:
  /// At most this many cubes cover the region's box, and they are halved only while at most
  /// this many are left (so that at most 8x as many, 256 MB, are ever held).
  static constexpr double max_cubes = 1.0e6;

  FreeCubes(const geometry::Cavity& cavity, const InsertionRegion& region, double r_min)
      : cavity_(cavity), region_(region), r_min_(r_min) {}
  /// Cubes of side r_min over the region's box, or wider for tiny pebbles in a big region (at
  /// most max_cubes), but those that cannot hold a centre.
  void cover(const OverlapGrid& grid) {
    const double r_wall = cavity_.side().r_max();
    const double box = 4 * r_wall * r_wall * (region_.z_max - region_.z_min);
    side_ = std::max(r_min_, std::cbrt(box / max_cubes));
    const auto n = [&](double length) {
      return std::max<std::int64_t>(1, static_cast<std::int64_t>(std::ceil(length / side_)));
    };
    const std::int64_t nxy = n(2 * r_wall), nz = n(region_.z_max - region_.z_min);
    for (std::int64_t k = 0; k < nz; ++k)
      for (std::int64_t j = 0; j < nxy; ++j)
        for (std::int64_t i = 0; i < nxy; ++i)
          keep({{-r_wall + i * side_, -r_wall + j * side_, region_.z_min + k * side_}, true}, grid);
  }
  /// Halves the side: each cube's eight children that may still hold a centre.
  void split(const OverlapGrid& grid) {
    std::vector<Cube> parents;
    parents.swap(cubes_);
    side_ *= 0.5;
    for (const Cube& c : parents)
      for (int k = 0; k < 8; ++k)
        keep({c.lo + Vec3{(k & 1) * side_, ((k >> 1) & 1) * side_, ((k >> 2) & 1) * side_},
              c.near_wall},
             grid);
  }
  /// A uniformly random point of a uniformly random cube (so uniform over the cubes' volume).
  Vec3 draw(std::mt19937_64& rng) const {
    std::uniform_int_distribution<std::size_t> pick(0, cubes_.size() - 1);
    std::uniform_real_distribution<double> u(0.0, side_);
    const Vec3& lo = cubes_[pick(rng)].lo;
    const double x = u(rng), y = u(rng), z = u(rng);
    return lo + Vec3{x, y, z};
  }
  std::size_t size() const { return cubes_.size(); }

 private:
  struct Cube {
    Vec3 lo;         ///< lower corner
    bool near_wall;  ///< a wall or the region's end may cut it (false: its parent was clear)
  };
  /// Keeps the cube unless no centre in it can take a pebble of radius r_min: one pebble
  /// blocks all of it, it lies outside [z_min, z_max], or every point of it is within r_min of
  /// a wall. A cube whose every point is at least r_min from the walls and inside [z_min,
  /// z_max] is marked clear, and so are its children.
  void keep(Cube cube, const OverlapGrid& grid) {
    const double half_diagonal = 0.5 * std::sqrt(3.0) * side_;
    const Vec3 centre = cube.lo + Vec3{0.5 * side_, 0.5 * side_, 0.5 * side_};
    if (grid.blocks_ball(centre, half_diagonal, r_min_)) return;
    if (cube.near_wall) {
      if (cube.lo.z > region_.z_max || cube.lo.z + side_ < region_.z_min) return;
      // Every point within half_diagonal of a centre that is within r_min - half_diagonal of a
      // wall (or outside) is within r_min of it (for a cube narrower than r_min only).
      if (half_diagonal < r_min_ && !cavity_.contains(centre, r_min_ - half_diagonal)) return;
      cube.near_wall = cube.lo.z < region_.z_min || cube.lo.z + side_ > region_.z_max ||
                       !cavity_.contains(centre, r_min_ + half_diagonal);
    }
    cubes_.push_back(cube);
  }
  const geometry::Cavity& cavity_;
  InsertionRegion region_;
  double r_min_, side_ = 0.0;
  std::vector<Cube> cubes_;
};
}  // namespace

ParticleSet insert_saturated(const geometry::Cavity& cavity, const InsertionRegion& region,
                             std::int64_t count, const PebbleSpec& spec,
                             const ParticleSet& existing, std::mt19937_64& rng,
                             std::int64_t first_id) {
  OverlapGrid grid = region_grid(cavity, region, spec, existing);
  FreeCubes cubes(cavity, region, spec.min_radius());
  cubes.cover(grid);
  ParticleSet out;
  StopPoll poll;  // an absurd count or size must not hold off SIGINT/SIGTERM
  // Zhang & Torquato 2013 (Phys. Rev. E 88, 053312): tries in the cubes that may still hold a
  // centre, then halve the cubes and drop those a pebble blocks; at 1/1024 of the smallest
  // radius the room left is below any pebble count.
  constexpr int max_halvings = 10;
  int halvings = 0;
  while (cubes.size() > 0 && static_cast<std::int64_t>(out.size()) < count) {
    const std::size_t before = out.size();
    for (std::size_t t = 0, tries = cubes.size();
         t < tries && static_cast<std::int64_t>(out.size()) < count; ++t) {
      poll();
      const Drawn d = draw_pebble(first_id + static_cast<std::int64_t>(out.size()), spec, rng);
      place(cubes.draw(rng), d, cavity, region, grid, rng, first_id, out);
    }
    if (cubes.size() > FreeCubes::max_cubes) {
      // Too many to halve (tiny pebbles in a big region): try again while pebbles still land.
      if (out.size() == before) break;
      continue;
    }
    if (halvings++ == max_halvings) break;
    cubes.split(grid);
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
