#include "dem/neighbor_list.hpp"

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

#include "core/binary_io.hpp"
#include "core/error.hpp"
#include "core/stop.hpp"

namespace pebsim::dem {

double NeighborList::max_displacement2(const std::vector<Vec3>& position) const {
  constexpr double unknown = std::numeric_limits<double>::infinity();
  if (reference_.size() != position.size()) return unknown;
  const std::size_t n = position.size();
  const int threads = team_size(n);
  double d2max = 0.0;  // infinite (the max of the blocks) when a position is NaN
#pragma omp parallel num_threads(threads) reduction(max : d2max)
  {
    const std::size_t t = static_cast<std::size_t>(threads);
    const std::size_t tid = static_cast<std::size_t>(omp_get_thread_num());
    d2max = max_displacement2(position, n * tid / t, n * (tid + 1) / t);
  }
  return d2max;
}

double NeighborList::max_displacement2(const std::vector<Vec3>& position, std::size_t first,
                                       std::size_t last) const {
  double d2max = 0.0;
  int bad = 0;
  for (std::size_t i = first; i < last; ++i) {
    const double d2 = norm2(position[i] - reference_[i]);
    d2max = std::max(d2max, d2);
    bad |= std::isnan(d2) ? 1 : 0;  // std::max drops NaN: a NaN position counts as moved
  }
  return bad ? std::numeric_limits<double>::infinity() : d2max;
}

int NeighborList::cell_of(const Vec3& p) const {
  auto idx = [this](double v, double lo, int n) {
    const int k = static_cast<int>(std::floor((v - lo) / cell_size_));
    return std::clamp(k, 0, n - 1);
  };
  return (idx(p.z, box_min_.z, nz_) * ny_ + idx(p.y, box_min_.y, ny_)) * nx_ +
         idx(p.x, box_min_.x, nx_);
}

void NeighborList::bin(const std::vector<Vec3>& position, double cell_size) {
  cell_size_ = cell_size;
  auto count = [&](double lo, double hi) {
    return std::max(1, static_cast<int>(std::ceil((hi - lo) / cell_size_)));
  };
  nx_ = count(box_min_.x, box_max_.x);
  ny_ = count(box_min_.y, box_max_.y);
  nz_ = count(box_min_.z, box_max_.z);
  const std::size_t cells = static_cast<std::size_t>(nx_) * ny_ * nz_;
  if (cells > 200'000'000)
    fail("neighbour grid of {} cells is too large: the domain is far bigger than the pebbles",
         cells);
  cell_start_.assign(cells + 1, 0);
  cell_.resize(position.size());
  for (std::size_t i = 0; i < position.size(); ++i) {
    cell_[i] = static_cast<std::uint32_t>(cell_of(position[i]));
    ++cell_start_[cell_[i] + 1];
  }
  std::partial_sum(cell_start_.begin(), cell_start_.end(), cell_start_.begin());
  cell_items_.resize(position.size());
  std::vector<std::uint32_t> cursor(cell_start_.begin(), cell_start_.end() - 1);
  for (std::size_t i = 0; i < position.size(); ++i)
    cell_items_[cursor[cell_[i]]++] = static_cast<std::uint32_t>(i);
}

std::vector<std::size_t> NeighborList::cell_order(const std::vector<Vec3>& position,
                                                  double cell_size) const {
  NeighborList tmp(*this);
  tmp.bin(position, cell_size);
  return std::vector<std::size_t>(tmp.cell_items_.begin(), tmp.cell_items_.end());
}

void NeighborList::fill(const std::vector<Vec3>& position, const std::vector<double>& radius) {
  const std::size_t n = position.size();
  const double r_max = n ? *std::max_element(radius.begin(), radius.end()) : 0.0;
  bin(position, 2.0 * r_max + skin_);
  offsets_.assign(n + 1, 0);
  const int threads = team_size(n);
  // One pass over the stencil: each thread collects the partners of its contiguous pebbles (in
  // pebble order), then copies them into place.
  std::vector<std::vector<std::uint32_t>> found(threads);
  std::vector<std::size_t> first_of(threads, n);
  // A stop request (SIGINT/SIGTERM) is polled every 4096 pebbles; an exception cannot leave an
  // OpenMP loop, so each thread skips its remaining pebbles and the throw comes after the loop.
  int aborted = 0;
#pragma omp parallel num_threads(threads)
  {
    const int tid = omp_get_thread_num();
    std::vector<std::uint32_t>& out = found[tid];
    out.clear();
    out.reserve(8 * (n / threads + 1));
    std::size_t used = 0;
    bool stop = false;
#pragma omp for schedule(static)
    for (std::size_t i = 0; i < n; ++i) {
      if (stop) continue;
      if ((i & 4095) == 0 && interrupt_pending()) {
        stop = true;
#pragma omp atomic write
        aborted = 1;
        continue;
      }
      if (first_of[tid] == n) first_of[tid] = i;
      const Vec3 p = position[i];
      const double ri = radius[i];
      const std::uint32_t c = cell_[i];
      const int cx = static_cast<int>(c % nx_);
      const int cy = static_cast<int>((c / nx_) % ny_);
      const int cz = static_cast<int>(c / (nx_ * ny_));
      const int x0 = std::max(cx - 1, 0), x1 = std::min(cx + 1, nx_ - 1);
      const std::size_t start = used;
      for (int z = std::max(cz - 1, 0); z <= std::min(cz + 1, nz_ - 1); ++z)
        for (int y = std::max(cy - 1, 0); y <= std::min(cy + 1, ny_ - 1); ++y) {
          // The three cells x0..x1 of a row are consecutive: one range of candidates.
          const int row = (z * ny_ + y) * nx_;
          const std::uint32_t k0 = cell_start_[row + x0], k1 = cell_start_[row + x1 + 1];
          if (out.size() < used + (k1 - k0)) out.resize(2 * (used + (k1 - k0)));
          for (std::uint32_t k = k0; k < k1; ++k) {  // branch-free: write, keep when listed
            const std::uint32_t j = cell_items_[k];
            const double reach = ri + radius[j] + skin_;
            out[used] = j;
            used += (j > i) & (norm2(position[j] - p) < reach * reach) ? 1 : 0;
          }
        }
      // Partners sorted by index (insertion sort: a handful, mostly in order already).
      for (std::size_t a = start + 1; a < used; ++a) {
        const std::uint32_t v = out[a];
        std::size_t b = a;
        for (; b > start && out[b - 1] > v; --b) out[b] = out[b - 1];
        out[b] = v;
      }
      offsets_[i + 1] = static_cast<std::uint32_t>(used - start);
    }
    out.resize(used);
  }
  if (aborted) {  // leave the list empty ("never built"): the next step rebuilds it
    offsets_.clear(), partners_.clear(), history_.clear(), reference_.clear();
    throw Interrupted();
  }
  std::partial_sum(offsets_.begin(), offsets_.end(), offsets_.begin());
  partners_.resize(offsets_[n]);
  for (int t = 0; t < threads; ++t)
    if (first_of[t] < n)
      std::copy(found[t].begin(), found[t].end(), partners_.begin() + offsets_[first_of[t]]);
  find_extents();
  reference_ = position;
  ++builds_;
}

void NeighborList::find_extents() {
  max_gap_ = 0, max_count_ = 0;
  for (std::size_t i = 0; i + 1 < offsets_.size(); ++i) {
    max_count_ = std::max<std::size_t>(max_count_, offsets_[i + 1] - offsets_[i]);
    if (offsets_[i + 1] > offsets_[i])  // partners sorted: the last is the farthest
      max_gap_ = std::max<std::size_t>(max_gap_, partners_[offsets_[i + 1] - 1] - i);
  }
}

void NeighborList::build(const std::vector<Vec3>& position, const std::vector<double>& radius) {
  const std::vector<std::uint32_t> old_offsets = std::move(offsets_);
  const std::vector<std::uint32_t> old_partners = std::move(partners_);
  const std::vector<Vec3> old_history = std::move(history_);
  fill(position, radius);
  history_.assign(partners_.size(), Vec3{});
  if (old_offsets.empty()) return;
  const std::size_t n = std::min(pebble_count(), old_offsets.size() - 1);
#pragma omp parallel for schedule(static) if (n >= parallel_threshold)
  for (std::size_t i = 0; i < n; ++i) {
    // Merge two sorted partner lists.
    std::uint32_t a = old_offsets[i], b = offsets_[i];
    const std::uint32_t a_end = old_offsets[i + 1], b_end = offsets_[i + 1];
    while (a < a_end && b < b_end) {
      if (old_partners[a] < partners_[b]) {
        ++a;
      } else if (partners_[b] < old_partners[a]) {
        ++b;
      } else {
        history_[b++] = old_history[a++];
      }
    }
  }
}

void NeighborList::build_permuted(const std::vector<Vec3>& position,
                                  const std::vector<double>& radius,
                                  const std::vector<std::size_t>& order) {
  // Old pairs with history, renamed to the new indices, sorted by (i, j).
  std::vector<std::uint32_t> new_index(order.size());
  for (std::size_t k = 0; k < order.size(); ++k)
    new_index[order[k]] = static_cast<std::uint32_t>(k);
  struct Entry {
    std::uint32_t i, j;
    Vec3 h;
  };
  std::vector<Entry> kept;
  for (std::size_t i = 0; i + 1 < offsets_.size(); ++i)
    for (std::uint32_t k = offsets_[i]; k < offsets_[i + 1]; ++k) {
      if (history_[k] == Vec3{}) continue;
      std::uint32_t a = new_index[i], b = new_index[partners_[k]];
      // The history belongs to the pair as seen from the lower index: flip when renumbering swaps.
      Vec3 h = history_[k];
      if (a > b) std::swap(a, b), h = -h;
      kept.push_back({a, b, h});
    }
  std::sort(kept.begin(), kept.end(),
            [](const Entry& x, const Entry& y) { return x.i != y.i ? x.i < y.i : x.j < y.j; });
  fill(position, radius);
  history_.assign(partners_.size(), Vec3{});
  std::size_t e = 0;
  for (std::size_t i = 0; i < pebble_count() && e < kept.size(); ++i)
    for (std::uint32_t k = offsets_[i]; k < offsets_[i + 1] && e < kept.size(); ++k) {
      while (e < kept.size() && (kept[e].i < i || (kept[e].i == i && kept[e].j < partners_[k])))
        ++e;
      if (e < kept.size() && kept[e].i == i && kept[e].j == partners_[k]) history_[k] = kept[e++].h;
    }
}

void NeighborList::write_state(std::ostream& os) const {
  binary::write(os, skin_);
  binary::write(os, builds_);
  binary::write(os, offsets_);
  binary::write(os, partners_);
  binary::write(os, history_);
  binary::write(os, reference_);
}

void NeighborList::read_state(std::istream& is, std::size_t pebbles) {
  double skin = 0.0;
  std::int64_t builds = 0;
  std::vector<std::uint32_t> offsets, partners;
  std::vector<Vec3> history, reference;
  binary::read(is, skin);
  binary::read(is, builds);
  binary::read(is, offsets);
  binary::read(is, partners);
  binary::read(is, history);
  binary::read(is, reference);
  // Everything the force loop indexes with is checked here: a bad offset or partner would read
  // outside the pebble arrays.
  if (!(std::isfinite(skin) && skin >= 0.0))
    fail("checkpoint is corrupt: neighbour skin {} m is not a finite length >= 0", skin);
  if (builds < 0) fail("checkpoint is corrupt: {} neighbour-list builds", builds);
  if (offsets.empty()) {
    if (!partners.empty() || !history.empty() || !reference.empty())
      fail("checkpoint is corrupt: a neighbour list without offsets has {} partners",
           partners.size());
  } else {
    // A list built before pebbles were added (a state written between DemSystem::add and the
    // next step, which rebuilds it) covers the first pebbles only.
    const std::size_t listed = offsets.size() - 1;
    if (listed > pebbles)
      fail("checkpoint is corrupt: neighbour offsets for {} pebbles, the state has {}", listed,
           pebbles);
    if (reference.size() != listed)
      fail("checkpoint is corrupt: {} neighbour reference positions for {} pebbles",
           reference.size(), listed);
    if (offsets.front() != 0 || offsets.back() != partners.size())
      fail("checkpoint is corrupt: neighbour offsets run from {} to {}, the partners from 0 to {}",
           offsets.front(), offsets.back(), partners.size());
    for (std::size_t i = 0; i < listed; ++i)  // monotone (hence all within the partners)
      if (offsets[i + 1] < offsets[i])
        fail("checkpoint is corrupt: neighbour offsets decrease at pebble {} ({} then {})", i,
             offsets[i], offsets[i + 1]);
    for (std::size_t i = 0; i < listed; ++i) {
      std::uint32_t previous = static_cast<std::uint32_t>(i);
      for (std::uint32_t k = offsets[i]; k < offsets[i + 1]; ++k) {
        // Half list: partners of i are j > i, ascending, and listed pebbles.
        if (partners[k] >= listed || partners[k] <= previous)
          fail("checkpoint is corrupt: neighbour partner {} of pebble {} (of {} listed pebbles)",
               partners[k], i, listed);
        previous = partners[k];
      }
    }
  }
  if (history.size() != partners.size())
    fail("checkpoint is corrupt: {} contact histories for {} neighbour pairs", history.size(),
         partners.size());
  for (const auto* v : {&history, &reference})
    for (const Vec3& h : *v)
      if (!(std::isfinite(h.x) && std::isfinite(h.y) && std::isfinite(h.z)))
        fail("checkpoint is corrupt: a neighbour-list vector is not finite");
  skin_ = skin;
  builds_ = builds;
  offsets_ = std::move(offsets);
  partners_ = std::move(partners);
  history_ = std::move(history);
  reference_ = std::move(reference);
  find_extents();
}

std::size_t NeighborList::memory_bytes() const {
  return (cell_start_.capacity() + cell_items_.capacity() + cell_.capacity() + offsets_.capacity() +
          partners_.capacity()) *
             sizeof(std::uint32_t) +
         (history_.capacity() + reference_.capacity()) * sizeof(Vec3);
}

}  // namespace pebsim::dem
