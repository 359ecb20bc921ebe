// [fuel] pebble_power reaches the coolant (docs/fuel.md, "Per-pebble power"): the cell power is
// the pebbles' powers spread over the cells they overlap by volume (coupling::cell_power), so the
// coolant receives exactly the file's power and distribution.
#include <gtest/gtest.h>

#include <cmath>
#include <numeric>
#include <vector>

#include "core/constants.hpp"
#include "coupling/cell_map.hpp"
#include "coupling/coupler.hpp"
#include "geometry/cavity.hpp"

using namespace pebsim;

namespace {

constexpr double a = 0.03, h = 0.075;  // pebble radius, cell size (4 rings x 8 slabs)

geometry::Cavity cylinder() {
  return geometry::Cavity(geometry::WallProfile({{0.3, 0.0}, {0.3, 0.6}}), {0.0, true},
                          geometry::HorizontalPlane{0.6, false}, {0.3, 0.0, 0.6});
}

fluid::Grid grid() {
  return fluid::Grid(cylinder(), {h, h, 0.0});
}

/// One pebble at the centre of every cell (each wholly inside its cell), ids 0..31.
dem::ParticleSet one_per_cell() {
  dem::ParticleSet p;
  for (int j = 0; j < 8; ++j)
    for (int i = 0; i < 4; ++i) p.add(4 * j + i, {(i + 0.5) * h, 0.0, (j + 0.5) * h}, a, 1857.0);
  return p;
}

}  // namespace

// Pebbles inside one cell give it their power; a pebble centred on a slab face gives each slab
// exactly half; a pebble cut by a ring face and a slab face splits as its pieces; the total is the
// sum of the pebbles' powers (1e-12).
TEST(PebblePowerMap, CellPowerIsThePebblePowersByVolume) {
  const fluid::Grid g = grid();
  dem::ParticleSet p;
  p.add(0, {0.1125, 0.0, 0.0375}, a, 1857.0);  // inside cell (1, 0)
  p.add(1, {0.0, 0.1125, 0.15}, a, 1857.0);    // halves in (1, 1) and (1, 2)
  p.add(2, {0.15, 0.0, 0.3}, a, 1857.0);       // quarters: ring face 0.15, slab face 0.3
  p.add(3, {0.0, -0.2, 0.465}, a, 1857.0);     // cut by the ring face 0.225 and slab face 0.45
  const auto m = coupling::map_pebbles(g, p, 0.2, 0.99);
  const std::vector<double> P = {812.4, 1000.0, 640.0, 333.3};
  const auto q = coupling::cell_power(m, P);
  ASSERT_EQ(static_cast<int>(q.size()), g.cell_count());
  const double total = std::accumulate(P.begin(), P.end(), 0.0);
  EXPECT_NEAR(std::accumulate(q.begin(), q.end(), 0.0), total, 1e-12 * total);
  EXPECT_NEAR(q[g.cell(1, 0)], 812.4, 1e-12 * 812.4);
  EXPECT_NEAR(q[g.cell(1, 1)], 500.0, 1e-12 * 1000.0);
  EXPECT_NEAR(q[g.cell(1, 2)], 500.0, 1e-12 * 1000.0);
  // Pebble 2 is cut into four pieces by the ring face r = 0.15 and the slab face z = 0.3: the
  // slab halves exactly; the ring split is the pebble's own (its pieces' share of its volume).
  const double v = sphere_volume(a);
  for (int j : {3, 4}) {
    const double s = q[g.cell(1, j)] + q[g.cell(2, j)];
    EXPECT_NEAR(s, 320.0, 1e-12 * 640.0) << j;
  }
  // Pebble 3's four pieces: a cell with a solid phase gets P V_ic / W_i, W_i the pebble's volume
  // in such cells; its slivers in cells below min_solid_fraction (no solid phase) get none
  // (docs/coupling.md, "Cells without solid").
  double v3 = 0.0, w3 = 0.0;
  int slivers = 0;
  for (auto k = m.offset[3]; k < m.offset[4]; ++k) {
    v3 += m.volume[k];
    if (coupling::has_solid_phase(m, m.cell[k])) w3 += m.volume[k];
  }
  EXPECT_NEAR(v3, v, 1e-12 * v);
  EXPECT_NEAR(coupling::heat_volume(m, 3), w3, 1e-15 * v);
  for (auto k = m.offset[3]; k < m.offset[4]; ++k) {
    if (coupling::has_solid_phase(m, m.cell[k])) {
      EXPECT_NEAR(q[m.cell[k]], 333.3 * m.volume[k] / w3, 1e-12 * 333.3);
    } else {
      ++slivers;
      EXPECT_EQ(q[m.cell[k]], 0.0);
    }
  }
  EXPECT_GE(slivers, 1);  // the pebble has a sliver in a nearly empty cell
  // A pebble-free cell gets nothing; a mismatched list of powers is refused.
  EXPECT_EQ(q[g.cell(0, 7)], 0.0);
  EXPECT_ANY_THROW(coupling::cell_power(m, std::vector<double>{1.0}));
}

// A pebble-power file equal to the cosine (every pebble its cell's cosine power, each pebble
// wholly inside one cell) gives the cosine run's cell power and temperatures to rounding, and the
// coolant's energy balance closes on the file's total.
TEST(PebblePowerMap, AFileEqualToTheCosineReproducesTheCosineRun) {
  fluid::FluidSettings f;
  f.flow.mass_flow_rate = 1.0;
  f.power.total_power = 1e5;
  f.solver.tolerance = 1e-6;
  f.solver.max_iterations = 2000;
  dem::DemSettings d;
  d.pebble_material = d.wall_material = {1e9, 0.3};
  auto run = [&](const std::vector<double>& by_id) {
    coupling::Coupler cp(grid(), f, {});
    dem::DemSystem sys(cylinder(), d, one_per_cell());
    if (!by_id.empty()) cp.set_pebble_power(by_id);
    cp.exchange(sys, coupling::FieldUpdate::steady);
    return std::pair{cp.solver().fields(), cp.solver().summary()};
  };
  const auto [cosine, cosine_summary] = run({});
  // The file: each pebble gets its cell's power (one pebble per cell, none clamped).
  const fluid::Grid g = grid();
  const dem::ParticleSet p = one_per_cell();
  const auto m = coupling::map_pebbles(g, p, 0.2, 0.99);
  ASSERT_EQ(m.clamped_cells, 0);
  std::vector<double> by_id(p.size(), 0.0);
  for (std::size_t i = 0; i < p.size(); ++i) {
    ASSERT_EQ(m.offset[i + 1] - m.offset[i], 1) << "pebble " << i << " is not inside one cell";
    by_id[p.id[i]] = cosine.power[m.cell[m.offset[i]]];
  }
  const auto [file, file_summary] = run(by_id);
  double total = 0.0;
  for (int c = 0; c < g.cell_count(); ++c) {
    EXPECT_NEAR(file.power[c], cosine.power[c], 1e-12 * 1e5) << c;
    EXPECT_NEAR(file.solid_temperature[c], cosine.solid_temperature[c], 1e-9) << c;
    EXPECT_NEAR(file.fluid_temperature[c], cosine.fluid_temperature[c], 1e-9) << c;
    total += file.power[c];
  }
  EXPECT_NEAR(total, std::accumulate(by_id.begin(), by_id.end(), 0.0), 1e-12 * 1e5);
  EXPECT_NEAR(file_summary.power_w, 1e5, 1e-12 * 1e5);
  EXPECT_LT(file_summary.energy_balance_relative_error, 1e-6);
  EXPECT_GT(file_summary.outlet_mixed_temperature_k, f.flow.inlet_temperature + 10.0);  // heated
  EXPECT_NEAR(file_summary.outlet_mixed_temperature_k, cosine_summary.outlet_mixed_temperature_k,
              1e-9);
}

// A file not equal to the cosine: the coolant receives its distribution (all the power in the
// bottom half of the bed here) and its total, with the energy balance closed.
TEST(PebblePowerMap, TheCoolantReceivesTheFilesDistribution) {
  fluid::FluidSettings f;
  f.flow.mass_flow_rate = 1.0;
  f.power.total_power = 1e5;
  f.solver.tolerance = 1e-6;
  f.solver.max_iterations = 2000;
  dem::DemSettings d;
  d.pebble_material = d.wall_material = {1e9, 0.3};
  coupling::Coupler cp(grid(), f, {});
  dem::DemSystem sys(cylinder(), d, one_per_cell());
  std::vector<double> by_id(32, 0.0);
  for (int id = 0; id < 16; ++id) by_id[id] = 1e5 / 16;  // slabs 0 to 3
  cp.set_pebble_power(by_id);
  cp.exchange(sys, coupling::FieldUpdate::steady);
  const auto& q = cp.solver().fields().power;
  const fluid::Grid g = grid();
  for (int j = 0; j < 8; ++j)
    for (int i = 0; i < 4; ++i)
      EXPECT_NEAR(q[g.cell(i, j)], j < 4 ? 1e5 / 16 : 0.0, 1e-12 * 1e5) << i << " " << j;
  ASSERT_EQ(cp.pebble_power().size(), 32u);
  const auto s = cp.solver().summary();
  EXPECT_NEAR(s.power_w, 1e5, 1e-12 * 1e5);
  EXPECT_LT(s.energy_balance_relative_error, 1e-6);
}
