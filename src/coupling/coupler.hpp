#pragma once
/// The exchange of the coupled DEM-CFD-thermal run (paper section 2.2, SPEC section 3).
///
/// One exchange: map the pebbles to the coarse grid (porosity, pebble velocity), solve the
/// coolant momentum/pressure and both energy equations, give every pebble its fluid force
/// (external_force, held until the next exchange). The caller steps the DEM N times between
/// exchanges (the scheduler lives in simulation/coupled_run.cpp).
///
/// Steady mode: every exchange solves the fields to convergence from scratch with a fresh
/// FlowSolver, so the fields are a pure function of the pebble state: no thermal physical time
/// is needed, and a restarted run reproduces them bit for bit. Transient mode: the first exchange
/// solves the steady state, later ones advance the fields by the exchange interval (implicit
/// Euler).
#include <cstdint>
#include <istream>
#include <limits>
#include <memory>
#include <ostream>
#include <unordered_map>
#include <unordered_set>
#include <vector>

#include "coupling/cell_map.hpp"
#include "coupling/fluid_force.hpp"
#include "coupling/pebble_store.hpp"
#include "dem/dem_system.hpp"
#include "fluid/flow_solver.hpp"

namespace pebsim::coupling {

struct CouplingSettings {
  enum class Mode { steady, transient };
  Mode mode = Mode::steady;
  std::int64_t exchange_interval = 1000;  ///< DEM steps between exchanges
  double min_porosity = 0.2;              ///< lower bound of the porosity handed to the solver
  double max_porosity = 0.99;             ///< upper bound (cells without pebbles; see cell_map)
  /// C_a of the pebbles' added mass C_a rho_f V_p (0: off; 0.5 for a sphere), with rho_f the
  /// coolant density at the inlet temperature (io sets dem::DemSettings::added_mass_density).
  double added_mass_coefficient = 0.0;
  // Steady convergence (docs/coupling.md, "Steady state"): over the last `convergence_window` of
  // simulated time, the drift of every quantity, taken as a rate (the change at an exchange over
  // the time since the previous one) times the window, stayed below its tolerance at every
  // exchange, together with dem.settle.kinetic_energy_per_pebble: independent of the interval.
  double convergence_window = 0.15;      ///< [s] (3 x the paper's 0.05 s exchange interval)
  double porosity_tolerance = 2e-3;      ///< max drift of a cell's eps over the window
  double temperature_tolerance = 0.05;   ///< max drift of a cell's T_s over the window [K]
  double pressure_tolerance = 1e-3;      ///< relative drift of (p_in - p_out) over the window
  int converged_exchanges = 1;           ///< at least this many exchanges in the window
  double end_time = 0.0;                 ///< transient: simulated end time [s]
  std::int64_t checkpoint_interval = 0;  ///< exchanges between checkpoints (0: at the end only)
  std::int64_t stop_at_step = 0;         ///< checkpoint and stop at this DEM step (0: never)
  /// Kinds of different radii: the coolant closures take each cell's Sauter mean diameter of its
  /// pebble pieces (CellMap::sauter_diameter; cells without pebbles: [fluid] pebble_diameter).
  /// false: one diameter, [fluid] pebble_diameter, everywhere.
  bool cell_sauter_diameter = false;
  /// Steady mode: false solves the exchanges of the fill (until every pebble is in) without the
  /// energy equations, the coolant at the inlet temperature (docs/coupling.md, "Heat during the
  /// fill"); the heat comes on at the first exchange after it. A heated gas at low flow through a
  /// loose, falling bed may have no steady state to solve for.
  bool heat_during_fill = true;
};

/// What an exchange does with the coolant fields before it hands out the forces.
enum class FieldUpdate {
  steady,       ///< solve them to their steady state from scratch (also when none exist yet)
  forces_only,  ///< keep them: forces from the current fields (e.g. for newly inserted pebbles)
  advance,      ///< advance them by a time step (transient runs; a zero step keeps them)
};

/// What one exchange did and how much the fields moved since the previous one.
struct ExchangeReport {
  std::int64_t index = 0;
  double max_porosity_change = 0.0;
  double max_temperature_change = 0.0;       ///< [K]
  double pressure_drop_change = 0.0;         ///< relative
  double solid_volume_relative_error = 0.0;  ///< |sum V_ic - sum V_p| / sum V_p
  int clamped_cells = 0;
  /// Smallest drag relaxation time (m_i + added mass) / K_i over the pebbles [s] (infinite: no
  /// drag); the drag is implicit (stable for any step), this says how fast pebbles follow it.
  double min_drag_relaxation_time_s = std::numeric_limits<double>::infinity();
  fluid::SolveReport solve;
  double wall_time_s = 0.0;
};

class Coupler {
 public:
  Coupler(fluid::Grid grid, fluid::FluidSettings fluid, CouplingSettings settings);

  /// Maps the pebbles, updates the fields as `update` says (`time_step` [s]: the step of
  /// FieldUpdate::advance, >= 0) and sets every pebble's external_force to its fluid force.
  ExchangeReport exchange(dem::DemSystem& sys, FieldUpdate update, double time_step = 0.0);

  /// `[fuel] pebble_power`: the power of every pebble by id [W] (ids past the end: 0). From then
  /// on the coolant's cell power is these powers mapped onto the cells (cell_power) instead of the
  /// power map of [power]. Empty: the power map (the default).
  void set_pebble_power(std::vector<double> power_by_id) { power_by_id_ = std::move(power_by_id); }
  /// The pebbles' powers of the last exchange in its particle order (empty without
  /// set_pebble_power).
  const std::vector<double>& pebble_power() const { return pebble_power_; }

  /// Transient mode: the pebbles' temperature profiles are the solid's heat store
  /// (pebble_store.hpp; not owned, must outlive the coupler): each pebble's heat is its profile's
  /// heat content, started steady at the first solve (and for a pebble new since the last solve,
  /// at the old level's T_s), and the profiles are stepped here at every advance. Null (the
  /// default): the lumped store, each pebble's share of its cells' (1 - eps) rho_s h_s(T_s) V.
  /// Set before the first exchange.
  void set_pebble_store(PebbleStore* store) { store_ = store; }
  bool has_pebble_store() const { return store_ != nullptr; }

  /// Steady mode: whether the solves include the energy equations (CouplingSettings::
  /// heat_during_fill: off during the fill); from the next solve on.
  void set_heat(bool on) { heat_ = on; }
  bool heat() const { return heat_; }

  bool has_fields() const { return solver_ != nullptr; }
  const fluid::FlowSolver& solver() const { return *solver_; }
  const fluid::Grid& grid() const { return grid_; }
  const CouplingSettings& settings() const { return settings_; }
  /// The map of the last exchange.
  const CellMap& map() const { return map_; }
  std::int64_t exchanges() const { return index_; }

  /// Transient mode: the solid's heat carried by the pebbles (docs/coupling.md, "Transient heat
  /// books"), relative to the inlet temperature [J].
  struct HeatBooks {
    double pebbles_j = 0.0;   ///< sum of the pebbles' heat now
    double inserted_j = 0.0;  ///< heat brought in by pebbles new since the first solve
    /// Coolant heat of the volume those pebbles took at the old level (counted in at the old
    /// level's porosity, docs/coupling.md "Insertion in a transient run").
    double displaced_fluid_j = 0.0;
    double removed_j = 0.0;  ///< heat carried out by pebbles that left the bed
  };
  const HeatBooks& heat_books() const { return books_; }
  /// The heat of pebble `id` [J] (0 when it has none yet).
  double pebble_heat(std::int64_t id) const;

  /// Inputs (porosity, solid fraction, pebble velocity, the pebble power file's cell power) and
  /// change references of the last exchange; read_state re-solves the fields from them (steady
  /// mode), identical to the ones written.
  void write_state(std::ostream& os) const;
  /// `particles`: the restored bed, mapped for map() and the pebble powers of set_pebble_power.
  void read_state(std::istream& is, const dem::ParticleSet* particles = nullptr);

 private:
  void solve_fresh();
  /// The old solid heat per cell: the pebbles' heat at their new positions (map_), pebbles new
  /// since the last solve bringing the heat of their cells' old T_s.
  std::vector<double> mapped_solid_heat(const dem::ParticleSet& p);
  /// Shares each cell's new solid heat among its pebbles by their heat weights (a lone pebble
  /// keeps its heat).
  void distribute_solid_heat(const dem::ParticleSet& p);
  /// Transient, after the first (steady) solve: the books start from the pebbles' heat (their
  /// profiles' with a pebble store, else their shares of the cells' solid heat).
  void start_books(const dem::ParticleSet& p);
  /// FieldUpdate::advance by time_step > 0 (`books`: transient mode's heat books).
  fluid::SolveReport advance(const dem::ParticleSet& p, double time_step, bool books);
  /// With a pebble store: steady profiles for the pebbles of `p` without one (`all`: for every
  /// pebble) at the surface temperatures of the solver's fields and the powers `power`.
  void start_profiles(const dem::ParticleSet& p, const std::vector<double>& power, bool all);
  /// With a pebble store, after the solve: steps the profiles of `store` at the new surface
  /// temperatures and takes every pebble's heat from them (a lone pebble keeps its profile).
  void step_profiles(const dem::ParticleSet& p, const ProfileSolidStore& store, double dt);
  /// Transient: adds the pieces of the pebbles new since the last solve (not yet counted) to
  /// inserted_volume_, at their positions now (their insertion).
  void count_inserted(const dem::ParticleSet& p);
  /// Transient, before an advance: the last solve's porosity and solid fraction with the
  /// inserted pebbles counted in, handed to the solver as the old level; clears the count.
  void set_old_level_with_inserted();
  /// CouplingSettings::cell_sauter_diameter: map_'s Sauter diameters ([fluid] pebble_diameter
  /// where a cell has no pebbles); else empty (the solver's one diameter).
  std::vector<double> cell_diameters() const;
  /// With set_pebble_power: the pebble powers and cell power of map_ for `p`.
  void map_pebble_power(const dem::ParticleSet& p);

  fluid::Grid grid_;
  fluid::FluidSettings fluid_;
  CouplingSettings settings_;
  std::unique_ptr<fluid::FlowSolver> solver_;
  bool heat_ = true;  ///< set_heat
  CellMap map_;
  std::int64_t index_ = 0;
  std::vector<double> porosity_, solid_fraction_, velocity_r_, velocity_z_;  // inputs of the
                                                                             // last solve
  std::vector<double> diameter_;  ///< per cell (cell_diameters) of the last solve
  std::vector<double> last_porosity_, last_temperature_;
  double last_pressure_drop_ = 0.0;
  std::unordered_map<std::int64_t, double> pebble_heat_;  ///< transient: id -> heat [J]
  PebbleStore* store_ = nullptr;                          ///< set_pebble_store
  std::unique_ptr<ProfileSolidStore> step_store_;         ///< the last step's (the solver's books)
  HeatBooks books_;
  std::vector<double> inserted_volume_;            ///< per cell [m^3], since the last solve
  std::unordered_set<std::int64_t> inserted_ids_;  ///< the pebbles counted in it
  std::vector<double> power_by_id_, pebble_power_, cell_power_;
};

}  // namespace pebsim::coupling
