// Cells at the bed's free surface with a pebble's sliver but almost no solid (issue 11 item 2,
// coupled side; docs/coupling.md "Cells without solid"): the Coupler hands the solver the map's
// true solid fraction, so such a cell has no solid phase (no T_s, power or solid storage), its
// pebbles' power, heat and surface temperature go with their heat weights to the cells where they
// really are, and a lone pebble in the empty freeboard keeps its heat; the energy balance closes.
#include <gtest/gtest.h>

#include <cmath>
#include <numeric>

#include "coupling/coupler.hpp"
#include "coupling/fluid_force.hpp"
#include "io/case_file.hpp"
#include "io/coupling_config.hpp"
#include "io/dem_case.hpp"
#include "io/flow_config.hpp"

using namespace pebsim;

namespace {

const std::string mini_case = std::string(PEBSIM_SOURCE_DIR) + "/cases/mini/fhr-coupled.toml";
constexpr std::int64_t lone_id = 100000;

/// The mini core's cylinder (r = 0.24 m, floor -0.1 m) with a lattice bed up to z ~ 0.205 m: its
/// top layer (centres at 0.175 m) pokes 5 mm slivers into the slab above the face z = 0.2 m; one
/// lone pebble floats in the empty slab above that (0.35 to 0.5 m), across a ring face.
dem::ParticleSet surface_bed(double radius, double density) {
  dem::ParticleSet p;
  std::int64_t id = 0;
  for (const double z : {-0.065, 0.001, 0.067, 0.133, 0.175})
    for (int i = -3; i <= 3; ++i)
      for (int j = -3; j <= 3; ++j) {
        // The top layer sits in the hollows of the one below (6.2 cm from its neighbours).
        const double shift = z > 0.15 ? 0.032 : 0.0;
        const double x = 0.064 * i + shift, y = 0.064 * j + shift;
        if (std::hypot(x, y) > 0.24 - radius - 0.005) continue;
        p.add(id++, {x, y, z}, radius, density);
      }
  p.add(lone_id, {0.18, 0.0, 0.425}, radius, density);  // halves below 1 % of two rings
  return p;
}

struct Rig {
  io::DemCase dem;
  fluid::FluidSettings fluid;
  io::CouplingConfig coupling;
};

Rig rig(coupling::CouplingSettings::Mode mode) {
  io::CaseFile file{mini_case};
  Rig r{io::read_dem_case(file), io::read_fluid_settings(file.root()),
        io::read_coupling_config(file.root())};
  r.fluid.pebble.law = fluid::PebbleLaw::graphite;  // c_s(T): the books need the enthalpy
  r.fluid.solver.energy_tolerance = 1e-9;
  r.coupling.grid.dz = 0.15;  // half a pebble is below 1 % of the outer two rings' cells
  r.coupling.settings.mode = mode;
  return r;
}

std::size_t index_of(const dem::ParticleSet& p, std::int64_t id) {
  for (std::size_t i = 0; i < p.size(); ++i)
    if (p.id[i] == id) return i;
  return p.size();
}

}  // namespace

TEST(BedSurfaceCells, SliverCellsHaveNoSolidPhaseAndTheirPebblesKeepTheirValues) {
  Rig r = rig(coupling::CouplingSettings::Mode::steady);
  coupling::Coupler cp{fluid::Grid(r.dem.cavity, r.coupling.grid), r.fluid, r.coupling.settings};
  dem::DemSystem sys{r.dem.cavity, r.dem.dem, surface_bed(r.dem.pebble.radius, 1857.0)};
  cp.exchange(sys, coupling::FieldUpdate::steady);
  const auto& m = cp.map();
  const fluid::Fields& f = cp.solver().fields();
  const fluid::Grid& g = cp.grid();
  int slivers = 0;
  for (int c = 0; c < g.cell_count(); ++c) {
    if (!g.active(c) || !(m.solid_fraction[c] > 0.0)) continue;
    EXPECT_EQ(fluid::has_solid(f, c), m.solid_fraction[c] >= fluid::min_solid_fraction) << c;
    if (fluid::has_solid(f, c)) continue;
    ++slivers;  // a pebble's sliver or the lone pebble: no power there, T_s a placeholder
    EXPECT_LT(m.solid_fraction[c], 0.01);
    EXPECT_EQ(f.power[c], 0.0) << c;
    EXPECT_EQ(f.solid_temperature[c], f.fluid_temperature[c]) << c;
  }
  EXPECT_GE(slivers, 4);
  const fluid::FlowSummary s = cp.solver().summary();
  EXPECT_NEAR(s.power_w, r.fluid.power.total_power, 1e-9 * r.fluid.power.total_power);
  EXPECT_LT(s.energy_balance_relative_error, 1e-8);
  // A surface pebble's temperature is that of the cells where it has a solid phase; the lone
  // pebble's that of its coolant.
  const auto& p = sys.particles();
  const std::vector<double> t = coupling::pebble_temperatures(m, f);
  int cut = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    double sum = 0.0, w = 0.0, placeholder = 0.0;
    for (auto k = m.offset[i]; k < m.offset[i + 1]; ++k) {
      const int c = m.cell[k];
      if (fluid::has_solid(f, c)) {
        sum += m.volume[k] * f.solid_temperature[c], w += m.volume[k];
      } else {
        placeholder += m.volume[k] * f.fluid_temperature[c];
      }
    }
    if (p.id[i] == lone_id) {
      EXPECT_EQ(w, 0.0);
      EXPECT_NEAR(t[i], placeholder / sphere_volume(p.radius[i]), 1e-9);
      continue;
    }
    ASSERT_GT(w, 0.0) << p.id[i];
    EXPECT_NEAR(t[i], sum / w, 1e-9) << p.id[i];
    if (w < 0.999 * sphere_volume(p.radius[i])) ++cut;
  }
  EXPECT_GE(cut, 4);  // pebbles with a sliver in a cell without a solid phase
  EXPECT_LT(t[index_of(p, lone_id)], s.max_solid_temperature_k);
}

TEST(BedSurfaceCells, ALonePebbleKeepsItsHeatAndTheBooksClose) {
  Rig r = rig(coupling::CouplingSettings::Mode::transient);
  coupling::Coupler cp{fluid::Grid(r.dem.cavity, r.coupling.grid), r.fluid, r.coupling.settings};
  dem::DemSystem sys{r.dem.cavity, r.dem.dem, surface_bed(r.dem.pebble.radius, 1857.0)};
  // Pebble powers (a pebble power file): the lone pebble's goes to its cells' coolant.
  std::vector<double> by_id(lone_id + 1, 0.0);
  for (std::size_t i = 0; i < sys.particles().size(); ++i) by_id[sys.particles().id[i]] = 900.0;
  cp.set_pebble_power(by_id);
  cp.exchange(sys, coupling::FieldUpdate::steady);
  const double lone0 = cp.pebble_heat(lone_id);
  EXPECT_GT(lone0, 0.0);  // at its coolant's temperature, above the inlet's
  const double pebbles0 = cp.heat_books().pebbles_j;
  double fluid0 = 0.0;
  for (double v : cp.solver().stored_heat().fluid) fluid0 += v;
  const int steps = 200;
  const double dt = steps * sys.time_step();
  double books = 0.0, scale = 0.0;
  for (int k = 0; k < 4; ++k) {
    for (int n = 0; n < steps; ++n) sys.step();
    cp.exchange(sys, coupling::FieldUpdate::advance, dt);
    const fluid::FlowSummary s = cp.solver().summary();
    EXPECT_LT(s.energy_balance_relative_error, 1e-9) << "exchange " << k;
    EXPECT_NEAR(s.power_w, 900.0 * static_cast<double>(sys.particles().size()), 1e-6);
    books += (s.power_w - s.outlet_heat_flow_w - s.wall_heat_loss_w) * dt;
    scale += s.power_w * dt;
  }
  const std::size_t lone = index_of(sys.particles(), lone_id);
  ASSERT_LT(lone, sys.particles().size());
  EXPECT_EQ(coupling::heat_volume(cp.map(), lone), 0.0);  // still alone in the freeboard
  EXPECT_EQ(cp.pebble_heat(lone_id), lone0);
  double fluid1 = 0.0;
  for (double v : cp.solver().stored_heat().fluid) fluid1 += v;
  const double change = (cp.heat_books().pebbles_j - pebbles0) + (fluid1 - fluid0);
  EXPECT_NEAR(change, books, 1e-9 * scale);
}
