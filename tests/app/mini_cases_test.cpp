// The CI twins of the DEM cases run end to end through the command line and meet stored
// expectations (DESIGN: every case has a mini twin that CI runs in seconds).
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

namespace fs = std::filesystem;

namespace {
nlohmann::json run_case(const std::string& name) {
  const fs::path out = fs::temp_directory_path() / "pebsim_mini" / name;
  fs::remove_all(out);
  const std::string cmd = std::string(PEBSIM_BINARY) + " run " + PEBSIM_SOURCE_DIR +
                          "/cases/mini/" + name + ".toml -q --threads 2 --output " + out.string() +
                          " > " + (out.string() + ".log") + " 2>&1";
  fs::create_directories(out.parent_path());
  const int rc = std::system(cmd.c_str());
  EXPECT_EQ(rc, 0) << cmd;
  std::ifstream is(out / "summary.json");
  return nlohmann::json::parse(is);
}
}  // namespace

TEST(MiniCases, DefaultTwinPacksAgainstTheScreen) {
  const auto s = run_case("default");
  EXPECT_EQ(s["status"], "completed");
  EXPECT_EQ(s["pebbles"], 400);
  EXPECT_EQ(s["pebbles_outside_cavity"], 0);
  EXPECT_TRUE(s["settled"].get<bool>());
  EXPECT_LT(s["max_overlap_over_radius"].get<double>(), 0.05);
}

TEST(MiniCases, DemSettleTwinTimesItsDensePhase) {
  const auto s = run_case("dem-settle");
  EXPECT_EQ(s["status"], "completed");
  EXPECT_EQ(s["dense_phase_steps"], 500);
  // The reported rate is the dense phase's own: pebbles x steps / its wall time.
  EXPECT_NEAR(s["dense_phase_particle_steps_per_second"].get<double>(),
              s["pebbles"].get<double>() * 500.0 / s["dense_phase_wall_time_s"].get<double>(),
              1e-9 * s["dense_phase_particle_steps_per_second"].get<double>());
  EXPECT_EQ(s["threads"], 2);
  EXPECT_GT(s["bulk_packing_fraction"].get<double>(), 0.5);
  EXPECT_LT(s["bulk_packing_fraction"].get<double>(), 0.66);
  EXPECT_LT(s["max_overlap_over_radius"].get<double>(), 0.01);
}
