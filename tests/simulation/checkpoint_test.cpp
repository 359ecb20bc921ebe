// Checkpoints of the coupled run (docs/reliability.md): bit-for-bit round trip, corruption of
// every kind rejected as "corrupt" (or "version") without a crash, edited cases refused naming
// the keys, allowed edits still restarting.
#include "simulation/checkpoint.hpp"

#include <fmt/format.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <sstream>
#include <string>
#include <vector>

#include "../support/test_cases.hpp"
#include "core/crc32.hpp"
#include "core/error.hpp"
#include "io/case_file.hpp"
#include "io/coupled_case.hpp"
#include "io/coupling_config.hpp"
#include "io/dem_case.hpp"
#include "io/flow_config.hpp"
#include "io/run_summary.hpp"
#include "simulation/coupled_run.hpp"

namespace fs = std::filesystem;
using pebsim::testing::slurp;
using namespace pebsim;
namespace cf = pebsim::simulation::checkpoint_format;

namespace {

const std::string mini_case = std::string(PEBSIM_SOURCE_DIR) + "/cases/mini/fhr-coupled.toml";
constexpr int stop_step = 450;  // after the first batch and the exchange at step 400

void spit(const fs::path& p, const std::string& bytes) {
  std::ofstream os(p, std::ios::binary | std::ios::trunc);
  os.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
}

/// The mini case text with `from` replaced by `to` (each must occur), plus `extra` at the end.
std::string mini_text(const std::vector<std::pair<std::string, std::string>>& edits,
                      const std::string& extra = "") {
  std::string text = slurp(mini_case);
  for (const auto& [from, to] : edits) {
    const auto at = text.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    if (at != std::string::npos) text.replace(at, from.size(), to);
  }
  return text + extra;
}
std::string with_stop(int step, const std::string& text) {
  std::string t = text;
  t.insert(t.find("[coupling]\n") + 11, "stop_at_step = " + std::to_string(step) + "\n");
  return t;
}

simulation::RunOptions options(const fs::path& dir) {
  return pebsim::testing::quiet_run_options(dir);
}

/// The objects a restart reads into, for the mini case.
struct Restart {
  io::CaseFile file{mini_case};
  io::DemCase dem = io::read_dem_case(file);
  fluid::FluidSettings fluid = io::read_fluid_settings(file.root());
  io::CouplingConfig coupling = io::read_coupling_config(file.root());
  simulation::Checkpoint checkpoint{dem, fluid, coupling, file.path()};
  dem::DemSystem sys{dem.cavity, dem.dem};
  coupling::Coupler coupler{fluid::Grid(dem.cavity, coupling.grid), fluid, coupling.settings};
  simulation::RunState state;
  void read(const fs::path& dir) { checkpoint.read(dir, sys, coupler, state); }
};

/// The message read() fails with ("" when it does not fail).
std::string read_error(const fs::path& dir) {
  try {
    Restart r;
    r.read(dir);
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

/// Byte offsets of the fields of a state payload: scalars of a fixed size, or vectors (a u64
/// count, then elements of `element` bytes).
struct Field {
  const char* name;
  std::size_t bytes;  // scalar size, or element size when vector
  bool vector;
};
const std::vector<Field> dem_layout{
    {"magic", 8, false},        {"dt", 8, false},          {"time", 8, false},
    {"steps", 8, false},        {"valid", 1, false},       {"id", 8, true},
    {"position", 24, true},     {"velocity", 24, true},    {"angular_velocity", 24, true},
    {"force", 24, true},        {"torque", 24, true},      {"external_force", 24, true},
    {"radius", 8, true},        {"density", 8, true},      {"wall_feature", 4, true},
    {"wall_history", 24, true}, {"wall_force", 24, false}, {"skin", 8, false},
    {"builds", 8, false},       {"offsets", 4, true},      {"partners", 4, true},
    {"history", 24, true},      {"reference", 24, true}};
const std::vector<Field> coupling_layout{{"magic", 8, false},
                                         {"phase", 1, false},
                                         {"next_insert_step", 8, false},
                                         {"empty_batches", 8, false},
                                         {"calm_exchanges", 8, false},
                                         {"last_exchange_time", 8, false},
                                         {"rng", 1, true},
                                         {"heat_on", 1, false},
                                         {"coupler_magic", 8, false},
                                         {"index", 8, false},
                                         {"solved", 1, false},
                                         {"porosity", 8, true}};

/// Offset of field `name` in `payload` (of a vector: its count; the elements follow at + 8).
std::size_t offset_of(const std::string& payload, const std::vector<Field>& layout,
                      const std::string& name) {
  std::size_t at = 0;
  for (const auto& f : layout) {
    if (name == f.name) return at;
    if (f.vector) {
      std::uint64_t n = 0;
      std::memcpy(&n, payload.data() + at, 8);
      at += 8 + n * f.bytes;
    } else {
      at += f.bytes;
    }
  }
  ADD_FAILURE() << "no field " << name;
  return 0;
}
template <typename T>
T get(const std::string& s, std::size_t at) {
  T v;
  std::memcpy(&v, s.data() + at, sizeof(T));
  return v;
}
template <typename T>
void put(std::string& s, std::size_t at, T v) {
  std::memcpy(s.data() + at, &v, sizeof(T));
}

/// Copies the fixture's checkpoint into a fresh folder.
fs::path fresh_copy(const fs::path& from, const fs::path& to) {
  fs::remove_all(to);
  fs::create_directories(to);
  for (const char* f : {"checkpoint.json", "checkpoint.dem", "checkpoint.coupling"})
    fs::copy_file(from / f, to / f);
  return to;
}

/// Writes `bytes` as file `name` of the checkpoint in `dir` and updates checkpoint.json to match
/// (sizes, CRC-32s, its own checksum): the damage is then only visible past the checksums.
void reseal_file(const fs::path& dir, const std::string& name, const std::string& bytes) {
  spit(dir / name, bytes);
  auto j = nlohmann::json::parse(slurp(dir / "checkpoint.json"));
  for (auto& e : j["files"])
    if (e["name"] == name) {
      e["bytes"] = bytes.size();
      e["crc32"] = cf::hex(crc32(bytes));
    }
  j["checksum"] = cf::json_checksum(j);
  spit(dir / "checkpoint.json", j.dump(2));
}

class Checkpoints : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    base_ = fs::temp_directory_path() / ("pebsim-checkpoint-test-" + std::to_string(::getpid()));
    fs::remove_all(base_);
    const auto s = io::to_json(simulation::run_coupled_case(
        io::CaseFile::from_string(with_stop(stop_step, slurp(mini_case)), mini_case),
        options(base_ / "ck"), ""));
    ASSERT_EQ(s["status"], "interrupted");
    ASSERT_EQ(s["dem_steps"].get<int>(), stop_step);
  }
  static void TearDownTestSuite() {
    if (!std::getenv("PEBSIM_KEEP_TEST_OUTPUT")) fs::remove_all(base_);
  }
  fs::path copy(const std::string& name) { return fresh_copy(base_ / "ck", base_ / name); }
  std::string payload(const std::string& name) {
    const fs::path p = base_ / "ck" / name;
    return cf::unseal(slurp(p), p.string(),
                      name == "checkpoint.dem" ? cf::dem_kind : cf::coupling_kind);
  }
  /// Applies `mutate` to a payload past the checksum and expects the restart to fail with
  /// `expected` in the message.
  void expect_rejected_past_checksum(const std::string& name,
                                     const std::function<void(std::string&)>& mutate,
                                     const std::string& label,
                                     const std::string& expected = "corrupt") {
    const fs::path dir = copy("mutated");
    std::string p = payload(name);
    mutate(p);
    reseal_file(dir, name,
                cf::seal(name == "checkpoint.dem" ? cf::dem_kind : cf::coupling_kind, p));
    const std::string e = read_error(dir);
    EXPECT_NE(e.find(expected), std::string::npos) << label << ": '" << e << "'";
  }
  static inline fs::path base_;
};

}  // namespace

TEST_F(Checkpoints, ARestartReadsAndRewritesTheCheckpointBitForBit) {
  Restart r;
  r.read(base_ / "ck");
  EXPECT_EQ(r.sys.steps(), stop_step);
  const fs::path again = base_ / "again";
  fs::create_directories(again);
  r.checkpoint.write(again, r.sys, r.coupler, r.state);
  for (const char* f : {"checkpoint.dem", "checkpoint.coupling", "checkpoint.json"})
    EXPECT_EQ(slurp(again / f), slurp(base_ / "ck" / f)) << f;
  // The index carries the version, both files' checksums and the readable fingerprint.
  const auto j = nlohmann::json::parse(slurp(base_ / "ck" / "checkpoint.json"));
  EXPECT_EQ(j["format_version"], cf::version);
  EXPECT_EQ(j["files"].size(), 2u);
  EXPECT_EQ(j["fingerprint"]["dem.time_step"], 5.0e-5);
  EXPECT_EQ(j["fingerprint"]["pebbles.count"], 480);
  EXPECT_EQ(j["fingerprint"]["fluid.mass_flow_rate"], 14.12);
}

TEST_F(Checkpoints, TruncationAtAnyOffsetIsCorrupt) {
  for (const char* name : {"checkpoint.dem", "checkpoint.coupling", "checkpoint.json"}) {
    const std::string bytes = slurp(base_ / "ck" / name);
    for (const double fraction : {0.0, 0.001, 0.01, 0.3, 0.5, 0.9, 0.999}) {
      const fs::path dir = copy("truncated");
      const auto size = static_cast<std::size_t>(fraction * static_cast<double>(bytes.size()));
      spit(dir / name, bytes.substr(0, std::min(size, bytes.size() - 1)));
      const std::string e = read_error(dir);
      EXPECT_NE(e.find("corrupt"), std::string::npos) << name << " cut at " << size << ": " << e;
    }
  }
}

TEST_F(Checkpoints, SingleBitFlipsAnywhereAreCaught) {
  for (const char* name : {"checkpoint.dem", "checkpoint.coupling", "checkpoint.json"}) {
    const std::string bytes = slurp(base_ / "ck" / name);
    const fs::path dir = copy("flipped");
    // Every byte of the header and ~200 spread over the rest, each bit position in turn.
    std::vector<std::size_t> at;
    for (std::size_t k = 0; k < 40 && k < bytes.size(); ++k) at.push_back(k);
    for (std::size_t k = 1; k < 200; ++k) at.push_back(k * (bytes.size() - 1) / 200);
    at.push_back(bytes.size() - 1);
    int caught = 0;
    for (std::size_t i = 0; i < at.size(); ++i) {
      std::string b = bytes;
      b[at[i]] = static_cast<char>(b[at[i]] ^ (1 << (i % 8)));
      spit(dir / name, b);
      const std::string e = read_error(dir);
      const bool ok =
          e.find("corrupt") != std::string::npos || e.find("version") != std::string::npos;
      caught += ok;
      EXPECT_TRUE(ok) << name << " byte " << at[i] << " bit " << i % 8 << ": '" << e << "'";
    }
    EXPECT_EQ(caught, static_cast<int>(at.size())) << name;
    spit(dir / name, bytes);
    EXPECT_EQ(read_error(dir), "") << "the intact copy reads";
  }
}

TEST_F(Checkpoints, BoundsAreCheckedPastTheChecksum) {
  const std::string dem = payload("checkpoint.dem");
  const auto n = get<std::uint64_t>(dem, offset_of(dem, dem_layout, "id"));
  const auto pairs = get<std::uint64_t>(dem, offset_of(dem, dem_layout, "partners"));
  ASSERT_GT(n, 100u);
  ASSERT_GT(pairs, 10u);
  auto at = [&](const std::string& p, const char* field) {
    return offset_of(p, dem_layout, field);
  };
  using Mutation = std::pair<const char*, std::function<void(std::string&)>>;
  const std::vector<Mutation> dem_mutations{
      {"steps = -5", [&](std::string& p) { put<std::int64_t>(p, at(p, "steps"), -5); }},
      {"time = -1", [&](std::string& p) { put<double>(p, at(p, "time"), -1.0); }},
      {"time = NaN", [&](std::string& p) { put<double>(p, at(p, "time"), std::nan("")); }},
      {"dt changed", [&](std::string& p) { put<double>(p, at(p, "dt"), 4.0e-5); }},
      {"force flag 7", [&](std::string& p) { put<std::uint8_t>(p, at(p, "valid"), 7); }},
      {"position NaN",
       [&](std::string& p) { put<double>(p, at(p, "position") + 8 + 24 * 3, std::nan("")); }},
      {"pebble outside",
       [&](std::string& p) { put<double>(p, at(p, "position") + 8 + 24 * 5, 10.0); }},
      {"velocity inf",
       [&](std::string& p) { put<double>(p, at(p, "velocity") + 8 + 16, HUGE_VAL); }},
      {"radius 0", [&](std::string& p) { put<double>(p, at(p, "radius") + 8 + 8 * 2, 0.0); }},
      {"radius 1 m", [&](std::string& p) { put<double>(p, at(p, "radius") + 8, 1.0); }},
      {"density", [&](std::string& p) { put<double>(p, at(p, "density") + 8, 1000.0); }},
      {"duplicate id",
       [&](std::string& p) {
         put<std::int64_t>(p, at(p, "id") + 8 + 8, get<std::int64_t>(p, at(p, "id") + 8));
       }},
      {"huge array", [&](std::string& p) { put<std::uint64_t>(p, at(p, "velocity"), 1ULL << 40); }},
      {"array one short", [&](std::string& p) { put<std::uint64_t>(p, at(p, "torque"), n - 1); }},
      {"wall feature 99",
       [&](std::string& p) { put<std::int32_t>(p, at(p, "wall_feature") + 8 + 4 * 7, 99); }},
      {"skin NaN", [&](std::string& p) { put<double>(p, at(p, "skin"), std::nan("")); }},
      {"offset out of range",
       [&](std::string& p) {
         put<std::uint32_t>(p, at(p, "offsets") + 8 + 4 * (n / 2), 0xFFFFFFF0U);
       }},
      {"offset too large at the end",
       [&](std::string& p) {
         put<std::uint32_t>(p, at(p, "offsets") + 8 + 4 * n, static_cast<std::uint32_t>(pairs + 5));
       }},
      {"partner index >= count",
       [&](std::string& p) {
         put<std::uint32_t>(p, at(p, "partners") + 8 + 4 * (pairs / 2),
                            static_cast<std::uint32_t>(n + 7));
       }},
      {"partner below its pebble",
       [&](std::string& p) { put<std::uint32_t>(p, at(p, "partners") + 8, 0U); }},
      {"history count differs",
       [&](std::string& p) { put<std::uint64_t>(p, at(p, "history"), pairs - 1); }},
      {"history NaN", [&](std::string& p) { put<double>(p, at(p, "history") + 8, std::nan("")); }},
      {"bytes left over", [&](std::string& p) { p += "junk"; }},
      {"truncated payload", [&](std::string& p) { p.resize(p.size() / 2); }},
      {"bad magic", [&](std::string& p) { p[0] = 'X'; }},
  };
  for (const auto& [label, mutate] : dem_mutations)
    expect_rejected_past_checksum("checkpoint.dem", mutate, label);

  auto cat = [&](const std::string& p, const char* field) {
    return offset_of(p, coupling_layout, field);
  };
  const std::vector<Mutation> coupling_mutations{
      {"phase byte 7", [&](std::string& p) { put<std::uint8_t>(p, cat(p, "phase"), 7); }},
      {"phase against the pebble count",  // fill <-> pack: fill has fewer pebbles than the case
       [&](std::string& p) {
         put<std::uint8_t>(p, cat(p, "phase"), get<std::uint8_t>(p, cat(p, "phase")) == 0 ? 1 : 0);
       }},
      {"next insertion -1",
       [&](std::string& p) { put<std::int64_t>(p, cat(p, "next_insert_step"), -1); }},
      {"calm exchanges -2",
       [&](std::string& p) { put<std::int64_t>(p, cat(p, "calm_exchanges"), -2); }},
      {"last exchange in the future",
       [&](std::string& p) { put<double>(p, cat(p, "last_exchange_time"), 1e9); }},
      {"rng state garbage",
       [&](std::string& p) {
         const auto r = cat(p, "rng") + 8;
         for (std::size_t k = 0; k < 12; ++k) p[r + k] = 'x';
       }},
      {"rng length huge",
       [&](std::string& p) { put<std::uint64_t>(p, cat(p, "rng"), 1ULL << 50); }},
      {"heat flag 3", [&](std::string& p) { put<std::uint8_t>(p, cat(p, "heat_on"), 3); }},
      {"exchange count -3", [&](std::string& p) { put<std::int64_t>(p, cat(p, "index"), -3); }},
      {"solved flag 5", [&](std::string& p) { put<std::uint8_t>(p, cat(p, "solved"), 5); }},
      {"porosity 2", [&](std::string& p) { put<double>(p, cat(p, "porosity") + 8 + 8, 2.0); }},
      {"porosity array short",
       [&](std::string& p) {
         put<std::uint64_t>(p, cat(p, "porosity"), get<std::uint64_t>(p, cat(p, "porosity")) - 1);
       }},
      {"bytes left over", [&](std::string& p) { p += "junk"; }},
  };
  for (const auto& [label, mutate] : coupling_mutations)
    expect_rejected_past_checksum("checkpoint.coupling", mutate, label);
}

TEST_F(Checkpoints, AnotherFormatVersionIsRefusedNamingTheVersion) {
  {  // A binary file of a later format (its header checksum intact).
    const fs::path dir = copy("version");
    std::string b = slurp(dir / "checkpoint.dem");
    put<std::uint32_t>(b, 8, cf::version + 1);
    put<std::uint32_t>(b, 28, crc32(std::string_view(b).substr(0, 28)));
    reseal_file(dir, "checkpoint.dem", b);
    const std::string e = read_error(dir);
    EXPECT_NE(e.find(fmt::format("format version {}", cf::version)), std::string::npos) << e;
  }
  {  // The index of a later format.
    const fs::path dir = copy("version");
    auto j = nlohmann::json::parse(slurp(dir / "checkpoint.json"));
    j["format_version"] = cf::version + 1;
    j["checksum"] = cf::json_checksum(j);
    spit(dir / "checkpoint.json", j.dump(2));
    const std::string e = read_error(dir);
    EXPECT_NE(e.find(fmt::format("format version {}", cf::version + 1)), std::string::npos) << e;
  }
  {  // Format 1 (no version, no checksums): its files are the bare states.
    const fs::path dir = copy("version");
    spit(dir / "checkpoint.dem", payload("checkpoint.dem"));
    spit(dir / "checkpoint.coupling", payload("checkpoint.coupling"));
    auto j = nlohmann::json::parse(slurp(dir / "checkpoint.json"));
    for (const char* k :
         {"format", "format_version", "checksum", "fingerprint", "fingerprint_crc32"})
      j.erase(k);
    j["files"] = {"checkpoint.dem", "checkpoint.coupling"};
    spit(dir / "checkpoint.json", j.dump(2));
    const std::string e = read_error(dir);
    EXPECT_NE(e.find("format version 1"), std::string::npos) << e;
  }
}

TEST_F(Checkpoints, FilesOfDifferentCheckpointsAreCorrupt) {
  // checkpoint.dem of another moment (a crash between the writes): the index does not match.
  const fs::path other = base_ / "other";
  simulation::run_coupled_case(
      io::CaseFile::from_string(with_stop(stop_step - 10, slurp(mini_case)), mini_case),
      options(other), "");
  const fs::path dir = copy("mixed");
  fs::copy_file(other / "checkpoint.dem", dir / "checkpoint.dem",
                fs::copy_options::overwrite_existing);
  const std::string e = read_error(dir);
  EXPECT_NE(e.find("corrupt"), std::string::npos) << e;
  EXPECT_NE(e.find("different checkpoints"), std::string::npos) << e;
}

TEST_F(Checkpoints, ARestartWithAnEditedCaseIsRefusedNamingEveryKeyThatDiffers) {
  auto pebble_power_file = [&] {
    const fs::path path = base_ / "pebble_power.csv";
    std::ofstream os(path);
    os << "id,power_w\n";
    for (int id = 0; id < 480; ++id) os << id << ",600\n";
    return path.string();
  };
  struct Edit {
    const char* label;
    std::vector<std::pair<std::string, std::string>> replace;
    std::string extra;
    std::vector<std::string> expected;
  };
  const std::vector<Edit> edits{
      {"time step",
       {{"time_step = 5.0e-5", "time_step = 4.0e-5"}},
       "",
       {"dem.time_step: checkpoint 5e-05, case 4e-05"}},
      {"radius",
       {{"radius = 0.03\n", "radius = 0.031\n"},
        {"pebble_diameter = 0.06", "pebble_diameter = 0.062"}},
       "",
       {"pebbles.radius: checkpoint 0.03, case 0.031", "fluid.pebble_diameter"}},
      {"count", {{"count = 480", "count = 520"}}, "", {"pebbles.count: checkpoint 480, case 520"}},
      {"Young's modulus",
       {{"youngs_modulus = 1.0e9", "youngs_modulus = 1.1e9"}},
       "",
       {"pebbles.youngs_modulus: checkpoint 1000000000.0, case 1100000000.0"}},
      {"density",
       {{"density = 1857.0", "density = 1800.0"}},
       "\n[properties.pebble]\ndensity = 1800.0\n",
       {"pebbles.density: checkpoint 1857.0, case 1800.0", "properties.pebble.density"}},
      {"mass flow",
       {{"mass_flow_rate = 14.12", "mass_flow_rate = 15.0"}},
       "",
       {"fluid.mass_flow_rate: checkpoint 14.12, case 15.0"}},
      {"exchange interval",
       {{"exchange_interval = 400", "exchange_interval = 500"}},
       "",
       {"coupling.exchange_interval: checkpoint 400, case 500"}},
      {"pebble power file",  // the coolant's power (a file of 600 W for every pebble)
       {},
       "\n[fuel]\npebble_power = \"" + pebble_power_file() + "\"\n",
       {"fuel.pebble_power_hash: checkpoint (absent), case "}},
      {"pebble kinds",  // one list of kinds: their DEM settings, draw and fuel zones
       {},
       "\n[pebbles.kind1]\nname = \"fuel\"\nfraction = 0.8\n[pebbles.kind2]\nname = "
       "\"graphite\"\nfraction = 0.2\nfuel_radius = 0.0\n",
       {"pebbles.kind_seed: checkpoint (absent), case 1", "pebbles.kind2.fraction",
        "pebbles.kind1.radius", "pebbles.kind1.youngs_modulus", "pebbles.kind2.fuel_radius",
        "pebbles.kind1.core_radius", "pebbles.kind1.power_share"}},
  };
  for (const auto& edit : edits) {
    const fs::path out = base_ / "edited";
    fs::remove_all(out);
    std::string e;
    try {
      simulation::run_coupled_case(
          io::CaseFile::from_string(mini_text(edit.replace, edit.extra), mini_case), options(out),
          (base_ / "ck").string());
    } catch (const Error& err) {
      e = err.what();
    }
    EXPECT_NE(e.find("was written for a different case"), std::string::npos) << edit.label << e;
    for (const auto& x : edit.expected)
      EXPECT_NE(e.find(x), std::string::npos) << edit.label << ": '" << e << "'";
    EXPECT_EQ(e.find('\n'), std::string::npos) << "one line";
    EXPECT_FALSE(fs::exists(out)) << edit.label << ": refused before writing anything";
  }
}

TEST_F(Checkpoints, AllowedEditsStillRestartOnTheSameTrajectory) {
  // Output, stop and convergence settings may change: the run continues where it stopped, and
  // equals a run that never stopped.
  const int stop2 = stop_step + 60;
  const auto resumed = io::to_json(simulation::run_coupled_case(
      io::CaseFile::from_string(
          with_stop(stop2,
                    mini_text({{"log_interval = 2000", "log_interval = 100"},
                               {"max_time = 6.0", "max_time = 9.0"},
                               {"porosity_tolerance = 2.0e-3", "porosity_tolerance = 3.0e-3"},
                               {"porosity_heights = [0.2]", "porosity_heights = [0.1, 0.3]"},
                               {"name = \"mini-fhr-coupled\"", "name = \"renamed\""}})),
          mini_case),
      options(base_ / "allowed"), (base_ / "ck").string()));
  EXPECT_EQ(resumed["status"], "interrupted");
  EXPECT_EQ(resumed["dem_steps"].get<int>(), stop2);
  simulation::run_coupled_case(
      io::CaseFile::from_string(with_stop(stop2, slurp(mini_case)), mini_case),
      options(base_ / "straight"), "");
  EXPECT_EQ(slurp(base_ / "allowed" / "checkpoint.dem"),
            slurp(base_ / "straight" / "checkpoint.dem"));
  EXPECT_EQ(slurp(base_ / "allowed" / "checkpoint.coupling"),
            slurp(base_ / "straight" / "checkpoint.coupling"));
}

TEST(CheckpointFingerprint, ListsThePhysicsAndLeavesOutputAndStopSettings) {
  io::CaseFile file(mini_case);
  const auto f =
      simulation::physics_fingerprint(io::read_dem_case(file), io::read_fluid_settings(file.root()),
                                      io::read_coupling_config(file.root()));
  for (const char* key :
       {"dem.time_step", "pebbles.count", "pebbles.radius", "pebbles.density",
        "pebbles.youngs_modulus", "pebbles.poisson_ratio", "dem.contact.restitution",
        "dem.contact.friction", "dem.contact.damping", "dem.gravity", "geometry.wall_profile",
        "dem.insertion.seed", "coupling.exchange_interval", "coupling.mode",
        "properties.coolant.density", "fluid.mass_flow_rate", "power.total", "fluid.grid.dr"})
    EXPECT_TRUE(f.contains(key)) << key;
  for (const auto& [key, value] : f.items()) {
    EXPECT_EQ(key.find("output."), std::string::npos) << key;
    EXPECT_EQ(key.find("settle"), std::string::npos) << key;
    EXPECT_NE(key, "coupling.stop_at_step");
    EXPECT_NE(key, "coupling.checkpoint_interval");
  }
  EXPECT_EQ(simulation::fingerprint_differences(f, f), "");
  auto g = f;
  g["dem.time_step"] = 2.5e-5;
  EXPECT_EQ(simulation::fingerprint_differences(f, g),
            "dem.time_step: checkpoint 5e-05, case 2.5e-05");
}

// A per-region drag law is physics: a restart with another one is refused; a case without
// [fluid.drag_regions] keeps the fingerprint it had before the key existed.
TEST(CheckpointFingerprint, ListsThePerRegionDragLawsACaseNames) {
  io::CaseFile file(mini_case);
  const io::DemCase dem = io::read_dem_case(file);
  const io::CouplingConfig cc = io::read_coupling_config(file.root());
  fluid::FluidSettings fl = io::read_fluid_settings(file.root());
  const auto plain = simulation::physics_fingerprint(dem, fl, cc);
  for (const auto& [key, value] : plain.items())
    EXPECT_EQ(key.find("drag_regions"), std::string::npos) << key;
  fl.flow.drag_regions.chute = fluid::DragLaw::kta;
  const auto with_chute = simulation::physics_fingerprint(dem, fl, cc);
  EXPECT_EQ(simulation::fingerprint_differences(with_chute, plain),
            "fluid.drag_regions.chute: checkpoint \"kta\", case (absent)");
}

TEST(CheckpointFormat, Crc32IsZlibs) {
  EXPECT_EQ(crc32("123456789"), 0xCBF43926U);  // the standard check value
  EXPECT_EQ(crc32(""), 0U);
}

// The kinds' settings are physics: every kind's fraction, radius, density, material and
// coefficients, the draw's seed and (coupled) each kind's fuel zones and power share; a case
// without kinds has none of these keys (its fingerprint as before).
TEST(CheckpointFingerprint, EveryKindSettingIsPhysics) {
  const std::string base = slurp(mini_case);
  const auto fingerprint = [&](const std::string& kinds, const std::string& pebbles = "",
                               const std::string& contact = "") {
    std::string text = base;
    const std::string anchor = "poisson_ratio = 0.3\n", table = "[dem.contact]\n";
    text.replace(text.find(anchor), anchor.size(), anchor + pebbles);
    text.replace(text.find(table), table.size(), table + contact);
    const io::CoupledCase k = io::read_coupled_case(io::CaseFile::from_string(text + kinds, "k"));
    auto f = simulation::physics_fingerprint(k.dem, k.fluid, k.coupling);
    simulation::add_fuel_kinds(f, k.fuel.settings);
    return f;
  };
  const nlohmann::json no_kinds = fingerprint("");
  for (const auto& [key, value] : no_kinds.items())
    EXPECT_EQ(key.find("kind"), std::string::npos) << key;
  const auto kinds = [](const std::string& one, const std::string& two, double f1 = 0.8) {
    return fmt::format(
        "\n[pebbles.kind1]\nname = \"fuel\"\nfraction = {}\n{}[pebbles.kind2]\nname = "
        "\"graphite\"\nfraction = {}\nfuel_radius = 0.0\n{}",
        f1, one, 1.0 - f1, two);
  };
  const auto f = fingerprint(kinds("", ""));
  EXPECT_NEAR(f["pebbles.kind1.fuel_radius"].get<double>(), 0.025, 1e-15);
  const std::vector<std::pair<nlohmann::json, std::string>> edits{
      {fingerprint(kinds("", ""), "kind_seed = 2\n"), "pebbles.kind_seed"},
      {fingerprint(kinds("", "", 0.7)), "pebbles.kind2.fraction"},
      {fingerprint(kinds("density = 1800.0\n", "")), "pebbles.kind1.density"},
      {fingerprint(kinds("", "youngs_modulus = 0.5e9\n")), "pebbles.kind2.youngs_modulus"},
      {fingerprint(kinds("", "friction = 0.3\n")), "pebbles.kind2.friction"},
      {fingerprint(kinds("fuel_radius = 0.02\n", "")), "pebbles.kind1.fuel_radius"},
      {fingerprint(kinds("core_radius = 0.01\n", "")), "pebbles.kind1.core_radius"},
      {fingerprint(kinds("power_share = 2.0\n", "")), "pebbles.kind1.power_share"},
      {fingerprint(kinds("", ""), "", "kind_pair_rule = \"minimum\"\n"),
       "dem.contact.kind_pair_rule"},
      {fingerprint(kinds("", ""), "", "restitution_pairs = [[\"fuel\", \"graphite\", 0.7]]\n"),
       "dem.contact.restitution_pairs"},
      {fingerprint(kinds("", ""), "", "friction_pairs = [[\"graphite\", \"fuel\", 0.3]]\n"),
       "dem.contact.friction_pairs"},
  };
  for (const auto& [g, key] : edits) {
    const std::string d = simulation::fingerprint_differences(f, g);
    EXPECT_NE(d.find(key + ": checkpoint"), std::string::npos) << key << ": " << d;
  }
  // Kinds mixed by count (480 pebbles): other counts, or fractions instead, are another case.
  const auto counts = [](int fuel) {
    return fmt::format(
        "\n[pebbles.kind1]\nname = \"fuel\"\ncount = {}\n[pebbles.kind2]\nname = "
        "\"graphite\"\ncount = {}\nfuel_radius = 0.0\n",
        fuel, 480 - fuel);
  };
  const auto by_count = fingerprint(counts(384));
  EXPECT_EQ(by_count["pebbles.kind2.count"].get<int>(), 96);
  EXPECT_FALSE(by_count.contains("pebbles.kind2.fraction"));
  EXPECT_FALSE(f.contains("pebbles.kind2.count"));  // fraction mixes: no count entries
  for (const auto& [g, key] : std::vector<std::pair<nlohmann::json, std::string>>{
           {fingerprint(counts(380)), "pebbles.kind1.count"}, {f, "pebbles.kind2.count"}}) {
    const std::string d = simulation::fingerprint_differences(by_count, g);
    EXPECT_NE(d.find(key + ": checkpoint"), std::string::npos) << key << ": " << d;
  }
}
