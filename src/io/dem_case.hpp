#pragma once
/// The DEM part of a case file, read and validated into plain structs.
#include <cstdint>
#include <string>
#include <vector>

#include "dem/dem_system.hpp"
#include "dem/insertion.hpp"
#include "geometry/cavity.hpp"
#include "io/case_file.hpp"
#include "io/vtk_xml.hpp"

namespace pebsim::io {

struct InsertionConfig {
  std::string method = "random";  ///< "random" or "saturated" (in batches), "lattice" or "file"
  std::string file;               ///< pebbles.csv to start from (method "file")
  dem::InsertionRegion region;
  std::uint64_t seed = 12345;
  double batch_interval = 0.2;  ///< simulated seconds between random-insertion batches
};

struct SettleConfig {
  double kinetic_energy_per_pebble = 1e-6;  ///< settled when mean (transl.+rot.) KE is below [J]
  std::int64_t check_interval = 2000;       ///< steps between checks
  double max_time = 10.0;                   ///< simulated-time limit [s]
  std::int64_t dense_phase_steps = 0;       ///< timed steps on the settled bed (benchmark)
};

/// Until the coolant is coupled: the hydrostatic buoyancy rho_f V_p g of a still coolant.
struct BuoyancyConfig {
  bool enabled = false;
  double fluid_density = 1950.0;  ///< [kg/m^3]
};

struct OutputConfig {
  double vtk_interval = 0.0;         ///< simulated seconds between pebble VTK files (0: first/last)
  std::int64_t log_interval = 1000;  ///< steps between rows of dem_log.csv
  bool figures = true;               ///< draw figures/*.png with tools/plot_results.py
  std::vector<double> porosity_heights;  ///< heights of the radial porosity profiles [m]
  double porosity_bin = 0.005;           ///< radial bin width of those profiles [m]

  VtkFormat vtk_format = VtkFormat::binary;  ///< of the .vtp (and, coupled, the .vtr) files
  bool neutronics_export = false;  ///< bed.pbed + pebbles_neutronics.csv at the end (docs/fuel.md)
};

struct DemCase {
  std::string path;
  std::string name;
  std::string description;
  geometry::Cavity cavity;
  dem::DemSettings dem;
  std::int64_t pebble_count = 0;
  dem::PebbleSpec pebble;
  std::vector<std::string> kind_names;  ///< [pebbles.kind1], ... (empty: one kind)
  dem::ParticleSet initial_pebbles;     ///< read from insertion.file (method "file")
  InsertionConfig insertion;
  SettleConfig settle;
  BuoyancyConfig buoyancy;
  OutputConfig output;
};

/// The radius of a DEM case's largest pebbles before radius_spread: [pebbles] radius, or with
/// kinds the largest kind's (the summary's pebble_radius_m and bulk margin).
double largest_pebble_radius(const DemCase& c);

/// Reads [case], [geometry], [pebbles], [walls], [dem], [dem.contact], [dem.wall_contact],
/// [dem.insertion], [dem.settle], [buoyancy], [output]. Throws pebsim::Error naming file, key and
/// value for anything invalid. Does not reject unknown keys (the caller does, once every reader
/// ran).
DemCase read_dem_case(const CaseFile& file);

}  // namespace pebsim::io

namespace pebsim::io {
/// The resolved configuration (every default filled in) as TOML, plus derived numbers as comments.
std::string resolved_toml(const DemCase& c);
}  // namespace pebsim::io
