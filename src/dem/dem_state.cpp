/// DemSystem's checkpoint: the whole dynamic state written and read back, every value checked
/// before the system changes.
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

#include "core/binary_io.hpp"
#include "core/error.hpp"
#include "dem/dem_error.hpp"
#include "dem/dem_system.hpp"

namespace pebsim::dem {

namespace {
constexpr std::uint64_t state_magic = 0x31454d4442455050ULL;  // "PPEBDEM1"
}

void DemSystem::write_state(std::ostream& os) const {
  const auto& P = particles_;
  binary::write(os, state_magic);
  binary::write(os, settings_.time_step);
  binary::write(os, time_);
  binary::write(os, steps_);
  binary::write(os, static_cast<std::uint8_t>(forces_valid_));
  binary::write(os, P.id);
  binary::write(os, P.position);
  binary::write(os, P.velocity);
  binary::write(os, P.angular_velocity);
  binary::write(os, P.force);
  binary::write(os, P.torque);
  binary::write(os, P.external_force);
  binary::write(os, P.radius);
  binary::write(os, P.density);
  binary::write(os, wall_feature_);
  binary::write(os, wall_history_);
  binary::write(os, wall_force_);
  list_.write_state(os);
  binary::write(os, drag_coefficient_);
  binary::write(os, drag_velocity_);
  binary::write(os, temperature_);
}

namespace {
bool finite(const Vec3& v) {
  return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z);
}

/// The clock of a checkpoint.
struct Clock {
  double dt = 0.0, time = 0.0;
  std::int64_t steps = 0;
  bool forces_valid = false;
};

Clock read_clock(std::istream& is) {
  std::uint64_t magic = 0;
  binary::read(is, magic);
  if (magic != state_magic)
    fail("checkpoint is corrupt: not a pebsim DEM state (bad magic number)");
  Clock c;
  std::uint8_t valid = 0;
  binary::read(is, c.dt);
  binary::read(is, c.time);
  binary::read(is, c.steps);
  binary::read(is, valid);
  if (!(std::isfinite(c.dt) && c.dt > 0.0))
    fail("checkpoint is corrupt: time step {} s is not a positive number", c.dt);
  if (c.steps < 0) fail("checkpoint is corrupt: step count {} is negative", c.steps);
  if (!(std::isfinite(c.time) && c.time >= 0.0))
    fail("checkpoint is corrupt: simulated time {} s is not a finite time >= 0", c.time);
  // The clock is the sum of `steps` time steps: rounding leaves < steps * 1.1e-16 relative
  // (1e-9 at 1e7 steps); a wrong step count or time step is off by far more.
  if (std::abs(c.time - static_cast<double>(c.steps) * c.dt) > 1e-6 * c.time + 1e-3 * c.dt)
    fail("checkpoint is corrupt: {} steps of {} s do not make the simulated time {} s", c.steps,
         c.dt, c.time);
  if (valid > 1) fail("checkpoint is corrupt: force flag {} is neither 0 nor 1", valid);
  c.forces_valid = valid != 0;
  return c;
}

/// Fails unless the ids are unique and >= 0.
void check_ids(std::vector<std::int64_t> ids) {
  std::sort(ids.begin(), ids.end());
  if (!ids.empty() && ids.front() < 0)
    fail("checkpoint is corrupt: pebble id {} is negative", ids.front());
  if (std::adjacent_find(ids.begin(), ids.end()) != ids.end())
    fail("checkpoint is corrupt: pebble id {} appears twice",
         *std::adjacent_find(ids.begin(), ids.end()));
}

/// The pebbles of a checkpoint, checked (sizes, ids, finite values, centres inside `cavity`),
/// with their masses and inertias derived.
ParticleSet read_pebbles(std::istream& is, const geometry::Cavity& cavity) {
  ParticleSet P;
  binary::read(is, P.id);
  binary::read(is, P.position);
  binary::read(is, P.velocity);
  binary::read(is, P.angular_velocity);
  binary::read(is, P.force);
  binary::read(is, P.torque);
  binary::read(is, P.external_force);
  binary::read(is, P.radius);
  binary::read(is, P.density);
  const std::size_t n = P.id.size();
  if (n >= std::numeric_limits<std::uint32_t>::max())
    fail("checkpoint is corrupt: {} pebbles (more than a neighbour list can index)", n);
  for (auto* v :
       {&P.position, &P.velocity, &P.angular_velocity, &P.force, &P.torque, &P.external_force})
    if (v->size() != n)
      fail("checkpoint is corrupt: a pebble array has {} entries, the ids {}", v->size(), n);
  if (P.radius.size() != n || P.density.size() != n)
    fail("checkpoint is corrupt: {} radii and {} densities for {} pebbles", P.radius.size(),
         P.density.size(), n);
  check_ids(P.id);
  for (std::size_t i = 0; i < n; ++i) {
    if (!(std::isfinite(P.radius[i]) && P.radius[i] > 0.0 && std::isfinite(P.density[i]) &&
          P.density[i] > 0.0))
      fail("checkpoint is corrupt: pebble id {} has radius {} m and density {} kg/m^3", P.id[i],
           P.radius[i], P.density[i]);
    if (!(finite(P.velocity[i]) && finite(P.angular_velocity[i]) && finite(P.force[i]) &&
          finite(P.torque[i]) && finite(P.external_force[i])))
      fail("checkpoint is corrupt: pebble id {} has a non-finite velocity or force", P.id[i]);
    // Centres stay inside (every list build checks it, and a pebble cannot pass a wall).
    if (!cavity.contains(P.position[i], 0.0))
      fail("checkpoint is corrupt: pebble id {} at ({}, {}, {}) m is outside the cavity", P.id[i],
           P.position[i].x, P.position[i].y, P.position[i].z);
  }
  P.mass.resize(n), P.inv_mass.resize(n), P.inv_inertia.resize(n), P.kind.assign(n, 0);
  for (std::size_t i = 0; i < n; ++i) {
    P.mass[i] = P.density[i] * sphere_volume(P.radius[i]);
    P.inv_mass[i] = 1.0 / P.mass[i];
    P.inv_inertia[i] = 1.0 / (0.4 * P.mass[i] * P.radius[i] * P.radius[i]);
  }
  return P;
}

/// The wall contacts of a checkpoint: `slots` per pebble for `n` pebbles, features of `cavity`.
struct WallState {
  std::vector<int> feature;
  std::vector<Vec3> history;
  Vec3 force;
};

WallState read_walls(std::istream& is, std::size_t n, std::size_t slots,
                     const geometry::Cavity& cavity) {
  WallState w;
  binary::read(is, w.feature);
  binary::read(is, w.history);
  binary::read(is, w.force);
  if (w.feature.size() != n * slots || w.history.size() != n * slots)
    fail("checkpoint is corrupt: {} wall-contact slots and {} histories for {} pebbles",
         w.feature.size(), w.history.size(), n);
  for (const int f : w.feature)
    if (f < -1 || f >= cavity.feature_count())
      fail("checkpoint is corrupt: wall feature {} (the cavity has {})", f, cavity.feature_count());
  for (const Vec3& h : w.history)
    if (!finite(h)) fail("checkpoint is corrupt: a wall-contact history is not finite");
  if (!finite(w.force)) fail("checkpoint is corrupt: the wall force is not finite");
  return w;
}
}  // namespace

void DemSystem::read_state(std::istream& is) {
  // Read everything into locals and check it before this system changes: a failure leaves the
  // system as it was, and nothing unchecked ever reaches the force loop.
  const Clock clock = read_clock(is);
  ParticleSet P = read_pebbles(is, cavity_);
  const std::size_t n = P.size();
  if (!settings_.kind_fractions.empty())  // kinds are drawn from the ids, not checkpointed
    for (std::size_t i = 0; i < n; ++i)
      P.kind[i] = static_cast<std::uint8_t>(
          draw_kind(P.id[i], settings_.kind_seed, settings_.kind_fractions, settings_.kind_counts));
  WallState walls = read_walls(is, n, max_wall_contacts, cavity_);
  // The list: checked against the pebble count before anything is replaced.
  NeighborList list = list_;
  list.read_state(is, n);
  if (settings_.skin > 0.0 && list.skin() != settings_.skin)
    throw DemError(DemError::Cause::checkpoint_skin,
                   fmt::format("checkpoint neighbour skin {} m differs from the case's {} m",
                               list.skin(), settings_.skin),
                   settings_.time_step, rayleigh_step_, list.skin(), settings_.skin);
  if (n > 0 && !(list.skin() > 0.0)) fail("checkpoint is corrupt: neighbour skin 0 m");
  std::vector<double> drag_k;
  std::vector<Vec3> drag_u;
  binary::read(is, drag_k);
  binary::read(is, drag_u);
  if ((drag_k.size() != n && !drag_k.empty()) || drag_u.size() != drag_k.size())
    fail("checkpoint is corrupt: {} drag coefficients and {} drag velocities for {} pebbles",
         drag_k.size(), drag_u.size(), n);
  for (std::size_t i = 0; i < drag_k.size(); ++i)
    if (!(std::isfinite(drag_k[i]) && drag_k[i] >= 0.0 && finite(drag_u[i])))
      fail("checkpoint is corrupt: drag coefficient {} kg/s is not a finite value >= 0", drag_k[i]);
  std::vector<double> temperature;
  binary::read(is, temperature);
  if (temperature.size() != (friction_tabled() ? n : 0))
    fail(
        "checkpoint has {} pebble temperatures for {} pebbles, and this case {} a friction "
        "table: run the case it was written by",
        temperature.size(), n, friction_tabled() ? "has" : "has no");
  for (const double t : temperature)
    if (!(std::isfinite(t) && t > 0.0))
      fail("checkpoint is corrupt: pebble temperature {} K is not a finite value > 0", t);
  // The time step is the case's and never replaced by the checkpoint's (0: derived, as in
  // configure(), from the smallest radius and the largest density).
  double case_dt = settings_.time_step;
  if (case_dt <= 0.0 && n > 0)
    case_dt = default_time_step_fraction *
              rayleigh_of(*std::min_element(P.radius.begin(), P.radius.end()),
                          *std::max_element(P.density.begin(), P.density.end()));
  if (clock.dt != case_dt)
    throw DemError(
        DemError::Cause::checkpoint_time_step,
        fmt::format("checkpoint time step {} s differs from the case's {} s", clock.dt, case_dt),
        settings_.time_step, rayleigh_step_, clock.dt, case_dt);

  time_ = clock.time;
  steps_ = clock.steps;
  particles_ = std::move(P);
  wall_feature_ = std::move(walls.feature);
  wall_history_ = std::move(walls.history);
  wall_force_ = walls.force;
  drag_coefficient_ = std::move(drag_k);
  drag_velocity_ = std::move(drag_u);
  derive_drag();
  temperature_ = std::move(temperature);
  // The skin the run derived (dem.skin = 0: from its first pebbles) is part of its state.
  if (list.skin() > 0.0) settings_.skin = list.skin();
  configure();  // Rayleigh step (time step and skin are set: only derived, no new choice)
  list_ = std::move(list);
  find_wall_candidates();
  forces_valid_ = clock.forces_valid;
  foreign_key_ = {-1, 0, 0};
  displacement_bound_ =
      std::numeric_limits<double>::infinity();  // a new list, perhaps with the same build count
}

}  // namespace pebsim::dem
