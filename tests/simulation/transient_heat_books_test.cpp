// The heat books of a coupled transient with moving pebbles (issue 11 item 8, issue 12 "Energy";
// docs/coupling.md "Transient heat books"): the pebbles carry the solid's heat between cells, so
// the change of the pebbles' heat content plus the coolant's equals power minus the heat given
// to the coolant outflow and the wall, to 1e-9 of the energy put in.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>
#include <vector>

#include "../support/test_cases.hpp"
#include "../support/transient_bed.hpp"
#include "coupling/coupler.hpp"
#include "io/case_file.hpp"
#include "io/coupling_config.hpp"
#include "io/dem_case.hpp"
#include "io/flow_config.hpp"
#include "io/run_summary.hpp"
#include "simulation/coupled_run.hpp"

using namespace pebsim;

using pebsim::testing::fluid_heat;
using pebsim::testing::lattice;

namespace {

const std::string mini_case = std::string(PEBSIM_SOURCE_DIR) + "/cases/mini/fhr-coupled.toml";

}  // namespace

TEST(TransientHeatBooks, PebbleHeatChangeEqualsPowerMinusHeatToCoolant) {
  io::CaseFile file{mini_case};
  const io::DemCase dem = io::read_dem_case(file);
  fluid::FluidSettings fluid = io::read_fluid_settings(file.root());
  fluid.pebble.law = fluid::PebbleLaw::graphite;  // c_s(T): the books need the enthalpy
  fluid.solver.energy_tolerance = 1e-9;
  io::CouplingConfig coupling = io::read_coupling_config(file.root());
  coupling.settings.mode = coupling::CouplingSettings::Mode::transient;
  coupling::Coupler cp{fluid::Grid(dem.cavity, coupling.grid), fluid, coupling.settings};
  dem::DemSystem sys{dem.cavity, dem.dem, lattice(dem.pebble.radius, dem.pebble.density)};
  ASSERT_GT(sys.particles().size(), 250u);

  cp.exchange(sys, coupling::FieldUpdate::steady);
  const double pebbles0 = cp.heat_books().pebbles_j, fluid0 = fluid_heat(cp);
  const std::vector<int> cells0(cp.map().cell.begin(), cp.map().cell.end());
  const auto z0 = sys.particles().position;
  const int steps = 200;
  const double dt = steps * sys.time_step();
  double books = 0.0, scale = 0.0;
  for (int k = 0; k < 6; ++k) {
    for (int n = 0; n < steps; ++n) sys.step();
    cp.exchange(sys, coupling::FieldUpdate::advance, dt);
    const fluid::FlowSummary s = cp.solver().summary();
    EXPECT_LT(s.energy_balance_relative_error, 1e-9) << "exchange " << k;
    books += (s.power_w - s.outlet_heat_flow_w - s.wall_heat_loss_w) * dt;
    scale += s.power_w * dt;
  }
  const auto& b = cp.heat_books();
  EXPECT_EQ(b.inserted_j, 0.0);
  EXPECT_EQ(b.removed_j, 0.0);
  // The pebbles moved (the books map them at their new positions at every advance).
  double moved = 0.0;
  for (std::size_t i = 0; i < z0.size(); ++i)
    moved = std::max(moved, std::abs(sys.particles().position[i].z - z0[i].z));
  EXPECT_GT(moved, 5e-4);  // ~1 mm in 0.06 s: short, see docs/coupling.md
  const double change = (b.pebbles_j - pebbles0) + (fluid_heat(cp) - fluid0);
  // The fields start from the steady state of the lattice: the pebbles' motion stores heat.
  EXPECT_GT(std::abs(b.pebbles_j - pebbles0), 1e-6 * scale);
  EXPECT_NEAR(change, books, 1e-9 * scale);
}

// Issue 11 item 8: pebbles inserted into a transient run appear; they do not push coolant out.
// Counted in at the old level's porosity (docs/coupling.md, "Insertion in a transient run"), a
// batch leaves the pressure drop as it was (to 5 %; the storage d(eps rho)/dt made it jump to
// 35 times its value here before, and ring with alternating sign), and the books close with the
// coolant heat of the volume the batch took: change = sum (P - outflow - wall) dt + inserted -
// displaced.
TEST(TransientHeatBooks, InsertedPebblesDisplaceNoCoolantAndTheBooksClose) {
  io::CaseFile file{mini_case};
  const io::DemCase dem = io::read_dem_case(file);
  fluid::FluidSettings fluid = io::read_fluid_settings(file.root());
  fluid.pebble.law = fluid::PebbleLaw::graphite;
  fluid.solver.energy_tolerance = 1e-9;
  io::CouplingConfig coupling = io::read_coupling_config(file.root());
  coupling.settings.mode = coupling::CouplingSettings::Mode::transient;
  coupling::Coupler cp{fluid::Grid(dem.cavity, coupling.grid), fluid, coupling.settings};
  dem::DemSystem sys{dem.cavity, dem.dem, lattice(dem.pebble.radius, dem.pebble.density)};
  cp.exchange(sys, coupling::FieldUpdate::steady);
  const double pebbles0 = cp.heat_books().pebbles_j, fluid0 = fluid_heat(cp);
  const int steps = 100;
  const double dt = steps * sys.time_step();
  double books = 0.0, scale = 0.0, dp_before = 0.0;
  for (int k = 0; k < 4; ++k) {
    if (k == 2) {  // a batch of 12 pebbles in the cone above the lattice, then its exchange
      dem::ParticleSet batch;
      for (int n = 0; n < 12; ++n) {
        const double a = 2.0 * 3.14159265358979 * n / 12.0;
        batch.add(1000 + n, {0.15 * std::cos(a), 0.15 * std::sin(a), 0.47}, dem.pebble.radius,
                  dem.pebble.density);
      }
      sys.add(batch);
      dp_before = cp.solver().summary().pressure_drop_pa;
      cp.exchange(sys, coupling::FieldUpdate::forces_only);
    }
    for (int n = 0; n < steps; ++n) sys.step();
    cp.exchange(sys, coupling::FieldUpdate::advance, dt);
    const fluid::FlowSummary s = cp.solver().summary();
    EXPECT_LT(s.energy_balance_relative_error, 1e-9) << "exchange " << k;
    if (k == 2) {
      EXPECT_NEAR(s.pressure_drop_pa, dp_before, 0.05 * dp_before);
    }
    books += (s.power_w - s.outlet_heat_flow_w - s.wall_heat_loss_w) * dt;
    scale += s.power_w * dt;
  }
  const auto& b = cp.heat_books();
  EXPECT_GT(b.inserted_j, 0.0);
  EXPECT_GT(b.displaced_fluid_j, 0.0);
  const double change = (b.pebbles_j - pebbles0) + (fluid_heat(cp) - fluid0);
  EXPECT_NEAR(change, books + b.inserted_j - b.displaced_fluid_j, 1e-9 * scale);
}

// The mini case run in transient mode through its fill to 480 pebbles and 0.3 s after: it
// completes, and its pressure drop stays between the first solve's and the last's (within 10 %)
// (before: +75 to +215 kPa against 14.5 kPa after each batch, -7 MPa at worst, and the energy
// solve failed at 3 s) and its last step's energy balance closes.
TEST(TransientHeatBooks, TheMiniCaseFillsInTransientModeWithoutPressurePulses) {
  std::stringstream text;
  text << std::ifstream(mini_case).rdbuf();
  std::string t = text.str();
  t.replace(t.find("mode = \"steady\""), 15, "mode = \"transient\"\nend_time = 0.3");
  const auto dir = pebsim::testing::scratch_path("transient_fill", "out");
  const auto s = io::to_json(simulation::run_coupled_case(
      io::CaseFile::from_string(t, mini_case), pebsim::testing::quiet_run_options(dir), ""));
  EXPECT_EQ(s["status"], "completed") << s.dump();
  EXPECT_EQ(s["pebbles"].get<int>(), 480);
  EXPECT_LT(s["energy_balance_relative_error"].get<double>(), 1e-9);
  std::ifstream log(dir / "coupling_log.csv");
  std::string line;
  std::getline(log, line);
  std::vector<double> dp;
  while (std::getline(log, line)) {
    std::stringstream row(line);
    std::string cell;
    for (int col = 0; col < 9; ++col) std::getline(row, cell, ',');  // pressure_drop_pa
    dp.push_back(std::stod(cell));
  }
  ASSERT_GT(dp.size(), 50u);
  // The drop grows with the bed (302 pebbles at the first solve, 480 at the end): every
  // exchange lies between the first's and the last's, within 10 %.
  const double lo = std::min(dp.front(), dp.back()), hi = std::max(dp.front(), dp.back());
  for (std::size_t k = 0; k < dp.size(); ++k) {
    EXPECT_GT(dp[k], 0.9 * lo) << "exchange " << k;
    EXPECT_LT(dp[k], 1.1 * hi) << "exchange " << k;
  }
}

// The helium twin (cone, discharge tube, free surface) in transient mode: a pebble resting on
// the tube's wall has a piece of zero volume in the cell beyond it, which holds no solid; its
// heat was 0 * 0 / 0 = NaN there and the energy solve failed at the first exchange after the
// pebble reached the tube (t ~ 0.4 s). And the transient books of a downward flow read the
// outlet link's cell at index -1 (the floor's outlet has no cell below): the outlet heat flow
// was ~0 and the books missed by 100 %. It completes now and its books close to 1e-9.
TEST(TransientHeatBooks, TheHeliumTwinRunsInTransientModeThroughItsCone) {
  const std::string helium_case = std::string(PEBSIM_SOURCE_DIR) + "/cases/mini/htr10-coupled.toml";
  std::stringstream text;
  text << std::ifstream(helium_case).rdbuf();
  std::string t = text.str();
  t.replace(t.find("mode = \"steady\""), 15, "mode = \"transient\"\nend_time = 1.0");
  const auto dir = pebsim::testing::scratch_path("transient_helium", "out");
  const auto s = io::to_json(simulation::run_coupled_case(
      io::CaseFile::from_string(t, helium_case), pebsim::testing::quiet_run_options(dir), ""));
  EXPECT_EQ(s["status"], "completed") << s.dump();
  EXPECT_EQ(s["pebbles"].get<int>(), 480);
  EXPECT_LT(s["energy_balance_relative_error"].get<double>(), 1e-9);
  EXPECT_LT(s["bed_bottom_z_m"].get<double>(), -0.14);  // the bed has reached the tube's floor
}
