/// DemSystem's diagnostics: energies, contact statistics, memory.
#include <algorithm>
#include <cstdint>
#include <limits>

#include "dem/contact.hpp"
#include "dem/dem_system.hpp"

namespace pebsim::dem {

namespace {
/// Calls f(i, j, k, kinematics) for every touching pair (i, j) of the neighbour list, k its slot.
template <class F>
void for_each_touching_pair(const ParticleSet& P, const NeighborList& list, F&& f) {
  const auto& off = list.offsets();
  const auto& nbr = list.partners();
  auto body = [&](std::size_t i) {
    return ContactBody{P.position[i], P.velocity[i], P.angular_velocity[i], P.radius[i], P.mass[i]};
  };
  for (std::size_t i = 0; i + 1 < off.size() && i < P.size(); ++i)
    for (std::uint32_t k = off[i]; k < off[i + 1]; ++k) {
      const std::uint32_t j = nbr[k];
      if (!spheres_touch(P.position[i], P.radius[i], P.position[j], P.radius[j])) continue;
      f(i, j, k, pair_geometry(body(i), body(j)));
    }
}
}  // namespace

Energy DemSystem::energy() const {
  Energy e;
  const auto& P = particles_;
  for (std::size_t i = 0; i < P.size(); ++i) {
    e.translational += 0.5 * P.mass[i] * norm2(P.velocity[i]);
    e.rotational += 0.5 / P.inv_inertia[i] * norm2(P.angular_velocity[i]);
    e.gravitational -= P.mass[i] * dot(settings_.gravity, P.position[i]);
  }
  const auto& hist = list_.history();
  for_each_touching_pair(
      P, list_, [&](std::size_t i, std::uint32_t j, std::uint32_t k, const ContactKinematics& c) {
        const ContactLaw& law = pair_law(P.kind[i], P.kind[j]);  // pebble_law_ with one law
        e.elastic += law.normal_energy(c.effective_radius, c.overlap);
        e.elastic += law.tangential_energy(c.effective_radius, c.overlap, hist[k]);
      });
  for (std::size_t i = 0; i < P.size(); ++i)
    cavity_.for_each_contact(P.position[i], P.radius[i], [&](const geometry::WallContact& c) {
      e.elastic += kind_wall_law(P.kind[i]).normal_energy(P.radius[i], c.overlap);
    });
  return e;
}

namespace {
/// The smallest, sum and largest of the friction coefficients of the contacts seen.
struct FrictionRange {
  double min = std::numeric_limits<double>::infinity(), sum = 0.0, max = 0.0;
  void add(double mu) {
    min = std::min(min, mu);
    max = std::max(max, mu);
    sum += mu;
  }
};
}  // namespace

ContactStats DemSystem::contact_stats() const {
  ContactStats s;
  const auto& P = particles_;
  const bool tabled = friction_tabled();
  // Constant friction: no temperature array to read (T is not used).
  auto temperature = [&](std::size_t i) { return tabled ? temperature_[i] : 0.0; };
  FrictionRange mu;
  s.coordination.assign(P.size(), 0);
  for_each_touching_pair(
      P, list_, [&](std::size_t i, std::uint32_t j, std::uint32_t, const ContactKinematics& c) {
        mu.add(pebble_law_.friction_tabled
                   ? pebble_friction(pair_contact_temperature(temperature(i), temperature(j)))
                   : pair_law(P.kind[i], P.kind[j]).friction);
        ++s.pair_contacts;
        ++s.coordination[i];
        ++s.coordination[j];
        s.max_overlap_over_radius =
            std::max(s.max_overlap_over_radius, c.overlap / std::min(P.radius[i], P.radius[j]));
      });
  for (std::size_t i = 0; i < P.size(); ++i)
    cavity_.for_each_contact(P.position[i], P.radius[i], [&](const geometry::WallContact& c) {
      ++s.wall_contacts;
      mu.add(wall_law_.friction_tabled ? wall_friction(wall_contact_temperature(temperature(i)))
                                       : kind_wall_law(P.kind[i]).friction);
      s.max_overlap_over_radius = std::max(s.max_overlap_over_radius, c.overlap / P.radius[i]);
    });
  s.mean_coordination = P.size() ? 2.0 * static_cast<double>(s.pair_contacts) / P.size() : 0.0;
  const std::int64_t contacts = s.pair_contacts + s.wall_contacts;
  if (contacts > 0) {
    s.min_friction = mu.min;
    s.mean_friction = mu.sum / static_cast<double>(contacts);
    s.max_friction = mu.max;
  }
  return s;
}

WallLoads DemSystem::wall_loads() const {
  WallLoads w;
  const auto& P = particles_;
  const int floor_id = 2 * static_cast<int>(cavity_.side().points().size()) - 1;
  for (std::size_t i = 0; i < P.size(); ++i) {
    const ContactBody pebble{P.position[i], P.velocity[i], P.angular_velocity[i], P.radius[i],
                             P.mass[i]};
    cavity_.for_each_contact(P.position[i], P.radius[i], [&](const geometry::WallContact& c) {
      Vec3 history{};
      for (int q = 0; q < max_wall_contacts; ++q)
        if (wall_feature_[i * max_wall_contacts + q] == c.feature)
          history = wall_history_[i * max_wall_contacts + q];
      ContactLaw law = kind_wall_law(P.kind[i]);
      if (law.friction_tabled)
        law.friction = wall_friction(wall_contact_temperature(temperature_[i]));
      const Vec3 on_wall =
          -wall_contact(law, pebble, WallBody{c.normal, c.overlap}, history, settings_.time_step)
               .force;
      if (c.feature == floor_id) {
        w.floor += on_wall;
        ++w.floor_contacts;
      } else if (c.feature == floor_id + 1) {
        w.ceiling += on_wall;
        ++w.ceiling_contacts;
      } else {
        w.side += on_wall;
        ++w.side_contacts;
      }
    });
  }
  return w;
}

double DemSystem::memory_bytes_per_pebble() const {
  const auto& P = particles_;
  if (P.size() == 0) return 0.0;
  const double particle_bytes =
      P.id.capacity() * 8.0 +
      (P.position.capacity() + P.velocity.capacity() + P.angular_velocity.capacity() +
       P.force.capacity() + P.torque.capacity() + P.external_force.capacity()) *
          sizeof(Vec3) +
      (P.radius.capacity() + P.density.capacity() + P.mass.capacity() + P.inv_mass.capacity() +
       P.inv_inertia.capacity()) *
          8.0;
  const double other =
      list_.memory_bytes() + wall_feature_.capacity() * sizeof(int) +
      (temperature_.capacity() + drag_coefficient_.capacity() + drag_shrink_.capacity()) * 8.0 +
      (wall_history_.capacity() + drag_velocity_.capacity() + drag_push_.capacity()) * sizeof(Vec3);
  double logs = 0.0;
  for (const ZoneLog& log : zone_logs_) logs += log.adds.capacity() * sizeof(ZoneAdd);
  return (particle_bytes + other + logs) / static_cast<double>(P.size());
}

}  // namespace pebsim::dem
