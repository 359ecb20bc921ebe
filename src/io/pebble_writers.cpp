#include "io/pebble_writers.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <numeric>

#include "core/error.hpp"
#include "io/vtk_xml.hpp"

namespace pebsim::io {

namespace {
std::ofstream open_or_fail(const std::string& path) {
  std::ofstream os(path);
  if (!os) fail("cannot write '{}' (does the output folder exist and is it writable?)", path);
  return os;
}

/// The x, y, z of each vector, one after another.
std::vector<double> flatten(const std::vector<Vec3>& v) {
  std::vector<double> out;
  out.reserve(3 * v.size());
  for (const Vec3& a : v) out.insert(out.end(), {a.x, a.y, a.z});
  return out;
}
}  // namespace

void write_pebbles_vtp(const std::string& path, const dem::ParticleSet& p,
                       const PebbleExtras& extra, VtkFormat format) {
  const std::size_t n = p.size();
  VtkXmlFile vtk(format, "PolyData");
  vtk.open("<PolyData>");
  vtk.open(
      fmt::format("<Piece NumberOfPoints=\"{}\" NumberOfVerts=\"0\" NumberOfLines=\"0\" "
                  "NumberOfStrips=\"0\" NumberOfPolys=\"0\">",
                  n));
  vtk.open("<Points>");
  vtk.array("position", flatten(p.position), 3);
  vtk.close("Points");
  vtk.open("<PointData Scalars=\"radius\">");
  vtk.array("id", p.id);
  vtk.array("radius", p.radius);
  vtk.array("velocity", flatten(p.velocity), 3);
  vtk.array("angular_velocity", flatten(p.angular_velocity), 3);
  vtk.array("force", flatten(p.force), 3);
  if (extra.coordination.size() == n) {
    const std::vector<std::int32_t> c(extra.coordination.begin(), extra.coordination.end());
    vtk.array("coordination", c);
  }
  if (extra.temperature.size() == n) vtk.array("temperature", extra.temperature);
  if (extra.fuel && extra.fuel->power.size() == n) {
    const PebbleFuelColumns& f = *extra.fuel;
    vtk.array("surface_temperature", f.surface_temperature);
    vtk.array("centre_temperature", f.centre_temperature);
    vtk.array("max_fuel_temperature", f.max_fuel_temperature);
    vtk.array("max_kernel_temperature", f.max_kernel_temperature);
    vtk.array("power", f.power);
    vtk.array("kind", std::vector<std::int32_t>(f.kind_index.begin(), f.kind_index.end()));
  } else if (extra.kind_names && !extra.kind_names->empty() && p.kind.size() == n) {
    vtk.array("kind", std::vector<std::int32_t>(p.kind.begin(), p.kind.end()));
  }
  vtk.close("PointData");
  vtk.close("Piece");
  vtk.close("PolyData");
  vtk.save(path);
}

void write_pebbles_csv(const std::string& path, const dem::ParticleSet& p,
                       const std::vector<double>& temperature, const PebbleFuelColumns* fuel,
                       const std::vector<std::string>* kind_names) {
  if (fuel && fuel->power.size() != p.size()) fuel = nullptr;
  // DEM kinds: the kind's name, only where kinds are given (one-kind files keep their columns).
  const bool dem_kinds = !fuel && kind_names && !kind_names->empty() && p.kind.size() == p.size();
  std::vector<std::size_t> order(p.size());
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(),
            [&](std::size_t a, std::size_t b) { return p.id[a] < p.id[b]; });
  const std::string tmp = path + ".tmp";
  {
    std::ofstream os = open_or_fail(tmp);
    os << "id,x_m,y_m,z_m,radius_m,vx_m_s,vy_m_s,vz_m_s,temperature_k";
    if (fuel)
      os << ",surface_temperature_k,centre_temperature_k,max_fuel_temperature_k,"
            "max_kernel_temperature_k,power_w,kind";
    if (dem_kinds) os << ",kind";
    os << '\n';
    for (std::size_t i : order) {
      const Vec3 &x = p.position[i], &v = p.velocity[i];
      os << fmt::format("{},{:.9g},{:.9g},{:.9g},{:.9g},{:.6g},{:.6g},{:.6g},", p.id[i], x.x, x.y,
                        x.z, p.radius[i], v.x, v.y, v.z);
      if (temperature.size() == p.size()) os << fmt::format("{:.6f}", temperature[i]);
      if (fuel)
        os << fmt::format(",{:.6f},{:.6f},{:.6f},{:.6f},{:.6g},{}", fuel->surface_temperature[i],
                          fuel->centre_temperature[i], fuel->max_fuel_temperature[i],
                          fuel->max_kernel_temperature[i], fuel->power[i], fuel->kind[i]);
      if (dem_kinds) os << ',' << kind_names->at(p.kind[i]);
      os << '\n';
    }
  }
  std::filesystem::rename(tmp, path);
}

dem::ParticleSet read_pebbles_csv(const std::string& path, double density) {
  std::ifstream is(path);
  if (!is) fail("pebble file '{}' not found or unreadable", path);
  std::string line;
  std::getline(is, line);
  if (line.rfind("id,x_m,y_m,z_m,radius_m", 0) != 0)
    fail(
        "{}:1: expected the header 'id,x_m,y_m,z_m,radius_m,vx_m_s,vy_m_s,vz_m_s,...' of "
        "pebbles.csv, got '{}'",
        path, line);
  dem::ParticleSet p;
  int number = 1;
  while (std::getline(is, line)) {
    ++number;
    if (line.empty()) continue;
    double v[8] = {0, 0, 0, 0, 0, 0, 0, 0};
    std::size_t at = 0;
    int k = 0;
    for (; k < 8 && at <= line.size(); ++k) {
      const std::size_t comma = std::min(line.find(',', at), line.size());
      const std::string cell = line.substr(at, comma - at);
      if (!cell.empty()) {
        try {
          std::size_t used = 0;
          v[k] = std::stod(cell, &used);
          if (used != cell.size()) throw std::invalid_argument(cell);
        } catch (const std::exception&) {
          fail("{}:{}: column {} is '{}', not a number", path, number, k + 1, cell);
        }
      } else if (k < 5) {
        fail("{}:{}: column {} (id, x, y, z, radius are required) is empty", path, number, k + 1);
      }
      at = comma + 1;
    }
    if (k < 5) fail("{}:{}: expected at least 5 columns", path, number);
    if (!(v[4] > 0.0)) fail("{}:{}: radius {} m must be > 0", path, number, v[4]);
    p.add(static_cast<std::int64_t>(v[0]), {v[1], v[2], v[3]}, v[4], density, {v[5], v[6], v[7]});
  }
  if (p.size() == 0) fail("pebble file '{}' holds no pebbles", path);
  return p;
}

void write_json(const std::string& path, const nlohmann::json& j) {
  const std::string tmp = path + ".tmp";
  {
    std::ofstream os = open_or_fail(tmp);
    os << j.dump(2) << '\n';
  }
  std::filesystem::rename(tmp, path);
}

CsvWriter::CsvWriter(const std::string& path, const std::string& header) {
  file_ = std::fopen(path.c_str(), "w");
  if (!file_) fail("cannot write '{}' (is the output folder writable?)", path);
  std::fputs(header.c_str(), file_);
  std::fputc('\n', file_);
  std::fflush(file_);
}

void CsvWriter::rows(const std::vector<std::string>& lines) {
  for (const std::string& l : lines) {
    std::fputs(l.c_str(), file_);
    std::fputc('\n', file_);
  }
  std::fflush(file_);
}

std::vector<std::string> csv_history(const std::string& path, const std::string& header,
                                     double until, std::string& why_not) {
  std::ifstream is(path);
  if (!is) {
    why_not = fmt::format("'{}' is absent or unreadable", path);
    return {};
  }
  std::string line;
  if (!std::getline(is, line) || line != header) {
    why_not = fmt::format("'{}' has other columns than this pebsim writes", path);
    return {};
  }
  std::vector<std::string> rows;
  while (std::getline(is, line)) {
    if (line.empty()) continue;
    char* end = nullptr;
    const double t = std::strtod(line.c_str(), &end);
    if (end == line.c_str() || !(t <= until * (1.0 + 1e-12) + 1e-12)) break;  // after the resume
    rows.push_back(line);
  }
  return rows;
}

CsvWriter::~CsvWriter() {
  if (file_) std::fclose(file_);
}

void CsvWriter::row(const std::vector<double>& values) {
  for (std::size_t k = 0; k < values.size(); ++k)
    std::fprintf(file_, k ? ",%.10g" : "%.10g", values[k]);
  std::fputc('\n', file_);
  std::fflush(file_);
}

}  // namespace pebsim::io
