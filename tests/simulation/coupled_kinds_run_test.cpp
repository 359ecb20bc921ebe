// Pebble kinds in coupled runs (docs/fuel.md, "Pebble kinds"; docs/coupling.md, "Kinds of
// different radii"): one list of kinds, the DEM's [pebbles.kindN] with their fuel zones.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

#include "../support/test_cases.hpp"
#include "io/case_file.hpp"
#include "io/coupled_case.hpp"
#include "simulation/coupled_run.hpp"

using namespace pebsim;
namespace fs = std::filesystem;
using pebsim::testing::slurp;

namespace {

std::string source(const std::string& rel) {
  return slurp(fs::path(PEBSIM_SOURCE_DIR) / rel);
}

/// Runs the coupled case `text` into a scratch folder named `name`.
fs::path run(const std::string& name, const std::string& text) {
  const fs::path dir = pebsim::testing::scratch_path("pebsim_coupled_kinds_run", name);
  fs::remove_all(dir);
  simulation::run_coupled_case(io::CaseFile::from_string(text, name + ".toml"),
                               pebsim::testing::quiet_run_options(dir), "");
  return dir;
}

/// The [fuel] of cases/fhr-annular-pebbles.toml, with `more` in [fuel].
std::string annular_fuel(const std::string& more = "") {
  return "\n[fuel]\ncore_radius = 0.025\nfuel_radius = 0.028\ngraphite_conductivity = 30.0\n"
         "mixing = \"chiew-glandt\"\n" +
         more + "[fuel.particle]\npacking_fraction = 0.40\n";
}

}  // namespace

// The mini twin of cases/fhr-annular-pebbles.toml mixed by [fuel] graphite_pebble_fraction = 0.2
// (mix_seed 1) and the same bed as [pebbles.kind1] (annular fuel, 0.8) and [pebbles.kind2]
// (graphite, fuel_radius = 0, 0.2) with kind_seed 1: the same draw, radius and density, so the
// same bed, fields and fuel temperatures, byte for byte; power only in the fuel kind.
TEST(CoupledKindsRun, KindsEqualTheFuelTablesGraphiteMix) {
  const std::string mini = source("cases/mini/fhr-coupled.toml");
  const fs::path a = run("fraction", mini + annular_fuel("graphite_pebble_fraction = 0.2\n"));
  std::string kinds = mini;
  const std::string anchor = "poisson_ratio = 0.3\n";
  kinds.replace(kinds.find(anchor), anchor.size(),
                anchor +
                    "kind_seed = 1\n[pebbles.kind1]\nname = \"fuel\"\nfraction = 0.8\n"
                    "[pebbles.kind2]\nname = \"graphite\"\nfraction = 0.2\nfuel_radius = 0.0\n");
  const fs::path b = run("kinds", kinds + annular_fuel());
  for (const char* f : {"pebbles.csv", "fields.csv", "fuel_temperature_profile.csv"})
    EXPECT_TRUE(slurp(a / f) == slurp(b / f)) << f;
  std::ifstream js(b / "summary.json");
  const nlohmann::json s = nlohmann::json::parse(js);
  EXPECT_EQ(s["pebbles_per_kind"]["fuel"].get<int>() + s["pebbles_per_kind"]["graphite"].get<int>(),
            480);
  EXPECT_GT(s["pebbles_per_kind"]["graphite"].get<int>(), 60);
  std::ifstream csv(b / "pebbles.csv");
  std::string line;
  std::getline(csv, line);
  ASSERT_EQ(line.substr(line.rfind(',') + 1), "kind");
  int graphite = 0;
  while (std::getline(csv, line)) {
    if (line.substr(line.rfind(',') + 1) != "graphite") continue;
    ++graphite;
    // power_w is the column before kind: 0 W for a graphite pebble
    const std::string head = line.substr(0, line.rfind(','));
    EXPECT_EQ(std::stod(head.substr(head.rfind(',') + 1)), 0.0) << line;
  }
  EXPECT_EQ(graphite, s["pebbles_per_kind"]["graphite"].get<int>());
}

// One kind of [pebbles]' radius and density is the single-kind run, byte for byte (the closures
// keep [fluid] pebble_diameter; the fuel kind's name is the standard one, "fuel").
TEST(CoupledKindsRun, OneKindIsTheSingleKindRun) {
  const std::string mini = source("cases/mini/fhr-coupled.toml");
  const fs::path a = run("no_kinds", mini);
  std::string one = mini;
  const std::string anchor = "poisson_ratio = 0.3\n";
  one.replace(one.find(anchor), anchor.size(),
              anchor + "[pebbles.kind1]\nname = \"fuel\"\nfraction = 1.0\n");
  const fs::path b = run("one_kind", one);
  for (const char* f : {"pebbles.csv", "fields.csv", "fuel_temperature_profile.csv"})
    EXPECT_TRUE(slurp(a / f) == slurp(b / f)) << f;
}

namespace {
/// summary.json's per_kind of the two-radii twin: each kind's count; the graphite kind carries no
/// power and has no fuel or kernel maxima; the overall maxima are the largest of the kinds' (with
/// their pebbles); each kind's centre maximum is pebbles.csv's (`centre`: kind -> max, id).
void check_per_kind(const nlohmann::json& s,
                    const std::map<std::string, std::pair<double, long>>& centre) {
  const nlohmann::json& k = s["per_kind"];
  ASSERT_TRUE(k.contains("fuel") && k.contains("graphite")) << k.dump();
  const nlohmann::json &f = k["fuel"], &g = k["graphite"];
  EXPECT_EQ(f["pebbles"], s["pebbles_per_kind"]["fuel"]);
  EXPECT_EQ(g["pebbles"], s["pebbles_per_kind"]["graphite"]);
  EXPECT_EQ(g["max_power_w"].get<double>(), 0.0);
  EXPECT_EQ(g["mean_power_w"].get<double>(), 0.0);
  EXPECT_FALSE(g.contains("max_fuel_temperature_k") || g.contains("max_kernel_temperature_k"));
  EXPECT_EQ(f["max_power_w"], s["max_pebble_power_w"]);
  const double P = s["pebble_power_w"].get<double>();
  EXPECT_NEAR(f["mean_power_w"].get<double>() * f["pebbles"].get<double>(), P, 1e-12 * P);
  EXPECT_GT(f["max_kernel_temperature_k"].get<double>(), f["max_fuel_temperature_k"].get<double>());
  for (const char* key : {"max_fuel_temperature", "max_kernel_temperature"}) {
    EXPECT_EQ(f[std::string(key) + "_k"], s[std::string(key) + "_k"]) << key;
    EXPECT_EQ(f[std::string(key) + "_pebble_id"], s[std::string(key) + "_pebble_id"]) << key;
    // (annular fuel: the adiabatic graphite core is at the fuel zone's inner, hottest, temperature)
    EXPECT_GT(f[std::string(key) + "_k"].get<double>(),
              f["max_centre_temperature_k"].get<double>() - 1e-9);
  }
  const auto hotter = [&](const char* key) {
    return f[key].get<double>() >= g[key].get<double>() ? f : g;
  };
  const nlohmann::json& surface = hotter("max_surface_temperature_k");
  EXPECT_EQ(surface["max_surface_temperature_k"].get<double>(),
            s["max_interpolated_pebble_surface_temperature_k"].get<double>());
  EXPECT_EQ(surface["max_surface_temperature_pebble_id"],
            s["max_interpolated_pebble_surface_temperature_pebble_id"]);
  EXPECT_EQ(hotter("max_centre_temperature_k")["max_centre_temperature_k"],
            s["max_pebble_centre_temperature_k"]);
  for (const char* kind : {"fuel", "graphite"}) {
    EXPECT_NEAR(k[kind]["max_centre_temperature_k"].get<double>(), centre.at(kind).first, 1e-6);
    EXPECT_EQ(k[kind]["max_centre_temperature_pebble_id"].get<long>(), centre.at(kind).second);
    EXPECT_GT(k[kind]["max_centre_temperature_k"].get<double>(),
              k[kind]["max_surface_temperature_k"].get<double>() - 1e-9);
  }
}
}  // namespace

// cases/mini/fhr-kinds-coupled.toml: 3 cm annular fuel and 2.5 cm graphite pebbles, the closures
// at each cell's d_32: it converges, every pebble has its kind's radius, the graphite ones carry
// no power, the fuel ones the case's power (the book closes), and the energy balance holds;
// summary.json's per_kind (check_per_kind).
// (Pebbles above the active core carry none of either kind.)
TEST(CoupledKindsRun, TheTwoRadiiMiniTwinConvergesWithItsPowerInTheFuelKind) {
  const fs::path dir = run("two_radii", source("cases/mini/fhr-kinds-coupled.toml"));
  std::ifstream js(dir / "summary.json");
  const nlohmann::json s = nlohmann::json::parse(js);
  ASSERT_EQ(s["status"], "completed");
  const double power = s["power_w"].get<double>();
  EXPECT_NEAR(s["pebble_power_w"].get<double>() + s["unassigned_power_w"].get<double>(), power,
              1e-9 * power);
  EXPECT_NEAR(s["pebble_power_w"].get<double>(), power, 1e-6 * power);
  EXPECT_LT(std::abs(s["energy_balance_relative_error"].get<double>()), 1e-6);
  const int fuel = s["pebbles_per_kind"]["fuel"].get<int>();
  const int graphite = s["pebbles_per_kind"]["graphite"].get<int>();
  EXPECT_EQ(fuel + graphite, 480);
  EXPECT_GT(graphite, 60);
  std::ifstream csv(dir / "pebbles.csv");
  std::string line;
  std::getline(csv, line);
  int rows = 0;
  double fuel_power = 0.0;
  std::map<std::string, std::pair<double, long>> centre;  // kind -> pebbles.csv's max, its id
  while (std::getline(csv, line)) {
    std::vector<std::string> cell;
    std::stringstream ss(line);
    for (std::string c; std::getline(ss, c, ',');) cell.push_back(c);
    ASSERT_EQ(cell.size(), 15u) << line;
    const bool is_graphite = cell[14] == "graphite";
    auto& [c_max, c_id] = centre.try_emplace(cell[14], -1.0, -1L).first->second;
    if (std::stod(cell[10]) > c_max) c_max = std::stod(cell[10]), c_id = std::stol(cell[0]);
    EXPECT_EQ(std::stod(cell[4]), is_graphite ? 0.025 : 0.03) << line;
    if (is_graphite) {
      EXPECT_EQ(std::stod(cell[13]), 0.0) << line;
    }
    fuel_power += is_graphite ? 0.0 : std::stod(cell[13]);
    ++rows;
  }
  EXPECT_EQ(rows, 480);
  EXPECT_NEAR(fuel_power, power, 1e-5 * power);  // pebbles.csv's 6 digits
  check_per_kind(s, centre);
}

// The two-radii twin stopped and resumed equals the run that never stopped, bit for bit: the
// checkpoint holds the cells' d_32 of the last exchange, and the fingerprint the kinds.
TEST(CoupledKindsRun, TheTwoRadiiTwinRestartsBitForBit) {
  const std::string text = source("cases/mini/fhr-kinds-coupled.toml");
  const auto stop_at = [&](int step) {
    std::string t = text;
    t.insert(t.find("[coupling]\n") + 11, "stop_at_step = " + std::to_string(step) + "\n");
    return t;
  };
  const fs::path first = run("stopped", stop_at(12000));
  const fs::path straight = run("straight", stop_at(20000));
  const fs::path dir = pebsim::testing::scratch_path("pebsim_coupled_kinds_run", "resumed");
  fs::remove_all(dir);
  simulation::run_coupled_case(io::CaseFile::from_string(stop_at(20000), "resumed.toml"),
                               pebsim::testing::quiet_run_options(dir), first.string());
  for (const char* f : {"checkpoint.dem", "checkpoint.coupling"})
    EXPECT_TRUE(slurp(dir / f) == slurp(straight / f)) << f;
  EXPECT_TRUE(slurp(dir / "fields.csv") == slurp(straight / "fields.csv"));
}

// The two-radii twin mixed by count (384 fuel, 96 graphite of the 480): stopped and resumed while
// still filling it equals the run that never stopped, bit for bit (the kinds are a pure function
// of the counts, the seed and the id); the whole run has exactly those counts in pebbles.csv and
// summary.json.
TEST(CoupledKindsRun, TheTwinByCountHasItsCountsAndRestartsBitForBit) {
  std::string text = source("cases/mini/fhr-kinds-coupled.toml");
  for (const auto& [from, to] :
       {std::pair<std::string, std::string>{"fraction = 0.8", "count = 384"},
        {"fraction = 0.2", "count = 96"}})
    text.replace(text.find(from), from.size(), to);
  const auto stop_at = [&](int step) {
    std::string t = text;
    t.insert(t.find("[coupling]\n") + 11, "stop_at_step = " + std::to_string(step) + "\n");
    return t;
  };
  const fs::path first = run("count_stopped", stop_at(12000));
  const fs::path straight = run("count_straight", stop_at(20000));
  const fs::path dir = pebsim::testing::scratch_path("pebsim_coupled_kinds_run", "count_resumed");
  fs::remove_all(dir);
  simulation::run_coupled_case(io::CaseFile::from_string(stop_at(20000), "resumed.toml"),
                               pebsim::testing::quiet_run_options(dir), first.string());
  for (const char* f : {"checkpoint.dem", "checkpoint.coupling"})
    EXPECT_TRUE(slurp(dir / f) == slurp(straight / f)) << f;
  EXPECT_TRUE(slurp(dir / "fields.csv") == slurp(straight / "fields.csv"));
  // (Stopped at step 20,000 the bed is still filling; the whole run has all 480.)
  const fs::path full = run("count_full", text);
  std::ifstream csv(full / "pebbles.csv");
  std::string line;
  std::getline(csv, line);
  std::map<std::string, int> per_kind;
  while (std::getline(csv, line)) ++per_kind[line.substr(line.rfind(',') + 1)];
  EXPECT_EQ(per_kind, (std::map<std::string, int>{{"fuel", 384}, {"graphite", 96}}));
  std::ifstream js(full / "summary.json");
  const nlohmann::json s = nlohmann::json::parse(js);
  EXPECT_EQ(s["status"], "completed");
  EXPECT_EQ(s["pebbles_per_kind"]["fuel"].get<int>(), 384);
  EXPECT_EQ(s["pebbles_per_kind"]["graphite"].get<int>(), 96);
}
