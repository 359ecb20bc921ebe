#pragma once
/// The core cavity: an axisymmetric side wall R(z) closed by horizontal planes, plus the
/// active (fuelled) region. The one geometry description shared by DEM and fluid.
#include <optional>
#include <string>
#include <vector>

#include "core/vec3.hpp"
#include "geometry/wall_profile.hpp"

namespace pebsim::geometry {

/// A horizontal plane closing the cavity at height z; `upward` tells which side is inside.
struct HorizontalPlane {
  double z = 0.0;
  bool inside_above = true;  ///< floor (inside above) or ceiling / retaining screen (inside below)
};

/// The fuelled cylinder where fission power is produced.
struct ActiveCore {
  double radius = 0.9;
  double z_bottom = 0.0;
  double z_top = 1.8;
};

/// One wall contact of a sphere: which wall feature, overlap and unit normal into the cavity.
struct WallContact {
  int feature = -1;  ///< stable id: profile features first, then planes
  double overlap = 0.0;
  Vec3 normal;  ///< from the wall towards the sphere centre
};

class Cavity {
 public:
  Cavity() = default;
  /// `floor` closes the bottom (required); `ceiling` the top (optional: open top).
  Cavity(WallProfile side, HorizontalPlane floor, std::optional<HorizontalPlane> ceiling,
         ActiveCore active);

  /// The paper's PB-FHR core: HTR-10 turned upside down (SPEC section 2).
  static Cavity htr10_flipped();
  /// The same core the right way up (cone and chute at the bottom), for gas-cooled cores.
  static Cavity htr10_upright();

  const WallProfile& side() const { return side_; }
  const HorizontalPlane& floor() const { return floor_; }
  const std::optional<HorizontalPlane>& ceiling() const { return ceiling_; }
  const ActiveCore& active_core() const { return active_; }
  double z_bottom() const { return floor_.z; }
  /// Top of the cavity: the ceiling, or the profile's top when open.
  double z_top() const { return ceiling_ ? ceiling_->z : side_.z_max(); }

  /// Wall radius at height z [m].
  double radius_at(double z) const { return side_.radius_at(z); }
  /// True when a sphere of radius `clearance` centred at p lies wholly inside the cavity.
  bool contains(const Vec3& p, double clearance = 0.0) const;
  /// Cavity volume between z0 and z1 [m^3].
  double volume(double z0, double z1) const { return side_.volume(z0, z1); }
  double volume() const { return volume(z_bottom(), z_top()); }
  /// Number of distinct wall feature ids (for sizing contact-history tables).
  int feature_count() const { return 2 * static_cast<int>(side_.points().size()) + 1; }

  /// Calls `emit(const WallContact&)` for each wall feature a sphere (centre p, radius a) overlaps.
  template <typename Emit>
  void for_each_contact(const Vec3& p, double a, Emit&& emit) const;

 private:
  WallProfile side_;
  HorizontalPlane floor_;
  std::optional<HorizontalPlane> ceiling_;
  ActiveCore active_;
};

template <typename Emit>
void Cavity::for_each_contact(const Vec3& p, double a, Emit&& emit) const {
  const double r = std::sqrt(p.x * p.x + p.y * p.y);
  if (r + a > side_.r_min()) {  // cheap reject: a sphere this close to the axis touches no wall
    side_.for_each_contact(r, p.z, a, [&](const ProfileContact& c) {
      // The radial direction, only for pebbles that touch the side.
      const double cx = r > 0.0 ? p.x / r : 1.0, cy = r > 0.0 ? p.y / r : 0.0;
      emit(WallContact{c.feature, a - c.distance,
                       Vec3{c.normal_r * cx, c.normal_r * cy, c.normal_z}});
    });
  }
  const int plane_id = 2 * static_cast<int>(side_.points().size()) - 1;
  const double d_floor = p.z - floor_.z;
  if (d_floor < a) emit(WallContact{plane_id, a - d_floor, Vec3{0.0, 0.0, 1.0}});
  if (ceiling_) {
    const double d_ceiling = ceiling_->z - p.z;
    if (d_ceiling < a) emit(WallContact{plane_id + 1, a - d_ceiling, Vec3{0.0, 0.0, -1.0}});
  }
}

}  // namespace pebsim::geometry
