#include "coupling/cell_map.hpp"

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <exception>
#include <span>

#include "core/error.hpp"
#include "core/stop.hpp"
#include "geometry/sphere_cell_volume.hpp"

namespace pebsim::coupling {

Vec3 radial_direction(const Vec3& x) {
  const double r = std::hypot(x.x, x.y);
  return r > 1e-12 ? Vec3{x.x / r, x.y / r, 0.0} : Vec3{};
}

double radial_factor(const fluid::Grid& g, int i, int j, double r) {
  double f = 1.0;
  if (i == 0) f = std::min(1.0, r / g.r_face(1));
  if (g.radial_area(g.radial_face(i + 1, j)) <= 0.0) {
    const double r0 = i == 0 ? 0.0 : g.r_face(i), r1 = g.r_face(i + 1);
    f *= std::clamp((r1 - r) / (r1 - r0), 0.0, 1.0);
  }
  return f;
}

namespace {
/// Per cell, from the summed pieces: solid fraction, clamped porosity, pebble velocity.
void finish_cells(const fluid::Grid& g, const std::vector<double>& mom_r,
                  const std::vector<double>& mom_z, const std::vector<double>& surface,
                  double min_porosity, double max_porosity, CellMap& m) {
  const int nc = g.cell_count();
  m.sauter_diameter.assign(nc, 0.0);
  m.solid_fraction.assign(nc, 0.0);
  m.porosity.assign(nc, 1.0);
  m.pebble_velocity_r.assign(nc, 0.0);
  m.pebble_velocity_z.assign(nc, 0.0);
  for (int c = 0; c < nc; ++c) {
    if (!g.active(c)) continue;
    if (m.solid_volume[c] > 0.0) {
      m.pebble_velocity_r[c] = mom_r[c] / m.solid_volume[c];
      m.pebble_velocity_z[c] = mom_z[c] / m.solid_volume[c];
      m.sauter_diameter[c] = 6.0 * m.solid_volume[c] / surface[c];
    }
    m.solid_fraction[c] = m.solid_volume[c] / g.volume(c);
    const double eps = 1.0 - m.solid_fraction[c];
    if (eps < min_porosity) ++m.clamped_cells;
    m.porosity[c] = std::clamp(eps, min_porosity, max_porosity);
  }
}
}  // namespace

namespace {
/// Pass 1 of map_pebbles, for a contiguous block of pebbles: each pebble's pieces (cell, volume,
/// radial factor) in its order, and their count per pebble.
struct PebblePieces {
  std::vector<int> cell;
  std::vector<double> volume, radial_factor;
  std::vector<std::int64_t> count;
  std::exception_ptr error;  // the block's first failure (its later pebbles are not mapped)
};

/// Appends the pieces of the pebble at x of radius a (id for the error) to `out`.
void add_pebble_pieces(const fluid::Grid& g, std::span<const double> edges, const Vec3& x, double a,
                       std::int64_t id, std::vector<double>& ring, PebblePieces& out) {
  const int nr = g.nr(), nz = g.nz();
  const double rc = std::hypot(x.x, x.y);
  const int j0 =
      std::clamp(static_cast<int>(std::floor((x.z - a - g.z_min()) / g.dz())), 0, nz - 1);
  const int j1 =
      std::clamp(static_cast<int>(std::floor((x.z + a - g.z_min()) / g.dz())), 0, nz - 1);
  const std::size_t first = out.cell.size();
  for (int j = j0; j <= j1; ++j) {
    std::fill(ring.begin(), ring.end(), 0.0);
    // The bottom and top slabs extend to infinity so that no part of a sphere is lost.
    const double z0 = j == 0 ? -1e30 : g.z_face(j);
    const double z1 = j == nz - 1 ? 1e30 : g.z_face(j + 1);
    geometry::add_sphere_ring_volumes(rc, x.z, a, edges, z0, z1, ring);
    for (int i = 0; i < nr; ++i)
      if (ring[i] > 0.0) {
        out.cell.push_back(g.cell(i, j));
        out.volume.push_back(ring[i]);
        out.radial_factor.push_back(radial_factor(g, i, j, rc));
      }
  }
  // Pieces in inactive cells go to the pebble's largest active piece.
  std::size_t best = first;
  double best_v = -1.0, lost = 0.0;
  for (std::size_t k = first; k < out.cell.size(); ++k) {
    if (!g.active(out.cell[k])) {
      lost += out.volume[k];
      out.volume[k] = 0.0;
    } else if (out.volume[k] > best_v) {
      best_v = out.volume[k], best = k;
    }
  }
  if (lost > 0.0) {
    if (best_v < 0.0)
      fail(
          "pebble {} at ({:.4f}, {:.4f}, {:.4f}) m lies in no active coolant cell; refine "
          "[fluid.grid]",
          id, x.x, x.y, x.z);
    out.volume[best] += lost;
  }
  out.count.push_back(static_cast<std::int64_t>(out.cell.size() - first));
}

/// Pass 1 over all pebbles, in contiguous blocks on the OpenMP threads; the blocks' pieces in
/// pebble order. A failure (a pebble in no active cell, a stop request) is rethrown from the
/// first block that had one, as the serial loop would have met it first.
std::vector<PebblePieces> pebble_pieces(const fluid::Grid& g, const dem::ParticleSet& p) {
  std::vector<double> edges(g.nr() + 1);
  for (int i = 0; i <= g.nr(); ++i) edges[i] = g.r_face(i);
  const std::size_t n = p.size();
  // Few pebbles: one block (a team costs more than it saves).
  const int threads = n < 2048 ? 1 : std::max(1, omp_get_max_threads());
  std::vector<PebblePieces> blocks(threads);
#pragma omp parallel num_threads(threads)
  {
    const auto t = static_cast<std::size_t>(omp_get_thread_num());
    const auto count = static_cast<std::size_t>(omp_get_num_threads());
    PebblePieces& out = blocks[t];
    const std::size_t begin = n * t / count, end = n * (t + 1) / count;
    out.count.reserve(end - begin);
    out.cell.reserve(8 * (end - begin));
    out.volume.reserve(8 * (end - begin));
    out.radial_factor.reserve(8 * (end - begin));
    std::vector<double> ring(g.nr(), 0.0);
    try {
      for (std::size_t k = begin; k < end; ++k) {
        throw_if_stopped();  // per pebble: on a fine grid each costs O(nr) (SIGINT/SIGTERM)
        add_pebble_pieces(g, edges, p.position[k], p.radius[k], p.id[k], ring, out);
      }
    } catch (...) {
      out.error = std::current_exception();
    }
  }
  for (const PebblePieces& b : blocks)
    if (b.error) std::rethrow_exception(b.error);
  return blocks;
}
}  // namespace

CellMap map_pebbles(const fluid::Grid& g, const dem::ParticleSet& p, double min_porosity,
                    double max_porosity) {
  const int nc = g.cell_count();
  // Pass 1 (threads): the pieces, the costly geometry. Pass 2 (serial, pebble order): the sums
  // per cell, so the map is the same numbers whatever the thread count.
  const std::vector<PebblePieces> blocks = pebble_pieces(g, p);
  CellMap m;
  m.offset.assign(p.size() + 1, 0);
  std::size_t pieces = 0;
  for (const PebblePieces& b : blocks) pieces += b.cell.size();
  m.cell.reserve(pieces);
  m.volume.reserve(pieces);
  m.radial_factor.reserve(pieces);
  std::size_t n = 0;
  for (const PebblePieces& b : blocks) {
    m.cell.insert(m.cell.end(), b.cell.begin(), b.cell.end());
    m.volume.insert(m.volume.end(), b.volume.begin(), b.volume.end());
    m.radial_factor.insert(m.radial_factor.end(), b.radial_factor.begin(), b.radial_factor.end());
    for (const std::int64_t c : b.count) m.offset[n + 1] = m.offset[n] + c, ++n;
  }
  m.solid_volume.assign(nc, 0.0);
  std::vector<double> mom_r(nc, 0.0), mom_z(nc, 0.0), surface(nc, 0.0);
  for (std::size_t i = 0; i < p.size(); ++i) {
    const double vr = dot(p.velocity[i], radial_direction(p.position[i]));
    for (auto k = m.offset[i]; k < m.offset[i + 1]; ++k) {
      const int c = m.cell[k];
      m.solid_volume[c] += m.volume[k];
      mom_r[c] += m.volume[k] * vr;
      mom_z[c] += m.volume[k] * p.velocity[i].z;
      surface[c] += 3.0 * m.volume[k] / p.radius[i];  // the piece's share of the sphere's surface
    }
  }
  finish_cells(g, mom_r, mom_z, surface, min_porosity, max_porosity, m);
  return m;
}

std::vector<double> cell_power(const CellMap& m, std::span<const double> pebble_power) {
  const std::size_t n = m.offset.empty() ? 0 : m.offset.size() - 1;
  if (pebble_power.size() != n)
    fail("cell_power: {} pebble powers for {} mapped pebbles", pebble_power.size(), n);
  std::vector<double> q(m.solid_volume.size(), 0.0);
  for (std::size_t i = 0; i < n; ++i) {
    if (pebble_power[i] == 0.0) continue;
    const double w = heat_volume(m, i);
    double v = 0.0;
    for (auto k = m.offset[i]; k < m.offset[i + 1]; ++k) v += m.volume[k];
    if (w > 0.0) {
      for (auto k = m.offset[i]; k < m.offset[i + 1]; ++k)
        q[m.cell[k]] += pebble_power[i] * (heat_weight(m, k) / w);
    } else if (v > 0.0) {  // a lone pebble: the coolant of its cells takes its power
      for (auto k = m.offset[i]; k < m.offset[i + 1]; ++k)
        q[m.cell[k]] += pebble_power[i] * (m.volume[k] / v);
    }
  }
  return q;
}

double heat_volume(const CellMap& m, std::size_t i) {
  double w = 0.0;
  for (auto k = m.offset[i]; k < m.offset[i + 1]; ++k) w += heat_weight(m, k);
  return w;
}

}  // namespace pebsim::coupling
