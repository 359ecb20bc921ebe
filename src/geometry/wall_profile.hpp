#pragma once
/// The side wall of an axisymmetric cavity: a polyline of (r, z) points, the wall radius R(z).
///
/// Cylinders, cones and chutes are all straight segments of one profile. The cavity is the region
/// r < R(z). Points must have r > 0 and non-decreasing z.
#include <cmath>
#include <vector>

namespace pebsim::geometry {

/// A point of the meridional (r, z) half-plane [m].
struct RZ {
  double r = 0.0;
  double z = 0.0;
};

/// Closest feature of the profile to a point, in the (r, z) half-plane.
struct ProfileContact {
  int feature = -1;       ///< segment index s, or segment_count() + vertex index v
  double distance = 0.0;  ///< from the point to the feature [m]
  double normal_r = 0.0;  ///< unit normal from the feature towards the point (r component)
  double normal_z = 0.0;  ///< (z component)
};

class WallProfile {
 public:
  WallProfile() = default;
  /// Throws pebsim::Error when a point has r <= 0, z decreases, or fewer than 2 points are given.
  explicit WallProfile(std::vector<RZ> points);

  const std::vector<RZ>& points() const { return points_; }
  int segment_count() const { return static_cast<int>(points_.size()) - 1; }
  double z_min() const { return points_.front().z; }
  double z_max() const { return points_.back().z; }
  /// Largest wall radius [m].
  double r_max() const { return r_max_; }
  /// Smallest wall radius [m].
  double r_min() const { return r_min_; }

  /// Wall radius R(z) [m], z clamped to the profile's range. At a horizontal step the larger
  /// radius.
  double radius_at(double z) const;

  /// Calls `emit(const ProfileContact&)` for each feature (segment interior or convex vertex) that
  /// is the locally closest feature to (r, z) and lies within `reach`. The Voronoi rule (a segment
  /// only for interior projections, a vertex only when both neighbours project onto it) gives each
  /// pebble exactly one contact per touched feature, with no gaps at junctions.
  template <typename Emit>
  void for_each_contact(double r, double z, double reach, Emit&& emit) const;

  /// Volume of the cavity between z0 and z1 (integral of pi R(z)^2) [m^3].
  double volume(double z0, double z1) const;

 private:
  double radius_at_segment(int s, double z) const;

  std::vector<RZ> points_;
  /// What the contact search reads of segment s, in one place (a pebble near a wall tests every
  /// segment each step).
  struct Segment {
    double r = 0.0, z = 0.0;    ///< its first point
    double tr = 0.0, tz = 0.0;  ///< unit tangent
    double length = 0.0;
    double previous_length = 0.0;  ///< of segment s - 1 (0 for the first)
    bool convex_start = false;     ///< its first point is an interior vertex whose solid
                                   ///< corner points into the cavity
  };
  std::vector<Segment> segments_;
  double r_max_ = 0.0, r_min_ = 0.0;
};

template <typename Emit>
void WallProfile::for_each_contact(double r, double z, double reach, Emit&& emit) const {
  const int ns = segment_count();
  // Projection parameter per segment is needed for the vertex rule; keep it in a small loop.
  double prev_t = 0.0;  // projection onto the previous segment (length units), for vertex tests
  for (int s = 0; s < ns; ++s) {
    const Segment& g = segments_[s];
    const double dr = r - g.r, dz = z - g.z;
    const double t = dr * g.tr + dz * g.tz;
    // Vertex s (between segment s-1 and s): contact when both project onto it.
    if (g.convex_start && prev_t >= g.previous_length && t <= 0.0) {
      const double d = std::sqrt(dr * dr + dz * dz);
      if (d < reach && d > 0.0) emit(ProfileContact{ns + s, d, dr / d, dz / d});
    }
    if (t > 0.0 && t < g.length) {
      // Inward normal of a segment: tangent rotated so that it points to smaller r.
      const double nr = -g.tz, nz = g.tr;
      const double d = dr * nr + dz * nz;  // signed: positive inside the cavity
      if (d < reach) emit(ProfileContact{s, d, nr, nz});
    }
    prev_t = t;
  }
}

}  // namespace pebsim::geometry
