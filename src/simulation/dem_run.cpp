#include "simulation/dem_run.hpp"

#include <fmt/format.h>
#include <omp.h>
#include <spdlog/spdlog.h>

#include <cstdlib>

#include "core/error.hpp"
#include "core/progress.hpp"
#include "core/stop.hpp"
#include "core/timer.hpp"
#include "io/pebble_writers.hpp"
#include "simulation/dem_outputs.hpp"
#include "simulation/dem_stages.hpp"
#include "simulation/plots.hpp"
#include "simulation/user_message.hpp"

namespace pebsim::simulation {

namespace {

/// Says whether and when the bed settled (a warning when it did not).
void report_settling(const dem::DemSystem& sys, const io::SettleConfig& settle,
                     std::int64_t settled_step) {
  if (settled_step < 0 && !stop_requested()) {
    const double ke = sys.energy().kinetic() /
                      static_cast<double>(std::max<std::size_t>(1, sys.particles().size()));
    if (sys.steps() < settle.check_interval)
      spdlog::warn(
          "dem.settle.max_time = {} s ended the run after {} steps, before the first settle "
          "check (dem.settle.check_interval = {} steps); kinetic energy per pebble {:.3g} J "
          "(threshold {:.3g} J); results are of a bed not checked for settling",
          settle.max_time, sys.steps(), settle.check_interval, ke,
          settle.kinetic_energy_per_pebble);
    else
      spdlog::warn(
          "the bed did not settle within dem.settle.max_time = {} s: at the last check the "
          "kinetic energy per pebble was still >= {:.3g} J (now {:.3g} J); results are of an "
          "unsettled bed",
          settle.max_time, settle.kinetic_energy_per_pebble, ke);
  } else if (settled_step >= 0)
    spdlog::info("settled at t = {:.3f} s (step {})", sys.time(), settled_step);
}

/// The timed dense phase on the settled bed (the benchmark of SPEC section 7).
io::DensePhaseSummary timed_dense_phase(dem::DemSystem& sys, std::int64_t steps, int threads) {
  Timer t;
  StepHooks runs;  // runs of up to progress_interval steps: a stop is seen within them
  runs.steps_until = [](const dem::DemSystem&, std::int64_t limit) {
    return std::min(limit, progress_interval);
  };
  const std::int64_t first = sys.steps();
  advance(sys, steps, runs);
  io::DensePhaseSummary d;
  d.steps = sys.steps() - first;  // fewer when a stop came
  d.wall_time_s = t.seconds();
  d.particle_steps_per_second =
      static_cast<double>(sys.particles().size()) * static_cast<double>(d.steps) / d.wall_time_s;
  spdlog::info("dense phase: {} steps in {:.2f} s = {:.3g} particle-steps/s on {} threads", d.steps,
               d.wall_time_s, d.particle_steps_per_second, threads);
  return d;
}

/// The clock and the bed of `summary` as they stand now.
void summarize_bed(io::RunSummary& summary, const dem::DemSystem& sys, const io::DemCase& c,
                   const Timer& wall) {
  summary.simulated_time_s = sys.time();
  summary.wall_time_s = wall.seconds();
  summary.bed = io::bed_summary(sys, c.cavity, io::largest_pebble_radius(c), summary.wall_time_s,
                                c.kind_names);
}

/// The summary of a run that ends inside a stage (interrupted or failed): its status is set by
/// the caller; the bed is summarised as it stands.
void write_early_summary(io::RunSummary& summary, const dem::DemSystem& sys, const io::DemCase& c,
                         const Timer& wall, io::OutputFolder& folder) {
  summarize_bed(summary, sys, c, wall);
  io::write_summary(folder.file("summary.json"), summary);
}

/// Between the stages' runs of steps: the log and VTK frames when due, progress every 100 steps.
StepHooks output_hooks(DemOutputs& out, Progress& progress, bool show_progress) {
  StepHooks hooks;
  hooks.steps_until = [&out](const dem::DemSystem& s, std::int64_t limit) {
    return out.steps_until_due(s,
                               std::min(limit, progress_interval - s.steps() % progress_interval));
  };
  hooks.after = [&out, &progress, show_progress](dem::DemSystem& s) {
    out.maybe(s);
    if (show_progress && s.steps() % progress_interval == 0)
      progress.update(s.steps(), s.time(), s.energy().kinetic());
  };
  return hooks;
}

}  // namespace

io::RunSummary run_dem_case(const io::DemCase& c, const RunOptions& options) {
  if (options.threads > 0) omp_set_num_threads(options.threads);
  const int threads = omp_get_max_threads();
  Timer wall;
  io::RunSummary summary;
  summary.kind = io::RunKind::dem;
  summary.case_name = c.name;
  summary.case_file = c.path;
  summary.threads = threads;

  dem::DemSystem sys(c.cavity, c.dem);
  summary.simd = dem::simd_target_name(sys.simd_target());
  io::OutputFolder folder(options.output_dir);
  folder.clear_previous();
  DemOutputs out(folder, c.output, c.kind_names);
  spdlog::info("{}: DEM on {} threads, SIMD {}", c.name, threads, summary.simd);
  std::mt19937_64 rng(c.insertion.seed);
  std::int64_t settled_step = -1;
  std::string phase = "fill";
  const auto max_steps = static_cast<std::int64_t>(std::ceil(c.settle.max_time / c.dem.time_step));
  Progress progress(c.name, max_steps);
  const StepHooks hooks = output_hooks(out, progress, options.progress);
  const InsertHook on_insert = [&](dem::DemSystem& s, std::size_t from) {
    if (c.buoyancy.enabled) apply_buoyancy(s, c.buoyancy.fluid_density, from);
  };
  try {
    // 1. Fill: a lattice at once, or random batches until every pebble is in.
    fill_cavity(sys, c, rng, on_insert, hooks);
    spdlog::info("{} pebbles inserted at t = {:.3f} s (dt = {:.3g} s, Rayleigh {:.3g} s)",
                 sys.particles().size(), sys.time(), sys.time_step(), sys.rayleigh_step());
    out.log(sys);
    out.vtk(sys);

    // 2. Settle: until the mean kinetic energy per pebble is below the threshold.
    phase = "settle";
    settled_step = settle_bed(sys, c.settle, hooks);
    progress.finish();
    report_settling(sys, c.settle, settled_step);

    // 3. Dense phase: timed steps on the settled bed (the benchmark of SPEC section 7).
    if (c.settle.dense_phase_steps > 0 && !stop_requested()) {
      phase = "dense";
      summary.dense_phase = timed_dense_phase(sys, c.settle.dense_phase_steps, threads);
    }
    phase = "done";
  } catch (const Interrupted&) {
    // A stop inside a fill or a neighbour-list build: the pebbles are mid-step, so only the
    // summary is written (a stop between steps ends the stages normally and writes everything).
    progress.finish();
    const FinishingScope finishing;
    summary.status = io::RunStatus::interrupted;
    summary.interrupted_in_phase = phase;
    write_early_summary(summary, sys, c, wall, folder);
    return summary;
  } catch (const Error& e) {
    summary.status = io::RunStatus::failed;
    summary.error = user_message(e);
    summary.failed_in_phase = phase;
    write_early_summary(summary, sys, c, wall, folder);
    throw;
  }

  // 4. Results (what a stop between steps asks for: the polls do not throw here).
  const FinishingScope finishing;
  out.final_state(sys, c.cavity);
  summary.status = stop_requested() ? io::RunStatus::interrupted : io::RunStatus::completed;
  summarize_bed(summary, sys, c, wall);
  summary.bed->settled = settled_step >= 0;
  summary.bed->memory_bytes_per_pebble = sys.memory_bytes_per_pebble();
  summary.cavity = io::cavity_summary(c.cavity);
  io::write_summary(folder.file("summary.json"), summary);
  if (c.output.figures) draw_figures(options.source_dir, folder);
  return summary;
}

}  // namespace pebsim::simulation
