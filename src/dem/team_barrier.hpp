#pragma once
/// The barrier of the DEM's thread team, and the measure that decides whether it may spin.
///
/// A step of the DEM has two points where its threads wait for each other (the sweep's middle and
/// its end). Sleeping there (a futex) costs a wake-up of ~50 us on a virtual machine, several
/// per cent of a step; spinning costs nothing on a quiet machine but burns a core that another
/// process could use on a shared one. So the team spins only while its threads find the cores
/// free: SpinGauge measures how long they waited, runnable, for a core (Linux's schedstat) and
/// allows spinning only while that stays a small part of the wall time.
#include <atomic>
#include <cstdint>

namespace pebsim::dem {

/// A reusable barrier for a fixed team of threads. wait() returns once all `threads` threads
/// called it; what any thread wrote before it, every thread sees after it.
class TeamBarrier {
 public:
  explicit TeamBarrier(int threads) : threads_(threads) {}
  TeamBarrier(const TeamBarrier&) = delete;
  TeamBarrier& operator=(const TeamBarrier&) = delete;

  /// With `spin`, polls for up to spin_ns before it sleeps; without, sleeps at once.
  void wait(bool spin);

  /// How long a spinning wait polls before it sleeps [ns]: longer than the usual imbalance of a
  /// step's threads, short against the time slice of a shared core.
  static constexpr std::int64_t spin_ns = 200'000;

 private:
  const int threads_;
  alignas(64) std::atomic<int> arrived_{0};
  alignas(64) std::atomic<std::uint32_t> generation_{0};
  alignas(64) std::atomic<int> sleepers_{0};
};

/// Time the calling thread spent runnable but waiting for a core since it started [ns]
/// (/proc/thread-self/schedstat); -1 where the system does not tell.
std::int64_t run_queue_wait_ns();

/// Whether the team may spin: a running total, over the team's last regions, of the time its
/// threads waited for a core against the wall time they ran. Each thread marks its start and end
/// of a region (Mark::now()); add() takes the differences, serially after the region, and judges
/// once a window of wall time has passed.
class SpinGauge {
 public:
  /// Spinning stays allowed while the threads waited for a core less than this part of the time
  /// (a quiet machine: ~0; beside one busy process on as many cores as threads: ~1/3).
  static constexpr double busy_fraction = 0.05;
  /// The wall time, summed over threads, over which the waits are judged [ns].
  static constexpr std::int64_t window_ns = 100'000'000;

  /// A thread's clocks: steady wall time and run_queue_wait_ns().
  struct Mark {
    std::int64_t wall_ns = 0, waited_ns = -1;
    static Mark now();
  };

  /// Whether the barrier may spin now (false until a window was measured, and where the system
  /// does not tell the waits).
  bool spin() const { return spin_; }
  /// Adds one thread's region, from `start` to `end`.
  void add(const Mark& start, const Mark& end);

 private:
  bool spin_ = false;
  std::int64_t wall_ns_ = 0, waited_ns_ = 0;
  bool unknown_ = false;
};

}  // namespace pebsim::dem
