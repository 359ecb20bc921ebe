// A coupled run that reaches dem.settle.max_time before its steady test could judge a window
// names what was missing instead of printing infinite drifts; its results and checkpoint stay.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "../support/test_cases.hpp"
#include "core/error.hpp"
#include "io/case_file.hpp"
#include "simulation/coupled_run.hpp"

using namespace pebsim;

TEST(NotConverged, AWindowNeverSpannedIsNamedAndTheResultsStay) {
  const std::string mini = std::string(PEBSIM_SOURCE_DIR) + "/cases/mini/fhr-coupled.toml";
  std::stringstream text;
  text << std::ifstream(mini).rdbuf();
  std::string t = text.str();
  // A window far longer than the run: the fill ends, the pack phase never spans it.
  const std::string window = "convergence_window = 0.06";
  t.replace(t.find(window), window.size(), "convergence_window = 50.0");
  const std::string limit = "max_time = 6.0";
  t.replace(t.find(limit), limit.size(), "max_time = 3.5");
  const auto dir = pebsim::testing::scratch_path("not_converged", "out");
  std::string message;
  try {
    simulation::run_coupled_case(io::CaseFile::from_string(t, mini),
                                 pebsim::testing::quiet_run_options(dir), "");
  } catch (const Error& e) {
    message = e.what();
  }
  EXPECT_NE(message.find("did not yet span one [coupling] convergence_window of 50 s"),
            std::string::npos)
      << message;
  EXPECT_EQ(message.find("inf"), std::string::npos) << message;
  EXPECT_TRUE(std::filesystem::exists(dir / "summary.json"));
  EXPECT_TRUE(std::filesystem::exists(dir / "checkpoint.json"));
}
