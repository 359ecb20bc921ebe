#include "dem/team_barrier.hpp"

#include <gtest/gtest.h>

#include <atomic>
#include <thread>
#include <vector>

using namespace pebsim::dem;

namespace {

// `threads` threads run `rounds` rounds; in each, every thread writes its round into its slot,
// waits, then reads every other slot: all must hold this round (no thread ran ahead or lagged).
// Returns the count of wrong reads.
int wrong_reads(int threads, int rounds, bool spin) {
  TeamBarrier barrier(threads);
  std::vector<std::atomic<int>> round(threads);
  std::atomic<int> wrong{0};
  std::vector<std::thread> team;
  for (int t = 0; t < threads; ++t)
    team.emplace_back([&, t] {
      for (int r = 0; r < rounds; ++r) {
        round[t].store(r, std::memory_order_relaxed);
        barrier.wait(spin);
        for (int q = 0; q < threads; ++q)
          if (round[q].load(std::memory_order_relaxed) != r) wrong.fetch_add(1);
        barrier.wait(spin);  // nobody writes the next round before all have read this one
      }
    });
  for (std::thread& th : team) th.join();
  return wrong.load();
}

SpinGauge::Mark mark(std::int64_t wall_ns, std::int64_t waited_ns) {
  SpinGauge::Mark m;
  m.wall_ns = wall_ns, m.waited_ns = waited_ns;
  return m;
}

}  // namespace

TEST(TeamBarrier, HoldsEveryThreadUntilAllArrive) {
  for (bool spin : {false, true}) {
    EXPECT_EQ(wrong_reads(2, 2000, spin), 0) << "spin " << spin;
    EXPECT_EQ(wrong_reads(3, 500, spin), 0) << "spin " << spin;  // more threads than cores here
  }
  EXPECT_EQ(wrong_reads(1, 10, true), 0);  // a team of one never waits
}

TEST(TeamBarrier, ASleepingWaiterIsWokenByTheLastArrival) {
  // One thread waits without spinning while the other arrives much later: it must be woken.
  TeamBarrier barrier(2);
  std::atomic<bool> passed{false};
  std::thread waiter([&] {
    barrier.wait(false);
    passed = true;
  });
  std::this_thread::sleep_for(std::chrono::milliseconds(20));
  EXPECT_FALSE(passed.load());
  barrier.wait(false);
  waiter.join();
  EXPECT_TRUE(passed.load());
}

TEST(SpinGauge, AllowsSpinningOnlyWhileTheThreadsFindTheCoresFree) {
  SpinGauge gauge;
  EXPECT_FALSE(gauge.spin());  // not measured yet
  const std::int64_t ms = 1'000'000;
  // Two threads, 30 ms each, waited 0.3 ms for a core: below the window, no decision yet.
  gauge.add(mark(0, 0), mark(30 * ms, ms / 3));
  gauge.add(mark(0, 0), mark(30 * ms, ms / 3));
  EXPECT_FALSE(gauge.spin());
  gauge.add(mark(0, 0), mark(60 * ms, ms));  // the window is full: quiet (1 % waiting)
  EXPECT_TRUE(gauge.spin());
  // Beside a busy process: a third of the time waiting for a core.
  gauge.add(mark(0, 10 * ms), mark(60 * ms, 30 * ms));
  gauge.add(mark(0, 10 * ms), mark(60 * ms, 30 * ms));
  EXPECT_FALSE(gauge.spin());
  // Quiet again: spinning comes back with the next window.
  gauge.add(mark(0, 30 * ms), mark(120 * ms, 30 * ms));
  EXPECT_TRUE(gauge.spin());
  // Where the system does not tell the waits: never.
  gauge.add(mark(0, -1), mark(120 * ms, -1));
  EXPECT_FALSE(gauge.spin());
}

TEST(SpinGauge, ReadsTheThreadsWaitsOnLinux) {
#if defined(__linux__)
  const std::int64_t a = run_queue_wait_ns();
  ASSERT_GE(a, 0);  // /proc/thread-self/schedstat
  volatile double x = 0.0;
  for (int i = 0; i < 1000000; ++i) x = x + 1.0;
  EXPECT_GE(run_queue_wait_ns(), a);
  const SpinGauge::Mark m = SpinGauge::Mark::now();
  EXPECT_GE(m.waited_ns, 0);
  EXPECT_GT(m.wall_ns, 0);
#else
  EXPECT_EQ(run_queue_wait_ns(), -1);
#endif
}
