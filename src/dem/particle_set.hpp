#pragma once
/// The pebbles, as a structure of arrays: one contiguous array per quantity.
#include <cstdint>
#include <vector>

#include "core/constants.hpp"
#include "core/kind_draw.hpp"
#include "core/vec3.hpp"

namespace pebsim::dem {

struct ParticleSet {
  std::vector<std::int64_t> id;        ///< stable identifier, kept through reordering
  std::vector<Vec3> position;          ///< centre [m]
  std::vector<Vec3> velocity;          ///< [m/s]
  std::vector<Vec3> angular_velocity;  ///< [rad/s]
  std::vector<Vec3> force;             ///< total force of the current step [N]
  std::vector<Vec3> torque;            ///< total torque [N m]
  std::vector<Vec3> external_force;    ///< body force besides gravity, e.g. from the coolant [N]
  std::vector<double> radius;          ///< [m]
  std::vector<double> density;         ///< [kg/m^3]
  std::vector<double> mass;            ///< derived: density * volume [kg]
  std::vector<double> inv_mass;        ///< 1 / mass
  std::vector<double> inv_inertia;     ///< 1 / (2/5 m r^2), solid sphere
  /// The pebble's kind: index into DemSettings::kind_materials / kind_contacts (its contact law)
  /// and the case's kinds (0 with one kind). Derived from the id (draw_kind), so not checkpointed.
  std::vector<std::uint8_t> kind;

  std::size_t size() const { return position.size(); }

  /// Appends a pebble at rest; returns its index.
  std::size_t add(std::int64_t pebble_id, const Vec3& x, double r, double rho, const Vec3& v = {},
                  std::uint8_t pebble_kind = 0) {
    id.push_back(pebble_id);
    position.push_back(x);
    velocity.push_back(v);
    angular_velocity.push_back({});
    force.push_back({});
    torque.push_back({});
    external_force.push_back({});
    radius.push_back(r);
    density.push_back(rho);
    const double m = rho * sphere_volume(r);
    mass.push_back(m);
    inv_mass.push_back(1.0 / m);
    inv_inertia.push_back(1.0 / (0.4 * m * r * r));
    kind.push_back(pebble_kind);
    return size() - 1;
  }

  /// Reorders every array by `order` (new index k takes old index order[k]).
  void permute(const std::vector<std::size_t>& order) {
    auto apply = [&](auto& a) {
      auto copy = a;
      for (std::size_t k = 0; k < order.size(); ++k) a[k] = copy[order[k]];
    };
    apply(id), apply(position), apply(velocity), apply(angular_velocity), apply(force);
    apply(torque), apply(external_force), apply(radius), apply(density), apply(mass);
    apply(inv_mass), apply(inv_inertia), apply(kind);
  }
};

using pebsim::draw_kind;  // core/kind_draw.hpp

}  // namespace pebsim::dem
