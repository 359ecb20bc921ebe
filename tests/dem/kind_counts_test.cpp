// Pebble kinds mixed by exact count (docs/dem.md, "Pebble kinds"): the seeded permutation of the
// ids, exact counts after a fill, the same kinds by id in one batch or many, and the fuel's draw
// agreeing with the DEM's.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include "core/kind_draw.hpp"
#include "dem/insertion.hpp"
#include "dem_test_support.hpp"
#include "fuel/bed_fuel.hpp"

using namespace pebsim;
using namespace pebsim::dem;

namespace {

PebbleSpec counted(std::vector<std::int64_t> counts, std::uint64_t seed = 7) {
  PebbleSpec s;
  s.kinds = {{0.03, 1750.0}, {0.025, 1900.0}, {0.03, 1800.0}};
  s.kinds.resize(counts.size());
  std::int64_t n = 0;
  for (std::int64_t c : counts) n += c;
  for (std::int64_t c : counts) s.fractions.push_back(static_cast<double>(c) / n);
  s.counts = std::move(counts);
  s.kind_seed = seed;
  return s;
}

std::vector<std::int64_t> tally(const ParticleSet& p, std::size_t kinds) {
  std::vector<std::int64_t> n(kinds, 0);
  for (std::size_t i = 0; i < p.size(); ++i) ++n[p.kind[i]];
  return n;
}

}  // namespace

// permuted_place is a bijection of [0, n) for sizes on and off the powers of 4, and depends on
// the seed.
TEST(KindCounts, ThePermutationIsABijectionOfTheIds) {
  for (const std::int64_t n : {1, 2, 3, 4, 5, 16, 17, 100, 1000, 4097, 30000}) {
    std::vector<char> hit(static_cast<std::size_t>(n), 0);
    for (std::int64_t id = 0; id < n; ++id) {
      const std::int64_t p = permuted_place(id, n, 11);
      ASSERT_GE(p, 0) << n;
      ASSERT_LT(p, n) << n;
      ASSERT_FALSE(hit[static_cast<std::size_t>(p)]) << "n " << n << " id " << id;
      hit[static_cast<std::size_t>(p)] = 1;
    }
  }
  int same = 0;
  for (std::int64_t id = 0; id < 1000; ++id)
    same += permuted_place(id, 1000, 11) == permuted_place(id, 1000, 12);
  EXPECT_LT(same, 20);  // another seed, another permutation (1 in 1000 agree by chance)
}

// A lattice fill of 30,000 pebbles with counts 21,000 / 6,000 / 3,000 has exactly those counts;
// each pebble has its kind's radius and density; the same seed gives the same kinds, another
// seed other ones (with the same counts).
TEST(KindCounts, AFillHasExactlyItsCounts) {
  const geometry::Cavity box = pebsim::testing::big_box();
  const auto fill = [&](std::uint64_t seed) {
    std::mt19937_64 rng(3);
    return insert_lattice(box, {0.05, 3.9, 0.0}, 30000, counted({21000, 6000, 3000}, seed), rng, 0);
  };
  const ParticleSet a = fill(7), b = fill(7), c = fill(8);
  ASSERT_EQ(a.size(), 30000u);
  EXPECT_EQ(tally(a, 3), (std::vector<std::int64_t>{21000, 6000, 3000}));
  EXPECT_EQ(tally(c, 3), (std::vector<std::int64_t>{21000, 6000, 3000}));
  const PebbleSpec spec = counted({21000, 6000, 3000});
  int differ = 0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    ASSERT_EQ(a.kind[i], b.kind[i]);
    differ += a.kind[i] != c.kind[i];
    EXPECT_EQ(a.radius[i], spec.kinds[a.kind[i]].radius);
    EXPECT_EQ(a.density[i], spec.kinds[a.kind[i]].density);
  }
  EXPECT_GT(differ, 5000);
  // The kinds are spread over the ids (the insertion order, bottom to top): the first half of
  // the ids holds half of kind 3's 3,000 within 4 sigma of the hypergeometric spread
  // sqrt(N p (1-p) / 4) ~ 26, not the block a plain count-by-count assignment would give.
  std::int64_t low = 0;
  for (std::size_t i = 0; i < a.size(); ++i) low += a.id[i] < 15000 && a.kind[i] == 2;
  EXPECT_LT(std::abs(static_cast<double>(low) - 1500.0), 4.0 * 26.0) << low;
}

// Random insertion in batches (ids in insertion order, first_id the pebbles already in) gives
// the kinds of one batch, pebble id by pebble id, and the exact counts; the fuel's draw (kind_of
// with the same counts and seed) is the DEM's.
TEST(KindCounts, BatchesDrawTheSameKindsAsOneFillAndTheFuelAgrees) {
  const PebbleSpec spec = counted({150, 50});
  const geometry::Cavity box = pebsim::testing::big_box();
  std::mt19937_64 rng(5);
  ParticleSet all = insert_random(box, {0.05, 1.0, 0.0}, 80, spec, {}, rng, 0);
  const ParticleSet more = insert_random(box, {1.2, 2.5, 0.0}, 120, spec, all, rng, 80);
  for (std::size_t i = 0; i < more.size(); ++i)
    all.add(more.id[i], more.position[i], more.radius[i], more.density[i], {}, more.kind[i]);
  ASSERT_EQ(all.size(), 200u);
  EXPECT_EQ(tally(all, 2), (std::vector<std::int64_t>{150, 50}));
  for (std::size_t i = 0; i < all.size(); ++i) {
    ASSERT_EQ(all.id[i], static_cast<std::int64_t>(i));
    ASSERT_EQ(all.kind[i], draw_kind(all.id[i], 7, spec.fractions, spec.counts));
    ASSERT_EQ(all.kind[i], fuel::kind_of(all.id[i], 7, spec.fractions, spec.counts));
  }
  // No counts: the fraction draw, unchanged.
  for (std::int64_t id = 0; id < 100; ++id)
    EXPECT_EQ(draw_kind(id, 7, spec.fractions, {}), draw_kind(id, 7, spec.fractions));
}
