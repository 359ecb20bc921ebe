#pragma once
/// Writers of a DEM run on their own schedule: dem_log.csv rows and pebbles_*.vtp + pebbles.pvd.
#include <string>
#include <vector>

#include "dem/dem_system.hpp"
#include "io/dem_case.hpp"
#include "io/output_folder.hpp"
#include "io/pebble_writers.hpp"
#include "io/pvd_series.hpp"

namespace pebsim::simulation {

/// The columns of dem_log.csv.
inline constexpr const char* dem_log_header =
    "time_s,step,kinetic_energy_j,pebbles,contacts,max_overlap_over_radius,friction_min,"
    "friction_mean,friction_max";

class DemOutputs {
 public:
  /// Writes into `folder` (which outlives it); `kind_names`: a DEM case's [pebbles.kindN] names
  /// (empty: one kind), written as the `kind` of pebbles.csv, the VTK files and the neutronics
  /// export.
  DemOutputs(io::OutputFolder& folder, const io::OutputConfig& cfg,
             std::vector<std::string> kind_names = {});
  /// One row of dem_log.csv: time, step, kinetic energy, pebbles, contacts, max overlap / radius,
  /// the contacts' friction min, mean, max.
  void log(const dem::DemSystem& sys);
  /// One pebbles_NNNNNN.vtp, added to pebbles.pvd; `temperature` per pebble may be empty.
  void vtk(const dem::DemSystem& sys, const std::vector<double>& temperature = {},
           const io::PebbleFuelColumns* fuel = nullptr);
  /// The final state: a log row, a VTK frame, pebbles.csv and porosity_radial.csv (the
  /// [output] porosity_heights and bin), with [output] neutronics_export bed.pbed and
  /// pebbles_neutronics.csv (kinds from `fuel`); `temperature` per pebble may be empty, `fuel`
  /// null.
  void final_state(const dem::DemSystem& sys, const geometry::Cavity& cavity,
                   const std::vector<double>& temperature = {},
                   const io::PebbleFuelColumns* fuel = nullptr);
  /// A restart: the resumed run's dem_log.csv rows (io::csv_history) go first.
  void carry_log(const std::vector<std::string>& rows) { log_.rows(rows); }
  /// Log and VTK when their intervals have passed.
  void maybe(const dem::DemSystem& sys, const std::vector<double>& temperature = {});
  /// The fewest steps from now after which maybe() writes something, at most `limit` (>= 1):
  /// the steps a caller may advance in one DemSystem::run before calling maybe() again.
  std::int64_t steps_until_due(const dem::DemSystem& sys, std::int64_t limit) const;

 private:
  /// Whether a VTK frame is due at simulated time `time` [s].
  bool vtk_due(double time) const;
  /// Each pebble's kind name in particle order (empty with one kind).
  std::vector<std::string> kind_per_pebble(const dem::DemSystem& sys) const;

  io::OutputFolder& folder_;
  io::OutputConfig cfg_;
  std::vector<std::string> kind_names_;
  io::PvdSeries series_;
  io::CsvWriter log_;
  int frame_ = 0;
  double last_vtk_time_ = 0.0;
};

}  // namespace pebsim::simulation
