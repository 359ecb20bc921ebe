// A DEM run with pebble kinds: the `kind` column of pebbles.csv and the VTK `kind` array (only
// when kinds are given), the kinds in the neutronics export and summary.json's pebbles_per_kind
// (docs/outputs.md).
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "../io/vtk_test_reader.hpp"
#include "../support/test_cases.hpp"
#include "core/kind_draw.hpp"
#include "io/dem_case.hpp"
#include "simulation/dem_run.hpp"

using namespace pebsim;
namespace fs = std::filesystem;

namespace {
const char* const kinds =
    "[pebbles.kind1]\nname = \"fuel\"\nfraction = 0.6\n"
    "[pebbles.kind2]\nname = \"graphite\"\nfraction = 0.4\nradius = 0.035\n";

/// Runs the tiny DEM case with `extra` (and the neutronics export) into a scratch folder.
fs::path run(const std::string& name, const std::string& extra) {
  const io::DemCase c = io::read_dem_case(io::CaseFile::from_string(
      std::string(pebsim::testing::tiny_dem_case) + "neutronics_export = true\n" + extra,
      name + ".toml"));
  const fs::path dir = pebsim::testing::scratch_path("pebsim_dem_kinds_run", name);
  fs::remove_all(dir);
  simulation::run_dem_case(c, pebsim::testing::quiet_run_options(dir));
  return dir;
}

std::vector<std::vector<std::string>> csv_rows(const fs::path& path, std::string& header) {
  std::ifstream is(path);
  std::getline(is, header);
  std::vector<std::vector<std::string>> rows;
  for (std::string line; std::getline(is, line);) {
    std::vector<std::string> cells;
    std::stringstream ss(line);
    for (std::string cell; std::getline(ss, cell, ',');) cells.push_back(cell);
    if (!line.empty() && line.back() == ',') cells.emplace_back();
    rows.push_back(cells);
  }
  return rows;
}
}  // namespace

// With kinds: pebbles.csv ends in `kind`, each pebble's kind name (its id's draw) and radius; the
// last VTK frame has the `kind` index array; pebbles_neutronics.csv names the kinds; summary.json
// counts them.
TEST(DemKindsRun, PebblesCsvAndVtkCarryTheKind) {
  const fs::path dir = run("two_kinds", kinds);
  std::string header;
  const auto rows = csv_rows(dir / "pebbles.csv", header);
  EXPECT_EQ(header, "id,x_m,y_m,z_m,radius_m,vx_m_s,vy_m_s,vz_m_s,temperature_k,kind");
  ASSERT_EQ(rows.size(), 20u);
  const std::vector<double> fractions{0.6, 0.4};
  const char* names[] = {"fuel", "graphite"};
  std::map<std::string, int> seen;
  for (const auto& r : rows) {
    ASSERT_EQ(r.size(), 10u);
    const int k = draw_kind(std::stoll(r[0]), 1, fractions);
    EXPECT_EQ(r[9], names[k]) << r[0];
    EXPECT_EQ(std::stod(r[4]), k == 0 ? 0.03 : 0.035) << r[0];
    ++seen[r[9]];
  }
  EXPECT_EQ(seen.size(), 2u);  // both kinds among the 20 pebbles
  const auto vtk = test::read_vtk((dir / "pebbles_000001.vtp").string());
  ASSERT_TRUE(vtk.arrays.count("kind"));
  const std::vector<double> kind = vtk.arrays.at("kind").values();
  const std::vector<double> radius = vtk.arrays.at("radius").values();
  ASSERT_EQ(kind.size(), 20u);
  for (std::size_t i = 0; i < kind.size(); ++i)
    EXPECT_EQ(radius[i], kind[i] == 0.0 ? 0.03 : 0.035) << i;
  std::string nheader;
  const auto bed = csv_rows(dir / "pebbles_neutronics.csv", nheader);
  ASSERT_EQ(bed.size(), 20u);
  for (std::size_t i = 0; i < bed.size(); ++i) EXPECT_EQ(bed[i][4], rows[i][9]) << i;
  // summary.json: pebbles_per_kind counts the same kinds.
  std::ifstream js(dir / "summary.json");
  const nlohmann::json summary = nlohmann::json::parse(js);
  ASSERT_TRUE(summary.contains("pebbles_per_kind"));
  EXPECT_EQ(summary["pebbles_per_kind"].size(), 2u);
  EXPECT_EQ(summary["pebbles_per_kind"]["fuel"].get<int>(), seen["fuel"]);
  EXPECT_EQ(summary["pebbles_per_kind"]["graphite"].get<int>(), seen["graphite"]);
  EXPECT_EQ(summary["pebble_radius_m"].get<double>(), 0.035);  // the largest kind's
}

// Without kinds a DEM run's files keep their columns: no `kind` in pebbles.csv or the VTK file,
// no pebbles_per_kind.
TEST(DemKindsRun, OneKindWritesNoKindColumn) {
  const fs::path dir = run("one_kind", "");
  std::string header;
  const auto rows = csv_rows(dir / "pebbles.csv", header);
  EXPECT_EQ(header, "id,x_m,y_m,z_m,radius_m,vx_m_s,vy_m_s,vz_m_s,temperature_k");
  ASSERT_FALSE(rows.empty());
  EXPECT_EQ(rows[0].size(), 9u);
  EXPECT_FALSE(test::read_vtk((dir / "pebbles_000001.vtp").string()).arrays.count("kind"));
  std::string nheader;
  EXPECT_EQ(csv_rows(dir / "pebbles_neutronics.csv", nheader)[0][4], "pebble");
  std::ifstream js(dir / "summary.json");
  EXPECT_FALSE(nlohmann::json::parse(js).contains("pebbles_per_kind"));
}
