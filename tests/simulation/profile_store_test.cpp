// The pebbles' temperature profiles as the solid's heat store of a coupled transient (issue 12
// item 2 and its "Energy" test; docs/fuel.md "The profiles as the store"): with moving pebbles,
// the change of the pebbles' heat content (their profiles') plus the coolant's equals power minus
// the heat given to the coolant outflow and the wall, to 1e-9 of the energy put in, for constant
// properties (heat affine in the surface temperature) and for graphite's c_p(T) (re-linearised).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "../support/transient_bed.hpp"
#include "core/constants.hpp"
#include "coupling/coupler.hpp"
#include "fluid/energy.hpp"
#include "io/case_file.hpp"
#include "io/coupling_config.hpp"
#include "io/dem_case.hpp"
#include "io/flow_config.hpp"
#include "io/fuel_config.hpp"
#include "simulation/fuel_temperatures.hpp"

using namespace pebsim;

using pebsim::testing::fluid_heat;
using pebsim::testing::lattice;

namespace {

const std::string mini_case = std::string(PEBSIM_SOURCE_DIR) + "/cases/mini/fhr-coupled.toml";

struct Books {
  double pebbles0 = 0.0, lumped0 = 0.0, change = 0.0, books = 0.0, scale = 0.0;
  double profiles_now = 0.0, pebbles_now = 0.0, moved = 0.0;
  double worst_step_balance = 0.0;
};

/// Six advances of 200 DEM steps with the profiles as the store (`graphite`: c_p(T)).
Books run(bool graphite) {
  io::CaseFile file{mini_case};
  const io::DemCase dem = io::read_dem_case(file);
  fluid::FluidSettings fluid = io::read_fluid_settings(file.root());
  if (graphite) fluid.pebble.law = fluid::PebbleLaw::graphite;  // the fuel's c_p follows
  fluid.solver.energy_tolerance = 1e-9;
  io::CouplingConfig coupling = io::read_coupling_config(file.root());
  coupling.settings.mode = coupling::CouplingSettings::Mode::transient;
  const io::FuelConfig fc = io::read_fuel_config(file.root(), dem.pebble.radius, fluid.pebble);
  simulation::FuelTemperatures fuel(fc.settings, true);
  const fluid::Grid grid(dem.cavity, coupling.grid);
  coupling::Coupler cp{grid, fluid, coupling.settings}, lumped{grid, fluid, coupling.settings};
  cp.set_pebble_store(&fuel);
  dem::DemSystem sys{dem.cavity, dem.dem, lattice(dem.pebble.radius, dem.pebble.density)};
  EXPECT_GT(sys.particles().size(), 250u);

  Books b;
  lumped.exchange(sys, coupling::FieldUpdate::steady);
  b.lumped0 = lumped.heat_books().pebbles_j;
  cp.exchange(sys, coupling::FieldUpdate::steady);
  b.pebbles0 = cp.heat_books().pebbles_j;
  const double fluid0 = fluid_heat(cp);
  const auto z0 = sys.particles().position;
  const int steps = 200;
  const double dt = steps * sys.time_step();
  for (int k = 0; k < 6; ++k) {
    for (int n = 0; n < steps; ++n) sys.step();
    cp.exchange(sys, coupling::FieldUpdate::advance, dt);
    const fluid::FlowSummary s = cp.solver().summary();
    b.worst_step_balance = std::max(b.worst_step_balance, s.energy_balance_relative_error);
    b.books += (s.power_w - s.outlet_heat_flow_w - s.wall_heat_loss_w) * dt;
    b.scale += s.power_w * dt;
  }
  for (std::size_t i = 0; i < z0.size(); ++i)
    b.moved = std::max(b.moved, std::abs(sys.particles().position[i].z - z0[i].z));
  b.pebbles_now = cp.heat_books().pebbles_j;
  b.change = (b.pebbles_now - b.pebbles0) + (fluid_heat(cp) - fluid0);
  const double t_in = fluid.flow.inlet_temperature;
  for (const std::int64_t id : sys.particles().id) b.profiles_now += fuel.heat(id, t_in);
  EXPECT_EQ(cp.heat_books().inserted_j, 0.0);
  EXPECT_EQ(cp.heat_books().removed_j, 0.0);
  return b;
}

void expect_books_close(const Books& b) {
  EXPECT_LT(b.worst_step_balance, 1e-9);
  EXPECT_GT(b.moved, 5e-4);  // the pebbles moved and took their heat along
  // The pebbles' books are their profiles' heat contents, and they close with the coolant's.
  EXPECT_NEAR(b.pebbles_now, b.profiles_now, 1e-12 * std::abs(b.profiles_now));
  EXPECT_GT(std::abs(b.pebbles_now - b.pebbles0), 1e-6 * b.scale);
  EXPECT_NEAR(b.change, b.books, 1e-9 * b.scale);
  // The profiles hold the hotter interior: far more heat than the pebbles lumped at their
  // surface temperature (the old store), here ~2-3x above the inlet temperature.
  EXPECT_GT(b.pebbles0, 1.5 * b.lumped0);
}

}  // namespace

TEST(ProfileStore, ConstantPropertiesBooksCloseWithMovingPebbles) {
  expect_books_close(run(false));
}

TEST(ProfileStore, GraphiteHeatCapacityBooksCloseWithMovingPebbles) {
  expect_books_close(run(true));
}
