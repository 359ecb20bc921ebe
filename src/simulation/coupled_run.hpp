#pragma once
/// The tightly coupled DEM-CFD-thermal run of a case with a [coupling] table (docs/coupling.md).
#include <string>

#include "io/case_file.hpp"
#include "io/coupled_case.hpp"
#include "simulation/dem_run.hpp"

namespace pebsim::simulation {

/// True when the case has a [coupling] table (then `pebsim run` calls run_coupled_case).
bool is_coupled_case(const io::CaseFile& file);

/// `pebsim check` of a coupled case: reads and validates every part (unknown keys rejected) and
/// returns the resolved DEM configuration plus a line on the coupling. Writes nothing.
std::string check_coupled_case(const io::CaseFile& file);

/// Runs a coupled case read and validated by io::read_coupled_case (before anything is written):
/// fills the cavity, lets the bed pack under gravity and
/// the coolant's forces with an exchange every N DEM steps, to the coupled steady state (or the
/// transient end time), and writes SPEC section 5's outputs into options.output_dir. Returns the
/// summary. `restart_dir` non-empty: resumes from that folder's checkpoint, bit for bit.
/// SIGINT/SIGTERM (stop_requested()) or [coupling] stop_at_step: writes a checkpoint and the
/// current results and returns with status "interrupted". A steady run that does not converge
/// by dem.settle.max_time writes its results (status "not_converged") and throws pebsim::Error.
io::RunSummary run_coupled_case(const io::CoupledCase& k, const RunOptions& options,
                                const std::string& restart_dir);
/// The same, reading the case first (io::read_coupled_case).
io::RunSummary run_coupled_case(const io::CaseFile& file, const RunOptions& options,
                                const std::string& restart_dir);

}  // namespace pebsim::simulation
