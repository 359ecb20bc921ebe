#pragma once
/// Figures are drawn by the project's Python script (numpy + matplotlib from Debian).
#include <string>

#include "io/output_folder.hpp"

namespace pebsim::simulation {

/// Runs `/usr/bin/python3 <source_dir>/tools/<script_name> <folder>`, which draws into
/// <folder>/figures/ (registered as pebsim's, with the files the script adds); a missing script,
/// Python or matplotlib only warns (the data files are the results, the figures a convenience).
void draw_figures(const std::string& source_dir, io::OutputFolder& folder,
                  const std::string& script_name = "plot_results.py");

/// The project folder holding tools/: `hint` if it has tools/plot_results.py, else the
/// folder above the executable's build folder, else the source tree pebsim was built from.
std::string find_source_dir(const std::string& hint, const std::string& executable_path);

}  // namespace pebsim::simulation
