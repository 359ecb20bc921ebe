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
#include <sstream>

#include "core/binary_io.hpp"
#include "core/error.hpp"
#include "core/progress.hpp"
#include "core/stop.hpp"
#include "core/timer.hpp"
#include "coupling/coupler.hpp"
#include "dem/bed_statistics.hpp"
#include "dem/insertion.hpp"
#include "dem/porosity_profile.hpp"
#include "io/coupling_config.hpp"
#include "io/dem_case.hpp"
#include "io/field_writers.hpp"
#include "io/flow_config.hpp"
#include "io/pebble_writers.hpp"
#include "io/pvd_series.hpp"
#include "simulation/dem_outputs.hpp"
#include "simulation/dem_stages.hpp"
#include "simulation/plots.hpp"

namespace pebsim::simulation {

namespace fs = std::filesystem;
using coupling::CouplingSettings;

bool is_coupled_case(const io::CaseFile& file) {
  return file.root().has("coupling");
}

namespace {

constexpr std::uint64_t run_magic = 0x314e555242455050ULL;  // "PPEBRUN1"
enum class Phase : std::uint8_t { fill = 0, pack = 1, done = 2 };

/// The scheduler's own state (what a checkpoint needs besides the DEM and the coupler).
struct RunState {
  Phase phase = Phase::fill;
  std::int64_t next_insert_step = 0;
  std::int64_t empty_batches = 0;
  std::int64_t calm_exchanges = 0;  ///< consecutive exchanges meeting every tolerance
  double last_exchange_time = 0.0;
  std::mt19937_64 rng;
};

/// Everything read from the case file.
struct CoupledCase {
  io::DemCase dem;
  fluid::FluidSettings fluid;
  io::CouplingConfig coupling;
};

void validate(const io::CaseFile& file, const CoupledCase& k) {
  const auto root = file.root();
  const auto& c = k.dem;
  if (root.has("buoyancy"))
    root.table("buoyancy")
        .fail_key("enabled",
                  "a coupled case takes the buoyancy from the coolant pressure (-V_p grad p "
                  "includes the hydrostatic head); remove the [buoyancy] table");
  if (c.insertion.method == "file")
    root.table("dem")
        .table("insertion")
        .fail_key("method",
                  "a coupled run fills with \"random\" or "
                  "\"lattice\" insertion");
  const double d = 2.0 * c.pebble.radius;
  if (std::abs(k.fluid.pebble.diameter - d) > 1e-9 * d)
    root.table("fluid").fail_key(
        "pebble_diameter",
        fmt::format("must equal twice [pebbles] radius = {} m in a coupled case", d));
  if (std::abs(k.fluid.pebble.density - c.pebble.density) > 1e-9 * c.pebble.density)
    root.table("properties")
        .table("pebble")
        .fail_key("density",
                  fmt::format("must equal [pebbles] density = {} kg/m^3 in a coupled case",
                              c.pebble.density));
  const Vec3 g = c.dem.gravity;
  if (std::abs(g.x) > 0.0 || std::abs(g.y) > 0.0 ||
      std::abs(-g.z - k.fluid.flow.gravity) > 1e-9 * k.fluid.flow.gravity)
    root.table("dem").fail_key(
        "gravity", fmt::format("must be [0, 0, -{}] (the [fluid] gravity) in a coupled case",
                               k.fluid.flow.gravity));
  if (k.coupling.settings.mode == CouplingSettings::Mode::transient &&
      k.coupling.settings.end_time > c.settle.max_time)
    root.table("coupling")
        .fail_key("end_time", fmt::format("exceeds dem.settle.max_time = {} s", c.settle.max_time));
}

void check_output_dir(const fs::path& out, const std::string& restart_dir) {
  if (!fs::exists(out)) return;
  if (!fs::is_directory(out))
    fail("output folder '{}' is a file; choose another --output", out.string());
  if (!fs::is_empty(out) && !fs::exists(out / "summary.json") && out != fs::path(restart_dir))
    fail("output folder '{}' exists and is not a pebsim result; choose another --output",
         out.string());
}

void write_atomic(const fs::path& path, const std::string& bytes) {
  const fs::path tmp = path.string() + ".tmp";
  {
    std::ofstream os(tmp, std::ios::binary);
    if (!os) fail("cannot write '{}'", tmp.string());
    os.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
    if (!os) fail("cannot write '{}'", tmp.string());
  }
  fs::rename(tmp, path);
}

std::string read_all(const fs::path& path) {
  std::ifstream is(path, std::ios::binary);
  if (!is)
    fail("cannot read checkpoint '{}' (is it a folder written by a coupled pebsim run?)",
         path.string());
  std::ostringstream ss;
  ss << is.rdbuf();
  return ss.str();
}

void write_checkpoint(const fs::path& dir, const dem::DemSystem& sys, const coupling::Coupler& cp,
                      const RunState& st, const std::string& case_path) {
  {
    std::ostringstream os;
    sys.write_state(os);
    write_atomic(dir / "checkpoint.dem", os.str());
  }
  {
    std::ostringstream os;
    binary::write(os, run_magic);
    binary::write(os, st.phase);
    binary::write(os, st.next_insert_step);
    binary::write(os, st.empty_batches);
    binary::write(os, st.calm_exchanges);
    binary::write(os, st.last_exchange_time);
    std::ostringstream rng;
    rng << st.rng;
    const std::string r = rng.str();
    binary::write(os, std::vector<char>(r.begin(), r.end()));
    cp.write_state(os);
    write_atomic(dir / "checkpoint.coupling", os.str());
  }
  nlohmann::json j;
  j["case_file"] = case_path;
  j["dem_steps"] = sys.steps();
  j["simulated_time_s"] = sys.time();
  j["pebbles"] = sys.particles().size();
  j["exchanges"] = cp.exchanges();
  j["phase"] = st.phase == Phase::fill ? "fill" : st.phase == Phase::pack ? "pack" : "done";
  j["files"] = {"checkpoint.dem", "checkpoint.coupling"};
  io::write_json((dir / "checkpoint.json").string(), j);
}

void read_checkpoint(const fs::path& dir, dem::DemSystem& sys, coupling::Coupler& cp,
                     RunState& st) {
  {
    std::istringstream is(read_all(dir / "checkpoint.dem"));
    sys.read_state(is);
  }
  std::istringstream is(read_all(dir / "checkpoint.coupling"));
  std::uint64_t magic = 0;
  binary::read(is, magic);
  if (magic != run_magic)
    fail("'{}' is not a coupled-run checkpoint", (dir / "checkpoint.coupling").string());
  binary::read(is, st.phase);
  binary::read(is, st.next_insert_step);
  binary::read(is, st.empty_batches);
  binary::read(is, st.calm_exchanges);
  binary::read(is, st.last_exchange_time);
  std::vector<char> r;
  binary::read(is, r);
  std::istringstream rng(std::string(r.begin(), r.end()));
  rng >> st.rng;
  if (!rng) fail("checkpoint is corrupt (random generator state)");
  cp.read_state(is);
}

/// Signals: a summary with status "interrupted" (and nothing else) in `dir`.
void write_interrupted_summary(const fs::path& dir, nlohmann::json summary, const char* phase) {
  summary["status"] = "interrupted";
  summary["interrupted_in_phase"] = phase;
  fs::create_directories(dir);
  io::write_json((dir / "summary.json").string(), summary);
}

/// The coolant grid; a stop while it is built (a huge grid) writes the interrupted summary.
fluid::Grid interruptible_grid(const io::DemCase& c, const CoupledCase& k, const fs::path& dir,
                               const std::string& case_path) {
  try {
    return fluid::Grid(c.cavity, k.coupling.grid);
  } catch (const Interrupted&) {
    write_interrupted_summary(dir, {{"case", c.name}, {"case_file", case_path}}, "grid");
    throw;
  }
}

}  // namespace

std::string check_coupled_case(const io::CaseFile& file) {
  CoupledCase k{io::read_dem_case(file), io::read_fluid_settings(file.root()),
                io::read_coupling_config(file.root())};
  file.reject_unknown_keys();
  validate(file, k);
  const fluid::Grid grid(k.dem.cavity, k.coupling.grid);  // fails when it does not cover the cavity
  return io::resolved_toml(k.dem) +
         fmt::format(
             "# coupled: exchange every {} DEM steps; coolant grid {} x {} cells; the "
             "[fluid], [heat], [power], [properties] and [coupling] tables are valid\n",
             k.coupling.settings.exchange_interval, grid.nr(), grid.nz());
}

nlohmann::json run_coupled_case(const io::CaseFile& file, const RunOptions& options,
                                const std::string& restart_dir) {
  Timer wall;
  // 1. Read and validate the whole case (and the checkpoint) before anything is written.
  CoupledCase k{io::read_dem_case(file), io::read_fluid_settings(file.root()),
                io::read_coupling_config(file.root())};
  file.reject_unknown_keys();
  validate(file, k);
  const io::DemCase& c = k.dem;
  const CouplingSettings& cs = k.coupling.settings;
  const bool transient = cs.mode == CouplingSettings::Mode::transient;
  const fs::path dir = options.output_dir;
  check_output_dir(dir, restart_dir);
  if (options.threads > 0)
    omp_set_num_threads(options.threads), Eigen::setNbThreads(options.threads);
  const int threads = omp_get_max_threads();

  dem::DemSystem sys(c.cavity, c.dem);
  coupling::Coupler coupler(interruptible_grid(c, k, dir, file.path()), k.fluid, cs);
  RunState st;
  st.rng.seed(c.insertion.seed);
  const std::int64_t N = cs.exchange_interval;
  const auto batch_steps = std::max<std::int64_t>(
      1, static_cast<std::int64_t>(std::ceil(c.insertion.batch_interval / sys.time_step())));
  const auto max_steps = static_cast<std::int64_t>(std::ceil(c.settle.max_time / sys.time_step()));
  if (!restart_dir.empty()) {
    read_checkpoint(restart_dir, sys, coupler, st);
    if (sys.particles().size() > static_cast<std::size_t>(c.pebble_count))
      fail("checkpoint in '{}' holds {} pebbles, the case {}", restart_dir, sys.particles().size(),
           c.pebble_count);
    spdlog::info("resuming from '{}' at step {} (t = {:.4f} s, {} exchanges)", restart_dir,
                 sys.steps(), sys.time(), coupler.exchanges());
  }

  // 2. Outputs.
  fs::create_directories(dir / "figures");
  DemOutputs out(dir.string(), c.output);
  io::PvdSeries field_series((dir / "fields.pvd").string());
  int field_frame = 0;
  double last_field_vtk = -1e300;
  io::CsvWriter log((dir / "coupling_log.csv").string(),
                    "time_s,step,exchange,pebbles,kinetic_energy_per_pebble_j,max_porosity_change,"
                    "max_solid_temperature_change_k,pressure_drop_change,pressure_drop_pa,"
                    "frictional_pressure_drop_pa,outlet_mixed_temperature_k,"
                    "max_solid_temperature_k,flow_iterations,exchange_wall_time_s,clamped_cells,"
                    "solid_volume_relative_error");
  nlohmann::json summary;
  summary["case"] = c.name;
  summary["case_file"] = file.path();
  summary["threads"] = threads;
  summary["status"] = "running";
  summary["restarted_from"] = restart_dir;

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
    io::write_fields_vtr((dir / name).string(), coupler.grid(), coupler.solver().fields());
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
  std::string status = "running", phase_name = "fill";
  bool converged = false;
  try {
    // 3. Fill, pack and converge: DEM steps with an exchange every N steps.
    while (true) {
      if (stop_requested() || (cs.stop_at_step > 0 && sys.steps() >= cs.stop_at_step)) {
        status = "interrupted";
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
          write_checkpoint(dir, sys, coupler, st, file.path());
        if (st.phase == Phase::pack) {
          if (transient) {
            if (sys.time() >= cs.end_time - 1e-12) {
              status = "completed", converged = true;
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
              status = "completed", converged = true;
              break;
            }
          }
        }
      }
      if (sys.steps() >= max_steps) {
        status = st.phase == Phase::fill ? "failed" : "not_converged";
        break;
      }
    }
    progress.finish();
  } catch (const Interrupted&) {
    // A stop inside an exchange, an insertion or a DEM step (neighbour list): no consistent
    // state to checkpoint; the last periodic checkpoint (if any) stays valid for --restart.
    progress.finish();
    summary["simulated_time_s"] = sys.time();
    summary["dem_steps"] = sys.steps();
    summary["pebbles"] = sys.particles().size();
    summary["wall_time_s"] = wall.seconds();
    summary["exchanges"] = coupler.exchanges();
    summary["interrupted_in"] = activity;
    write_interrupted_summary(dir, summary, phase_name.c_str());
    summary["status"] = "interrupted";
    return summary;
  } catch (const Error& e) {
    summary["status"] = "failed";
    summary["error"] = e.what();
    summary["failed_in_phase"] = phase_name;
    summary["simulated_time_s"] = sys.time();
    summary["dem_steps"] = sys.steps();
    io::write_json((dir / "summary.json").string(), summary);
    throw;
  }
  if (status == "completed") st.phase = Phase::done;
  write_checkpoint(dir, sys, coupler, st, file.path());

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
    io::write_fields_csv((dir / "fields.csv").string(), g, f);
    io::write_velocity_radial_csv((dir / "velocity_radial.csv").string(), g, f,
                                  k.coupling.profile_heights);
    if (sys.time() > last_field_vtk) write_field_frame();
  }
  out.log(sys);
  out.vtk(sys, temperature);
  io::write_pebbles_csv((dir / "pebbles.csv").string(), P, temperature);
  {
    io::CsvWriter csv((dir / "porosity_radial.csv").string(), "z_m,distance_from_wall_m,porosity");
    for (const auto& prof :
         dem::radial_porosity(P, c.cavity, c.output.porosity_heights, c.output.porosity_bin))
      for (std::size_t i = 0; i < prof.porosity.size(); ++i)
        csv.row({prof.z, prof.distance_from_wall[i], prof.porosity[i]});
  }
  const auto cst = sys.contact_stats();
  const double seconds = wall.seconds();
  double z_top = -1e300, z_bottom = 1e300, t_max = 0.0;
  for (std::size_t i = 0; i < P.size(); ++i) {
    z_top = std::max(z_top, P.position[i].z + P.radius[i]);
    z_bottom = std::min(z_bottom, P.position[i].z - P.radius[i]);
  }
  for (double t : temperature) t_max = std::max(t_max, t);
  summary["status"] = status;
  summary["pebbles"] = P.size();
  summary["dem_steps"] = sys.steps();
  summary["time_step_s"] = sys.time_step();
  summary["rayleigh_time_step_s"] = sys.rayleigh_step();
  summary["simulated_time_s"] = sys.time();
  summary["wall_time_s"] = seconds;
  summary["dem_wall_time_s"] = dem_seconds;
  summary["exchange_wall_time_s"] = exchange_seconds;
  summary["particle_steps_per_second"] =
      dem_seconds > 0 ? static_cast<double>(P.size()) * static_cast<double>(sys.steps()) / seconds
                      : 0.0;
  summary["kinetic_energy_per_pebble_j"] = ke_per_pebble();
  // Away from the walls by 6 r (3 d), or a quarter of the cavity radius in small cores.
  summary["bulk_packing_fraction"] = dem::bulk_packing_fraction(
      P, c.cavity, std::min(6.0 * c.pebble.radius, 0.25 * c.cavity.side().r_max()));
  summary["max_overlap_over_radius"] = cst.max_overlap_over_radius;
  summary["mean_coordination_number"] = cst.mean_coordination;
  summary["pebbles_outside_cavity"] = dem::pebbles_outside(P, c.cavity);
  summary["pebble_radius_m"] = c.pebble.radius;
  summary["bed_top_z_m"] = P.size() == 0 ? 0.0 : z_top;
  summary["bed_bottom_z_m"] = P.size() == 0 ? 0.0 : z_bottom;
  summary["cavity_top_z_m"] = c.cavity.z_top();
  summary["floor_z_m"] = c.cavity.z_bottom();
  nlohmann::json profile = nlohmann::json::array();
  for (const auto& pt : c.cavity.side().points()) profile.push_back({pt.r, pt.z});
  summary["wall_profile_r_z_m"] = profile;
  summary["max_pebble_temperature_k"] = t_max;
  nlohmann::json cj;
  cj["mode"] = transient ? "transient" : "steady";
  cj["exchange_interval_steps"] = N;
  cj["exchanges"] = coupler.exchanges();
  cj["converged"] = converged;
  cj["converged_exchanges_required"] = cs.converged_exchanges;
  cj["kinetic_energy_tolerance_j"] = ke_tol;
  cj["porosity_tolerance"] = cs.porosity_tolerance;
  cj["temperature_tolerance_k"] = cs.temperature_tolerance;
  cj["pressure_tolerance"] = cs.pressure_tolerance;
  cj["last_max_porosity_change"] = last.max_porosity_change;
  cj["last_max_solid_temperature_change_k"] = last.max_temperature_change;
  cj["last_pressure_drop_change"] = last.pressure_drop_change;
  cj["solid_volume_relative_error"] = last.solid_volume_relative_error;
  cj["clamped_cells"] = last.clamped_cells;
  cj["force_interpolation"] = "exact-volume weights (cell_map)";
  if (transient) cj["end_time_s"] = cs.end_time;
  summary["coupling"] = cj;
  if (coupler.has_fields()) {
    summary.update(
        io::coolant_summary_json(coupler.solver().summary(), coupler.grid(), last.solve));
    // Cells without pebbles carry max_porosity's token solid (and its share of the power): the
    // solid maxima are taken over cells with a solid fraction of at least 5 %.
    const auto now = coupling::map_pebbles(coupler.grid(), P, cs.min_porosity, cs.max_porosity);
    const auto& f = coupler.solver().fields();
    double ts = 0.0, dts = -1e300;
    for (int cell = 0; cell < coupler.grid().cell_count(); ++cell)
      if (coupler.grid().active(cell) && now.solid_fraction[cell] >= 0.05) {
        ts = std::max(ts, f.solid_temperature[cell]);
        dts = std::max(dts, f.solid_temperature[cell] - f.fluid_temperature[cell]);
      }
    summary["solver_max_solid_temperature_k"] = summary["max_solid_temperature_k"];
    summary["solver_max_solid_minus_fluid_k"] = summary["max_solid_minus_fluid_k"];
    summary["max_solid_temperature_k"] = ts;
    summary["max_solid_minus_fluid_k"] = dts;
  }
  io::write_json((dir / "summary.json").string(), summary);
  if (c.output.figures)
    draw_figures(find_source_dir(options.source_dir, "/proc/self/exe"), dir.string(),
                 "plot_coupled.py");
  if (status == "not_converged")
    fail(
        "the coupled steady state was not reached by dem.settle.max_time = {} s: kinetic energy "
        "per pebble {:.3g} J (tolerance {:.3g}), last max porosity change {:.3g} (tolerance "
        "{:.3g}), T_s change {:.3g} K (tolerance {:.3g}), pressure-drop change {:.3g} (tolerance "
        "{:.3g}); results and a checkpoint are in '{}': resume with --restart and a larger "
        "max_time, or loosen [coupling] tolerances",
        c.settle.max_time, ke_per_pebble(), ke_tol, last.max_porosity_change, cs.porosity_tolerance,
        last.max_temperature_change, cs.temperature_tolerance, last.pressure_drop_change,
        cs.pressure_tolerance, dir.string());
  if (status == "failed")
    fail("dem.settle.max_time = {} s reached while still inserting ({} of {} pebbles in)",
         c.settle.max_time, P.size(), c.pebble_count);
  return summary;
}

}  // namespace pebsim::simulation
