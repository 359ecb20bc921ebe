// The friction keys of a DEM case (issue 15): [dem.contact] / [dem.wall_contact] friction_table
// and [dem] temperature, and the errors that name them.
#include <gtest/gtest.h>

#include <string>

#include "../support/test_cases.hpp"
#include "core/error.hpp"
#include "io/dem_case.hpp"

using namespace pebsim;

namespace {
io::DemCase read(const std::string& extra) {
  return pebsim::testing::read_tiny_dem_case(extra, "mu.toml");
}

std::string error_of(const std::string& extra) {
  return pebsim::testing::tiny_dem_case_error(extra, "mu.toml");
}
}  // namespace

TEST(FrictionCase, ReadsTheTablesAndTheTemperature) {
  const io::DemCase c = read(
      "[dem]\ntemperature = 600.0\n[dem.contact]\nfriction_table = [[300, 0.55], [873.0, 0.33]]\n"
      "[dem.wall_contact]\nfriction_table = [[300.0, 0.4]]\n");
  EXPECT_EQ(c.dem.temperature, 600.0);
  ASSERT_EQ(c.dem.pebble_contact.friction_table.size(), 2u);
  EXPECT_EQ(c.dem.pebble_contact.friction_table[1][0], 873.0);
  EXPECT_EQ(c.dem.pebble_contact.friction_table[1][1], 0.33);
  ASSERT_EQ(c.dem.wall_contact.friction_table.size(), 1u);
  EXPECT_EQ(c.dem.wall_contact.friction_table[0][1], 0.4);
  // A wall contact without friction keys keeps the pebble contact's table; `friction` of its
  // own makes it constant.
  const char* pebble_table =
      "[dem]\ntemperature = 600.0\n[dem.contact]\nfriction_table = [[300, 0.55], [873.0, 0.33]]\n";
  EXPECT_EQ(read(pebble_table).dem.wall_contact.friction_table.size(), 2u);
  const io::DemCase w = read(std::string(pebble_table) + "[dem.wall_contact]\nfriction = 0.3\n");
  EXPECT_TRUE(w.dem.wall_contact.friction_table.empty());
  EXPECT_EQ(w.dem.wall_contact.friction, 0.3);
  // Without a table: constant friction, no temperature.
  EXPECT_TRUE(read("").dem.pebble_contact.friction_table.empty());
  EXPECT_EQ(read("").dem.temperature, 0.0);
}

TEST(FrictionCase, BadTablesNameTheKey) {
  const std::string t = "[dem]\ntemperature = 600.0\n";
  const std::string e1 =
      error_of(t + "[dem.contact]\nfriction_table = [[300.0, 0.55], [300.0, 0.33]]\n");
  EXPECT_NE(e1.find("[dem.contact] friction_table"), std::string::npos) << e1;
  EXPECT_NE(e1.find("strictly increasing"), std::string::npos) << e1;
  const std::string e2 = error_of(t + "[dem.wall_contact]\nfriction_table = [[300.0, -0.1]]\n");
  EXPECT_NE(e2.find("[dem.wall_contact] friction_table"), std::string::npos) << e2;
  EXPECT_NE(e2.find(">= 0"), std::string::npos) << e2;
  const std::string e3 = error_of(t + "[dem.contact]\nfriction_table = [[300.0, 0.5, 1.0]]\n");
  EXPECT_NE(e3.find("friction_table"), std::string::npos) << e3;
  const std::string e4 = error_of(t + "[dem.contact]\nfriction_table = []\n");
  EXPECT_NE(e4.find("is empty"), std::string::npos) << e4;
  const std::string e5 =
      error_of(t + "[dem.contact]\nfriction = 0.2\nfriction_table = [[300.0, 0.5]]\n");
  EXPECT_NE(e5.find("both given"), std::string::npos) << e5;
  const std::string e6 = error_of("[dem.contact]\nfriction_table = [[300.0, 0.5]]\n");
  EXPECT_NE(e6.find("[dem] temperature"), std::string::npos) << e6;
  const std::string e7 = error_of("[dem]\ntemperature = -3.0\n");
  EXPECT_NE(e7.find("[dem] temperature"), std::string::npos) << e7;
}
