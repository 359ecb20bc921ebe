// A DEM run filled by `[dem.insertion] method = "saturated"` (docs/dem.md, "Insertion and
// settling"): each batch fills the region until no pebble fits, so the first batch holds more
// pebbles than a `random` one, and the run still places every pebble.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "../support/test_cases.hpp"
#include "io/dem_case.hpp"
#include "simulation/dem_run.hpp"

using namespace pebsim;
namespace fs = std::filesystem;

namespace {
struct Fill {
  long first_batch = 0;  // pebbles in the first row of dem_log.csv
  nlohmann::json summary;
};

/// 600 pebbles (r = 3 cm) falling into a cylinder of radius 0.2 m, 1.2 m high, in batches.
Fill run(const std::string& method) {
  const std::string text = R"([case]
name = "fill"
[geometry]
preset = "custom"
wall_profile = [[0.2, 0.0], [0.2, 1.2]]
floor_z = 0.0
[pebbles]
count = 600
radius = 0.03
[dem.insertion]
batch_interval = 0.1
seed = 5
method = ")" + method + R"("
[dem.settle]
max_time = 4.0
[output]
figures = false
log_interval = 200
)";
  const io::DemCase c = io::read_dem_case(io::CaseFile::from_string(text, method + ".toml"));
  const fs::path dir = pebsim::testing::scratch_path("pebsim_fill_run", method);
  fs::remove_all(dir);
  auto options = pebsim::testing::quiet_run_options(dir);
  simulation::run_dem_case(c, options);
  Fill f;
  std::ifstream log(dir / "dem_log.csv");
  std::string header, row;
  std::getline(log, header);
  std::getline(log, row);  // time_s,step,kinetic_energy_j,pebbles,...
  std::size_t at = 0;
  for (int k = 0; k < 3; ++k) at = row.find(',', at) + 1;
  f.first_batch = std::stol(row.substr(at));
  std::ifstream js(dir / "summary.json");
  f.summary = nlohmann::json::parse(js);
  return f;
}
}  // namespace

TEST(FillRun, SaturatedBatchesHoldMoreAndPlaceEveryPebble) {
  const Fill saturated = run("saturated");
  const Fill random = run("random");
  EXPECT_EQ(saturated.summary["pebbles"].get<int>(), 600);
  EXPECT_EQ(random.summary["pebbles"].get<int>(), 600);
  EXPECT_LT(saturated.first_batch, 600);
  EXPECT_GT(saturated.first_batch, random.first_batch + random.first_batch / 10);
  EXPECT_LT(saturated.summary["max_overlap_over_radius"].get<double>(), 0.05);
}
