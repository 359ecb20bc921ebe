#include "dem/team_barrier.hpp"

#include <chrono>
#include <climits>
#include <cstdio>

#if defined(__linux__)
#include <linux/futex.h>
#include <sys/syscall.h>
#include <unistd.h>
#endif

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

// Sleeps while `word` holds `value`. On Linux straight on a futex: std::atomic::wait would first
// yield the core a few times (libstdc++), and a yielding thread on a shared core can lose it for
// a whole time slice, where a sleeping one is woken at once.
void sleep_while(std::atomic<std::uint32_t>& word, std::uint32_t value) {
#if defined(__linux__)
  static_assert(sizeof(std::atomic<std::uint32_t>) == sizeof(std::uint32_t));
  while (word.load(std::memory_order_seq_cst) == value)
    syscall(SYS_futex, reinterpret_cast<std::uint32_t*>(&word), FUTEX_WAIT_PRIVATE, value, nullptr,
            nullptr, 0);
#else
  while (word.load(std::memory_order_seq_cst) == value) word.wait(value, std::memory_order_seq_cst);
#endif
}

void wake_all(std::atomic<std::uint32_t>& word) {
#if defined(__linux__)
  syscall(SYS_futex, reinterpret_cast<std::uint32_t*>(&word), FUTEX_WAKE_PRIVATE, INT_MAX, nullptr,
          nullptr, 0);
#else
  word.notify_all();
#endif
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
    if (sleepers_.load(std::memory_order_seq_cst) > 0) wake_all(generation_);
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
  sleep_while(generation_, generation);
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
