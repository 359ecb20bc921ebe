#pragma once
/// The stages of a DEM run, shared by `pebsim run` with and without coolant coupling.
#include <cstdint>
#include <functional>
#include <random>

#include "core/stop.hpp"
#include "dem/dem_system.hpp"
#include "io/dem_case.hpp"

namespace pebsim::simulation {

/// Steps between progress lines of a run, and the longest run of steps between stop checks.
inline constexpr std::int64_t progress_interval = 100;

/// What a stage does between its DEM steps (writers, progress, ...). The steps go in runs
/// (DemSystem::run, which fuses each step's closing half kick with the next one's opening kick):
/// `steps_until(sys, limit)` says how many steps may pass before `after` is due again (between
/// 1 and limit; empty: every step), and `after` is called after each run.
struct StepHooks {
  std::function<std::int64_t(const dem::DemSystem&, std::int64_t limit)> steps_until;
  std::function<void(dem::DemSystem&)> after;
};

/// Advances `steps` DEM steps in the runs `hooks` allow, calling hooks.after after each; returns
/// early when a stop is requested (seen between runs: keep them short, e.g. <= 100 steps).
void advance(dem::DemSystem& sys, std::int64_t steps, const StepHooks& hooks);
/// Called for pebbles [from, size) right after they are inserted (e.g. to give them body forces).
using InsertHook = std::function<void(dem::DemSystem&, std::size_t from)>;

/// One insertion batch: the lattice (all at once) or one random batch of the pebbles still to
/// come. Counts batches that found no room in `empty_batches` (part of a run's state) and throws
/// after 50 in a row. Returns the pebbles added. The one batch of both the DEM and coupled runs.
std::size_t insert_batch(dem::DemSystem& sys, const io::DemCase& c, std::mt19937_64& rng,
                         std::int64_t& empty_batches);

/// Inserts the case's pebbles: a lattice at once, or random batches with `batch_interval` of
/// simulated time between them until all are in. Throws when the region stays full or
/// settle.max_time passes first. Returns early when a stop is requested between steps; throws
/// pebsim::Interrupted when it comes inside a lattice or random insertion.
void fill_cavity(dem::DemSystem& sys, const io::DemCase& c, std::mt19937_64& rng,
                 const InsertHook& on_insert, const StepHooks& hooks);

/// Steps until the mean kinetic energy per pebble is below settle.kinetic_energy_per_pebble
/// (checked every check_interval steps) or settle.max_time is reached. Returns the step at which
/// the bed settled, or -1.
std::int64_t settle_bed(dem::DemSystem& sys, const io::SettleConfig& s, const StepHooks& hooks);

/// Hydrostatic buoyancy of a still coolant on pebbles [from, size): -rho_f V_p g.
void apply_buoyancy(dem::DemSystem& sys, double fluid_density, std::size_t from);

/// Set by SIGINT/SIGTERM (core/stop.hpp): stages stop at the next step and the caller writes its
/// results; the long loops inside a step or a fill throw pebsim::Interrupted.
using pebsim::install_stop_handler;
using pebsim::stop_requested;

}  // namespace pebsim::simulation
