#pragma once
/// `pebsim flow CASE.toml`: coolant flow and heat on a prescribed porosity field (no DEM).
#include <string>

namespace pebsim::simulation {

/// Reads the case, solves (steady, or transient steps), writes summary.json, fields.csv,
/// velocity_radial.csv, fields_*.vtr + fields.pvd and figures/*.png into `output_dir` (empty:
/// results/<case name>), and returns the process exit code. Throws pebsim::Error for user errors;
/// nothing partial is left behind (results are written into a temporary folder next to
/// `output_dir` and renamed at the end). `threads` <= 0: default. A stop request (SIGINT/SIGTERM,
/// pebsim::Interrupted) leaves only summary.json with status "interrupted" and returns 130.
int run_flow_case(const std::string& case_path, const std::string& output_dir, int threads);

}  // namespace pebsim::simulation
