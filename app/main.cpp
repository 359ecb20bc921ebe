// pebsim: pebble-bed reactor cores by DEM (and, coupled, porous-media coolant flow and heat).
//
//   pebsim run   cases/default.toml --output results/default --threads 2
//   pebsim check cases/fhr-bed.toml
//   pebsim flow  cases/fhr-flow-case1.toml
//
// main() reads like the run itself: 1. parse the command line, 2. read and validate the case,
// 3. run it, 4. say where the results are. Every user error ends here as one clear message and
// a non-zero exit code.
#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>
#include <cmath>
#include <filesystem>

#include "core/error.hpp"
#include "core/stop.hpp"
#include "io/case_file.hpp"
#include "io/dem_case.hpp"
#include "simulation/coupled_run.hpp"
#include "simulation/dem_run.hpp"
#include "simulation/flow_run.hpp"
#include "simulation/plots.hpp"

namespace {

std::string default_output(const std::string& case_path) {
  return "results/" + std::filesystem::path(case_path).stem().string();
}

/// Signals: a stop inside a phase (pebsim::Interrupted) leaves only summary.json; say so. True
/// when the summary is such a one (then the caller exits with 130).
bool report_interrupted_phase(const nlohmann::json& summary, const std::string& dir) {
  if (!summary.contains("interrupted_in_phase")) return false;
  fmt::print("\ninterrupted in phase {} after {} DEM steps; summary in {}/summary.json\n",
             summary["interrupted_in_phase"].get<std::string>(), summary.value("dem_steps", 0L),
             dir);
  return true;
}

}  // namespace

int main(int argc, char** argv) {
  // 1. Command line.
  CLI::App app{
      "pebsim: pebble-bed reactor core simulator (DEM pebbles, porous-media coolant, heat)"};
  app.set_version_flag("--version", std::string("pebsim ") + PEBSIM_VERSION);
  app.require_subcommand(1);

  std::string case_path, output;
  int threads = 0;
  bool quiet = false;
  CLI::App* run = app.add_subcommand(
      "run", "Run a case: fill and settle the bed (coupled to the coolant when it has [coupling])");
  run->add_option("case", case_path, "Case file (TOML)")->required();
  run->add_option("-o,--output", output, "Output folder (default: results/<case name>)");
  run->add_option("-t,--threads", threads, "OpenMP threads (default: all cores)")
      ->check(CLI::Range(1, 1024));
  run->add_flag("-q,--quiet", quiet, "No progress line");
  std::string restart;
  run->add_option(
         "--restart", restart,
         "Resume a coupled run from the checkpoint in this folder (an earlier output folder)")
      ->check(CLI::ExistingDirectory);

  CLI::App* check =
      app.add_subcommand("check", "Validate a case; print the resolved configuration");
  check->add_option("case", case_path, "Case file (TOML)")->required();

  std::string flow_output;
  CLI::App* flow =
      app.add_subcommand("flow", "Coolant flow and heat on a prescribed porosity field (no DEM)");
  flow->add_option("case", case_path, "Case file (TOML)")->required();
  flow->add_option("-o,--output", flow_output, "Output folder (default: results/<case name>)");
  flow->add_option("-t,--threads", threads, "OpenMP threads (default: all cores)")
      ->check(CLI::Range(1, 1024));

  CLI11_PARSE(app, argc, argv);
  spdlog::set_pattern("[%l] %v");

  try {
    if (flow->parsed()) {
      pebsim::install_stop_handler();  // SIGINT/SIGTERM: status "interrupted", exit 130
      return pebsim::simulation::run_flow_case(case_path, flow_output, threads);
    }
    // 2. Read and validate the case before anything is written.
    pebsim::io::CaseFile file(case_path);
    pebsim::simulation::RunOptions options;
    options.output_dir = output.empty() ? default_output(case_path) : output;
    options.threads = threads;
    options.progress = !quiet;
    options.source_dir = pebsim::simulation::find_source_dir("", argv[0]);
    if (pebsim::simulation::is_coupled_case(file)) {
      if (check->parsed()) {
        fmt::print("# {}: valid\n{}", case_path, pebsim::simulation::check_coupled_case(file));
        return 0;
      }
      // 3a. A coupled DEM-CFD-thermal run (it validates the whole case before writing).
      pebsim::simulation::install_stop_handler();
      const auto summary = pebsim::simulation::run_coupled_case(file, options, restart);
      if (report_interrupted_phase(summary, options.output_dir)) return 130;
      fmt::print(
          "\n{} pebbles, {} DEM steps, {:.3f} s simulated in {:.1f} s wall; outlet {:.2f} K, "
          "max T_s {:.2f} K, pressure drop {:.0f} Pa\n",
          summary["pebbles"].get<long>(), summary["dem_steps"].get<long>(),
          summary["simulated_time_s"].get<double>(), summary["wall_time_s"].get<double>(),
          summary.value("outlet_mixed_temperature_k", NAN),  // absent when stopped before
          summary.value("max_solid_temperature_k", NAN),     // the first exchange
          summary.value("pressure_drop_pa", NAN));
      fmt::print("results in {}/ (summary.json, fields.csv, pebbles.csv, *.pvd, figures/)\n",
                 options.output_dir);
      return summary["status"] == "interrupted" ? 130 : 0;
    }
    if (!restart.empty())
      throw pebsim::Error("--restart resumes coupled runs (cases with a [coupling] table) only");
    pebsim::io::DemCase c = pebsim::io::read_dem_case(file);
    file.reject_unknown_keys();
    if (check->parsed()) {
      fmt::print("# {}: valid\n{}", case_path, pebsim::io::resolved_toml(c));
      return 0;
    }
    // 3. Run.
    pebsim::simulation::install_stop_handler();
    const auto summary = pebsim::simulation::run_dem_case(c, options);
    if (report_interrupted_phase(summary, options.output_dir)) return 130;
    // 4. Where the results are.
    fmt::print(
        "\n{} pebbles, {} steps, {:.3f} s simulated in {:.1f} s wall ({:.3g} particle-steps/s)\n",
        summary["pebbles"].get<long>(), summary["dem_steps"].get<long>(),
        summary["simulated_time_s"].get<double>(), summary["wall_time_s"].get<double>(),
        summary["particle_steps_per_second"].get<double>());
    fmt::print("bulk packing fraction {:.4f}, max overlap / radius {:.4f}\n",
               summary["bulk_packing_fraction"].get<double>(),
               summary["max_overlap_over_radius"].get<double>());
    fmt::print("results in {}/ (summary.json, pebbles.csv, pebbles.pvd, dem_log.csv, figures/)\n",
               options.output_dir);
    return summary["status"] == "interrupted" ? 130 : 0;
  } catch (const pebsim::Interrupted&) {
    fmt::print(stderr, "pebsim: interrupted\n");
    return 130;
  } catch (const pebsim::Error& e) {
    fmt::print(stderr, "pebsim: error: {}\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    fmt::print(stderr, "pebsim: internal error: {}\n", e.what());
    return 3;
  }
}
