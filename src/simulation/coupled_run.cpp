#include "simulation/coupled_run.hpp"

#include <fmt/format.h>
#include <omp.h>
#include <spdlog/spdlog.h>

#include <Eigen/Core>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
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
#include "simulation/plots.hpp"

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

io::RunSummary run_coupled_case(const io::CoupledCase& k, const RunOptions& options,
                                const std::string& restart_dir) {
  Timer wall;
  // 1. The case was read and validated by io; the checkpoint is read before anything is written.
  const io::DemCase& c = k.dem;
  const CouplingSettings& cs = k.coupling.settings;
  const bool transient = cs.mode == CouplingSettings::Mode::transient;
  if (options.threads > 0)
    omp_set_num_threads(options.threads), Eigen::setNbThreads(options.threads);
  const int threads = omp_get_max_threads();
  const Checkpoint checkpoint(c, k.fluid, k.coupling, k.path);

  dem::DemSystem sys(c.cavity, c.dem);
  coupling::Coupler coupler(fluid::Grid(c.cavity, k.coupling.grid), k.fluid, cs);
  RunState st;
  st.rng.seed(c.insertion.seed);
  const std::int64_t N = cs.exchange_interval;
  const auto batch_steps = std::max<std::int64_t>(
      1, static_cast<std::int64_t>(std::ceil(c.insertion.batch_interval / sys.time_step())));
  const auto max_steps = static_cast<std::int64_t>(std::ceil(c.settle.max_time / sys.time_step()));
  if (!restart_dir.empty()) {
    checkpoint.read(restart_dir, sys, coupler, st);
    spdlog::info("resuming from '{}' at step {} (t = {:.4f} s, {} exchanges)", restart_dir,
                 sys.steps(), sys.time(), coupler.exchanges());
  }

  io::OutputFolder folder(options.output_dir);
  const fs::path dir = folder.path();
  // 2. Outputs: the earlier result here goes (but the checkpoint this run resumes from stays
  // until the run writes its own).
  std::error_code same_ec;
  const bool resume_in_place =
      !restart_dir.empty() && fs::equivalent(fs::path(restart_dir), dir, same_ec);
  folder.clear_previous(resume_in_place ? checkpoint_files : std::set<std::string>{});
  for (const std::string& name : checkpoint_files) folder.file(name);
  DemOutputs out(folder, c.output);
  io::PvdSeries field_series(folder.file("fields.pvd"));
  int field_frame = 0;
  double last_field_vtk = -1e300;
  io::CsvWriter log(folder.file("coupling_log.csv"),
                    "time_s,step,exchange,pebbles,kinetic_energy_per_pebble_j,max_porosity_change,"
                    "max_solid_temperature_change_k,pressure_drop_change,pressure_drop_pa,"
                    "frictional_pressure_drop_pa,outlet_mixed_temperature_k,"
                    "max_solid_temperature_k,flow_iterations,exchange_wall_time_s,clamped_cells,"
                    "solid_volume_relative_error");
  io::RunSummary summary;
  summary.kind = io::RunKind::coupled;
  summary.case_name = c.name;
  summary.case_file = k.path;
  summary.threads = threads;

  coupling::ExchangeReport last;
  const char* activity = "dem_step";  // where a stop request throws Interrupted (Signals)
  double dem_seconds = 0.0, exchange_seconds = 0.0;
  const double ke_tol = c.settle.kinetic_energy_per_pebble;
  auto ke_per_pebble = [&] {
    return sys.energy().kinetic() /
           static_cast<double>(std::max<std::size_t>(1, sys.particles().size()));
  };
  auto write_field_frame = [&] {
    if (!k.coupling.field_vtk || !coupler.has_fields()) return;
    const std::string name = fmt::format("fields_{:06d}.vtr", field_frame++);
    io::write_fields_vtr(folder.file(name), coupler.grid(), coupler.solver().fields(),
                         c.output.vtk_format);
    field_series.add(sys.time(), name);
    last_field_vtk = sys.time();
  };
  // dt < 0: steady solve; dt == 0: forces from the current fields; dt > 0: advance the fields.
  auto exchange = [&](double dt) {
    activity = "exchange";
    Timer t;
    if (!transient || !coupler.has_fields()) dt = -1.0;
    last = coupler.exchange(sys, dt);
    st.last_exchange_time = sys.time();
    exchange_seconds += t.seconds();
    const auto s = coupler.solver().summary();
    log.row({sys.time(), static_cast<double>(sys.steps()), static_cast<double>(last.index),
             static_cast<double>(sys.particles().size()), ke_per_pebble(), last.max_porosity_change,
             last.max_temperature_change, last.pressure_drop_change, s.pressure_drop_pa,
             s.frictional_pressure_drop_pa, s.outlet_mixed_temperature_k, s.max_solid_temperature_k,
             static_cast<double>(last.solve.flow_iterations), last.wall_time_s,
             static_cast<double>(last.clamped_cells), last.solid_volume_relative_error});
    if (c.output.vtk_interval > 0.0 && sys.time() - last_field_vtk >= c.output.vtk_interval - 1e-12)
      write_field_frame();
    activity = "dem_step";
  };
  auto insert_batch = [&] {
    activity = "insertion";
    const auto have = static_cast<std::int64_t>(sys.particles().size());
    const std::size_t before = sys.particles().size();
    if (c.insertion.method == "lattice")
      sys.add(dem::insert_lattice(c.cavity, c.insertion.region, c.pebble_count - have, c.pebble,
                                  st.rng, have));
    else
      sys.add(dem::insert_random(c.cavity, c.insertion.region, c.pebble_count - have, c.pebble,
                                 sys.particles(), st.rng, have));
    if (sys.particles().size() == before) {
      if (++st.empty_batches > 50)
        fail(
            "dem.insertion: no room for more pebbles after {} of {} were inserted: the region "
            "[z_min, z_max] stays full; widen it or insert fewer pebbles",
            before, c.pebble_count);
    } else {
      st.empty_batches = 0;
    }
    if (static_cast<std::int64_t>(sys.particles().size()) >= c.pebble_count) st.phase = Phase::pack;
    st.next_insert_step = sys.steps() + batch_steps;
    exchange(0.0);
  };

  Progress progress(c.name, max_steps);
  io::RunStatus status = io::RunStatus::running;
  std::string phase_name = "fill";
  bool converged = false;
  try {
    // 3. Fill, pack and converge: DEM steps with an exchange every N steps.
    while (true) {
      if (stop_requested() || (cs.stop_at_step > 0 && sys.steps() >= cs.stop_at_step)) {
        status = io::RunStatus::interrupted;
        break;
      }
      if (st.phase == Phase::fill && sys.steps() >= st.next_insert_step) insert_batch();
      phase_name = st.phase == Phase::fill ? "fill" : "pack";
      Timer t;
      sys.step();
      dem_seconds += t.seconds();
      out.maybe(sys);
      if (options.progress && sys.steps() % 100 == 0)
        progress.update(sys.steps(), sys.time(), sys.energy().kinetic());
      if (sys.steps() % N == 0) {
        exchange(sys.time() - st.last_exchange_time);
        if (cs.checkpoint_interval > 0 && last.index % cs.checkpoint_interval == 0)
          checkpoint.write(dir, sys, coupler, st);
        if (st.phase == Phase::pack) {
          if (transient) {
            if (sys.time() >= cs.end_time - 1e-12) {
              status = io::RunStatus::completed, converged = true;
              break;
            }
          } else {
            const double ke = ke_per_pebble();
            if (!std::isfinite(ke))
              fail("kinetic energy became {} at t = {:.6g} s; reduce dem.time_step", ke,
                   sys.time());
            const bool calm = ke < ke_tol && last.max_porosity_change < cs.porosity_tolerance &&
                              last.max_temperature_change < cs.temperature_tolerance &&
                              last.pressure_drop_change < cs.pressure_tolerance;
            st.calm_exchanges = calm ? st.calm_exchanges + 1 : 0;
            if (st.calm_exchanges >= cs.converged_exchanges) {
              status = io::RunStatus::completed, converged = true;
              break;
            }
          }
        }
      }
      if (sys.steps() >= max_steps) {
        status = st.phase == Phase::fill ? io::RunStatus::failed : io::RunStatus::not_converged;
        break;
      }
    }
    progress.finish();
  } catch (const Interrupted&) {
    // A stop inside an exchange, an insertion or a DEM step (neighbour list): no consistent
    // state to checkpoint; the last periodic checkpoint (if any) stays valid for --restart.
    progress.finish();
    const FinishingScope finishing;
    summary.status = io::RunStatus::interrupted;
    summary.interrupted_in_phase = phase_name;
    summary.interrupted_in = activity;
    summary.simulated_time_s = sys.time();
    summary.wall_time_s = wall.seconds();
    summary.bed = io::bed_summary(sys, c.cavity, c.pebble.radius, summary.wall_time_s);
    io::write_summary(folder.file("summary.json"), summary);
    return summary;
  } catch (const Error& e) {
    summary.status = io::RunStatus::failed;
    summary.error = e.what();
    summary.failed_in_phase = phase_name;
    summary.simulated_time_s = sys.time();
    summary.wall_time_s = wall.seconds();
    summary.bed = io::bed_summary(sys, c.cavity, c.pebble.radius, summary.wall_time_s);
    io::write_summary(folder.file("summary.json"), summary);
    throw;
  }
  if (status == io::RunStatus::completed) st.phase = Phase::done;
  checkpoint.write(dir, sys, coupler, st);

  // 4. Results: fields, profiles, pebbles with temperatures, figures, summary (what a stop
  // asks for: the polls do not throw here).
  const FinishingScope finishing;
  const auto& P = sys.particles();
  std::vector<double> temperature;
  if (coupler.has_fields()) {
    const auto now = coupling::map_pebbles(coupler.grid(), P, cs.min_porosity, cs.max_porosity);
    temperature = coupling::pebble_temperatures(now, coupler.solver().fields());
    const auto& g = coupler.grid();
    const auto& f = coupler.solver().fields();
    io::write_fields_csv(folder.file("fields.csv"), g, f);
    io::write_velocity_radial_csv(folder.file("velocity_radial.csv"), g, f,
                                  k.coupling.profile_heights);
    if (sys.time() > last_field_vtk) write_field_frame();
  }
  out.final_state(sys, c.cavity, temperature);
  summary.status = status;
  summary.simulated_time_s = sys.time();
  summary.wall_time_s = wall.seconds();
  summary.bed = io::bed_summary(sys, c.cavity, c.pebble.radius, summary.wall_time_s);
  summary.cavity = io::cavity_summary(c.cavity);
  io::CouplingSummary cj;
  cj.mode = transient ? "transient" : "steady";
  cj.exchange_interval_steps = N;
  cj.exchanges = coupler.exchanges();
  cj.converged = converged;
  cj.converged_exchanges_required = cs.converged_exchanges;
  cj.kinetic_energy_tolerance_j = ke_tol;
  cj.porosity_tolerance = cs.porosity_tolerance;
  cj.temperature_tolerance_k = cs.temperature_tolerance;
  cj.pressure_tolerance = cs.pressure_tolerance;
  cj.last_max_porosity_change = last.max_porosity_change;
  cj.last_max_solid_temperature_change_k = last.max_temperature_change;
  cj.last_pressure_drop_change = last.pressure_drop_change;
  cj.solid_volume_relative_error = last.solid_volume_relative_error;
  cj.clamped_cells = last.clamped_cells;
  if (transient) cj.end_time_s = cs.end_time;
  for (double t : temperature)
    cj.max_interpolated_pebble_surface_temperature_k =
        std::max(cj.max_interpolated_pebble_surface_temperature_k, t);
  cj.dem_wall_time_s = dem_seconds;
  cj.exchange_wall_time_s = exchange_seconds;
  cj.restarted_from = restart_dir;
  summary.coupling = cj;
  if (coupler.has_fields()) summary.coolant = io::coolant_summary(coupler.solver(), last.solve);
  if (status == io::RunStatus::not_converged)
    summary.error = fmt::format(
        "the coupled steady state was not reached by dem.settle.max_time = {} s: kinetic energy "
        "per pebble {:.3g} J (tolerance {:.3g}), last max porosity change {:.3g} (tolerance "
        "{:.3g}), T_s change {:.3g} K (tolerance {:.3g}), pressure-drop change {:.3g} (tolerance "
        "{:.3g}); results and a checkpoint are in '{}': resume with --restart and a larger "
        "max_time, or loosen [coupling] tolerances",
        c.settle.max_time, ke_per_pebble(), ke_tol, last.max_porosity_change, cs.porosity_tolerance,
        last.max_temperature_change, cs.temperature_tolerance, last.pressure_drop_change,
        cs.pressure_tolerance, dir.string());
  if (status == io::RunStatus::failed) {
    summary.failed_in_phase = "fill";
    summary.error = fmt::format(
        "dem.settle.max_time = {} s reached while still inserting ({} of {} pebbles in)",
        c.settle.max_time, P.size(), c.pebble_count);
  }
  io::write_summary(folder.file("summary.json"), summary);
  if (c.output.figures)
    draw_figures(find_source_dir(options.source_dir, "/proc/self/exe"), folder, "plot_coupled.py");
  if (!summary.error.empty()) throw Error(summary.error);
  return summary;
}

}  // namespace pebsim::simulation
