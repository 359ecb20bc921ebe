// The output-folder policy (io/output_folder.hpp, docs/reliability.md): nothing is deleted that
// pebsim did not write, whatever the subcommand, the path spelling or the failure.
#include "io/output_folder.hpp"

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>

#include "../support/run_command.hpp"
#include "core/error.hpp"

namespace fs = std::filesystem;
using pebsim::Error;
using pebsim::io::OutputFolder;

namespace {

fs::path scratch(const std::string& name) {
  const fs::path p =
      fs::temp_directory_path() / ("pebsim-output-folder-" + std::to_string(::getpid())) / name;
  fs::remove_all(p);
  fs::create_directories(p);
  return p;
}

void write(const fs::path& p, const std::string& text) {
  fs::create_directories(p.parent_path());
  std::ofstream(p) << text;
}

std::string read(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

using Result = pebsim::testing::CommandResult;

/// Runs the pebsim binary in `cwd` with `args`.
Result run_pebsim(const fs::path& cwd, const std::string& args) {
  return pebsim::testing::run_command("cd '" + cwd.string() + "' && " + std::string(PEBSIM_BINARY) +
                                      " " + args);
}

/// The user's files: one beside the output folder, one inside it, one in a subfolder of it, and
/// one in figures/ (pebsim's own subfolder).
void plant_user_files(const fs::path& out) {
  write(out.parent_path() / "beside.txt", "mine");
  write(out / "notes.txt", "mine");
  write(out / "my-data" / "run.log", "mine");
  write(out / "figures" / "my-sketch.png", "mine");
}

void expect_user_files(const fs::path& out, const std::string& context) {
  for (const fs::path& p : {out.parent_path() / "beside.txt", out / "notes.txt",
                            out / "my-data" / "run.log", out / "figures" / "my-sketch.png"}) {
    EXPECT_TRUE(fs::exists(p)) << context << ": " << p << " was deleted";
    if (fs::exists(p)) {
      EXPECT_EQ(read(p), "mine") << context << ": " << p;
    }
  }
}

const std::string src = PEBSIM_SOURCE_DIR;
const std::string dem_case = src + "/cases/mini/default.toml";
const std::string flow_case = src + "/cases/mini/fhr-flow-case1.toml";

}  // namespace

TEST(OutputFolder, NewFolderIsCreatedWithItsManifest) {
  const fs::path out = scratch("new") / "a" / "b";
  {
    OutputFolder f(out.string());
    f.clear_previous();
    write(f.file("summary.json"), "{}");
    f.subfolder("figures");
  }
  EXPECT_TRUE(fs::is_directory(out / "figures"));
  const std::string m = read(out / OutputFolder::manifest_name);
  EXPECT_NE(m.find("summary.json\n"), std::string::npos) << m;
  EXPECT_NE(m.find("figures/\n"), std::string::npos) << m;
}

TEST(OutputFolder, RefusesAFileAndAForeignFolder) {
  const fs::path dir = scratch("foreign");
  write(dir / "file", "x");
  EXPECT_THROW(OutputFolder((dir / "file").string()), Error);
  write(dir / "home" / "thesis.tex", "x");
  try {
    OutputFolder f((dir / "home").string());
    FAIL() << "a foreign folder was accepted";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("is not a pebsim result"), std::string::npos) << e.what();
  }
  // A summary.json that is not pebsim's does not make a folder pebsim's.
  write(dir / "other" / "summary.json", "{\"mine\": 1}");
  EXPECT_THROW(OutputFolder((dir / "other").string()), Error);
  EXPECT_EQ(read(dir / "home" / "thesis.tex"), "x");
}

TEST(OutputFolder, RemovesOnlyWhatItsManifestLists) {
  const fs::path out = scratch("only-listed") / "out";
  {
    OutputFolder f(out.string());
    f.clear_previous();
    write(f.file("summary.json"), "{}");
    write(f.file("pebbles_000000.vtp"), "x");
    write(f.file("checkpoint.dem"), "x");
    f.subfolder("figures");
    write(out / "figures" / "ours.png", "x");
    f.adopt_new_files("figures", {});
  }
  write(out / "pebbles_000000.vtp.tmp", "x");  // a temporary left by an atomic write
  plant_user_files(out);
  {
    OutputFolder f(out.string());
    f.clear_previous({"checkpoint.dem"});
  }
  EXPECT_FALSE(fs::exists(out / "summary.json"));
  EXPECT_FALSE(fs::exists(out / "pebbles_000000.vtp"));
  EXPECT_FALSE(fs::exists(out / "figures" / "ours.png"));
  EXPECT_FALSE(fs::exists(out / "pebbles_000000.vtp.tmp"));
  EXPECT_TRUE(fs::exists(out / "checkpoint.dem"));  // kept, and listed again
  EXPECT_NE(read(out / OutputFolder::manifest_name).find("checkpoint.dem\n"), std::string::npos);
  expect_user_files(out, "clear_previous");
}

TEST(OutputFolder, ListedFigureFolderGoesOnlyWhenEmpty) {
  const fs::path out = scratch("figures-empty") / "out";
  {
    OutputFolder f(out.string());
    f.clear_previous();
    f.subfolder("figures");
    write(out / "figures" / "a.png", "x");
    f.adopt_new_files("figures", {});
  }
  {
    OutputFolder f(out.string());
    f.clear_previous();
  }
  EXPECT_FALSE(fs::exists(out / "figures"));
}

TEST(OutputFolder, AHostileManifestCannotReachOutside) {
  const fs::path dir = scratch("hostile-manifest");
  const fs::path out = dir / "out";
  write(dir / "precious.txt", "mine");
  write(dir / "elsewhere" / "x.png", "mine");
  fs::create_directories(out);
  fs::create_directory_symlink(dir / "elsewhere", out / "figures");
  write(out / OutputFolder::manifest_name,
        "../precious.txt\n" + (dir / "precious.txt").string() + "\nfigures/x.png\n./x\n");
  {
    OutputFolder f(out.string());
    f.clear_previous();
  }
  EXPECT_EQ(read(dir / "precious.txt"), "mine");
  EXPECT_EQ(read(dir / "elsewhere" / "x.png"), "mine");
}

TEST(OutputFolder, TrailingSlashAndDotNameTheSameFolder) {
  const fs::path out = scratch("slash") / "x";
  {
    OutputFolder f(out.string() + "/");
    EXPECT_EQ(f.path(), out);
    f.clear_previous();
    write(f.file("summary.json"), "{}");
  }
  {
    OutputFolder f(out.string() + "//./");
    EXPECT_EQ(f.path(), out);
  }
}

TEST(OutputFolder, ASecondRunIntoTheSameFolderIsRefused) {
  const fs::path out = scratch("lock") / "out";
  OutputFolder first(out.string());
  try {
    OutputFolder second(out.string());
    FAIL() << "two runs took the same folder";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("another pebsim run"), std::string::npos) << e.what();
  }
}

TEST(OutputFolder, AKilledRunsFolderIsRecognisedAsItsOwn) {
  const fs::path out = scratch("killed") / "out";
  const pid_t child = fork();
  if (child == 0) {
    OutputFolder f(out.string());
    f.clear_previous();
    write(f.file("pebbles_000000.vtp"), "x");
    ::raise(SIGKILL);  // dies holding the lock, before any summary.json
  }
  int status = 0;
  waitpid(child, &status, 0);
  ASSERT_TRUE(WIFSIGNALED(status));
  OutputFolder again(out.string());  // the lock died with the process; the folder is pebsim's
  again.clear_previous();
  EXPECT_FALSE(fs::exists(out / "pebbles_000000.vtp"));
}

TEST(OutputFolder, OlderResultsWithoutManifestAreRecognisedByTheirNames) {
  const fs::path out = scratch("legacy") / "out";
  write(out / "summary.json", "{\"simulated_time_s\": 1.0, \"wall_time_s\": 2.0}");
  write(out / "pebbles_000003.vtp", "x");
  write(out / "figures" / "porosity_radial.png", "x");
  plant_user_files(out);
  {
    OutputFolder f(out.string());
    f.clear_previous();
  }
  EXPECT_FALSE(fs::exists(out / "summary.json"));
  EXPECT_FALSE(fs::exists(out / "pebbles_000003.vtp"));
  EXPECT_FALSE(fs::exists(out / "figures" / "porosity_radial.png"));
  expect_user_files(out, "legacy");
}

// The rule as a test: a user file beside and inside the output folder survives every
// subcommand and every failure.
TEST(OutputFolderRule, UserFilesSurviveEverySubcommandAndFailure) {
  const fs::path dir = scratch("rule");
  write(dir / "diverge.toml",
        "[fluid]\nmass_flow_rate = 198.5\n[fluid.solver]\nmax_iterations = 1\ntolerance = 1e-15\n"
        "[output]\nfigures = false\n");
  write(dir / "bad.toml", "[pebbles]\ncount = -3\n");
  struct Attempt {
    const char* what;
    std::string args;
    int exit_code;
  };
  const Attempt attempts[] = {
      {"flow", "flow '" + flow_case + "' -o out", 0},
      {"flow again", "flow '" + flow_case + "' -o out", 0},
      {"flow, trailing slash", "flow '" + flow_case + "' -o out/", 0},
      {"run (DEM)", "run '" + dem_case + "' -q -o out", 0},
      {"check", "check '" + dem_case + "'", 0},
      {"flow that fails to converge", "flow diverge.toml -o out", 2},
      {"run with a bad case", "run bad.toml -q -o out", 2},
      {"flow with a bad case", "flow bad.toml -o out", 2},
  };
  plant_user_files(dir / "out");
  write(dir / "out" / OutputFolder::manifest_name, "");  // make it a pebsim folder to begin with
  for (const Attempt& a : attempts) {
    const Result r = run_pebsim(dir, a.args);
    EXPECT_EQ(r.exit_code, a.exit_code) << a.what << ": " << r.output;
    expect_user_files(dir / "out", a.what);
    EXPECT_TRUE(fs::exists(dir / "diverge.toml")) << a.what;
  }
  // A failure is recorded, not hidden: summary.json says so.
  EXPECT_NE(read(dir / "out" / "summary.json").find("\"failed\""), std::string::npos);
}

// The critical data-loss row: `--output .` in a folder holding a summary.json deleted every file
// of the working folder.
TEST(OutputFolderRule, OutputDotKeepsTheWorkingFolder) {
  const fs::path dir = scratch("dot");
  write(dir / "summary.json", "{\"simulated_time_s\": 0.0, \"wall_time_s\": 0.1}");
  write(dir / "thesis.tex", "mine");
  write(dir / "data" / "a.csv", "mine");
  const Result r = run_pebsim(dir, "flow '" + flow_case + "' --output .");
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_EQ(read(dir / "thesis.tex"), "mine");
  EXPECT_EQ(read(dir / "data" / "a.csv"), "mine");
  EXPECT_TRUE(fs::exists(dir / "fields.csv"));
  EXPECT_NE(read(dir / "summary.json").find("outlet_mixed_temperature_k"), std::string::npos);
  // Without a pebsim result there, `.` is refused and nothing is written.
  const fs::path home = scratch("dot-foreign");
  write(home / "thesis.tex", "mine");
  const Result refused = run_pebsim(home, "flow '" + flow_case + "' --output .");
  EXPECT_EQ(refused.exit_code, 2) << refused.output;
  EXPECT_NE(refused.output.find("is not a pebsim result"), std::string::npos) << refused.output;
  EXPECT_FALSE(fs::exists(home / "fields.csv"));
  EXPECT_FALSE(fs::exists(home / OutputFolder::manifest_name));
}

// The trailing-slash row: `--output out/x/` failed with "cannot rename" and deleted the result.
TEST(OutputFolderRule, TrailingSlashWorksAndKeepsNothingStale) {
  const fs::path dir = scratch("trailing");
  Result r = run_pebsim(dir, "flow '" + flow_case + "' --output out/x/");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  r = run_pebsim(dir, "flow '" + flow_case + "' --output out/x/");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_TRUE(fs::exists(dir / "out" / "x" / "summary.json"));
  int entries = 0;
  for (const auto& e : fs::directory_iterator(dir / "out")) entries += e.path().filename() != "x";
  EXPECT_EQ(entries, 0) << "temporary folders left beside the result";
}

// The concurrent-runs row: two runs started into one --output both exited 0 and mixed their files.
TEST(OutputFolderRule, ASecondRunIntoAFolderInUseIsRefused) {
  const fs::path dir = scratch("concurrent");
  const std::string coupled = src + "/cases/mini/fhr-coupled.toml";
  // The first run in the background (its pid on stdout); it holds the folder for seconds.
  std::FILE* pipe = popen(("cd '" + dir.string() + "' && { " + std::string(PEBSIM_BINARY) +
                           " run '" + coupled + "' -q -t 1 -o out > first.log 2>&1 & echo $!; }")
                              .c_str(),
                          "r");
  ASSERT_NE(pipe, nullptr);
  long pid = 0;
  ASSERT_EQ(std::fscanf(pipe, "%ld", &pid), 1);
  pclose(pipe);
  for (int k = 0; k < 500 && !fs::exists(dir / "out" / "dem_log.csv"); ++k)
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  const Result second = run_pebsim(dir, "run '" + coupled + "' -q -t 1 -o out");
  ::kill(static_cast<pid_t>(pid), SIGTERM);
  for (int k = 0; k < 1000 && ::kill(static_cast<pid_t>(pid), 0) == 0; ++k)
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  EXPECT_EQ(second.exit_code, 2) << second.output;
  EXPECT_NE(second.output.find("another pebsim run is writing into"), std::string::npos)
      << second.output;
}
