#include "simulation/coupled_run.hpp"

#include <fmt/format.h>
#include <omp.h>
#include <spdlog/spdlog.h>

#include <Eigen/Core>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <random>
#include <set>
#include <sstream>

#include "core/error.hpp"
#include "core/progress.hpp"
#include "core/stop.hpp"
#include "core/timer.hpp"
#include "coupling/coupler.hpp"
#include "dem/bed_statistics.hpp"
#include "dem/insertion.hpp"
#include "dem/porosity_profile.hpp"
#include "io/coupled_case.hpp"
#include "io/coupling_config.hpp"
#include "io/dem_case.hpp"
#include "io/field_writers.hpp"
#include "io/flow_config.hpp"
#include "io/output_folder.hpp"
#include "io/pebble_writers.hpp"
#include "io/pvd_series.hpp"
#include "simulation/checkpoint.hpp"
#include "simulation/dem_outputs.hpp"
#include "simulation/dem_stages.hpp"
#include "simulation/exchange_schedule.hpp"
#include "simulation/fuel_temperatures.hpp"
#include "simulation/plots.hpp"
#include "simulation/user_message.hpp"

namespace pebsim::simulation {

namespace fs = std::filesystem;
using coupling::CouplingSettings;

bool is_coupled_case(const io::CaseFile& file) {
  return io::is_coupled_case(file);
}

namespace {

/// The files of a checkpoint (kept when a run resumes in the folder it resumes from).
const std::set<std::string> checkpoint_files = {"checkpoint.dem", "checkpoint.coupling",
                                                "checkpoint.json"};

}  // namespace

std::string check_coupled_case(const io::CaseFile& file) {
  const io::CoupledCase k = io::read_coupled_case(file);
  const fluid::Grid grid(k.dem.cavity, k.coupling.grid);  // fails when it does not cover the cavity
  return io::resolved_toml(k.dem) +
         fmt::format(
             "# coupled: exchange every {} DEM steps; coolant grid {} x {} cells; the "
             "[fluid], [heat], [power], [properties] and [coupling] tables are valid\n",
             k.coupling.settings.exchange_interval, grid.nr(), grid.nz());
}

io::RunSummary run_coupled_case(const io::CaseFile& file, const RunOptions& options,
                                const std::string& restart_dir) {
  return run_coupled_case(io::read_coupled_case(file), options, restart_dir);
}

namespace {

const char* const coupling_log_header =
    "time_s,step,exchange,pebbles,kinetic_energy_per_pebble_j,max_porosity_change,"
    "max_solid_temperature_change_k,pressure_drop_change,pressure_drop_pa,"
    "frictional_pressure_drop_pa,outlet_mixed_temperature_k,max_solid_temperature_k,"
    "flow_iterations,exchange_wall_time_s,clamped_cells,solid_volume_relative_error,"
    "window_porosity_drift,window_solid_temperature_drift_k,window_pressure_drop_drift";

/// One coupled run: the modules it owns and its stages (docs/coupling.md). The public function
/// below reads as the sequence: restore, open outputs, fill/pack/exchange loop, results.
class CoupledRun {
 public:
  CoupledRun(const io::CoupledCase& k, const RunOptions& options, std::string restart_dir)
      : k_(k),
        c_(k.dem),
        options_(options),
        restart_dir_(std::move(restart_dir)),
        schedule_(k.coupling.settings, k.dem.settle.kinetic_energy_per_pebble, k.dem.dem.time_step),
        checkpoint_(k.dem, k.fluid, k.coupling, k.path),
        sys_(k.dem.cavity, k.dem.dem),
        coupler_(fluid::Grid(k.dem.cavity, k.coupling.grid), k.fluid, k.coupling.settings) {
    st_.rng.seed(c_.insertion.seed);
    st_.heat_on = k_.coupling.settings.heat_during_fill;  // off: until the bed settles
    batch_steps_ = std::max<std::int64_t>(
        1, static_cast<std::int64_t>(std::ceil(c_.insertion.batch_interval / sys_.time_step())));
    max_steps_ = static_cast<std::int64_t>(std::ceil(c_.settle.max_time / sys_.time_step()));
    checkpoint_.set_fuel_kinds(k.fuel.settings);  // [pebbles.kindN]'s fuel zones
    if (k.fuel.enabled)
      fuel_ = std::make_unique<FuelTemperatures>(k.fuel.settings, schedule_.transient(),
                                                 k.fuel.pebble_power, k.fluid.power.total_power);
    // Transient: the profiles are the solid's heat store; the coupler starts and steps them.
    if (fuel_ && schedule_.transient()) coupler_.set_pebble_store(fuel_.get());
    if (fuel_ && !k.fuel.pebble_power.empty()) {  // the coolant gets the pebbles' own powers
      const std::vector<double> by_id = fuel_->listed_power_by_id(k.dem.pebble_count);
      coupler_.set_pebble_power(by_id);
      checkpoint_.set_pebble_power(by_id);  // a restart needs the same powers
    }
  }

  /// 1. A restart reads its checkpoint (before anything is written).
  void restore() {
    if (restart_dir_.empty()) return;
    checkpoint_.read(restart_dir_, sys_, coupler_, st_);
    // The logs' history up to the checkpoint goes into the new logs (read now: a restart in
    // place clears the folder next).
    const auto history = [&](const char* name, const char* header) {
      std::string why_not;
      auto rows =
          io::csv_history((fs::path(restart_dir_) / name).string(), header, sys_.time(), why_not);
      if (!why_not.empty())
        spdlog::warn("{}: the history before the restart is not carried over", why_not);
      return rows;
    };
    coupling_history_ = history("coupling_log.csv", coupling_log_header);
    dem_history_ = history("dem_log.csv", dem_log_header);
    spdlog::info("resuming from '{}' at step {} (t = {:.4f} s, {} exchanges)", restart_dir_,
                 sys_.steps(), sys_.time(), coupler_.exchanges());
  }

  /// 2. The output folder: the earlier result there goes (but the checkpoint this run resumes
  /// from stays until the run writes its own).
  void open_outputs() {
    folder_ = std::make_unique<io::OutputFolder>(options_.output_dir);
    std::error_code same;
    const bool in_place =
        !restart_dir_.empty() && fs::equivalent(fs::path(restart_dir_), folder_->path(), same);
    folder_->clear_previous(in_place ? checkpoint_files : std::set<std::string>{});
    for (const std::string& name : checkpoint_files) folder_->file(name);
    out_ = std::make_unique<DemOutputs>(*folder_, c_.output, c_.kind_names);
    field_series_ = std::make_unique<io::PvdSeries>(folder_->file("fields.pvd"));
    log_ = std::make_unique<io::CsvWriter>(folder_->file("coupling_log.csv"), coupling_log_header);
    log_->rows(coupling_history_);
    out_->carry_log(dem_history_);
    summary_.kind = io::RunKind::coupled;
    summary_.case_name = c_.name;
    summary_.case_file = k_.path;
    summary_.threads = omp_get_max_threads();
    summary_.simd = dem::simd_target_name(sys_.simd_target());
    spdlog::info("{}: DEM on {} threads, SIMD {}", c_.name, summary_.threads, summary_.simd);
  }

  /// 3. Fill, pack and converge: DEM steps with an exchange every N steps. A failure writes the
  /// summary and rethrows; a stop inside a phase writes the summary and returns false.
  bool step_loop() {
    Progress progress(c_.name, max_steps_);
    try {
      while (status_ == io::RunStatus::running) {
        one_step(progress);
        if (sys_.steps() >= max_steps_ && status_ == io::RunStatus::running)
          status_ = st_.phase == Phase::fill ? io::RunStatus::failed : io::RunStatus::not_converged;
      }
      progress.finish();
    } catch (const Interrupted&) {
      // A stop inside an exchange, an insertion or a DEM step (neighbour list): no consistent
      // state to checkpoint; the last periodic checkpoint (if any) stays valid for --restart.
      progress.finish();
      const FinishingScope finishing;
      summary_.status = io::RunStatus::interrupted;
      summary_.interrupted_in_phase = phase_name_;
      summary_.interrupted_in = activity_;
      write_partial_summary();
      return false;
    } catch (const Error& e) {
      summary_.status = io::RunStatus::failed;
      summary_.error = user_message(e);
      summary_.failed_in_phase = phase_name_;
      write_partial_summary();
      throw Error(summary_.error);
    }
    if (status_ == io::RunStatus::completed) st_.phase = Phase::done;
    checkpoint_.write(folder_->path(), sys_, coupler_, st_);
    return true;
  }

  /// 4. Results: fields, profiles, pebbles with temperatures, the summary, figures (what a stop
  /// asks for: the polls do not throw here). Throws for a run that failed or did not converge.
  void write_results() {
    const FinishingScope finishing;
    std::vector<double> temperature;
    if (coupler_.has_fields()) {
      const auto& cs = k_.coupling.settings;
      const auto now = coupling::map_pebbles(coupler_.grid(), sys_.particles(), cs.min_porosity,
                                             cs.max_porosity);
      temperature = coupling::pebble_temperatures(now, coupler_.solver().fields());
      const auto& g = coupler_.grid();
      const auto& f = coupler_.solver().fields();
      // Steady: the profiles of the final fields; transient: those stepped at every exchange.
      if (fuel_)
        fuel_->update(sys_.particles(), now, f,
                      fuel_->transient() ? coupling::FieldUpdate::forces_only
                                         : coupling::FieldUpdate::steady);
      io::write_fields_csv(folder_->file("fields.csv"), g, f, coupler_.solver().settings().coolant);
      io::write_velocity_radial_csv(folder_->file("velocity_radial.csv"), g, f,
                                    k_.coupling.profile_heights);
      if (sys_.time() > last_field_vtk_) write_field_frame();
    }
    io::PebbleFuelColumns fuel_columns;
    if (fuel_ && coupler_.has_fields()) {
      fuel_columns = fuel_->columns(sys_.particles());
      summary_.fuel = fuel_->summary(sys_.particles(), coupler_.solver().fields());
      fuel_->write_profile_csv(folder_->file("fuel_temperature_profile.csv"), sys_.particles());
    }
    out_->final_state(sys_, c_.cavity, temperature, fuel_columns.empty() ? nullptr : &fuel_columns);
    fill_summary(temperature);
    io::write_summary(folder_->file("summary.json"), summary_);
    if (c_.output.figures)
      draw_figures(find_source_dir(options_.source_dir, "/proc/self/exe"), *folder_,
                   "plot_coupled.py");
    if (!summary_.error.empty()) throw Error(summary_.error);
  }

  const io::RunSummary& summary() const { return summary_; }

 private:
  double ke_per_pebble() const {
    return sys_.energy().kinetic() /
           static_cast<double>(std::max<std::size_t>(1, sys_.particles().size()));
  }

  void one_step(Progress& progress) {
    if (stop_requested() || schedule_.planned_stop(sys_.steps())) {
      status_ = io::RunStatus::interrupted;
      return;
    }
    if (st_.phase == Phase::fill && sys_.steps() >= st_.next_insert_step) insert();
    phase_name_ = st_.phase == Phase::fill ? "fill" : "pack";
    Timer t;
    sys_.run(steps_to_next_event());
    dem_seconds_ += t.seconds();
    Timer output;
    out_->maybe(sys_);
    output_seconds_ += output.seconds();
    if (options_.progress && sys_.steps() % progress_interval == 0)
      progress.update(sys_.steps(), sys_.time(), sys_.energy().kinetic());
    // A stop that came during the run of steps: end between steps, with full results, instead
    // of starting an exchange it would interrupt.
    if (stop_requested()) return;
    if (!schedule_.exchange_due(sys_.steps())) return;
    exchange(schedule_.regular_solve(coupler_.has_fields()));
    drift_ = WindowDrift{};
    const bool converged =
        st_.phase == Phase::pack &&
        schedule_.after_exchange(snapshot(), st_.window, st_.calm_exchanges, &drift_) ==
            ExchangeSchedule::Verdict::completed;
    log_exchange();
    if (schedule_.checkpoint_due(last_.index)) {
      Timer write;
      checkpoint_.write(folder_->path(), sys_, coupler_, st_);
      output_seconds_ += write.seconds();
    }
    if (converged) status_ = io::RunStatus::completed, converged_ = true;
  }

  /// The DEM steps up to the next step at which the loop acts (progress, exchange, insertion,
  /// output, planned stop, max_time), at least 1: advanced in one DemSystem::run, which fuses
  /// each step's closing half kick with the next one's opening kick (the same numbers as step by
  /// step, in one pass over the pebbles fewer per step). At most progress_interval steps, so
  /// that a stop is seen within ~0.1 s.
  std::int64_t steps_to_next_event() const {
    const std::int64_t now = sys_.steps();
    std::int64_t n = progress_interval - now % progress_interval;
    const std::int64_t exchange = k_.coupling.settings.exchange_interval;
    n = std::min(n, exchange - now % exchange);
    if (st_.phase == Phase::fill) n = std::min(n, st_.next_insert_step - now);
    if (k_.coupling.settings.stop_at_step > 0)
      n = std::min(n, k_.coupling.settings.stop_at_step - now);
    n = std::min(n, max_steps_ - now);
    return out_->steps_until_due(sys_, std::max<std::int64_t>(1, n));
  }

  /// What the steady test keeps of this exchange.
  FieldSnapshot snapshot() const {
    FieldSnapshot s;
    s.time = sys_.time();
    s.kinetic_energy_per_pebble = ke_per_pebble();
    s.porosity = coupler_.map().porosity;
    s.solid_temperature = coupler_.solver().fields().solid_temperature;
    s.pressure_drop = coupler_.solver().summary().pressure_drop_pa;
    return s;
  }

  void insert() {
    activity_ = "insertion";
    Timer t;
    insert_batch(sys_, c_, st_.rng, st_.empty_batches);
    insertion_seconds_ += t.seconds();
    if (static_cast<std::int64_t>(sys_.particles().size()) >= c_.pebble_count)
      st_.phase = Phase::pack;
    st_.next_insert_step = sys_.steps() + batch_steps_;
    exchange(schedule_.insertion_solve(coupler_.has_fields()));
    drift_ = WindowDrift{};
    log_exchange();
  }

  /// A row of coupling_log.csv for the exchange just made (the window drift: NaN until the
  /// steady test has covered its window).
  void log_exchange() {
    const auto s = coupler_.solver().summary();
    const double nan = std::numeric_limits<double>::quiet_NaN();
    const auto covered = [&](double v) { return drift_.covered ? v : nan; };
    log_->row({sys_.time(), static_cast<double>(sys_.steps()), static_cast<double>(last_.index),
               static_cast<double>(sys_.particles().size()), ke_per_pebble(),
               last_.max_porosity_change, last_.max_temperature_change, last_.pressure_drop_change,
               s.pressure_drop_pa, s.frictional_pressure_drop_pa, s.outlet_mixed_temperature_k,
               s.max_solid_temperature_k, static_cast<double>(last_.solve.flow_iterations),
               last_.wall_time_s, static_cast<double>(last_.clamped_cells),
               last_.solid_volume_relative_error, covered(drift_.porosity),
               covered(drift_.temperature), covered(drift_.pressure_drop)});
  }

  void exchange(ExchangeSchedule::Solve solve) {
    activity_ = "exchange";
    Timer t;
    const double elapsed = sys_.time() - st_.last_exchange_time;
    if (!st_.heat_on && st_.phase != Phase::fill &&
        ke_per_pebble() <= schedule_.kinetic_energy_tolerance()) {
      st_.heat_on = true;  // docs/coupling.md, "Heat during the fill"
      spdlog::info(
          "{}: the bed has settled at t = {:.3f} s: the heat is on ([coupling] "
          "heat_during_fill = false)",
          c_.name, sys_.time());
    }
    coupler_.set_heat(st_.heat_on);
    last_ = coupler_.exchange(sys_, solve, elapsed);
    if (sys_.friction_tabled())  // the contacts' friction at the pebbles' surface temperatures
      sys_.set_temperatures(
          coupling::pebble_temperatures(coupler_.map(), coupler_.solver().fields()));
    // A forces-only exchange (a transient run's insertion) does not advance the fields: the next
    // advance covers the time since the last one (its porosity change over its whole interval).
    if (solve != ExchangeSchedule::Solve::forces_only) st_.last_exchange_time = sys_.time();
    exchange_seconds_ += t.seconds();
    check_drag_relaxation();
    if (c_.output.vtk_interval > 0.0 &&
        sys_.time() - last_field_vtk_ >= c_.output.vtk_interval - 1e-12) {
      Timer write;
      write_field_frame();
      output_seconds_ += write.seconds();
    }
    activity_ = "dem_step";
  }

  /// The drag is implicit (stable for any ratio); a relaxation time below the exchange interval
  /// means the frozen coolant lags the pebbles by more than their response: warned once.
  void check_drag_relaxation() {
    min_tau_ = std::min(min_tau_, last_.min_drag_relaxation_time_s);
    const double interval =
        static_cast<double>(k_.coupling.settings.exchange_interval) * sys_.time_step();
    if (warned_tau_ || !(interval > min_tau_)) return;
    warned_tau_ = true;
    spdlog::warn(
        "the drag relaxation time of some pebble, {:.3g} s, is below the exchange interval {:.3g} "
        "s: the drag is implicit and stable, but the frozen coolant fields lag the pebbles; a "
        "smaller coupling.exchange_interval follows them closer",
        min_tau_, interval);
  }

  void write_field_frame() {
    if (!k_.coupling.field_vtk || !coupler_.has_fields()) return;
    const std::string name = fmt::format("fields_{:06d}.vtr", field_frame_++);
    io::write_fields_vtr(folder_->file(name), coupler_.grid(), coupler_.solver().fields(),
                         coupler_.solver().settings().coolant, c_.output.vtk_format);
    field_series_->add(sys_.time(), name);
    last_field_vtk_ = sys_.time();
  }

  void write_partial_summary() {
    summary_.simulated_time_s = sys_.time();
    summary_.wall_time_s = wall_.seconds();
    summary_.bed = io::bed_summary(sys_, c_.cavity, io::largest_pebble_radius(c_),
                                   summary_.wall_time_s, c_.kind_names);
    io::write_summary(folder_->file("summary.json"), summary_);
  }

  void fill_summary(const std::vector<double>& temperature) {
    const auto& cs = k_.coupling.settings;
    summary_.status = status_;
    summary_.simulated_time_s = sys_.time();
    summary_.wall_time_s = wall_.seconds();
    summary_.bed = io::bed_summary(sys_, c_.cavity, io::largest_pebble_radius(c_),
                                   summary_.wall_time_s, c_.kind_names);
    summary_.cavity = io::cavity_summary(c_.cavity);
    io::CouplingSummary cj;
    cj.mode = schedule_.transient() ? "transient" : "steady";
    cj.exchange_interval_steps = cs.exchange_interval;
    cj.exchanges = coupler_.exchanges();
    cj.converged = converged_;
    cj.converged_exchanges_required = std::max(cs.converged_exchanges, 1);
    cj.window_exchanges = schedule_.window_exchanges();
    if (drift_.covered) {
      cj.window_porosity_drift = drift_.porosity;
      cj.window_solid_temperature_drift_k = drift_.temperature;
      cj.window_pressure_drop_drift = drift_.pressure_drop;
      cj.window_max_kinetic_energy_per_pebble_j = drift_.max_kinetic_energy;
    }
    cj.convergence_window_s = cs.convergence_window;
    cj.kinetic_energy_tolerance_j = schedule_.kinetic_energy_tolerance();
    cj.porosity_tolerance = cs.porosity_tolerance;
    cj.temperature_tolerance_k = cs.temperature_tolerance;
    cj.pressure_tolerance = cs.pressure_tolerance;
    cj.last_max_porosity_change = last_.max_porosity_change;
    cj.last_max_solid_temperature_change_k = last_.max_temperature_change;
    cj.last_pressure_drop_change = last_.pressure_drop_change;
    cj.solid_volume_relative_error = last_.solid_volume_relative_error;
    cj.clamped_cells = last_.clamped_cells;
    if (std::isfinite(min_tau_)) {
      cj.min_drag_relaxation_time_s = min_tau_;
      cj.exchange_interval_over_drag_relaxation_time =
          static_cast<double>(cs.exchange_interval) * sys_.time_step() / min_tau_;
      cj.time_step_over_drag_relaxation_time = sys_.time_step() / min_tau_;
    }
    if (schedule_.transient()) cj.end_time_s = cs.end_time;
    for (double t : temperature)
      cj.max_interpolated_pebble_surface_temperature_k =
          std::max(cj.max_interpolated_pebble_surface_temperature_k, t);
    cj.dem_wall_time_s = dem_seconds_;
    cj.exchange_wall_time_s = exchange_seconds_;
    cj.insertion_wall_time_s = insertion_seconds_;
    cj.output_wall_time_s = output_seconds_;
    cj.restarted_from = restart_dir_;
    summary_.coupling = cj;
    if (coupler_.has_fields()) {
      summary_.coolant = io::coolant_summary(coupler_.solver(), last_.solve);
      for (const auto& e : summary_.coolant->flow.closure_ranges) spdlog::warn("{}", describe(e));
    }
    if (status_ == io::RunStatus::not_converged && !drift_.covered)
      summary_.error = fmt::format(
          "the coupled steady state was not reached by dem.settle.max_time = {} s: the packed "
          "bed's exchanges did not yet span one [coupling] convergence_window of {} s, so no "
          "drift could be judged; results and a checkpoint are in '{}': resume with --restart "
          "and a larger max_time, or shorten convergence_window",
          c_.settle.max_time, cs.convergence_window, folder_->path().string());
    else if (status_ == io::RunStatus::not_converged)
      summary_.error = fmt::format(
          "the coupled steady state was not reached by dem.settle.max_time = {} s: over the "
          "last {} s window the largest kinetic energy per pebble was {:.3g} J (tolerance "
          "{:.3g}), the drift of the porosity {:.3g} (tolerance {:.3g}), of T_s {:.3g} K "
          "(tolerance {:.3g}), of the pressure drop {:.3g} (tolerance {:.3g}); results and a "
          "checkpoint are in '{}': resume with --restart and a larger max_time, or loosen "
          "[coupling] tolerances",
          c_.settle.max_time, cs.convergence_window, drift_.max_kinetic_energy,
          schedule_.kinetic_energy_tolerance(), drift_.porosity, cs.porosity_tolerance,
          drift_.temperature, cs.temperature_tolerance, drift_.pressure_drop, cs.pressure_tolerance,
          folder_->path().string());
    if (status_ == io::RunStatus::failed) {
      summary_.failed_in_phase = "fill";
      summary_.error = fmt::format(
          "dem.settle.max_time = {} s reached while still inserting ({} of {} pebbles in)",
          c_.settle.max_time, sys_.particles().size(), c_.pebble_count);
    }
  }

  const io::CoupledCase& k_;
  const io::DemCase& c_;
  const RunOptions& options_;
  std::string restart_dir_;
  Timer wall_;
  ExchangeSchedule schedule_;
  Checkpoint checkpoint_;
  dem::DemSystem sys_;
  coupling::Coupler coupler_;
  std::unique_ptr<FuelTemperatures> fuel_;  ///< [fuel] enabled: the profiles inside the pebbles
  RunState st_;
  std::int64_t batch_steps_ = 1, max_steps_ = 0;
  std::unique_ptr<io::OutputFolder> folder_;
  std::unique_ptr<DemOutputs> out_;
  std::unique_ptr<io::PvdSeries> field_series_;
  std::unique_ptr<io::CsvWriter> log_;
  io::RunSummary summary_;
  coupling::ExchangeReport last_;
  std::vector<std::string> coupling_history_, dem_history_;  ///< a restart's earlier log rows
  WindowDrift drift_;  ///< the steady test's drift at the last pack-phase exchange
  io::RunStatus status_ = io::RunStatus::running;
  bool converged_ = false;
  std::string phase_name_ = "fill";
  const char* activity_ = "dem_step";  ///< where a stop request throws Interrupted (Signals)
  int field_frame_ = 0;
  double last_field_vtk_ = -1e300;
  // Wall time: DEM steps, exchanges, insertion batches, periodic outputs (log, VTK, checkpoints).
  double dem_seconds_ = 0.0, exchange_seconds_ = 0.0, insertion_seconds_ = 0.0,
         output_seconds_ = 0.0;
  double min_tau_ = std::numeric_limits<double>::infinity();  ///< drag relaxation time [s]
  bool warned_tau_ = false;
};

}  // namespace

io::RunSummary run_coupled_case(const io::CoupledCase& k, const RunOptions& options,
                                const std::string& restart_dir) {
  if (options.threads > 0)
    omp_set_num_threads(options.threads), Eigen::setNbThreads(options.threads);
  CoupledRun run(k, options, restart_dir);
  run.restore();          // 1. the checkpoint of a restart
  run.open_outputs();     // 2. the output folder (nothing is written before)
  if (run.step_loop())    // 3. fill, pack, exchange to the coupled steady state or the end time
    run.write_results();  // 4. fields, profiles, pebbles, summary, figures
  return run.summary();
}

}  // namespace pebsim::simulation
