// The AVX-512 pair kernel against the scalar pair loop: same trajectories, bit for bit (the kernel
// repeats the scalar arithmetic operation for operation), for alike and polydisperse pebbles, on 1
// and 2 threads, with collisions, sliding, wall contacts and list rebuilds.
#include "dem/pair_kernel.hpp"

#include <gtest/gtest.h>
#include <omp.h>

#include <cmath>
#include <cstring>
#include <random>

#include "dem/dem_system.hpp"
#include "dem/insertion.hpp"
#include "dem_test_support.hpp"

using namespace pebsim;
using namespace pebsim::dem;

namespace {

DemSystem colliding_bed(double radius_spread, PairKernel kernel) {
  // A cylinder of radius 0.6 m; 2,500 pebbles thrown about at up to 1 m/s, falling onto the floor.
  geometry::Cavity cavity(geometry::WallProfile({{0.6, 0.0}, {0.6, 2.0}}),
                          geometry::HorizontalPlane{0.0, true}, std::nullopt,
                          geometry::ActiveCore{});
  DemSettings s = pebsim::testing::paper_settings(0.5, 0.3);
  s.pair_kernel = kernel;
  DemSystem sys(cavity, s);
  std::mt19937_64 rng(11);
  PebbleSpec spec;
  spec.radius_spread = radius_spread;
  sys.add(insert_lattice(cavity, {0.035, 1.9, 1.0}, 2500, spec, rng, 0));
  return sys;
}

// Exact agreement needs both paths free of fused multiply-adds; a -march=native build may fuse in
// the scalar loop, and then the paths agree to rounding.
bool agree(double a, double b) {
#ifdef __FMA__
  return std::abs(a - b) <= 1e-9 * (1.0 + std::abs(a));
#else
  return std::memcmp(&a, &b, sizeof(double)) == 0 || (a == 0.0 && b == 0.0);
#endif
}

void expect_same_state(const DemSystem& a, const DemSystem& b) {
  const ParticleSet &p = a.particles(), &q = b.particles();
  ASSERT_EQ(p.size(), q.size());
  std::size_t differing = 0;
  for (std::size_t i = 0; i < p.size(); ++i)
    for (auto member : {&ParticleSet::position, &ParticleSet::velocity,
                        &ParticleSet::angular_velocity, &ParticleSet::force})
      for (auto c : {&Vec3::x, &Vec3::y, &Vec3::z})
        if (!agree((p.*member)[i].*c, (q.*member)[i].*c)) ++differing;
  EXPECT_EQ(differing, 0u);
  const auto &ha = a.neighbors().history(), &hb = b.neighbors().history();
  ASSERT_EQ(ha.size(), hb.size());
  std::size_t histories = 0, nonzero = 0;
  for (std::size_t k = 0; k < ha.size(); ++k) {
    if (!agree(ha[k].x, hb[k].x) || !agree(ha[k].y, hb[k].y) || !agree(ha[k].z, hb[k].z))
      ++histories;
    if (norm2(ha[k]) > 0.0) ++nonzero;
  }
  EXPECT_EQ(histories, 0u);
  EXPECT_GT(nonzero, p.size() / 4);  // the comparison covers many live tangential springs
}

void compare_kernels(double radius_spread, int threads) {
  if (!vector_pair_kernel_available()) GTEST_SKIP() << "this CPU has no AVX-512";
  const int saved = omp_get_max_threads();
  omp_set_num_threads(threads);
  DemSystem scalar = colliding_bed(radius_spread, PairKernel::scalar);
  DemSystem vector = colliding_bed(radius_spread, PairKernel::automatic);
  EXPECT_FALSE(scalar.uses_vector_kernel());
  EXPECT_TRUE(vector.uses_vector_kernel());
  scalar.run(6000);
  vector.run(6000);
  omp_set_num_threads(saved);
  EXPECT_GT(scalar.neighbors().builds(), 3);  // rebuilds (and re-sorts) happened on the way
  EXPECT_GT(scalar.contact_stats().wall_contacts, 100);
  expect_same_state(scalar, vector);
}

}  // namespace

TEST(PairKernel, VectorPairLoopMatchesScalarForAlikePebbles) {
  compare_kernels(0.0, 1);
}

TEST(PairKernel, VectorPairLoopMatchesScalarForPolydispersePebbles) {
  compare_kernels(0.1, 1);
}

TEST(PairKernel, VectorPairLoopMatchesScalarOnTwoThreads) {
  compare_kernels(0.1, 2);
}

TEST(PairKernel, AutomaticUsesTheVectorKernelWhereTheCpuHasIt) {
  DemSystem sys = colliding_bed(0.0, PairKernel::automatic);
  EXPECT_EQ(sys.uses_vector_kernel(), vector_pair_kernel_available());
}
