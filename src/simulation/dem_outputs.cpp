#include "simulation/dem_outputs.hpp"

#include <fmt/format.h>

#include "core/error.hpp"

namespace pebsim::simulation {

DemOutputs::DemOutputs(io::OutputFolder& folder, const io::OutputConfig& cfg)
    : folder_(folder),
      cfg_(cfg),
      series_(folder.file("pebbles.pvd")),
      log_(folder.file("dem_log.csv"),
           "time_s,step,kinetic_energy_j,pebbles,contacts,max_overlap_over_radius") {}

void DemOutputs::log(const dem::DemSystem& sys) {
  const auto st = sys.contact_stats();
  log_.row({sys.time(), static_cast<double>(sys.steps()), sys.energy().kinetic(),
            static_cast<double>(sys.particles().size()),
            static_cast<double>(st.pair_contacts + st.wall_contacts), st.max_overlap_over_radius});
}

void DemOutputs::vtk(const dem::DemSystem& sys, const std::vector<double>& temperature) {
  const std::string name = fmt::format("pebbles_{:06d}.vtp", frame_++);
  io::PebbleExtras extra;
  extra.coordination = sys.contact_stats().coordination;
  extra.temperature = temperature;
  io::write_pebbles_vtp(folder_.file(name), sys.particles(), extra, cfg_.vtk_format);
  series_.add(sys.time(), name);
  last_vtk_time_ = sys.time();
}

void DemOutputs::maybe(const dem::DemSystem& sys, const std::vector<double>& temperature) {
  if (sys.steps() % cfg_.log_interval == 0) log(sys);
  if (cfg_.vtk_interval > 0.0 && sys.time() - last_vtk_time_ >= cfg_.vtk_interval - 1e-12)
    vtk(sys, temperature);
}

}  // namespace pebsim::simulation
