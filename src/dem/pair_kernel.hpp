#pragma once
/// The pebble-pebble contact law evaluated eight pairs at a time (AVX-512), for the dense-bed hot
/// loop of DemSystem::compute_forces.
///
/// A block of consecutive neighbour-list pairs is evaluated in one vector pass: positions,
/// velocities, radii and masses are gathered per lane, the tangential histories (contiguous, in
/// list order) are loaded, rotated, advanced and stored back in place, and the per-pair results
/// (force on the lower-index pebble, the two torque arms) are written to a small
/// structure-of-arrays block that the caller adds to the pebbles in list order. Pairs that do not
/// touch get a zero result and lose their history, as in the scalar loop.
///
/// The arithmetic is the scalar loop's, operation for operation and without fused multiply-adds
/// (this file is compiled with -ffp-contract=off), so both paths give the same numbers; the test
/// DemKernel.VectorPairLoopMatchesScalar checks it.
#include <cstddef>
#include <cstdint>
#include <vector>

#include "core/vec3.hpp"
#include "dem/contact_law.hpp"

namespace pebsim::dem {

/// The touching pairs of one block and their results, in list order. Indices and separations are
/// structure of arrays; the results are padded 3-vectors [x y z 0], ready for the accumulation.
struct PairBlock {
  static constexpr std::size_t capacity = 256;  ///< listed pairs per block (~46 KB of buffers)
  static constexpr std::size_t stride = capacity + 8;        // slack for whole-vector stores
  std::uint32_t touching = 0;                                ///< touching pairs in the block
  alignas(64) std::uint32_t list_owner[stride];              ///< i of each listed pair of the block
  alignas(64) std::uint32_t pair[stride];                    ///< list index k of each touching pair
  alignas(64) std::uint32_t owner[stride], partner[stride];  ///< its i and j
  alignas(64) double dx[stride], dy[stride], dz[stride], dist2[stride];  ///< x_i - x_j
  alignas(64) double history[4 * stride];   ///< updated tangential history
  alignas(64) double force[4 * stride];     ///< force on i (on j: minus it)
  alignas(64) double torque_i[4 * stride];  ///< a_i n x F_t (torque on i: minus it)
  /// a_j n x F_t (torque on j: minus it); not written for alike pebbles, where it equals torque_i.
  alignas(64) double torque_j[4 * stride];
};

/// What the vector pass reads.
struct PairInput {
  const Vec3* position = nullptr;
  const Vec3* velocity = nullptr;
  const Vec3* angular_velocity = nullptr;
  const double* radius = nullptr;
  const double* mass = nullptr;
  std::size_t pebbles = 0;  ///< length of the pebble arrays
  /// The list: partners of i at [offsets[i], offsets[i+1]).
  const std::uint32_t* offsets = nullptr;
  const std::uint32_t* partner = nullptr;  ///< j of each pair
  std::size_t pairs = 0;                   ///< length of the list
  Vec3* history = nullptr;                 ///< tangential history per pair, updated in place
  const ContactLaw* law = nullptr;
  double dt = 0.0;
  /// Arrays (with position, velocity, angular_velocity) whose lines of pebbles
  /// [prefetch_first, prefetch_last) the pass prefetches, spread over its loop.
  const Vec3* force = nullptr;
  const Vec3* torque = nullptr;
  std::size_t prefetch_first = 0, prefetch_last = 0;
  std::size_t prefetch_own_last = 0;  ///< force and torque lines only below this pebble
  /// All pebbles alike (one radius, one mass): R* and m* of every pair are these constants.
  bool uniform = false;
  double uniform_radius = 0.0, uniform_effective_radius = 0.0, uniform_effective_mass = 0.0;
};

/// The pebble-wall contacts of one block of pebbles, structure of arrays, in pebble order.
struct WallBlock {
  std::vector<std::uint32_t> pebble;
  std::vector<std::int32_t> slot;  ///< index of its tangential history; -1: none (starts afresh)
  std::vector<double> overlap, nx, ny, nz;  ///< and the unit normal into the cavity
  std::vector<double> fx, fy, fz;           ///< force on the pebble
  std::vector<double> tx, ty, tz;           ///< a n x F_t (torque on the pebble: minus it)
  std::vector<double> hx, hy, hz;           ///< updated tangential history

  std::size_t size() const { return pebble.size(); }
  void clear() {
    for (auto* v : {&overlap, &nx, &ny, &nz}) v->clear();
    pebble.clear();
    slot.clear();
  }
  void add(std::uint32_t i, std::int32_t history_slot, double delta, const Vec3& normal) {
    pebble.push_back(i);
    slot.push_back(history_slot);
    overlap.push_back(delta);
    nx.push_back(normal.x);
    ny.push_back(normal.y);
    nz.push_back(normal.z);
  }
  void size_results() {
    for (auto* v : {&fx, &fy, &fz, &tx, &ty, &tz, &hx, &hy, &hz}) v->resize(size());
  }
};

/// What the wall pass reads.
struct WallInput {
  const Vec3* velocity = nullptr;
  const Vec3* angular_velocity = nullptr;
  const double* radius = nullptr;
  const double* mass = nullptr;
  const Vec3* history = nullptr;  ///< the wall-contact history slots
  const ContactLaw* law = nullptr;
  double dt = 0.0;
  bool uniform = false;  ///< all pebbles alike: these radius and mass
  double uniform_radius = 0.0, uniform_mass = 0.0;
};

/// True when this CPU (and its operating system) runs the AVX-512 kernel.
bool vector_pair_kernel_available();

/// Evaluates the listed pairs of pebbles [first_pebble, last_pebble) (at most
/// PairBlock::capacity pairs) into `out` (accumulate_pairs then adds the results and stores the
/// histories). Only call when vector_pair_kernel_available().
void evaluate_pair_block(const PairInput& in, std::size_t first_pebble, std::size_t last_pebble,
                         PairBlock& out);

/// Adds the results of a block's touching pairs to the forces f and torques t of both pebbles,
/// pair by pair in list order as the scalar loop does, and stores their updated histories.
/// Partners j >= own_end (another thread's pebbles) add to fb and tb instead. `uniform` as in
/// PairInput.
void accumulate_pairs(const PairBlock& pairs, bool uniform, Vec3* f, Vec3* t, std::size_t own_end,
                      Vec3* fb, Vec3* tb, Vec3* history);

/// Evaluates the wall contacts of `out` into its results (the law of ContactLaw::evaluate with
/// R* = R_i, m* = m_i; same numbers as DemSystem's scalar wall loop). Only call when
/// vector_pair_kernel_available().
void evaluate_wall_block(const WallInput& in, WallBlock& out);

}  // namespace pebsim::dem
