#pragma once
/// Physical and size bounds applied at the edge (docs/case-file.md, "Bounds"): a value outside
/// them is a typo or a unit slip, or a case no machine can run, and is refused before anything
/// starts.
#include <cstdint>

#include "io/case_file.hpp"

namespace pebsim::io::bounds {

/// Pebble radius [m]: 1 micrometre to 1 m.
inline const Range pebble_radius{1e-6, 1.0, true, true};
/// Any length of the cavity (wall radius, active-core radius) [m]: up to 100 m.
inline constexpr double max_radius = 100.0;
/// Any height (profile z, floor, ceiling) [m]: within +-1000 m.
inline constexpr double max_abs_z = 1000.0;
/// Young's modulus [Pa]: 1e5 (soft rubber) to 1e13 (beyond diamond).
inline const Range youngs_modulus{1e5, 1e13, true, true};
/// Densities of pebbles and coolant [kg/m^3]: 1 (a gas) to 1e5 (beyond osmium).
inline const Range density{1.0, 1e5, true, true};
/// Each gravity component [m/s^2].
inline const Range gravity_component{-1000.0, 1000.0, true, true};
/// Simulated times (max_time, batch_interval) [s].
inline const Range duration{0.0, 1e6, false, true};
/// Initial speed of inserted pebbles [m/s].
inline const Range initial_speed{0.0, 1000.0, true, true};
/// Integer counts cast to int (iterations, steps, intervals).
inline constexpr double max_int_count = 1e9;
/// DEM steps of a run: max_time / time_step.
inline constexpr double max_dem_steps = 1e12;
/// VTK frames of a run: max_time / vtk_interval.
inline constexpr double max_vtk_frames = 1e5;
/// Radial bins of one porosity profile: wall radius / porosity_bin.
inline constexpr double max_porosity_bins = 1e5;
/// Neighbour-list cells of a DEM run (the limit of dem::NeighborList).
inline constexpr double max_neighbor_cells = 2e8;
/// Cells of a coolant grid (flow and coupled cases).
inline constexpr double max_grid_cells = 1e5;
/// Memory of one pebble [B] (docs/performance.md: 451 B at 1 thread, 499 at 2).
inline constexpr double bytes_per_pebble = 500.0;
/// Bytes per neighbour-list cell (the cell_start array).
inline constexpr double bytes_per_neighbor_cell = 4.0;
/// The physical memory of this machine [B] (0 when unknown).
double physical_memory_bytes();

}  // namespace pebsim::io::bounds
