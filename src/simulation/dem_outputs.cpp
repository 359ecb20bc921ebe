#include "simulation/dem_outputs.hpp"

#include <fmt/format.h>

#include <utility>

#include "core/error.hpp"
#include "dem/porosity_profile.hpp"
#include "io/neutronics_io.hpp"

namespace pebsim::simulation {

DemOutputs::DemOutputs(io::OutputFolder& folder, const io::OutputConfig& cfg,
                       std::vector<std::string> kind_names)
    : folder_(folder),
      cfg_(cfg),
      kind_names_(std::move(kind_names)),
      series_(folder.file("pebbles.pvd")),
      log_(folder.file("dem_log.csv"), dem_log_header) {}

void DemOutputs::log(const dem::DemSystem& sys) {
  const auto st = sys.contact_stats();
  log_.row({sys.time(), static_cast<double>(sys.steps()), sys.energy().kinetic(),
            static_cast<double>(sys.particles().size()),
            static_cast<double>(st.pair_contacts + st.wall_contacts), st.max_overlap_over_radius,
            st.min_friction, st.mean_friction, st.max_friction});
}

void DemOutputs::vtk(const dem::DemSystem& sys, const std::vector<double>& temperature,
                     const io::PebbleFuelColumns* fuel) {
  const std::string name = fmt::format("pebbles_{:06d}.vtp", frame_++);
  io::PebbleExtras extra;
  extra.coordination = sys.contact_stats().coordination;
  extra.temperature = temperature;
  extra.fuel = fuel;
  extra.kind_names = &kind_names_;
  io::write_pebbles_vtp(folder_.file(name), sys.particles(), extra, cfg_.vtk_format);
  series_.add(sys.time(), name);
  last_vtk_time_ = sys.time();
}

std::vector<std::string> DemOutputs::kind_per_pebble(const dem::DemSystem& sys) const {
  std::vector<std::string> kind;
  if (kind_names_.empty()) return kind;  // one kind: "pebble"
  for (const std::uint8_t k : sys.particles().kind) kind.push_back(kind_names_.at(k));
  return kind;
}

void DemOutputs::final_state(const dem::DemSystem& sys, const geometry::Cavity& cavity,
                             const std::vector<double>& temperature,
                             const io::PebbleFuelColumns* fuel) {
  log(sys);
  vtk(sys, temperature, fuel);
  io::write_pebbles_csv(folder_.file("pebbles.csv"), sys.particles(), temperature, fuel,
                        &kind_names_);
  io::CsvWriter csv(folder_.file("porosity_radial.csv"), "z_m,distance_from_wall_m,porosity");
  for (const auto& prof :
       dem::radial_porosity(sys.particles(), cavity, cfg_.porosity_heights, cfg_.porosity_bin))
    for (std::size_t k = 0; k < prof.porosity.size(); ++k)
      csv.row({prof.z, prof.distance_from_wall[k], prof.porosity[k]});
  if (cfg_.neutronics_export) {
    const auto bed = io::neutronics_bed(sys.particles(), fuel ? fuel->kind : kind_per_pebble(sys));
    io::write_serpent_pbed(folder_.file("bed.pbed"), bed);
    io::write_neutronics_csv(folder_.file("pebbles_neutronics.csv"), bed);
  }
}

bool DemOutputs::vtk_due(double time) const {
  return cfg_.vtk_interval > 0.0 && time - last_vtk_time_ >= cfg_.vtk_interval - 1e-12;
}

void DemOutputs::maybe(const dem::DemSystem& sys, const std::vector<double>& temperature) {
  if (sys.steps() % cfg_.log_interval == 0) log(sys);
  if (vtk_due(sys.time())) vtk(sys, temperature);
}

std::int64_t DemOutputs::steps_until_due(const dem::DemSystem& sys, std::int64_t limit) const {
  const std::int64_t log_in = cfg_.log_interval - sys.steps() % cfg_.log_interval;
  limit = std::max<std::int64_t>(1, std::min(limit, log_in));
  // The clock as DemSystem::run advances it (one addition of dt per step), so the frame falls
  // on the step a step-by-step run would write it.
  double t = sys.time();
  for (std::int64_t k = 1; k <= limit; ++k) {
    t += sys.time_step();
    if (vtk_due(t)) return k;
  }
  return limit;
}

}  // namespace pebsim::simulation
