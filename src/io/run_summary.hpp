#pragma once
/// The typed result of every run kind and its one writer, summary.json (docs/outputs.md lists
/// every key with its meaning and unit). A part that does not apply to a run kind is empty, and
/// its keys are absent from the file, never 0.
#include <cstdint>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "dem/dem_system.hpp"
#include "fluid/flow_solver.hpp"
#include "geometry/cavity.hpp"

namespace pebsim::io {

enum class RunKind { dem, flow, coupled };
enum class RunStatus { running, completed, interrupted, not_converged, failed };
const char* name(RunKind kind);
const char* name(RunStatus status);

/// The pebble bed at the end of a DEM or coupled run.
struct BedSummary {
  std::int64_t pebbles = 0;
  std::int64_t dem_steps = 0;
  double time_step_s = 0.0;
  double rayleigh_time_step_s = 0.0;
  double particle_steps_per_second = 0.0;  ///< pebbles x steps / wall time of the whole run
  /// Solid fraction of the pebbles at least bulk_margin_m from the walls and the bed's ends.
  double bulk_packing_fraction = 0.0;
  double bulk_margin_m = 0.0;  ///< min(3 d, R_max / 4)
  double max_overlap_over_radius = 0.0;
  double mean_coordination_number = 0.0;
  /// mu of the touching contacts (pebble-pebble and wall): smallest, mean, largest (0: none).
  double contact_friction_min = 0.0, contact_friction_mean = 0.0, contact_friction_max = 0.0;
  double kinetic_energy_per_pebble_j = 0.0;
  std::int64_t pebbles_outside_cavity = 0;
  double pebble_radius_m = 0.0;
  std::optional<double> bed_top_z_m, bed_bottom_z_m;  ///< absent without pebbles
  std::optional<bool> settled;                        ///< DEM runs: settled before max_time
  std::optional<double> memory_bytes_per_pebble;      ///< DEM runs
  /// The axial (z, + up) force of the pebbles on the floor, the ceiling and the side walls [N]
  /// at the end, with their contact counts (dem::DemSystem::wall_loads).
  double floor_load_z_n = 0.0, ceiling_load_z_n = 0.0, side_load_z_n = 0.0;
  std::int64_t floor_contacts = 0, ceiling_contacts = 0, side_contacts = 0;
  /// A DEM run with [pebbles.kindN]: kind name -> pebbles of that kind (empty: one kind, not
  /// written; a coupled run's fuel kinds are FuelSummary's).
  std::map<std::string, std::int64_t> pebbles_per_kind;
};

/// The cavity of a DEM or coupled run (for the figure scripts).
struct CavitySummary {
  double floor_z_m = 0.0;
  double top_z_m = 0.0;
  std::vector<std::pair<double, double>> wall_profile_r_z_m;
};

/// The timed dense phase of a DEM run (SPEC section 7's benchmark).
struct DensePhaseSummary {
  std::int64_t steps = 0;
  double wall_time_s = 0.0;
  double particle_steps_per_second = 0.0;
};

/// The coolant and heat of a flow or coupled run.
struct CoolantSummary {
  fluid::FlowSummary flow;  ///< the solver's integral numbers
  /// Max of the cell solid (pebble surface) temperature and of T_s - T_f over the active cells
  /// whose solid fraction is at least 5 % (see docs/outputs.md).
  double max_pebble_surface_temperature_k = 0.0;
  double max_surface_minus_fluid_k = 0.0;
  double mean_packing_fraction = 0.0;  ///< volume-weighted 1 - eps over the active cells
  int grid_radial_cells = 0, grid_axial_cells = 0;
  double grid_dr_m = 0.0, grid_dz_m = 0.0;
  fluid::SolveReport solve;  ///< the last solve's convergence
};

/// The exchange schedule of a coupled run.
struct CouplingSummary {
  std::string mode;  ///< "steady" or "transient"
  std::int64_t exchange_interval_steps = 0;
  std::int64_t exchanges = 0;
  bool converged = false;
  std::int64_t converged_exchanges_required = 0;  ///< calm exchanges in a row to converge
  std::int64_t window_exchanges = 0;              ///< exchange intervals in the convergence window
  double convergence_window_s = 0.0;
  /// The steady test's net drift over the window at the last exchange (absent: not covered).
  std::optional<double> window_porosity_drift, window_solid_temperature_drift_k,
      window_pressure_drop_drift, window_max_kinetic_energy_per_pebble_j;
  double kinetic_energy_tolerance_j = 0.0;
  double porosity_tolerance = 0.0;
  double temperature_tolerance_k = 0.0;
  double pressure_tolerance = 0.0;
  double last_max_porosity_change = 0.0;
  double last_max_solid_temperature_change_k = 0.0;
  double last_pressure_drop_change = 0.0;
  double solid_volume_relative_error = 0.0;
  std::int64_t clamped_cells = 0;
  /// Smallest drag relaxation time (m + added mass) / K of any pebble at any exchange [s], and
  /// the exchange interval and the DEM time step over it (absent: no drag).
  std::optional<double> min_drag_relaxation_time_s;
  std::optional<double> exchange_interval_over_drag_relaxation_time;
  std::optional<double> time_step_over_drag_relaxation_time;
  std::optional<double> end_time_s;  ///< transient runs
  /// Max of pebbles.csv's temperature_k (each pebble's surface temperature from the cell field).
  double max_interpolated_pebble_surface_temperature_k = 0.0;
  double dem_wall_time_s = 0.0;
  double exchange_wall_time_s = 0.0;
  double insertion_wall_time_s = 0.0;  ///< random insertion batches (their exchanges apart)
  double output_wall_time_s = 0.0;     ///< periodic outputs: logs, VTK frames, checkpoints
  std::string restarted_from;          ///< empty: not a restart
};

/// Where a pebble maximum occurs.
struct HottestPebble {
  double temperature_k = 0.0;
  std::int64_t pebble_id = -1;
  double x_m = 0.0, y_m = 0.0, z_m = 0.0;
};

/// One pebble kind's temperatures and powers in a coupled run (FuelSummary::per_kind).
struct KindFuelSummary {
  std::int64_t pebbles = 0;
  bool has_fuel = false;  ///< false: a graphite kind, no fuel or kernel maxima
  HottestPebble max_surface, max_centre, max_fuel, max_kernel;
  double max_power_w = 0.0;
  double mean_power_w = 0.0;  ///< over the kind's pebbles
};

/// The temperatures inside the pebbles of a coupled run (docs/fuel.md).
struct FuelSummary {
  std::string profiles;  ///< "steady" or "transient"
  int nodes = 0;
  double fuel_zone_outer_radius_m = 0.0;
  HottestPebble max_fuel, max_kernel, max_surface;
  double max_pebble_centre_temperature_k = 0.0;
  double pebble_power_w = 0.0;  ///< summed over the pebbles
  double max_pebble_power_w = 0.0;
  double unassigned_power_w = 0.0;  ///< cell power where no fuel pebble is
  std::map<std::string, std::int64_t> pebbles_per_kind;
  std::map<std::string, KindFuelSummary> per_kind;  ///< by kind name
};

struct RunSummary {
  RunKind kind = RunKind::dem;
  RunStatus status = RunStatus::running;
  std::string error;            ///< status failed / not_converged: the message
  std::string failed_in_phase;  ///< status failed: fill, settle, dense, pack, solve, ...
  /// status interrupted by a stop inside a phase (only summary.json written): fill, settle, ...
  std::string interrupted_in_phase;
  std::string interrupted_in;  ///< coupled runs, with interrupted_in_phase: dem_step, insertion,
                               ///< exchange
  std::string case_name;
  std::string case_file;
  int threads = 0;
  std::string simd;  ///< DEM, coupled: the pair and wall loops' target (dem::SimdTarget's name)
  double simulated_time_s = 0.0;
  double wall_time_s = 0.0;
  std::optional<BedSummary> bed;
  std::optional<CavitySummary> cavity;
  std::optional<DensePhaseSummary> dense_phase;
  std::optional<CoolantSummary> coolant;
  std::optional<CouplingSummary> coupling;
  std::optional<FuelSummary> fuel;
};

/// The bed part from a DEM system (one definition of every bed key for every run kind); the bulk
/// packing fraction is measured min(3 d, R_max / 4) from the walls and the bed's ends;
/// `kind_names` (a DEM case's [pebbles.kindN] names, indexed by ParticleSet::kind) gives
/// pebbles_per_kind.
BedSummary bed_summary(const dem::DemSystem& sys, const geometry::Cavity& cavity,
                       double pebble_radius, double wall_time_s,
                       const std::vector<std::string>& kind_names = {});
/// The cavity part (floor, top, wall profile).
CavitySummary cavity_summary(const geometry::Cavity& cavity);

/// The coolant part from a solver's state (one definition of the maxima for every run kind).
CoolantSummary coolant_summary(const fluid::FlowSolver& solver, const fluid::SolveReport& report);

/// summary.json's content: every key once (docs/outputs.md), with the deprecated aliases.
nlohmann::json to_json(const RunSummary& s);
/// Writes summary.json atomically.
void write_summary(const std::string& path, const RunSummary& s);

}  // namespace pebsim::io
