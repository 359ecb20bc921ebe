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

#include "core/vec3.hpp"
#include "dem/contact_law.hpp"

namespace pebsim::dem {

/// The touching pairs of one block and their results, structure of arrays, in list order.
struct PairBlock {
  static constexpr std::size_t capacity = 512;               ///< listed pairs per block
  static constexpr std::size_t stride = capacity + 8;        // slack for whole-vector stores
  std::uint32_t touching = 0;                                ///< touching pairs in the block
  alignas(64) std::uint32_t pair[stride];                    ///< list index k of each touching pair
  alignas(64) std::uint32_t owner[stride], partner[stride];  ///< its i and j
  alignas(64) double dx[stride], dy[stride], dz[stride], dist2[stride];  ///< x_i - x_j
  alignas(64) double hx[stride], hy[stride], hz[stride];     ///< updated tangential history
  alignas(64) double fx[stride], fy[stride], fz[stride];     ///< force on i (on j: minus it)
  alignas(64) double tix[stride], tiy[stride], tiz[stride];  ///< a_i n x F_t (torque on i: minus)
  alignas(64) double tjx[stride], tjy[stride], tjz[stride];  ///< a_j n x F_t (torque on j: minus)
};

/// What the vector pass reads.
struct PairInput {
  const Vec3* position = nullptr;
  const Vec3* velocity = nullptr;
  const Vec3* angular_velocity = nullptr;
  const double* radius = nullptr;
  const double* mass = nullptr;
  const std::uint32_t* owner = nullptr;    ///< i of each pair
  const std::uint32_t* partner = nullptr;  ///< j of each pair
  Vec3* history = nullptr;                 ///< tangential history per pair, updated in place
  const ContactLaw* law = nullptr;
  double dt = 0.0;
  /// All pebbles alike (one radius, one mass): R* and m* of every pair are these constants.
  bool uniform = false;
  double uniform_radius = 0.0, uniform_effective_radius = 0.0, uniform_effective_mass = 0.0;
};

/// True when this CPU (and its operating system) runs the AVX-512 kernel.
bool vector_pair_kernel_available();

/// Evaluates pairs [first, last) (last - first <= PairBlock::capacity) into `out`; the caller
/// stores out.h* into the history of out.pair[t] and adds the forces and torques.
/// Only call when vector_pair_kernel_available().
void evaluate_pair_block(const PairInput& in, std::uint32_t first, std::uint32_t last,
                         PairBlock& out);

}  // namespace pebsim::dem
