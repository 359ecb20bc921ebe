#pragma once
/// Verlet neighbour list built by cell binning, with per-pair tangential contact history.
///
/// Half list: pair (i, j) is stored once, under i < j, partners of i sorted by j. A pair enters the
/// list when the gap between the spheres is below `skin`; the list stays valid until some pebble
/// has moved more than skin / 2 since the build. Rebuilding carries the history of every surviving
/// pair over, so a contact's tangential spring is independent of when rebuilds happen.
#include <cstddef>
#include <cstdint>
#include <istream>
#include <ostream>
#include <vector>

#include "core/vec3.hpp"
#include "dem/threads.hpp"

namespace pebsim::dem {

class NeighborList {
 public:
  /// `box_min`/`box_max`: region binned into cells (positions outside are clamped to edge cells).
  NeighborList(double skin, Vec3 box_min, Vec3 box_max)
      : skin_(skin), box_min_(box_min), box_max_(box_max) {}

  double skin() const { return skin_; }
  /// Largest squared displacement of a pebble since the last build; infinite when never built
  /// for these pebbles or a position is NaN.
  double max_displacement2(const std::vector<Vec3>& position) const;
  /// The same over pebbles [first, last) only, on the calling thread (the list is built for
  /// these pebbles).
  double max_displacement2(const std::vector<Vec3>& position, std::size_t first,
                           std::size_t last) const;
  /// The squared displacement beyond which a rebuild is due.
  double rebuild_distance2() const { return 0.25 * skin_ * skin_; }
  /// Whether a largest squared displacement `d2` (max_displacement2) makes a rebuild due (NaN:
  /// yes); when not, sqrt(d2) bounds every displacement since the build.
  bool rebuild_due(double d2) const { return !(d2 <= rebuild_distance2()); }
  /// Rebuilds from the current positions, keeping the history of pairs that remain. Throws
  /// pebsim::Interrupted on a stop request (SIGINT/SIGTERM), leaving the list empty (never built).
  void build(const std::vector<Vec3>& position, const std::vector<double>& radius);
  /// Renumbers pebbles after ParticleSet::permute(order) and rebuilds, keeping history.
  void build_permuted(const std::vector<Vec3>& position, const std::vector<double>& radius,
                      const std::vector<std::size_t>& order);

  std::size_t pebble_count() const { return offsets_.empty() ? 0 : offsets_.size() - 1; }
  std::size_t pair_count() const { return partners_.size(); }
  std::int64_t builds() const { return builds_; }
  /// Largest j - i over the listed pairs (i < j).
  std::size_t max_partner_gap() const { return max_gap_; }
  /// The most partners listed under one pebble.
  std::size_t max_partner_count() const { return max_count_; }
  /// Partners of i are partners()[offsets()[i] .. offsets()[i+1]).
  const std::vector<std::uint32_t>& offsets() const { return offsets_; }
  const std::vector<std::uint32_t>& partners() const { return partners_; }
  /// The positions of the last build (empty: never built).
  const std::vector<Vec3>& reference() const { return reference_; }
  /// Tangential displacement history per pair, aligned with partners().
  std::vector<Vec3>& history() { return history_; }
  const std::vector<Vec3>& history() const { return history_; }
  /// Cell ordering of pebbles (for spatial sorting): pebble indices sorted by cell.
  std::vector<std::size_t> cell_order(const std::vector<Vec3>& position, double cell_size) const;

  /// Checkpoint: the list, its history and reference positions, bit for bit. read_state checks
  /// the list against `pebbles` (offsets monotone and within the partners, partners j > i and
  /// < pebbles, one history per pair, finite vectors) and fails "checkpoint is corrupt: ..."
  /// leaving the list unchanged.
  void write_state(std::ostream& os) const;
  void read_state(std::istream& is, std::size_t pebbles);

  /// Bytes held, for the memory report.
  std::size_t memory_bytes() const;

 private:
  void bin(const std::vector<Vec3>& position, double cell_size);
  void fill(const std::vector<Vec3>& position, const std::vector<double>& radius);
  /// max_gap_ and max_count_ of the list.
  void find_extents();
  int cell_of(const Vec3& p) const;

  double skin_;
  Vec3 box_min_, box_max_;
  // cells
  double cell_size_ = 0.0;
  int nx_ = 0, ny_ = 0, nz_ = 0;
  std::vector<std::uint32_t> cell_start_, cell_items_, cell_;  // cell_: of each pebble
  // list
  std::vector<std::uint32_t> offsets_, partners_;
  std::vector<Vec3> history_;
  std::vector<Vec3> reference_;
  std::int64_t builds_ = 0;
  std::size_t max_gap_ = 0, max_count_ = 0;
};

}  // namespace pebsim::dem
