// Pebble kinds with their own DEM radius, density and contact material (docs/dem.md, "Pebble
// kinds"): the mix of an insertion, the masses, and the Hertz contact of an unlike pair.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "core/constants.hpp"
#include "dem/dem_system.hpp"
#include "dem/insertion.hpp"
#include "dem_test_support.hpp"

using namespace pebsim;
using namespace pebsim::dem;

namespace {

PebbleSpec two_kinds(double fraction_a) {
  PebbleSpec s;
  s.kinds = {{0.03, 1750.0}, {0.025, 1900.0}};
  s.fractions = {fraction_a, 1.0 - fraction_a};
  s.kind_seed = 7;
  return s;
}

}  // namespace

// A two-kind fill of 30,000 pebbles matches its fractions within 3 binomial sigma; every pebble
// has its kind's radius, density and mass rho 4/3 pi r^3.
TEST(PebbleKinds, AFillMatchesItsFractionsAndEachKindItsMass) {
  for (const double fa : {0.2, 0.5}) {
    const PebbleSpec spec = two_kinds(fa);
    const geometry::Cavity box = pebsim::testing::big_box();
    std::mt19937_64 rng(3);
    const ParticleSet p = insert_lattice(box, {0.05, 3.9, 0.0}, 30000, spec, rng, 0);
    ASSERT_EQ(p.size(), 30000u);
    std::size_t a = 0;
    for (std::size_t i = 0; i < p.size(); ++i) {
      const int k = p.kind[i];
      ASSERT_EQ(k, draw_kind(p.id[i], 7, spec.fractions));
      a += k == 0;
      EXPECT_EQ(p.radius[i], spec.kinds[k].radius);
      EXPECT_EQ(p.density[i], spec.kinds[k].density);
      const double m = spec.kinds[k].density * 4.0 / 3.0 * pi * std::pow(spec.kinds[k].radius, 3);
      EXPECT_NEAR(p.mass[i], m, 1e-14 * m);
    }
    const double n = 30000.0, sigma = std::sqrt(n * fa * (1.0 - fa));
    EXPECT_LT(std::abs(static_cast<double>(a) - n * fa), 3.0 * sigma) << fa;
  }
  // The kinds' masses: 0.2 kg (3 cm, 1750) and 0.1244 kg (2.5 cm, 1900).
  EXPECT_NEAR(1750.0 * sphere_volume(0.03), 0.197920, 1e-6);
  EXPECT_NEAR(1900.0 * sphere_volume(0.025), 0.124355, 1e-6);
}

// Random insertion draws the same kinds (by id) and keeps the kinds' radii apart.
TEST(PebbleKinds, RandomInsertionDrawsTheKindsById) {
  const PebbleSpec spec = two_kinds(0.3);
  std::mt19937_64 rng(5);
  const ParticleSet p =
      insert_random(pebsim::testing::big_box(), {0.05, 1.0, 0.0}, 2000, spec, {}, rng, 100);
  ASSERT_EQ(p.size(), 2000u);
  for (std::size_t i = 0; i < p.size(); ++i) {
    ASSERT_EQ(p.kind[i], draw_kind(p.id[i], 7, spec.fractions));
    EXPECT_EQ(p.radius[i], spec.kinds[p.kind[i]].radius);
  }
}

// Two unlike pebbles (3 cm, 1 GPa, nu 0.3, 1750 kg/m^3 against 2.5 cm, 10 GPa, nu 0.2,
// 1900 kg/m^3) approaching at 0.1 m/s with overlap delta: the force is the Hertz law with the
// pair's E* = 1/((1-nu1^2)/E1 + (1-nu2^2)/E2), R* = r1 r2/(r1+r2), m* = m1 m2/(m1+m2), computed
// here: F = 4/3 E* sqrt(R*) delta^1.5 + c sqrt(2 E*) sqrt(m* sqrt(R* delta)) v_n.
TEST(PebbleKinds, AnUnlikePairGetsTheHertzForceOfItsMixedMaterial) {
  DemSettings s = pebsim::testing::paper_settings(0.5, 0.0);
  s.gravity = {0.0, 0.0, 0.0};
  s.kind_materials = {{1e9, 0.3}, {1e10, 0.2}};
  s.kind_fractions = {0.5, 0.5};
  s.time_step = 1e-9;  // the overlap and speed change by < 1e-6 of themselves in the step
  s.sort_interval = 0;
  s.simd = SimdTarget::automatic;
  const double r1 = 0.03, r2 = 0.025, rho1 = 1750.0, rho2 = 1900.0, delta = 1e-4, v = 0.1;
  ParticleSet p;
  p.add(0, {0.0, 0.0, 1.0}, r1, rho1, {0.5 * v, 0.0, 0.0}, 0);
  p.add(1, {r1 + r2 - delta, 0.0, 1.0}, r2, rho2, {-0.5 * v, 0.0, 0.0}, 1);
  DemSystem sys(pebsim::testing::big_box(), s, p);
  EXPECT_TRUE(sys.per_kind_laws());
  EXPECT_EQ(sys.simd_target(), SimdTarget::scalar);  // the vector kernel holds one law
  const double E = 1.0 / ((1 - 0.3 * 0.3) / 1e9 + (1 - 0.2 * 0.2) / 1e10);
  EXPECT_NEAR(sys.pair_law(0, 1).effective_modulus, E, 1e-12 * E);
  EXPECT_NEAR(sys.pair_law(1, 0).effective_modulus, E, 1e-12 * E);
  EXPECT_NEAR(sys.pair_law(0, 0).effective_modulus, 1e9 / (2 * (1 - 0.09)), 1e-3);
  sys.step();
  const double R = r1 * r2 / (r1 + r2);
  const double m1 = rho1 * sphere_volume(r1), m2 = rho2 * sphere_volume(r2);
  const double m = m1 * m2 / (m1 + m2);
  const double c = calibrated_damping_coefficient(0.5);
  const double elastic = 4.0 / 3.0 * E * std::sqrt(R) * std::pow(delta, 1.5);
  const double damping = c * std::sqrt(2.0 * E) * std::sqrt(m * std::sqrt(R * delta)) * v;
  const auto& q = sys.particles();
  const std::size_t i = q.id[0] == 0 ? 0 : 1;
  EXPECT_GT(damping, 0.05 * elastic);  // large enough that a wrong m* would show
  EXPECT_NEAR(-q.force[i].x, elastic + damping, 1e-5 * (elastic + damping));
  EXPECT_NEAR(q.force[1 - i].x, elastic + damping, 1e-5 * (elastic + damping));
}

// One material for every kind (radius and density may differ): the vector kernel still runs and
// the laws are the single pebble law.
TEST(PebbleKinds, KindsOfOneMaterialKeepTheOneLaw) {
  DemSettings s = pebsim::testing::paper_settings(0.5, 0.2);
  s.kind_materials = {s.pebble_material, s.pebble_material};
  s.kind_fractions = {0.5, 0.5};
  DemSystem sys(pebsim::testing::big_box(), s, {});
  EXPECT_FALSE(sys.per_kind_laws());
  EXPECT_EQ(&sys.pair_law(0, 1), &sys.pebble_law());
}
