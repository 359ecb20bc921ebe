// [fuel] and [fuel.particle] of a coupled case (io/fuel_config.hpp).
#include "io/fuel_config.hpp"

#include <gtest/gtest.h>

#include "core/error.hpp"

using namespace pebsim;

namespace {
io::FuelConfig read(const std::string& text, fluid::PebbleMaterial pebble = {}) {
  const auto file = io::CaseFile::from_string(text, "fuel.toml");
  return io::read_fuel_config(file.root(), 0.03, pebble);
}
std::string error_of(const std::string& text) {
  try {
    read(text);
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}
}  // namespace

TEST(FuelConfig, DefaultsAreTheStandardPebbleWithThePebbleProperties) {
  fluid::PebbleMaterial pebble;
  pebble.conductivity = 12.0;
  pebble.law = fluid::PebbleLaw::graphite;
  const auto c = read("", pebble);
  EXPECT_TRUE(c.enabled);
  EXPECT_EQ(c.settings.nodes, 41);
  const auto& z = c.settings.kinds[0].zones;
  ASSERT_EQ(z.size(), 2u);
  EXPECT_EQ(z[0].role, fuel::ZoneRole::fuel);
  EXPECT_NEAR(z[0].outer_radius, 0.025, 1e-15);
  EXPECT_EQ(z[1].outer_radius, 0.03);
  EXPECT_EQ(z[1].material.conductivity.value, 12.0);
  EXPECT_EQ(z[0].material.heat_capacity.law, fuel::HeatCapacityLaw::butland_maddison);
}

TEST(FuelConfig, AnnularMixedAndTabulated) {
  const auto c = read(
      "[fuel]\ncore_radius = 0.0125\nfuel_radius = 0.014\nmixing = \"chiew-glandt\"\n"
      "graphite_conductivity_table = [[600.0, 30.0], [1200.0, 20.0]]\n");
  const auto& z = c.settings.kinds[0].zones;
  ASSERT_EQ(z.size(), 3u);
  EXPECT_EQ(z[1].role, fuel::ZoneRole::fuel);
  EXPECT_EQ(z[0].material.conductivity.law, fuel::ConductivityLaw::table);
  EXPECT_LT(z[1].material.conductivity.at(600.0), 30.0);  // particles conduct worse than graphite
}

// The named k(T) of matrix graphite (docs/fuel.md): read into both graphite zones; one way only.
TEST(FuelConfig, GontardNabielekGraphiteByName) {
  const auto c = read("[fuel]\ngraphite_conductivity_law = \"gontard-nabielek\"\n");
  const auto& z = c.settings.kinds[0].zones;
  EXPECT_EQ(z[1].material.conductivity.law, fuel::ConductivityLaw::table);
  EXPECT_NEAR(z[1].material.conductivity.at(373.15), 47.4, 1e-12);
  EXPECT_NEAR(z[0].material.conductivity.at(1273.15), fuel::gontard_nabielek_k(1273.15), 1e-9);
  EXPECT_NE(error_of("[fuel]\ngraphite_conductivity_law = \"gontard-nabielek\"\n"
                     "graphite_conductivity = 20.0\n")
                .find("graphite_conductivity_law"),
            std::string::npos);
  EXPECT_NE(error_of("[fuel]\ngraphite_conductivity_law = \"gontard\"\n").find("gontard-nabielek"),
            std::string::npos);
  EXPECT_NE(
      error_of("[fuel]\nmixing = \"chiew-glandt\"\nfuel_conductivity_law = \"gontard-nabielek\"\n")
          .find("fuel_conductivity_law"),
      std::string::npos);
}

// The fluence-dependent matrix graphite by name, at [fuel] fast_fluence [n/m^2] (0 by default);
// the fluence without that law is refused, naming the key.
TEST(FuelConfig, ThermixHtr10GraphiteAtTheFastFluence) {
  const auto c =
      read("[fuel]\ngraphite_conductivity_law = \"thermix-htr10\"\nfast_fluence = 1.5e25\n");
  const auto& z = c.settings.kinds[0].zones;
  EXPECT_NEAR(z[0].material.conductivity.at(1173.15), fuel::thermix_htr10_k(1173.15, 1.5e25), 1e-9);
  EXPECT_NEAR(z[1].material.conductivity.at(1000.0), fuel::thermix_htr10_k(1000.0, 1.5e25),
              3.3e-5 * fuel::thermix_htr10_k(1000.0, 1.5e25));  // mixing "given": the graphite's
  const auto fresh = read("[fuel]\ngraphite_conductivity_law = \"thermix-htr10\"\n");
  EXPECT_NEAR(fresh.settings.kinds[0].zones[0].material.conductivity.at(723.15), 46.160754783272104,
              1e-9);
  const auto given = read(
      "[fuel]\nfuel_conductivity_law = \"thermix-htr10\"\nfast_fluence = 1e25\n"
      "graphite_conductivity = 30.0\n");
  const auto& g = given.settings.kinds[0].zones;  // the fuel zone inside the graphite shell
  ASSERT_EQ(g[0].role, fuel::ZoneRole::fuel);
  EXPECT_NEAR(g[0].material.conductivity.at(1073.15), fuel::thermix_htr10_k(1073.15, 1e25), 1e-9);
  EXPECT_EQ(g[1].material.conductivity.at(1073.15), 30.0);
  const std::string alone = error_of("[fuel]\nfast_fluence = 1e25\n");
  EXPECT_NE(alone.find("[fuel] fast_fluence = 1e+25"), std::string::npos) << alone;
  EXPECT_NE(alone.find("thermix-htr10"), std::string::npos) << alone;
  const std::string other =
      error_of("[fuel]\ngraphite_conductivity_law = \"gontard-nabielek\"\nfast_fluence = 1e25\n");
  EXPECT_NE(other.find("fast_fluence"), std::string::npos) << other;
  const std::string negative =
      error_of("[fuel]\ngraphite_conductivity_law = \"thermix-htr10\"\nfast_fluence = -1.0\n");
  EXPECT_NE(negative.find("[fuel] fast_fluence = -1"), std::string::npos) << negative;
  EXPECT_NE(error_of("[fuel]\ngraphite_conductivity_law = \"thermix\"\n").find("thermix-htr10"),
            std::string::npos);
}

TEST(FuelConfig, BadInputNamesTheKey) {
  EXPECT_NE(error_of("[fuel]\ncore_radius = 0.026\n").find("core_radius"), std::string::npos);
  EXPECT_NE(error_of("[fuel]\ngraphite_conductivity_table = [[900.0, 3.0], [800.0, 2.0]]\n")
                .find("temperatures must increase"),
            std::string::npos);
  EXPECT_NE(error_of("[fuel]\nmixing = \"maxwell-eucken\"\nfuel_conductivity = 5.0\n")
                .find("fuel_conductivity"),
            std::string::npos);
  EXPECT_NE(error_of("[fuel]\nmixing = \"maxwell\"\n").find("maxwell-eucken"), std::string::npos);
  EXPECT_NE(error_of("[fuel.particle]\nlayer_radii = [3e-4]\n").find("layer_conductivities"),
            std::string::npos);
  EXPECT_NE(error_of("[fuel]\nfuel_radius = 0.04\n").find("fuel_radius"), std::string::npos);
}

TEST(FuelConfig, GraphitePebblesMixedIn) {
  const auto c = read("[fuel]\ngraphite_pebble_fraction = 0.25\nmix_seed = 3\n");
  ASSERT_EQ(c.settings.kinds.size(), 2u);
  EXPECT_EQ(c.settings.kinds[1].name, "graphite");
  EXPECT_FALSE(c.settings.kinds[1].has_fuel());
  EXPECT_DOUBLE_EQ(c.settings.fractions[1], 0.25);
  EXPECT_EQ(c.settings.seed, 3u);
  EXPECT_NE(error_of("[fuel]\nfuel_radius = 0.0\ngraphite_pebble_fraction = 0.5\n")
                .find("graphite_pebble_fraction"),
            std::string::npos);
}
