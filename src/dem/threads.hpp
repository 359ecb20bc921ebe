#pragma once
/// The DEM's threads: how many (team_size), and which pebbles each one sweeps (work_split, from
/// the estimated work of the list and the measured speed of each thread, ThreadSpeeds).
/// docs/dem.md, "Deterministic threading".
#include <cstddef>
#include <cstdint>
#include <utility>
#include <vector>

namespace pebsim::dem {

/// Below this many pebbles the engine runs on one thread: thread start-up and barriers would cost
/// more than they save (and oversubscribed machines stall on them).
inline constexpr std::size_t parallel_threshold = 2000;

/// The team of the engine's parallel regions for n pebbles: 1 below parallel_threshold, else all
/// the threads OpenMP allows (omp_get_max_threads, at most OMP_THREAD_LIMIT). Switches OpenMP's
/// dynamic adjustment off, so that every region gets exactly that team: the sweep gives each
/// thread its own block of pebbles, and OMP_DYNAMIC=true would shrink teams by the load average.
int team_size(std::size_t n);

class NeighborList;

/// The estimated sweep work of each of the `radius.size()` pebbles: 10 + its listed pairs + 15 x
/// those that touched at the list's build (the DEM sweep's cost on case 1's fill, fitted per
/// step: ~14 ns a pebble, ~1.4 ns a listed pair, ~21 ns a touching one), so the dense and the
/// loose parts of a bed (a packed bed above a floating fill) share the threads evenly. 10 each
/// when the list is not built for these pebbles.
std::vector<std::uint64_t> pebble_work(const NeighborList& list, const std::vector<double>& radius);

/// Contiguous blocks of pebbles for `threads` threads: thread q takes [split[q], split[q + 1])
/// (split[0] = 0, split[threads] = n) and about `shares[q]` of the `work` (pebble_work; empty
/// shares: equal ones). With `work_of` set, it receives each block's work.
std::vector<std::size_t> work_split(const std::vector<std::uint64_t>& work, int threads,
                                    const std::vector<double>& shares = {},
                                    std::vector<double>* work_of = nullptr);
/// work_split of the pebble_work of `list`.
std::vector<std::size_t> work_split(const NeighborList& list, const std::vector<double>& radius,
                                    int threads, const std::vector<double>& shares = {},
                                    std::vector<double>* work_of = nullptr);

/// How fast each thread of the team has been getting through the sweep's work, so that the next
/// split gives each its share of the work in proportion: work that follows the cores that
/// actually run (a thread that shares its core with another process, or a vCPU the host slows,
/// gets less). The sweep adds in an order that does not depend on the split, so the shares change
/// the time a run takes and no number of its results.
class ThreadSpeeds {
 public:
  /// Sizes the tallies for a team of `threads` (serially, before the region).
  void prepare(int threads);
  /// Thread `tid` got through `work` units in `seconds` (each thread writes only its own tally).
  void record(int tid, double work, double seconds) {
    tally_[static_cast<std::size_t>(tid)].work += work;
    tally_[static_cast<std::size_t>(tid)].seconds += seconds;
  }
  /// The shares of the next split for `threads` threads (summing to 1): the speeds measured
  /// since the last call, averaged with the earlier ones (half weight each time, so a core that
  /// became busy or free is followed within a few list builds), each at least a fifth of an
  /// equal share; equal shares until every thread has been measured. Clears the tallies.
  std::vector<double> next_shares(int threads);
  /// Whether to split anew without waiting for a list build (a settled bed rebuilds rarely):
  /// after 50 ms of a thread's sweeps, when next_shares would move a share by more than 0.02
  /// (a new split costs a serial pass, and the pebbles that change thread their cache lines);
  /// and after 0.5 s in any case, so that the tallies stay recent. After a check that found
  /// no such move, the next comes 50 ms of sweeps later (the check allocates).
  bool resplit_due();
  /// Fixed shares instead of the measured ones (tests, benchmarks), for a team of as many
  /// threads (another team, or empty: measured again).
  void fix(std::vector<double> shares) { fixed_ = std::move(shares); }

 private:
  struct alignas(64) Tally {  // one cache line per thread
    double work = 0.0, seconds = 0.0;
  };
  /// speed_ with the tallies averaged in (as it is unless every thread has a tally).
  std::vector<double> blended(std::size_t threads) const;
  /// Shares of relative speeds: each at least a fifth of an equal share, summing to 1.
  static std::vector<double> shares_of(const std::vector<double>& speed);

  std::vector<Tally> tally_;
  std::vector<double> speed_;    // relative speeds, summing to 1 (empty: none measured)
  std::vector<double> applied_;  // the last shares next_shares gave
  double next_check_ = 0.05;     // thread 0's tallied seconds at which resplit_due looks again
  std::vector<double> fixed_;
};

}  // namespace pebsim::dem
