#include "simulation/dem_stages.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <cmath>

#include "core/constants.hpp"
#include "core/error.hpp"
#include "dem/insertion.hpp"

namespace pebsim::simulation {

void apply_buoyancy(dem::DemSystem& sys, double fluid_density, std::size_t from) {
  const auto& p = sys.particles();
  std::vector<Vec3> f = p.external_force;
  for (std::size_t i = from; i < p.size(); ++i)
    f[i] = sys.settings().gravity * (-fluid_density * sphere_volume(p.radius[i]));
  sys.set_external_forces(f);
}

std::size_t insert_batch(dem::DemSystem& sys, const io::DemCase& c, std::mt19937_64& rng,
                         std::int64_t& empty_batches) {
  const auto have = static_cast<std::int64_t>(sys.particles().size());
  const std::size_t before = sys.particles().size();
  if (c.insertion.method == "lattice")
    sys.add(dem::insert_lattice(c.cavity, c.insertion.region, c.pebble_count - have, c.pebble, rng,
                                have));
  else if (c.insertion.method == "saturated")
    sys.add(dem::insert_saturated(c.cavity, c.insertion.region, c.pebble_count - have, c.pebble,
                                  sys.particles(), rng, have));
  else
    sys.add(dem::insert_random(c.cavity, c.insertion.region, c.pebble_count - have, c.pebble,
                               sys.particles(), rng, have));
  const std::size_t added = sys.particles().size() - before;
  if (added > 0) {
    empty_batches = 0;
  } else if (++empty_batches > 50) {
    fail(
        "dem.insertion: no room for more pebbles after {} of {} were inserted: the region "
        "[z_min, z_max] stays full; widen it or insert fewer pebbles",
        before, c.pebble_count);
  }
  return added;
}

void advance(dem::DemSystem& sys, std::int64_t steps, const StepHooks& hooks) {
  while (steps > 0 && !stop_requested()) {
    const std::int64_t n =
        hooks.steps_until ? std::clamp<std::int64_t>(hooks.steps_until(sys, steps), 1, steps) : 1;
    sys.run(n);
    steps -= n;
    if (hooks.after) hooks.after(sys);
  }
}

void fill_cavity(dem::DemSystem& sys, const io::DemCase& c, std::mt19937_64& rng,
                 const InsertHook& on_insert, const StepHooks& hooks) {
  auto inserted = [&] { return static_cast<std::int64_t>(sys.particles().size()); };
  if (c.insertion.method == "file") {
    const std::size_t before = sys.particles().size();
    sys.add(c.initial_pebbles);
    if (on_insert) on_insert(sys, before);
    return;
  }
  std::int64_t empty_batches = 0;
  if (c.insertion.method == "lattice") {
    const std::size_t before = sys.particles().size();
    insert_batch(sys, c, rng, empty_batches);
    if (on_insert) on_insert(sys, before);
    return;
  }
  const auto batch_steps =
      static_cast<std::int64_t>(std::ceil(c.insertion.batch_interval / sys.time_step()));
  while (inserted() < c.pebble_count && !stop_requested()) {
    const std::size_t before = sys.particles().size();
    insert_batch(sys, c, rng, empty_batches);
    if (on_insert) on_insert(sys, before);
    if (inserted() == c.pebble_count) break;
    advance(sys, batch_steps, hooks);
    if (sys.time() > c.settle.max_time)
      fail("dem.settle.max_time = {} s reached while still inserting ({} of {} pebbles in)",
           c.settle.max_time, inserted(), c.pebble_count);
  }
}

std::int64_t settle_bed(dem::DemSystem& sys, const io::SettleConfig& s, const StepHooks& hooks) {
  const auto max_steps = static_cast<std::int64_t>(std::ceil(s.max_time / sys.time_step()));
  const double n = static_cast<double>(std::max<std::size_t>(1, sys.particles().size()));
  while (!stop_requested() && sys.steps() < max_steps) {
    advance(sys,
            std::min(s.check_interval - sys.steps() % s.check_interval, max_steps - sys.steps()),
            hooks);
    if (sys.steps() % s.check_interval == 0) {
      const double ke = sys.energy().kinetic() / n;
      if (!std::isfinite(ke))
        fail("kinetic energy became {} at t = {:.6g} s; reduce dem.time_step", ke, sys.time());
      if (ke < s.kinetic_energy_per_pebble) return sys.steps();
    }
  }
  return -1;
}

}  // namespace pebsim::simulation
