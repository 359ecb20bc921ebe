#pragma once
/// A DEM run: fill the cavity, settle the bed, optionally time a dense phase, write the results.
#include <string>

#include "io/dem_case.hpp"
#include "io/run_summary.hpp"
#include "simulation/dem_stages.hpp"

namespace pebsim::simulation {

struct RunOptions {
  std::string output_dir = "results";
  int threads = 0;         ///< 0: OpenMP's default
  bool progress = true;    ///< progress line on a terminal
  std::string source_dir;  ///< project folder (for tools/); empty: next to the executable
};

/// Runs the case and writes SPEC section 5's DEM outputs into options.output_dir. Returns the
/// summary. On an error mid-run the files written so far stay, summary.json records the error,
/// and the pebsim::Error is rethrown. A stop request (SIGINT/SIGTERM) between steps ends the
/// stages and writes every result with status "interrupted"; one inside a fill or a neighbour
/// list build (pebsim::Interrupted) writes summary.json only, with status "interrupted" and
/// `interrupted_in_phase`.
io::RunSummary run_dem_case(const io::DemCase& c, const RunOptions& options);

}  // namespace pebsim::simulation
