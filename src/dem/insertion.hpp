#pragma once
/// Filling a region of the cavity with non-overlapping pebbles.
#include <cstdint>
#include <random>
#include <vector>

#include "dem/particle_set.hpp"
#include "geometry/cavity.hpp"

namespace pebsim::dem {

/// One pebble kind's DEM size and density (docs/dem.md, "Pebble kinds").
struct PebbleKindSpec {
  double radius = 0.03;     ///< [m]
  double density = 1857.0;  ///< [kg/m^3]
};

/// Size and density of the pebbles to insert; radius uniform in radius * [1 - spread, 1 + spread].
/// With `kinds`: pebble `id` is of kind draw_kind(id, kind_seed, fractions, counts), with that
/// kind's radius (times the same spread) and density, and ParticleSet::kind set.
struct PebbleSpec {
  double radius = 0.03;
  double radius_spread = 0.0;
  double density = 1857.0;
  std::vector<PebbleKindSpec> kinds = {};  ///< empty: one kind (radius, density above)
  std::vector<double> fractions = {};      ///< number fraction per kind (sum 1)
  /// Exact number of pebbles per kind (summing to the pebble count; fractions = counts / sum);
  /// empty: the kinds are drawn by fraction.
  std::vector<std::int64_t> counts = {};
  std::uint64_t kind_seed = 1;
  /// The largest radius any pebble can get.
  double max_radius() const;
  /// The smallest radius any pebble can get.
  double min_radius() const;
};

/// Where and how to insert.
struct InsertionRegion {
  double z_min = 0.0;      ///< lowest centre height [m]
  double z_max = 0.0;      ///< highest centre height [m]
  double max_speed = 0.0;  ///< initial velocity components uniform in [-max_speed, max_speed]
};

/// Random sequential insertion of up to `count` pebbles inside the cavity within the region,
/// overlapping neither each other nor `existing`. Returns the pebbles placed (possibly fewer
/// than `count` when the region is full), with ids from `first_id` on. Deterministic for a seed.
ParticleSet insert_random(const geometry::Cavity& cavity, const InsertionRegion& region,
                          std::int64_t count, const PebbleSpec& spec, const ParticleSet& existing,
                          std::mt19937_64& rng, std::int64_t first_id);

/// Random sequential insertion to saturation: as insert_random, but the candidates are drawn
/// only where a pebble's centre may still fit (cubes of free space, halved as the region fills),
/// so a batch stops only when no pebble fits anywhere (for equal spheres away from walls, the
/// saturation packing 0.384) or `count` are placed. Deterministic for a seed.
ParticleSet insert_saturated(const geometry::Cavity& cavity, const InsertionRegion& region,
                             std::int64_t count, const PebbleSpec& spec,
                             const ParticleSet& existing, std::mt19937_64& rng,
                             std::int64_t first_id);

/// A jittered simple-cubic lattice (spacing 1.04 d_max), filled from z_min up, as the LIGGGHTS
/// benchmark's initial state (peers/common/make_init.py). Fails when the region cannot hold
/// `count`.
ParticleSet insert_lattice(const geometry::Cavity& cavity, const InsertionRegion& region,
                           std::int64_t count, const PebbleSpec& spec, std::mt19937_64& rng,
                           std::int64_t first_id);

}  // namespace pebsim::dem
