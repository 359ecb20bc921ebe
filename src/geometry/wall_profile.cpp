#include "geometry/wall_profile.hpp"

#include <algorithm>
#include <cmath>

#include "core/constants.hpp"
#include "core/error.hpp"

namespace pebsim::geometry {

WallProfile::WallProfile(std::vector<RZ> points) : points_(std::move(points)) {
  if (points_.size() < 2)
    fail("wall_profile: needs at least 2 (r, z) points, got {}", points_.size());
  for (std::size_t i = 0; i < points_.size(); ++i) {
    if (!(points_[i].r > 0.0) || !std::isfinite(points_[i].r) || !std::isfinite(points_[i].z))
      fail("wall_profile: point {} has r = {} m; every wall radius must be finite and > 0", i,
           points_[i].r);
    if (i > 0 && points_[i].z < points_[i - 1].z)
      fail("wall_profile: z must not decrease, but point {} has z = {} m after z = {} m", i,
           points_[i].z, points_[i - 1].z);
    if (i > 0 && points_[i].z == points_[i - 1].z && points_[i].r == points_[i - 1].r)
      fail("wall_profile: points {} and {} coincide at (r, z) = ({}, {})", i - 1, i, points_[i].r,
           points_[i].z);
  }
  const int ns = segment_count();
  segments_.resize(ns);
  for (int s = 0; s < ns; ++s) {
    Segment& g = segments_[s];
    const double dr = points_[s + 1].r - points_[s].r, dz = points_[s + 1].z - points_[s].z;
    g.r = points_[s].r, g.z = points_[s].z;
    g.length = std::hypot(dr, dz);
    g.tr = dr / g.length;
    g.tz = dz / g.length;
  }
  for (int v = 1; v < ns; ++v) {
    // Walking up the profile the cavity lies to the left (smaller r). The solid corner juts into
    // the cavity when the path turns right (towards larger r), i.e. cross(t_prev, t_next) < 0.
    const Segment &before = segments_[v - 1], &after = segments_[v];
    segments_[v].convex_start = before.tr * after.tz - before.tz * after.tr < 0.0;
    segments_[v].previous_length = before.length;
  }
  auto by_r = [](const RZ& a, const RZ& b) { return a.r < b.r; };
  r_max_ = std::max_element(points_.begin(), points_.end(), by_r)->r;
  r_min_ = std::min_element(points_.begin(), points_.end(), by_r)->r;
}

double WallProfile::radius_at(double z) const {
  if (z <= points_.front().z) return points_.front().r;
  if (z >= points_.back().z) return points_.back().r;
  // First point with point.z > z; the segment before it contains z.
  auto it = std::upper_bound(points_.begin(), points_.end(), z,
                             [](double zz, const RZ& p) { return zz < p.z; });
  const RZ& b = *it;
  const RZ& a = *(it - 1);
  if (b.z == a.z) return std::max(a.r, b.r);
  const double f = (z - a.z) / (b.z - a.z);
  return a.r + f * (b.r - a.r);
}

double WallProfile::radius_at_segment(int s, double z) const {
  const RZ& a = points_[s];
  const RZ& b = points_[s + 1];
  if (b.z == a.z) return std::max(a.r, b.r);
  return a.r + (z - a.z) / (b.z - a.z) * (b.r - a.r);
}

double WallProfile::volume(double z0, double z1) const {
  if (z1 < z0) std::swap(z0, z1);
  z0 = std::max(z0, z_min());
  z1 = std::min(z1, z_max());
  double v = 0.0;
  for (int s = 0; s < segment_count(); ++s) {
    const double lo = std::max(z0, points_[s].z), hi = std::min(z1, points_[s + 1].z);
    if (hi <= lo) continue;
    const double ra = radius_at_segment(s, lo), rb = radius_at_segment(s, hi);
    v += pi * (hi - lo) * (ra * ra + ra * rb + rb * rb) / 3.0;  // frustum
  }
  return v;
}

}  // namespace pebsim::geometry
