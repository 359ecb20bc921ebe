#include "io/field_writers.hpp"

#include <fmt/format.h>
#include <fmt/os.h>

#include <algorithm>
#include <cmath>
#include <fstream>

#include "core/error.hpp"

namespace pebsim::io {

namespace {

std::ofstream open(const std::string& path) {
  std::ofstream os(path);
  if (!os) fail("cannot write '{}' (is the output folder writable?)", path);
  return os;
}

}  // namespace

void write_fields_csv(const std::string& path, const fluid::Grid& g, const fluid::Fields& f) {
  auto os = open(path);
  os << "r_m,z_m,porosity,u_r_m_s,u_z_m_s,pressure_pa,fluid_temperature_k,solid_temperature_k\n";
  for (int j = 0; j < g.nz(); ++j)
    for (int i = 0; i < g.nr(); ++i) {
      const int c = g.cell(i, j);
      if (!g.active(c)) continue;
      os << fmt::format("{:.6g},{:.6g},{:.6g},{:.6g},{:.6g},{:.9g},{:.9g},{:.9g}\n", g.r_centre(i),
                        g.z_centre(j), f.porosity[c], f.cell_velocity_r[c], f.cell_velocity_z[c],
                        f.pressure[c], f.fluid_temperature[c], f.solid_temperature[c]);
    }
}

void write_velocity_radial_csv(const std::string& path, const fluid::Grid& g,
                               const fluid::Fields& f, const std::vector<double>& heights) {
  auto os = open(path);
  os << "z_m,r_m,u_z_m_s\n";
  for (double z : heights) {
    const double s = std::clamp((z - g.z_min()) / g.dz() - 0.5, 0.0, g.nz() - 1.0);
    const int j0 = std::min(static_cast<int>(s), g.nz() - 1), j1 = std::min(j0 + 1, g.nz() - 1);
    const double w = s - j0;
    for (int i = 0; i < g.nr(); ++i) {
      const int a = g.cell(i, j0), b = g.cell(i, j1);
      if (!g.active(a) && !g.active(b)) continue;
      const double u = !g.active(b)   ? f.cell_velocity_z[a]
                       : !g.active(a) ? f.cell_velocity_z[b]
                                      : (1 - w) * f.cell_velocity_z[a] + w * f.cell_velocity_z[b];
      os << fmt::format("{:.6g},{:.6g},{:.6g}\n", z, g.r_centre(i), u);
    }
  }
}

void write_fields_vtr(const std::string& path, const fluid::Grid& g, const fluid::Fields& f) {
  auto os = open(path);
  os << "<?xml version=\"1.0\"?>\n<VTKFile type=\"RectilinearGrid\" version=\"0.1\" "
        "byte_order=\"LittleEndian\">\n";
  os << fmt::format("  <RectilinearGrid WholeExtent=\"0 {} 0 0 0 {}\">\n", g.nr(), g.nz());
  os << fmt::format("    <Piece Extent=\"0 {} 0 0 0 {}\">\n", g.nr(), g.nz());
  os << "      <Coordinates>\n        <DataArray type=\"Float64\" Name=\"r\" format=\"ascii\">";
  for (int i = 0; i <= g.nr(); ++i) os << ' ' << g.r_face(i);
  os << "</DataArray>\n        <DataArray type=\"Float64\" Name=\"y\" format=\"ascii\"> "
        "0</DataArray>\n"
        "        <DataArray type=\"Float64\" Name=\"z\" format=\"ascii\">";
  for (int j = 0; j <= g.nz(); ++j) os << ' ' << fmt::format("{:.9g}", g.z_face(j));
  os << "</DataArray>\n      </Coordinates>\n      <CellData Scalars=\"porosity\">\n";
  auto scalar = [&](const char* name, auto value) {
    os << fmt::format("        <DataArray type=\"Float64\" Name=\"{}\" format=\"ascii\">", name);
    for (int c = 0; c < g.cell_count(); ++c) os << ' ' << fmt::format("{:.9g}", value(c));
    os << "</DataArray>\n";
  };
  scalar("porosity", [&](int c) { return f.porosity[c]; });
  scalar("fluid_fraction", [&](int c) { return g.volume_fraction(c); });
  scalar("pressure", [&](int c) { return f.pressure[c]; });
  scalar("fluid_temperature", [&](int c) { return f.fluid_temperature[c]; });
  scalar("solid_temperature", [&](int c) { return f.solid_temperature[c]; });
  scalar("solid_minus_fluid",
         [&](int c) { return f.solid_temperature[c] - f.fluid_temperature[c]; });
  scalar("power_density", [&](int c) { return g.volume(c) > 0 ? f.power[c] / g.volume(c) : 0.0; });
  scalar("drag_coefficient", [&](int c) { return f.drag_coefficient[c]; });
  scalar("heat_transfer_coefficient", [&](int c) { return f.heat_transfer_coefficient[c]; });
  os << "        <DataArray type=\"Float64\" Name=\"velocity\" NumberOfComponents=\"3\" "
        "format=\"ascii\">";
  for (int c = 0; c < g.cell_count(); ++c)
    os << fmt::format(" {:.9g} 0 {:.9g}", f.cell_velocity_r[c], f.cell_velocity_z[c]);
  os << "</DataArray>\n      </CellData>\n    </Piece>\n  </RectilinearGrid>\n</VTKFile>\n";
}

}  // namespace pebsim::io
