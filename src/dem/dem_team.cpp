/// DemSystem::run_team: the steps between list builds in one parallel region (docs/dem.md, "One
/// parallel region for the steps between list builds").
#include <omp.h>

#include <cmath>
#include <cstdint>
#include <vector>

#include "core/stop.hpp"
#include "dem/dem_system.hpp"

namespace pebsim::dem {

std::int64_t DemSystem::run_team(std::int64_t steps, int& moved) {
  const int threads = prepare_sweep(0);
  const ContactLaw pl = pebble_law_, wl = wall_law_;  // copies the kernels read
  const SweepInput in{pair_input(pl), wall_input(wl), uses_vector_kernel(), threads,
                      spin_gauge_.spin()};
  const double dt = settings_.time_step;
  TeamBarrier barrier(threads);
  // What each step's end shares, per thread on its own cache line; two steps' worth, so that a
  // thread writing the next step's never overwrites what another still reads of this one.
  struct alignas(64) Slot {
    double vmax2 = 0.0, d2 = 0.0;
    bool too_many_partners = false, stop = false;
  };
  std::vector<Slot> slots(2 * static_cast<std::size_t>(threads));
  std::vector<SpinGauge::Mark> marks(2 * static_cast<std::size_t>(threads));
  std::int64_t done = 0;
  bool too_many_partners = false;
#pragma omp parallel num_threads(threads)
  {
    const int tid = omp_get_thread_num();
    marks[2 * tid] = SpinGauge::Mark::now();
    // Every thread reduces the same slots in the same order, so all take the same decisions.
    double bound = displacement_bound_;
    int next = 0;
    bool overfull = false;
    std::int64_t k = 0;
    while (true) {
      SweepThread s = begin_thread(threads);
      sweep_thread<2, true>(s, in, barrier);
      Slot* step = slots.data() + (k & 1) * threads;
      step[tid].vmax2 = s.vmax2;
      step[tid].too_many_partners = s.too_many_partners;
      if (tid == 0) step[0].stop = stop_requested();  // one answer for the whole team
      barrier.wait(in.spin);
      ++k;
      double vmax2 = 0.0;
      for (int q = 0; q < threads; ++q) {
        vmax2 = std::max(vmax2, step[q].vmax2);
        overfull = overfull || step[q].too_many_partners;
      }
      // advance_displacement_bound and, when it asks, update_neighbors' check, each thread over
      // its own pebbles.
      bound += std::sqrt(vmax2) * dt;
      next = moved_within(bound);
      if (overfull) break;
      if (next < 0) {
        step[tid].d2 = list_.max_displacement2(particles_.position, s.first, s.last);
        barrier.wait(in.spin);
        double d2 = 0.0;
        for (int q = 0; q < threads; ++q) d2 = std::max(d2, step[q].d2);
        if (list_.rebuild_due(d2)) {
          next = 1;  // a rebuild is due: that step runs outside the team
          break;
        }
        bound = std::sqrt(d2), next = 0;
      }
      if (k >= steps || step[0].stop) break;
    }
    marks[2 * tid + 1] = SpinGauge::Mark::now();
    if (tid == 0) {
      done = k, moved = next, too_many_partners = overfull;
      displacement_bound_ = bound;
    }
  }
  for (int q = 0; q < threads; ++q) spin_gauge_.add(marks[2 * q], marks[2 * q + 1]);
  // The clock as the steps one by one would advance it (before the step that failed).
  for (std::int64_t k = 0; k + 1 < done; ++k) time_ += dt;
  steps_ += done - 1;
  team_steps_ += done;
  finish_sweep(too_many_partners);
  time_ += dt;
  ++steps_;
  return done;
}

}  // namespace pebsim::dem
