// Random sequential insertion (dem/insertion.cpp): no pebble overlaps another or a wall, and a
// batch fills its region to the loose packing random insertion reaches, also when the overlap
// grid had to widen its cells (tiny pebbles in a big cavity).
#include "dem/insertion.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "core/constants.hpp"
#include "dem_test_support.hpp"

using namespace pebsim;
using namespace pebsim::dem;

namespace {
/// Pairs of pebbles closer than the sum of their radii (a sweep along z: exact, and fast).
std::int64_t overlapping_pairs(const ParticleSet& a, const ParticleSet& b = {}) {
  std::vector<std::pair<Vec3, double>> all;
  for (const ParticleSet* p : {&a, &b})
    for (std::size_t i = 0; i < p->size(); ++i) all.emplace_back(p->position[i], p->radius[i]);
  std::sort(all.begin(), all.end(),
            [](const auto& x, const auto& y) { return x.first.z < y.first.z; });
  double r_max = 0.0;
  for (const auto& s : all) r_max = std::max(r_max, s.second);
  std::int64_t bad = 0;
  for (std::size_t i = 0; i < all.size(); ++i)
    for (std::size_t j = i + 1; j < all.size() && all[j].first.z - all[i].first.z < 2 * r_max;
         ++j) {
      const double reach = all[i].second + all[j].second;
      bad += norm2(all[i].first - all[j].first) < reach * reach ? 1 : 0;
    }
  return bad;
}

double solid_volume(const ParticleSet& p) {
  double v = 0.0;
  for (double r : p.radius) v += sphere_volume(r);
  return v;
}

/// A closed cylinder of radius 0.5 m between z = 0 and 1 m.
geometry::Cavity cylinder() {
  return geometry::Cavity(geometry::WallProfile({{0.5, 0.0}, {0.5, 1.0}}),
                          geometry::HorizontalPlane{0.0, true},
                          geometry::HorizontalPlane{1.0, false}, geometry::ActiveCore{});
}

/// Pebbles of `p` outside the cavity (with their radius) or with a centre outside the region.
int outside(const geometry::Cavity& cavity, const ParticleSet& p, const InsertionRegion& region) {
  int n = 0;
  for (std::size_t i = 0; i < p.size(); ++i)
    n += cavity.contains(p.position[i], p.radius[i]) && p.position[i].z >= region.z_min &&
                 p.position[i].z <= region.z_max
             ? 0
             : 1;
  return n;
}
}  // namespace

TEST(RandomInsertion, TwoBatchesOfMixedSizesOverlapNothingAndStayInside) {
  // The paper's core, pebbles of radius 3 cm +- 10 %: a batch, then one into an overlapping band.
  const auto cavity = geometry::Cavity::htr10_flipped();
  PebbleSpec spec;
  spec.radius_spread = 0.1;
  std::mt19937_64 rng(7);
  const ParticleSet first = insert_random(cavity, {-0.56, -0.2, 0.0}, 100000, spec, {}, rng, 0);
  const ParticleSet second = insert_random(cavity, {-0.35, 0.0, 0.0}, 100000, spec, first, rng,
                                           static_cast<std::int64_t>(first.size()));
  ASSERT_GT(first.size(), 1500u);
  ASSERT_GT(second.size(), 300u);  // room left above the first band
  EXPECT_EQ(overlapping_pairs(first), 0);
  EXPECT_EQ(overlapping_pairs(second, first), 0);
  int outside = 0;
  for (const ParticleSet* p : {&first, &second})
    for (std::size_t i = 0; i < p->size(); ++i)
      outside += cavity.contains(p->position[i], p->radius[i]) ? 0 : 1;
  EXPECT_EQ(outside, 0);
}

TEST(RandomInsertion, FillsARegionToTheLoosePackingOfRandomInsertion) {
  // Random sequential addition of equal spheres jams at 0.38 (Feder 1980, J. Theor. Biol. 87,
  // 237); giving up after 20,000 misses in a row stops near 0.3, lower beside the walls. A grid
  // that saw overlaps where there are none would stop far below.
  const geometry::Cavity cavity = cylinder();
  std::mt19937_64 rng(11);
  const ParticleSet p = insert_random(cavity, {0.03, 0.57, 0.0}, 1000000, {}, {}, rng, 0);
  const double packing = solid_volume(p) / cavity.volume(0.0, 0.6);
  EXPECT_GT(packing, 0.25);
  EXPECT_LT(packing, 0.38);
  EXPECT_EQ(overlapping_pairs(p), 0);
}

TEST(RandomInsertion, WideCellsForTinyPebblesStillSeeEveryNeighbour) {
  // 1.5 mm pebbles in a cylinder of radius 0.5 m, a band 0.2 m high: the grid caps its cells at
  // ~4 million, 3.7 mm wide instead of one diameter (3 mm). About 1 % of the candidates fall
  // within reach of a pebble in another cell: a grid that missed a neighbour cell would let
  // ~200 of the 20,000 overlap.
  const geometry::Cavity cavity = cylinder();
  PebbleSpec spec;
  spec.radius = 0.0015;
  std::mt19937_64 rng(13);
  const ParticleSet p = insert_random(cavity, {0.002, 0.202, 0.0}, 20000, spec, {}, rng, 0);
  ASSERT_EQ(p.size(), 20000u);
  EXPECT_EQ(overlapping_pairs(p), 0);
}

TEST(SaturatedInsertion, FillsARegionUntilNoPebbleFits) {
  // Random sequential addition of equal spheres saturates at 0.3841 (Zhang & Torquato 2013, Phys.
  // Rev. E 88, 053312); a cylinder's wall and the region's ends lower it by a few %. Saturated:
  // 200,000 uniform candidates afterwards find no room (insert_random places none).
  const geometry::Cavity cavity = cylinder();
  std::mt19937_64 rng(11);
  const InsertionRegion region{0.03, 0.57, 0.0};
  const ParticleSet p = insert_saturated(cavity, region, 1000000, {}, {}, rng, 0);
  const double packing = solid_volume(p) / cavity.volume(0.0, 0.6);
  EXPECT_GT(packing, 0.34);
  EXPECT_LT(packing, 0.3841);
  EXPECT_EQ(overlapping_pairs(p), 0);
  EXPECT_EQ(outside(cavity, p, region), 0);
  const ParticleSet more = insert_random(cavity, region, 1000000, {}, p, rng, 1000000);
  EXPECT_EQ(more.size(), 0u);
}

TEST(SaturatedInsertion, MixedSizesBesideAnExistingBedOverlapNothingAndRepeatForASeed) {
  // The paper's core, radius 3 cm +- 10 %: a random band, then a saturated batch into a band
  // overlapping it. No overlap with either, every pebble inside the cavity and its region, more
  // pebbles than a random batch of the same region gets, and the same pebbles for the same seed.
  const auto cavity = geometry::Cavity::htr10_flipped();
  PebbleSpec spec;
  spec.radius_spread = 0.1;
  std::mt19937_64 rng(7);
  const ParticleSet first = insert_random(cavity, {-0.56, -0.2, 0.0}, 100000, spec, {}, rng, 0);
  const InsertionRegion band{-0.35, 0.0, 0.0};
  const auto id = static_cast<std::int64_t>(first.size());
  std::mt19937_64 a(21), b(21), c(21);
  const ParticleSet second = insert_saturated(cavity, band, 100000, spec, first, a, id);
  const ParticleSet again = insert_saturated(cavity, band, 100000, spec, first, b, id);
  const ParticleSet random = insert_random(cavity, band, 100000, spec, first, c, id);
  EXPECT_EQ(overlapping_pairs(second, first), 0);
  EXPECT_EQ(outside(cavity, second, band), 0);
  EXPECT_GT(second.size(), random.size() + random.size() / 10);
  ASSERT_EQ(again.size(), second.size());
  for (std::size_t i = 0; i < second.size(); ++i) {
    EXPECT_EQ(again.position[i], second.position[i]);
    EXPECT_EQ(again.radius[i], second.radius[i]);
  }
}

TEST(SaturatedInsertion, StopsAtTheCountAsked) {
  const auto cavity = geometry::Cavity::htr10_flipped();
  std::mt19937_64 rng(3);
  const ParticleSet p = insert_saturated(cavity, {-0.56, 0.5, 0.0}, 700, {}, {}, rng, 40);
  ASSERT_EQ(p.size(), 700u);
  EXPECT_EQ(p.id.front(), 40);
  EXPECT_EQ(p.id.back(), 739);
}

TEST(SaturatedInsertion, TinyPebblesInABigRegionWidenTheCubes) {
  // 1.5 mm pebbles in a cylinder of radius 0.5 m, a band 0.2 m high: cubes of one radius would be
  // 6e7; at most 1e6 cover the box (5.8 mm wide, wider than the radius). The count is placed,
  // without overlap, inside, out to the wall.
  const geometry::Cavity cavity = cylinder();
  PebbleSpec spec;
  spec.radius = 0.0015;
  std::mt19937_64 rng(13);
  const InsertionRegion region{0.002, 0.202, 0.0};
  const ParticleSet p = insert_saturated(cavity, region, 20000, spec, {}, rng, 0);
  ASSERT_EQ(p.size(), 20000u);
  EXPECT_EQ(overlapping_pairs(p), 0);
  EXPECT_EQ(outside(cavity, p, region), 0);
  double r_far = 0.0;
  for (const Vec3& x : p.position) r_far = std::max(r_far, std::hypot(x.x, x.y));
  EXPECT_GT(r_far, 0.49);  // the cubes at the wall were kept
}
