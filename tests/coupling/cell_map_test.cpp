// The porosity map (issue test 3): exact sphere/cell volumes conserve the solid volume.
#include "coupling/cell_map.hpp"

#include <gtest/gtest.h>
#include <omp.h>

#include <random>
#include <string>

#include "core/constants.hpp"
#include "core/error.hpp"
#include "geometry/cavity.hpp"

using namespace pebsim;

namespace {

/// The paper's core on its coarse grid (cylinder, cone with cut cells, chute).
fluid::Grid paper_grid() {
  return fluid::Grid(geometry::Cavity::htr10_flipped(), {0.1125, 0.144, 0.0});
}

double total(const std::vector<double>& v) {
  double s = 0.0;
  for (double x : v) s += x;
  return s;
}

/// `count` pebbles of radii 2.7-3.3 cm at random in the paper's core, inside its walls, falling at
/// 0.1 m/s; `volume` their total volume.
dem::ParticleSet random_bed(std::size_t count, double& volume) {
  const auto cav = geometry::Cavity::htr10_flipped();
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  dem::ParticleSet p;
  volume = 0.0;
  while (p.size() < count) {
    const double z = -0.57 + 2.94 * u(rng);
    const double R = cav.side().radius_at(z);
    const double r = (R - 0.031) * std::sqrt(u(rng)), phi = 2 * pi * u(rng);
    const double a = 0.03 * (0.9 + 0.2 * u(rng));
    if (r < 0.0 || z - a < -0.6 || z + a > 2.4 || r + a > cav.side().radius_at(z + a) ||
        r + a > cav.side().radius_at(z - a))
      continue;
    p.add(static_cast<std::int64_t>(p.size()), {r * std::cos(phi), r * std::sin(phi), z}, a, 1857.0,
          {0.0, 0.0, -0.1});
    volume += sphere_volume(a);
  }
  return p;
}

/// Runs f with `threads` OpenMP threads, then restores the previous count.
template <typename F>
auto with_threads(int threads, F&& f) {
  const int before = omp_get_max_threads();
  omp_set_num_threads(threads);
  auto result = f();
  omp_set_num_threads(before);
  return result;
}

}  // namespace

TEST(CellMap, OnePebbleInsideOneCellGivesItsVolumeAndPorosity) {
  const auto g = paper_grid();
  dem::ParticleSet p;
  const double r = g.r_centre(3), z = g.z_centre(6);
  p.add(0, {r, 0.0, z}, 0.03, 1857.0, {0.0, 0.0, 0.25});
  const auto m = coupling::map_pebbles(g, p, 0.2);
  const int c = g.cell(3, 6);
  EXPECT_NEAR(m.solid_volume[c], sphere_volume(0.03), 1e-14);
  EXPECT_NEAR(m.porosity[c], 1.0 - sphere_volume(0.03) / g.volume(c), 1e-14);
  EXPECT_DOUBLE_EQ(m.pebble_velocity_z[c], 0.25);
  EXPECT_EQ(m.offset[1] - m.offset[0], 1);
}

TEST(CellMap, PebblesOnTheAxisAcrossCornersAndInTheConeConserveTheirVolume) {
  const auto g = paper_grid();
  dem::ParticleSet p;
  p.add(0, {0.0, 0.0, 0.5}, 0.03, 1857.0);                  // on the axis
  p.add(1, {g.r_face(2), 0.0, g.z_face(9)}, 0.03, 1857.0);  // centred on a cell corner
  p.add(2, {0.0, g.r_face(4) + 1e-9, g.z_face(4) - 1e-9}, 0.03, 1857.0);  // a hair off a corner
  p.add(3, {0.5, 0.2, 1.95}, 0.03, 1857.0);                               // in the cone (cut cells)
  p.add(4, {0.15, -0.1, 2.3}, 0.03, 1857.0);                              // in the chute
  p.add(5, {0.87, 0.0, -0.57}, 0.03, 1857.0);                             // wall and floor corner
  const auto m = coupling::map_pebbles(g, p, 0.2);
  for (std::size_t i = 0; i < p.size(); ++i) {
    double v = 0.0;
    for (auto k = m.offset[i]; k < m.offset[i + 1]; ++k) {
      EXPECT_TRUE(g.active(m.cell[k]));
      v += m.volume[k];
    }
    EXPECT_NEAR(v / sphere_volume(0.03), 1.0, 1e-12) << "pebble " << i;
  }
  EXPECT_GE(m.offset[2] - m.offset[1], 4);  // the corner pebble lies in four cells
  EXPECT_NEAR(total(m.solid_volume) / (6 * sphere_volume(0.03)), 1.0, 1e-12);
}

TEST(CellMap, ARandomBedConservesSolidVolumeAndWeightsVelocityByVolume) {
  const auto g = paper_grid();
  double volume = 0.0;
  const dem::ParticleSet p = random_bed(4000, volume);
  const auto m = coupling::map_pebbles(g, p, 0.2);
  EXPECT_NEAR(total(m.solid_volume) / volume, 1.0, 1e-8);
  for (int c = 0; c < g.cell_count(); ++c) {
    if (m.solid_volume[c] <= 0.0) continue;
    EXPECT_NEAR(m.pebble_velocity_z[c], -0.1, 1e-12);
    EXPECT_NEAR(m.pebble_velocity_r[c], 0.0, 1e-12);
    EXPECT_NEAR(m.porosity[c], std::clamp(1.0 - m.solid_volume[c] / g.volume(c), 0.2, 1.0), 1e-15);
  }
}

// The pieces are cut on the threads, the cells summed in pebble order: the same numbers on any
// thread count.
TEST(CellMap, TheMapIsTheSameOnOneAndOnTwoThreads) {
  const auto g = paper_grid();
  double volume = 0.0;
  const dem::ParticleSet p = random_bed(6000, volume);
  const auto one = with_threads(1, [&] { return coupling::map_pebbles(g, p, 0.2); });
  const auto two = with_threads(2, [&] { return coupling::map_pebbles(g, p, 0.2); });
  EXPECT_EQ(one.offset, two.offset);
  EXPECT_EQ(one.cell, two.cell);
  EXPECT_EQ(one.volume, two.volume);
  EXPECT_EQ(one.radial_factor, two.radial_factor);
  EXPECT_EQ(one.solid_volume, two.solid_volume);
  EXPECT_EQ(one.porosity, two.porosity);
  EXPECT_EQ(one.pebble_velocity_r, two.pebble_velocity_r);
  EXPECT_EQ(one.pebble_velocity_z, two.pebble_velocity_z);
  EXPECT_EQ(one.sauter_diameter, two.sauter_diameter);
  EXPECT_EQ(one.offset.back(), static_cast<std::int64_t>(one.cell.size()));
}

// A pebble in no active cell (in the cone, beyond its wall) fails naming the first such pebble, as
// a serial loop meets it: on two threads the second one lies in the other thread's block.
TEST(CellMap, APebbleInNoActiveCellFailsNamingTheFirstOneOnAnyThreadCount) {
  const auto g = paper_grid();
  double volume = 0.0;
  dem::ParticleSet p = random_bed(6000, volume);
  for (const std::size_t bad : {std::size_t{1000}, std::size_t{4500}})
    p.position[bad] = {0.85, 0.0, 2.3};  // the chute is 0.25 m wide there
  for (const int threads : {1, 2}) {
    try {
      with_threads(threads, [&] { return coupling::map_pebbles(g, p, 0.2); });
      ADD_FAILURE() << "no error on " << threads << " threads";
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find("pebble 1000 at (0.8500, 0.0000, 2.3000) m lies in no "
                                           "active coolant cell; refine [fluid.grid]"),
                std::string::npos)
          << e.what();
    }
  }
}
