#include "simulation/dem_run.hpp"

#include <fmt/format.h>
#include <omp.h>
#include <spdlog/spdlog.h>

#include <cstdlib>
#include <filesystem>

#include "core/error.hpp"
#include "core/progress.hpp"
#include "core/stop.hpp"
#include "core/timer.hpp"
#include "dem/bed_statistics.hpp"
#include "dem/porosity_profile.hpp"
#include "io/pebble_writers.hpp"
#include "simulation/dem_outputs.hpp"
#include "simulation/dem_stages.hpp"
#include "simulation/plots.hpp"

namespace pebsim::simulation {

namespace fs = std::filesystem;

nlohmann::json run_dem_case(const io::DemCase& c, const RunOptions& options) {
  if (options.threads > 0) omp_set_num_threads(options.threads);
  const int threads = omp_get_max_threads();
  prepare_output_dir(options.output_dir);
  const std::string dir = options.output_dir;
  Timer wall;
  nlohmann::json summary;
  summary["case"] = c.name;
  summary["case_file"] = c.path;
  summary["threads"] = threads;
  summary["status"] = "running";

  dem::DemSystem sys(c.cavity, c.dem);
  DemOutputs out(dir, c.output);
  std::mt19937_64 rng(c.insertion.seed);
  std::int64_t settled_step = -1;
  double dense_rate = 0.0;
  std::string phase = "fill";
  const auto max_steps = static_cast<std::int64_t>(std::ceil(c.settle.max_time / c.dem.time_step));
  Progress progress(c.name, max_steps);
  const StepHook after_step = [&](dem::DemSystem& s) {
    out.maybe(s);
    if (options.progress && s.steps() % 100 == 0)
      progress.update(s.steps(), s.time(), s.energy().kinetic());
  };
  const InsertHook on_insert = [&](dem::DemSystem& s, std::size_t from) {
    if (c.buoyancy.enabled) apply_buoyancy(s, c.buoyancy.fluid_density, from);
  };
  try {
    // 1. Fill: a lattice at once, or random batches until every pebble is in.
    fill_cavity(sys, c, rng, on_insert, after_step);
    spdlog::info("{} pebbles inserted at t = {:.3f} s (dt = {:.3g} s, Rayleigh {:.3g} s)",
                 sys.particles().size(), sys.time(), sys.time_step(), sys.rayleigh_step());
    out.log(sys);
    out.vtk(sys);

    // 2. Settle: until the mean kinetic energy per pebble is below the threshold.
    phase = "settle";
    settled_step = settle_bed(sys, c.settle, after_step);
    progress.finish();
    if (settled_step < 0 && !stop_requested())
      spdlog::warn(
          "the bed did not settle within dem.settle.max_time = {} s (kinetic energy per "
          "pebble {:.3g} J > {:.3g} J); results are of an unsettled bed",
          c.settle.max_time, sys.energy().kinetic() / sys.particles().size(),
          c.settle.kinetic_energy_per_pebble);
    else if (settled_step >= 0)
      spdlog::info("settled at t = {:.3f} s (step {})", sys.time(), settled_step);

    // 3. Dense phase: timed steps on the settled bed (the benchmark of SPEC section 7).
    if (c.settle.dense_phase_steps > 0 && !stop_requested()) {
      phase = "dense";
      Timer t;
      for (std::int64_t k = 0; k < c.settle.dense_phase_steps && !stop_requested(); ++k) sys.step();
      const double s = t.seconds();
      dense_rate = static_cast<double>(sys.particles().size()) * c.settle.dense_phase_steps / s;
      summary["dense_phase_steps"] = c.settle.dense_phase_steps;
      summary["dense_phase_wall_time_s"] = s;
      summary["dense_phase_particle_steps_per_second"] = dense_rate;
      spdlog::info("dense phase: {} steps in {:.2f} s = {:.3g} particle-steps/s on {} threads",
                   c.settle.dense_phase_steps, s, dense_rate, threads);
    }
    phase = "done";
  } catch (const Interrupted&) {
    // A stop inside a fill or a neighbour-list build: the pebbles are mid-step, so only the
    // summary is written (a stop between steps ends the stages normally and writes everything).
    progress.finish();
    summary["status"] = "interrupted";
    summary["interrupted_in_phase"] = phase;
    summary["pebbles"] = sys.particles().size();
    summary["simulated_time_s"] = sys.time();
    summary["dem_steps"] = sys.steps();
    summary["wall_time_s"] = wall.seconds();
    io::write_json(dir + "/summary.json", summary);
    return summary;
  } catch (const Error& e) {
    summary["status"] = "failed";
    summary["error"] = e.what();
    summary["failed_in_phase"] = phase;
    summary["simulated_time_s"] = sys.time();
    summary["dem_steps"] = sys.steps();
    io::write_json(dir + "/summary.json", summary);
    throw;
  }

  // 4. Results (what a stop between steps asks for: the polls do not throw here).
  const FinishingScope finishing;
  out.log(sys);
  out.vtk(sys);
  io::write_pebbles_csv(dir + "/pebbles.csv", sys.particles(), {});
  {
    io::CsvWriter csv(dir + "/porosity_radial.csv", "z_m,distance_from_wall_m,porosity");
    for (const auto& prof : dem::radial_porosity(sys.particles(), c.cavity,
                                                 c.output.porosity_heights, c.output.porosity_bin))
      for (std::size_t k = 0; k < prof.porosity.size(); ++k)
        csv.row({prof.z, prof.distance_from_wall[k], prof.porosity[k]});
  }
  const auto st = sys.contact_stats();
  const double seconds = wall.seconds();
  summary["status"] = stop_requested() ? "interrupted" : "completed";
  summary["pebbles"] = sys.particles().size();
  summary["dem_steps"] = sys.steps();
  summary["time_step_s"] = sys.time_step();
  summary["rayleigh_time_step_s"] = sys.rayleigh_step();
  summary["simulated_time_s"] = sys.time();
  summary["wall_time_s"] = seconds;
  summary["particle_steps_per_second"] =
      seconds > 0 ? static_cast<double>(sys.particles().size()) * sys.steps() / seconds : 0.0;
  summary["settled"] = settled_step >= 0;
  summary["kinetic_energy_per_pebble_j"] =
      sys.energy().kinetic() / std::max<std::size_t>(1, sys.particles().size());
  summary["bulk_packing_fraction"] =
      dem::bulk_packing_fraction(sys.particles(), c.cavity, 6.0 * c.pebble.radius);
  summary["max_overlap_over_radius"] = st.max_overlap_over_radius;
  summary["mean_coordination_number"] = st.mean_coordination;
  summary["pebbles_outside_cavity"] = dem::pebbles_outside(sys.particles(), c.cavity);
  summary["memory_bytes_per_pebble"] = sys.memory_bytes_per_pebble();
  summary["pebble_radius_m"] = c.pebble.radius;
  nlohmann::json profile = nlohmann::json::array();
  for (const auto& pt : c.cavity.side().points()) profile.push_back({pt.r, pt.z});
  summary["wall_profile_r_z_m"] = profile;
  summary["floor_z_m"] = c.cavity.z_bottom();
  summary["top_z_m"] = c.cavity.z_top();
  io::write_json(dir + "/summary.json", summary);
  if (c.output.figures) draw_figures(options.source_dir, dir);
  return summary;
}

}  // namespace pebsim::simulation
