#include "simulation/flow_run.hpp"

#include <fmt/format.h>
#include <unistd.h>

#include <Eigen/Core>
#include <cstdlib>
#include <filesystem>
#include <fstream>

#include "core/error.hpp"
#include "core/stop.hpp"
#include "core/timer.hpp"
#include "fluid/flow_solver.hpp"
#include "fluid/porosity.hpp"
#include "io/case_file.hpp"
#include "io/field_writers.hpp"
#include "io/flow_config.hpp"
#include "io/pebble_writers.hpp"
#include "io/pvd_series.hpp"
#include "simulation/plots.hpp"

namespace pebsim::simulation {

namespace fs = std::filesystem;

namespace {

std::vector<double> initial_porosity(const io::FlowCase& c, const fluid::Grid& grid) {
  switch (c.porosity.model) {
    case io::PorosityInput::Model::uniform:
      return fluid::uniform_porosity(grid, c.porosity.value);
    case io::PorosityInput::Model::csv:
      return fluid::porosity_from_samples(grid, c.porosity.samples);
    case io::PorosityInput::Model::de_klerk:
      break;
  }
  return fluid::de_klerk_porosity(grid, {c.porosity.bulk_porosity}, c.settings.pebble.diameter);
}

/// Writes every output of the run into `dir`.
void write_outputs(const fs::path& dir, const io::FlowCase& c, const fluid::FlowSolver& solver,
                   const fluid::SolveReport& report, double simulated_time, double wall_time,
                   io::PvdSeries* series, int frame) {
  const auto& g = solver.grid();
  const auto& f = solver.fields();
  io::write_fields_csv((dir / "fields.csv").string(), g, f);
  io::write_velocity_radial_csv((dir / "velocity_radial.csv").string(), g, f,
                                c.output.profile_heights);
  if (series) {
    const std::string name = fmt::format("fields_{:06d}.vtr", frame);
    io::write_fields_vtr((dir / name).string(), g, f);
    series->add(simulated_time, name);
  }
  nlohmann::json j;
  j["pebbles"] = 0;
  j["dem_steps"] = 0;
  j["simulated_time_s"] = simulated_time;
  j["wall_time_s"] = wall_time;
  j["particle_steps_per_second"] = 0.0;
  j["bulk_packing_fraction"] = io::bulk_packing_fraction(g, f);
  j["max_overlap_over_radius"] = 0.0;
  j.update(io::coolant_summary_json(solver.summary(), g, report));
  std::ofstream os(dir / "summary.json");
  if (!os) fail("cannot write '{}'", (dir / "summary.json").string());
  os << j.dump(2) << '\n';
}

int solve_and_write(const std::string& case_path, const std::string& output_dir, int threads,
                    fs::path& out_dir) {
  Timer timer;
  // 1. Read and validate the whole case before anything is written.
  io::CaseFile file(case_path);
  const io::FlowCase c = io::read_flow_case(file.root());
  file.reject_unknown_keys();
  if (threads > 0) Eigen::setNbThreads(threads);
  const fs::path out =
      output_dir.empty() ? fs::path("results") / fs::path(case_path).stem() : fs::path(output_dir);
  if (fs::exists(out) &&
      (!fs::is_directory(out) || (!fs::is_empty(out) && !fs::exists(out / "summary.json"))))
    fail("output folder '{}' exists and is not a pebsim result; choose another --output",
         out.string());
  out_dir = out;  // Signals: where run_flow_case writes an interrupted summary

  // 2. Build the grid and solver, set the porosity.
  fluid::FlowSolver solver(fluid::Grid(c.cavity, c.grid), c.settings);
  solver.set_porosity(initial_porosity(c, solver.grid()));

  // 3. Write into a temporary folder; rename at the end so a failure leaves nothing partial.
  const fs::path tmp =
      out.parent_path() / fmt::format(".{}.tmp-{}", out.filename().string(), getpid());
  if (!out.parent_path().empty()) fs::create_directories(out.parent_path());
  fs::remove_all(tmp);
  fs::create_directories(tmp / "figures");
  try {
    std::unique_ptr<io::PvdSeries> series;
    if (c.output.vtk) series = std::make_unique<io::PvdSeries>((tmp / "fields.pvd").string());
    fluid::SolveReport report;
    double time = 0.0;
    int frame = 0;
    if (!c.control.transient) {
      report = solver.solve_steady();
    } else {
      for (int n = 1; n <= c.control.steps; ++n) {
        report = solver.step(c.control.time_step);
        time += c.control.time_step;
        if (series && c.control.write_every > 0 && n % c.control.write_every == 0 &&
            n < c.control.steps) {
          const std::string name = fmt::format("fields_{:06d}.vtr", frame++);
          io::write_fields_vtr((tmp / name).string(), solver.grid(), solver.fields());
          series->add(time, name);
        }
      }
    }
    write_outputs(tmp, c, solver, report, time, timer.seconds(), series.get(), frame);
    if (c.output.figures)
      draw_figures(find_source_dir("", "/proc/self/exe"), tmp.string(), "plot_flow.py");
    const auto s = solver.summary();
    fs::remove_all(out);
    fs::rename(tmp, out);
    fmt::print(
        "pebsim flow: {} x {} cells (dr = {:.4f} m, dz = {:.4f} m), {} flow + {} energy "
        "iterations, {:.2f} s\n",
        solver.grid().nr(), solver.grid().nz(), solver.grid().dr(), solver.grid().dz(),
        report.flow_iterations, report.energy_iterations, timer.seconds());
    fmt::print(
        "  pressure drop {:.1f} Pa (frictional {:.1f} Pa), outlet {:.2f} K, max T_s {:.2f} K, "
        "energy balance error {:.2e}\n  results in {}\n",
        s.pressure_drop_pa, s.frictional_pressure_drop_pa, s.outlet_mixed_temperature_k,
        s.max_solid_temperature_k, s.energy_balance_relative_error, out.string());
  } catch (...) {
    std::error_code ec;
    fs::remove_all(tmp, ec);
    throw;
  }
  return 0;
}

// --- Signals (docs/reliability.md) --------------------------------------------------------------

/// A stop inside the solve (pebsim::Interrupted) leaves `out` holding only summary.json with
/// status "interrupted" (the fields are mid-iteration; the temporary folder is already removed).
void write_interrupted_summary(const fs::path& out, const std::string& case_path, double seconds) {
  nlohmann::json j;
  j["case_file"] = case_path;
  j["status"] = "interrupted";
  j["interrupted_in_phase"] = "solve";
  j["wall_time_s"] = seconds;
  const fs::path tmp =
      out.parent_path() / fmt::format(".{}.interrupted-{}", out.filename().string(), getpid());
  fs::remove_all(tmp);
  fs::create_directories(tmp);
  io::write_json((tmp / "summary.json").string(), j);
  fs::remove_all(out);
  fs::rename(tmp, out);
}

}  // namespace

int run_flow_case(const std::string& case_path, const std::string& output_dir, int threads) {
  Timer timer;
  fs::path out;
  try {
    return solve_and_write(case_path, output_dir, threads, out);
  } catch (const Interrupted&) {
    if (out.empty()) throw;  // stopped before the case was read: nothing to write
    write_interrupted_summary(out, case_path, timer.seconds());
    fmt::print("pebsim flow: interrupted; summary in {}/summary.json\n", out.string());
    return 130;
  }
}

}  // namespace pebsim::simulation
