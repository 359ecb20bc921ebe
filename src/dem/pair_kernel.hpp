#pragma once
/// The pebble-pebble and pebble-wall contact law evaluated several contacts at a time, for the
/// dense-bed hot loop of DemSystem (docs/dem.md, "The pair loop: scalar and vector kernels").
///
/// One source (pair_kernel.cpp), written with Google Highway and compiled for every vector
/// target of the toolchain (x86: SSE4, AVX2, AVX-512; ARM: NEON; plus Highway's portable
/// EMU128), dispatched at run time: `SimdTarget::automatic` takes the best one the CPU runs.
///
/// A block of consecutive neighbour-list pairs is evaluated in two vector passes: positions are
/// gathered per lane and the touching pairs packed; then velocities, angular velocities and
/// tangential histories are gathered and the law evaluated, and the per-pair results (force on
/// the lower-index pebble, the torque arms, the new history) written to a small block that the
/// caller adds to the pebbles in list order. Pairs that do not touch lose their history, as in
/// the scalar loop.
///
/// The arithmetic is the reference contact's (dem/contact.hpp), operation for operation and
/// without fused multiply-adds (the file is compiled with -ffp-contract=off), so every target
/// gives the scalar loop's numbers bit for bit; tests/dem/pair_kernel_test.cpp checks each
/// target this CPU runs.
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "core/named_choices.hpp"
#include "core/vec3.hpp"
#include "dem/contact_law.hpp"

namespace pebsim::dem {

/// The instruction set the pair and wall loops run on (`[dem] simd`, `--simd`): `automatic` the
/// best vector target this CPU runs, `scalar` the scalar loop, or one vector target.
enum class SimdTarget { automatic, scalar, avx512, avx2, sse4, neon, emu128 };

/// The registry of the names ("auto", "scalar", "avx512", "avx2", "sse4", "neon", "emu128").
const NamedChoices<SimdTarget>& simd_targets();
/// The vector targets compiled into this binary that this CPU runs, best first.
const std::vector<SimdTarget>& supported_vector_targets();
/// Whether `target` runs here (automatic and scalar always do).
bool simd_target_runs(SimdTarget target);
/// The names that run here: auto, scalar, then supported_vector_targets().
std::vector<std::string> runnable_simd_target_names();
/// `automatic` -> the best supported vector target (scalar where there is none); another target
/// as it is. Throws pebsim::Error naming the targets this CPU runs when it does not run `target`.
SimdTarget resolve_simd_target(SimdTarget target);
/// A name the user understands: "avx512", "scalar"... (of a resolved target).
const std::string& simd_target_name(SimdTarget target);

/// The touching pairs of one block and their results, in list order, structure of arrays: the
/// indices, the separations and the results (3-vectors as x, y and z arrays).
struct PairBlock {
  static constexpr std::size_t capacity = 256;  ///< listed pairs per block (~42 KB of buffers)
  static constexpr std::size_t stride = capacity + 16;      // slack for whole-vector stores
  std::uint32_t touching = 0;                               ///< touching pairs in the block
  SimdTarget target = SimdTarget::automatic;                ///< the target that evaluated it
  alignas(64) std::uint32_t list_owner[stride];             ///< i of each listed pair of the block
  alignas(64) std::int64_t pair[stride];                    ///< list index k of each touching pair
  alignas(64) std::int64_t owner[stride], partner[stride];  ///< its i and j
  alignas(64) double dx[stride], dy[stride], dz[stride], dist2[stride];  ///< x_i - x_j
  /// A 3-vector per touching pair, structure of arrays (whole-vector stores, no interleaving).
  struct Vectors {
    alignas(64) double x[stride], y[stride], z[stride];
    Vec3 at(std::size_t q) const { return {x[q], y[q], z[q]}; }
  };
  Vectors history;   ///< updated tangential history
  Vectors force;     ///< force on i (on j: minus it)
  Vectors torque_i;  ///< a_i n x F_t (torque on i: minus it)
  /// a_j n x F_t (torque on j: minus it); not written for alike pebbles, where it equals torque_i.
  Vectors torque_j;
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
  /// The vector target that evaluates it (a resolved one that runs here, not scalar).
  SimdTarget target = SimdTarget::automatic;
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
  SimdTarget target = SimdTarget::automatic;  ///< as PairInput::target
};

/// What the vector kick reads and writes: DemSystem::kick_pebbles's half kicks, drift and reset
/// of the body forces, eight (or N) pebbles at a time, with its operations in its order.
struct KickInput {
  Vec3* position = nullptr;
  Vec3* velocity = nullptr;
  Vec3* angular_velocity = nullptr;
  Vec3* force = nullptr;
  Vec3* torque = nullptr;
  const Vec3* external_force = nullptr;  ///< added to the weight by the drift; null: none
  /// The drag (DemSystem::derive_drag): K U per pebble and 1 / (1 + dt/2 K/m); null: no drag.
  const Vec3* drag_push = nullptr;
  const double* drag_shrink = nullptr;
  const double* mass = nullptr;
  const double* inv_mass = nullptr;
  const double* inv_inertia = nullptr;
  bool alike = false;  ///< one mass and inertia for all pebbles: element 0 of the arrays
  Vec3 gravity;
  double dt = 0.0;
  SimdTarget target = SimdTarget::automatic;  ///< as PairInput::target
};

/// What kick_vectors did: pebbles [first, end) kicked (whole vectors; the caller kicks the rest),
/// a bound on their largest v^2 after the drift ((max vx^2 + max vy^2) + max vz^2), and whether a
/// v^2 was NaN.
struct KickResult {
  std::size_t end = 0;
  double vmax2 = 0.0;
  bool nan = false;
};

/// `half_kicks` (1 or 2) half kicks of pebbles [first, last), then with `drift` the drift, a
/// bound on the largest v^2 (KickResult) and the forces reset to the weight (plus the external
/// force) and the torques to zero, for whole vectors of pebbles from `first`: bit for bit
/// DemSystem::kick_pebbles.
KickResult kick_vectors(const KickInput& in, int half_kicks, bool drift, std::size_t first,
                        std::size_t last);

/// Evaluates the listed pairs of pebbles [first_pebble, last_pebble) (at most
/// PairBlock::capacity pairs) into `out` (accumulate_pairs then adds the results and stores the
/// histories), on the target `in.target` (`automatic`: the best one).
void evaluate_pair_block(const PairInput& in, std::size_t first_pebble, std::size_t last_pebble,
                         PairBlock& out);

/// Adds the results of a block's touching pairs to the forces f and torques t of both pebbles,
/// pair by pair in list order as the scalar loop does, and stores their updated histories.
/// `uniform` as in PairInput.
void accumulate_pairs(const PairBlock& pairs, bool uniform, Vec3* f, Vec3* t, Vec3* history);

/// Evaluates the wall contacts of `out` into its results (the law of ContactLaw::evaluate with
/// R* = R_i, m* = m_i; same numbers as DemSystem's scalar wall loop), on `in.target`.
void evaluate_wall_block(const WallInput& in, WallBlock& out);

}  // namespace pebsim::dem
