#pragma once
/// Pebble output: VTK PolyData (.vtp) for ParaView, pebbles.csv, and small text helpers.
#include <cstdio>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "dem/particle_set.hpp"
#include "io/vtk_xml.hpp"

namespace pebsim::io {

/// Per-pebble results of the conduction inside the pebbles (docs/fuel.md), in particle order;
/// empty: not written.
struct PebbleFuelColumns {
  std::vector<double> surface_temperature;     ///< [K]
  std::vector<double> centre_temperature;      ///< [K]
  std::vector<double> max_fuel_temperature;    ///< [K]
  std::vector<double> max_kernel_temperature;  ///< [K] (TRISO kernel centre)
  std::vector<double> power;                   ///< [W]
  std::vector<std::string> kind;               ///< pebble kind name
  std::vector<int> kind_index;                 ///< its index (VTK)
  bool empty() const { return power.empty(); }
};

/// Per-pebble extras written beside the particle state (may be empty).
struct PebbleExtras {
  std::vector<int> coordination;    ///< pebble-pebble contacts
  std::vector<double> temperature;  ///< surface temperature [K]
  const PebbleFuelColumns* fuel = nullptr;
  /// A DEM run's kind names ([pebbles.kindN] name, indexed by ParticleSet::kind); empty or null:
  /// one kind, no `kind` array (with `fuel`, the fuel's kinds are written instead).
  const std::vector<std::string>* kind_names = nullptr;
};

/// One .vtp file: points at pebble centres with id, radius, velocity, angular_velocity, force,
/// coordination and temperature (when given) as point data, in `format`; `kind` (the kind's
/// index) with fuel columns or DEM kinds.
void write_pebbles_vtp(const std::string& path, const dem::ParticleSet& p,
                       const PebbleExtras& extra, VtkFormat format);

/// SPEC section 5: id,x_m,y_m,z_m,radius_m,vx_m_s,vy_m_s,vz_m_s,temperature_k (sorted by id;
/// temperature empty when there is no thermal field); with `fuel`, followed by
/// surface_temperature_k,centre_temperature_k,max_fuel_temperature_k,max_kernel_temperature_k,
/// power_w,kind; without `fuel` but with DEM kinds (`kind_names` not empty), followed by kind
/// (the name of ParticleSet::kind).
void write_pebbles_csv(const std::string& path, const dem::ParticleSet& p,
                       const std::vector<double>& temperature,
                       const PebbleFuelColumns* fuel = nullptr,
                       const std::vector<std::string>* kind_names = nullptr);

/// Reads a pebbles.csv (the columns above; temperature and velocities may be empty) into a
/// particle set of the given density. Throws naming the file and line on malformed rows.
dem::ParticleSet read_pebbles_csv(const std::string& path, double density);

/// Writes JSON atomically (temporary file, then rename) so a reader never sees half a file.
void write_json(const std::string& path, const nlohmann::json& j);

/// An earlier run's log `path` (a CsvWriter file with this `header`, time [s] in its first
/// column): its data rows up to time `until`, carried into the log of the run that restarts
/// from it. Sets `why_not` and returns none when the file is absent or unreadable, or its
/// header differs (an older pebsim's columns).
std::vector<std::string> csv_history(const std::string& path, const std::string& header,
                                     double until, std::string& why_not);

/// A CSV file written row by row and flushed, so a killed run keeps its log.
class CsvWriter {
 public:
  CsvWriter(const std::string& path, const std::string& header);
  ~CsvWriter();
  CsvWriter(const CsvWriter&) = delete;
  CsvWriter& operator=(const CsvWriter&) = delete;
  void row(const std::vector<double>& values);
  /// Rows already formatted (an earlier run's history, csv_history below), as they are.
  void rows(const std::vector<std::string>& lines);

 private:
  std::FILE* file_ = nullptr;
};

}  // namespace pebsim::io
