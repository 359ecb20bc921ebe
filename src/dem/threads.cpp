#include "dem/threads.hpp"

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numeric>

#include "dem/neighbor_list.hpp"

namespace pebsim::dem {

int team_size(std::size_t n) {
  if (n < parallel_threshold) return 1;
  if (omp_get_dynamic()) omp_set_dynamic(0);
  return std::max(1, std::min(omp_get_max_threads(), omp_get_thread_limit()));
}

std::vector<std::uint64_t> pebble_work(const NeighborList& list,
                                       const std::vector<double>& radius) {
  const std::size_t n = radius.size();
  if (list.reference().size() != n || list.pebble_count() != n)
    return std::vector<std::uint64_t>(n, 10);
  const std::uint32_t* off = list.offsets().data();
  const std::uint32_t* nbr = list.partners().data();
  const Vec3* x = list.reference().data();
  std::vector<std::uint64_t> work(n);
  for (std::size_t i = 0; i < n; ++i) {
    std::uint64_t touching = 0;
    for (std::uint32_t k = off[i]; k < off[i + 1]; ++k) {
      const double reach = radius[i] + radius[nbr[k]];
      touching += norm2(x[i] - x[nbr[k]]) < reach * reach ? 1 : 0;
    }
    work[i] = 10 + (off[i + 1] - off[i]) + 15 * touching;
  }
  return work;
}

std::vector<std::size_t> work_split(const std::vector<std::uint64_t>& work, int threads,
                                    const std::vector<double>& shares,
                                    std::vector<double>* work_of) {
  const std::size_t n = work.size(), t = static_cast<std::size_t>(threads);
  std::vector<std::size_t> split(t + 1, n);
  split[0] = 0;
  const std::uint64_t total = std::accumulate(work.begin(), work.end(), std::uint64_t{0});
  const bool equal = shares.size() != t;
  double cumulative = equal ? 0.0 : shares[0];  // of thread q's block's end
  std::uint64_t done = 0;
  std::size_t q = 1;
  for (std::size_t i = 0; i < n && q < t; ++i) {
    done += work[i];
    // Equal shares in integers (exact); others by their cumulative fraction.
    while (q < t &&
           (equal ? done * t >= total * q
                  : static_cast<double>(done) >= cumulative * static_cast<double>(total))) {
      split[q++] = i + 1;
      if (!equal && q < t) cumulative += shares[q - 1];
    }
  }
  if (work_of) {
    work_of->assign(t, 0.0);
    for (std::size_t b = 0; b < t; ++b)
      for (std::size_t i = split[b]; i < split[b + 1]; ++i)
        (*work_of)[b] += static_cast<double>(work[i]);
  }
  return split;
}

std::vector<std::size_t> work_split(const NeighborList& list, const std::vector<double>& radius,
                                    int threads, const std::vector<double>& shares,
                                    std::vector<double>* work_of) {
  return work_split(pebble_work(list, radius), threads, shares, work_of);
}

void ThreadSpeeds::prepare(int threads) {
  if (tally_.size() != static_cast<std::size_t>(threads)) tally_.assign(threads, Tally{});
}

std::vector<double> ThreadSpeeds::blended(std::size_t t) const {
  std::vector<double> speed =
      speed_.size() == t ? speed_ : std::vector<double>(t, 1.0 / static_cast<double>(t));
  std::vector<double> now(t, 0.0);
  bool measured = tally_.size() == t;
  for (std::size_t q = 0; q < t && measured; ++q) {
    measured = tally_[q].seconds > 0.0 && tally_[q].work > 0.0;
    if (measured) now[q] = tally_[q].work / tally_[q].seconds;
  }
  if (measured) {
    const double sum = std::accumulate(now.begin(), now.end(), 0.0);
    for (std::size_t q = 0; q < t; ++q) speed[q] = 0.5 * speed[q] + 0.5 * now[q] / sum;
  }
  return speed;
}

std::vector<double> ThreadSpeeds::shares_of(const std::vector<double>& speed) {
  // At least a fifth of an equal share each: one slow measurement (a thread descheduled for a
  // while) must not leave a thread without work, and hence without a measurement.
  std::vector<double> shares(speed.size());
  const double floor = 0.2 / static_cast<double>(speed.size());
  for (std::size_t q = 0; q < speed.size(); ++q) shares[q] = std::max(speed[q], floor);
  const double sum = std::accumulate(shares.begin(), shares.end(), 0.0);
  for (double& s : shares) s /= sum;
  return shares;
}

std::vector<double> ThreadSpeeds::next_shares(int threads) {
  const std::size_t t = static_cast<std::size_t>(threads);
  if (fixed_.size() == t) return fixed_;
  speed_ = blended(t);
  tally_.assign(t, Tally{});
  next_check_ = 0.05;
  applied_ = shares_of(speed_);
  return applied_;
}

bool ThreadSpeeds::resplit_due() {
  const std::size_t t = tally_.size();
  if (t < 2 || fixed_.size() == t || applied_.size() != t || tally_[0].seconds < next_check_)
    return false;
  if (tally_[0].seconds >= 0.5) return true;
  const std::vector<double> next = shares_of(blended(t));
  for (std::size_t q = 0; q < t; ++q)
    if (std::abs(next[q] - applied_[q]) > 0.02) return true;
  next_check_ = tally_[0].seconds + 0.05;
  return false;
}

}  // namespace pebsim::dem
