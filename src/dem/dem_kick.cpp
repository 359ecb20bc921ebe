/// Velocity Verlet's kicks and drift of DemSystem (docs/dem.md, "Time integration"), and the
/// bound on the pebbles' displacements since the last list build that the drift advances.
#include <omp.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "dem/dem_system.hpp"

namespace pebsim::dem {

bool DemSystem::kick_input(KickInput& in) {
  in.target = resolve_simd_target(settings_.simd);
  if (in.target == SimdTarget::scalar) return false;
  auto& P = particles_;
  in.position = P.position.data();
  in.velocity = P.velocity.data();
  in.angular_velocity = P.angular_velocity.data();
  in.force = P.force.data();
  in.torque = P.torque.data();
  in.external_force = has_external_ ? P.external_force.data() : nullptr;
  const bool drag = !drag_shrink_.empty();
  in.drag_push = drag ? drag_push_.data() : nullptr;
  in.drag_shrink = drag ? drag_shrink_.data() : nullptr;
  in.mass = P.mass.data();
  in.inv_mass = P.inv_mass.data();
  in.inv_inertia = P.inv_inertia.data();
  in.alike = alike_;
  in.gravity = settings_.gravity;
  in.dt = settings_.time_step;
  return true;
}

template <int half_kicks, bool drift>
double DemSystem::kick_pebbles(std::size_t first, std::size_t last, const KickInput* vector) {
  if (!vector || last <= first) return kick_scalar<half_kicks, drift>(first, last);
  const KickResult r = kick_vectors(*vector, half_kicks, drift, first, last);
  const double rest = kick_scalar<half_kicks, drift>(r.end, last);
  return r.nan ? std::numeric_limits<double>::infinity() : std::max(r.vmax2, rest);
}

template <int half_kicks, bool drift>
double DemSystem::kick_scalar(std::size_t first, std::size_t last) {
  const double dt = settings_.time_step, half = 0.5 * dt;
  auto& P = particles_;
  const Vec3 g = settings_.gravity;
  // Alike pebbles: one mass and inertia for all (element 0), so the pass streams less memory.
  const std::size_t each = alike_ ? 0 : 1;
  const double *mass = P.mass.data(), *inv_mass = P.inv_mass.data();
  const double* inv_inertia = P.inv_inertia.data();
  const bool external = has_external_;
  const bool drag = !drag_shrink_.empty();
  const Vec3* push = drag_push_.data();
  const double* shrink = drag_shrink_.data();
  double vmax2 = 0.0;
  int bad = 0;
  for (std::size_t i = first; i < last; ++i) {
    const Vec3 f = P.force[i], t = P.torque[i];
    const double cv = half * inv_mass[i * each], cw = half * inv_inertia[i * each];
    Vec3 v = P.velocity[i], w = P.angular_velocity[i];
    if (drag) {  // derive_drag: the drag K (U - v) at the kicked velocity
      const Vec3 fu = f + push[i];
      const double s = shrink[i];
      for (int k = 0; k < half_kicks; ++k) {
        v = (v + fu * cv) * s;
        w += t * cw;
      }
    } else {
      for (int k = 0; k < half_kicks; ++k) {
        v += f * cv;
        w += t * cw;
      }
    }
    P.velocity[i] = v;
    P.angular_velocity[i] = w;
    if constexpr (drift) {
      P.position[i] += v * dt;
      const double v2 = norm2(v);
      vmax2 = std::max(vmax2, v2);
      bad |= std::isnan(v2) ? 1 : 0;  // std::max drops NaN
      const Vec3 weight = g * mass[i * each];
      P.force[i] = external ? weight + P.external_force[i] : weight;
      P.torque[i] = Vec3{};
    }
  }
  return bad ? std::numeric_limits<double>::infinity() : vmax2;
}

template <int half_kicks, bool drift>
double DemSystem::kick() {
  const std::size_t n = particles_.size();
  const int threads = team_size(n);
  double vmax2 = 0.0;
#pragma omp parallel num_threads(threads) reduction(max : vmax2)
  {
    const auto [first, last] = thread_block(threads, omp_get_thread_num());
    KickInput in;
    vmax2 = std::max(vmax2,
                     kick_pebbles<half_kicks, drift>(first, last, kick_input(in) ? &in : nullptr));
  }
  return vmax2;
}

int DemSystem::advance_displacement_bound(double vmax2) {
  // This step's drift moved no pebble farther than sqrt(vmax2) dt. Only when the sum of these
  // since the last check nears skin/2 are the displacements themselves checked (update_neighbors),
  // so the list is rebuilt at the same steps as by checking every step (the 1 % margin covers
  // rounding), without streaming the reference positions every step.
  displacement_bound_ += std::sqrt(vmax2) * settings_.time_step;
  return moved_within(displacement_bound_);
}

int DemSystem::moved_within(double bound) const {
  return bound < 0.99 * std::sqrt(list_.rebuild_distance2()) ? 0 : -1;
}

// The sweep's kicks (dem_sweep.cpp) and run()'s opening one.
template double DemSystem::kick_pebbles<2, true>(std::size_t, std::size_t, const KickInput*);
template double DemSystem::kick_pebbles<1, false>(std::size_t, std::size_t, const KickInput*);
template double DemSystem::kick<1, true>();

}  // namespace pebsim::dem
