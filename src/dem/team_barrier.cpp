#include "dem/team_barrier.hpp"

#include <chrono>
#include <cstdio>

namespace pebsim::dem {

namespace {

// One pause of a polling loop: tells the core (and its sibling hyper-thread) that it spins.
inline void cpu_relax() {
#if defined(__x86_64__) || defined(__i386__)
  __builtin_ia32_pause();
#elif defined(__aarch64__) || defined(__arm__)
  asm volatile("yield" ::: "memory");
#endif
}

std::int64_t steady_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
             std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

}  // namespace

void TeamBarrier::wait(bool spin) {
  const std::uint32_t generation = generation_.load(std::memory_order_acquire);
  if (arrived_.fetch_add(1, std::memory_order_acq_rel) + 1 == threads_) {
    // The last one in: reset the count before it opens the barrier (no thread can arrive at the
    // next one before), then wake the sleepers. Seq_cst with the sleepers' count: a thread that
    // goes to sleep either sees the new generation or is counted here.
    arrived_.store(0, std::memory_order_relaxed);
    generation_.store(generation + 1, std::memory_order_seq_cst);
    if (sleepers_.load(std::memory_order_seq_cst) > 0) generation_.notify_all();
    return;
  }
  if (spin) {
    const std::int64_t until = steady_ns() + spin_ns;
    for (int k = 1;; ++k) {
      if (generation_.load(std::memory_order_acquire) != generation) return;
      cpu_relax();
      if (k % 64 == 0 && steady_ns() > until) break;
    }
  }
  sleepers_.fetch_add(1, std::memory_order_seq_cst);
  while (generation_.load(std::memory_order_seq_cst) == generation)
    generation_.wait(generation, std::memory_order_acquire);
  sleepers_.fetch_sub(1, std::memory_order_relaxed);
}

std::int64_t run_queue_wait_ns() {
#if defined(__linux__)
  // Three numbers: time on a core, time runnable waiting for one (both ns), time slices run.
  std::FILE* f = std::fopen("/proc/thread-self/schedstat", "r");
  if (!f) return -1;
  long long on_core = 0, waiting = 0;
  const int read = std::fscanf(f, "%lld %lld", &on_core, &waiting);
  std::fclose(f);
  return read == 2 && waiting >= 0 ? waiting : -1;
#else
  return -1;
#endif
}

SpinGauge::Mark SpinGauge::Mark::now() {
  return {steady_ns(), run_queue_wait_ns()};
}

void SpinGauge::add(const Mark& start, const Mark& end) {
  if (start.waited_ns < 0 || end.waited_ns < start.waited_ns) unknown_ = true;
  wall_ns_ += end.wall_ns - start.wall_ns;
  waited_ns_ += end.waited_ns - start.waited_ns;
  if (wall_ns_ < window_ns) return;
  spin_ = !unknown_ && static_cast<double>(waited_ns_) < busy_fraction * wall_ns_;
  wall_ns_ = waited_ns_ = 0;
  unknown_ = false;
}

}  // namespace pebsim::dem
