// The vector pair, wall and kick kernels, one source for every target (Google Highway):
// foreach_target compiles this file once per target into its own namespace, and the tables at the
// end pick one at run time. The arithmetic repeats the reference contact (dem/contact.hpp)
// operation for operation; the file is compiled with -ffp-contract=off, so no target fuses a
// multiply-add. Not compiled: SSSE3 (SSE4 covers the CPUs), AVX3_DL (the same double code as
// AVX-512), and SVE (its sizeless vectors cannot be members of the 3-vector struct this kernel is
// written in).
#ifndef HWY_DISABLED_TARGETS
#define HWY_DISABLED_TARGETS \
  (HWY_SSSE3 | HWY_AVX3_DL | HWY_SVE | HWY_SVE2 | HWY_SVE_256 | HWY_SVE2_128)
#endif
#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "dem/pair_kernel.cpp"
#include <hwy/foreach_target.h>  // IWYU pragma: keep
// clang-format off: foreach_target.h must come first
#include <hwy/highway.h>

#include "dem/pair_kernel-inl.h"
// clang-format on

#include <algorithm>
#include <array>
#include <cstring>
#include <iterator>

#include "core/error.hpp"
#include "dem/pair_kernel.hpp"

HWY_BEFORE_NAMESPACE();
namespace pebsim::dem {
namespace HWY_NAMESPACE {
namespace hn = hwy::HWY_NAMESPACE;

// The prefetches of pass 1 over the listed pairs [first, last), as PairInput describes.
class BlockPrefetch {
 public:
  BlockPrefetch(const PairInput& in, std::uint32_t first, std::uint32_t last)
      : in_(in),
        pf_{reinterpret_cast<const char*>(in.position + in.prefetch_first),
            reinterpret_cast<const char*>(in.velocity + in.prefetch_first),
            reinterpret_cast<const char*>(in.angular_velocity + in.prefetch_first),
            reinterpret_cast<const char*>(in.force + in.prefetch_first),
            reinterpret_cast<const char*>(in.torque + in.prefetch_first)},
        len_((in.prefetch_last - in.prefetch_first) * sizeof(Vec3)),
        // Forces and torques only of this thread's pebbles: the next thread writes its own.
        len_own_((std::max(in.prefetch_first, std::min(in.prefetch_last, in.prefetch_own_last)) -
                  in.prefetch_first) *
                 sizeof(Vec3)),
        span_(last - first),
        ahead_end_(in.pairs > span_ + 8 ? static_cast<std::uint32_t>(in.pairs - 8) : 0),
        next_(first) {}

  /// One line of each prefetched array per eight pairs, for the pairs before `k`; and the next
  /// block's partners and histories (as far ahead as this block is long): the hardware
  /// prefetchers fall behind on them.
  void up_to(std::uint32_t k) {
    for (; next_ < k; next_ += 8) {
      if (at_ < len_) {
        for (int a = 0; a < 3; ++a) __builtin_prefetch(pf_[a] + at_);
        if (at_ < len_own_)
          for (int a = 3; a < 5; ++a) __builtin_prefetch(pf_[a] + at_);
        at_ += 64;
      }
      if (next_ + span_ < ahead_end_) {
        const char* h = reinterpret_cast<const char*>(in_.history + next_ + span_);
        __builtin_prefetch(in_.partner + next_ + span_);
        __builtin_prefetch(h, 1);
        __builtin_prefetch(h + 64, 1);
        __builtin_prefetch(h + 128, 1);
      }
    }
  }
  /// The pebble lines the loop did not reach.
  void rest() {
    for (; at_ < len_; at_ += 64)
      for (int a = 0; a < (at_ < len_own_ ? 5 : 3); ++a) __builtin_prefetch(pf_[a] + at_);
  }

 private:
  const PairInput& in_;
  const char* pf_[5];
  std::size_t len_, len_own_, at_ = 0;
  std::uint32_t span_, ahead_end_, next_;
};

// Lane e of the c-th vector of a lane group's interleaved x y z belongs to lane (c N + e) / 3 of
// the group: lookup c spreads a vector of per-pebble numbers over the c-th vector of their Vec3s.
// The indices are a constant table (the compiled targets have N = kMaxLanes lanes), so the kick
// of each block of pebbles builds nothing.
constexpr auto spread_lanes = [] {
  std::array<std::array<std::int64_t, kMaxLanes>, 3> table{};
  for (std::size_t c = 0; c < 3; ++c)
    for (std::size_t e = 0; e < kMaxLanes; ++e)
      table[c][e] = static_cast<std::int64_t>((c * kMaxLanes + e) / 3);
  return table;
}();

struct Spread {
  Spread()
      : at{hn::SetTableIndices(D(), spread_lanes[0].data()),
           hn::SetTableIndices(D(), spread_lanes[1].data()),
           hn::SetTableIndices(D(), spread_lanes[2].data())} {
    HWY_DASSERT(hn::Lanes(D()) == kMaxLanes);
  }
  V operator()(V per_pebble, std::size_t c) const {
    return hn::TableLookupLanes(per_pebble, at[c]);
  }
  Index at[3];
};

// Pass 1, over the listed pairs [first, last): which touch. Their indices and separations are
// packed into `out`; the others lose their history. Prefetches as PairInput describes.
template <bool Uniform>
void TouchingPairs(const PairInput& in, std::uint32_t first, std::uint32_t last, PairBlock& out) {
  const D d;
  const DI di;
  const std::size_t lanes = hn::Lanes(d);
  const Spread spread;
  std::uint32_t touching = 0;
  BlockPrefetch prefetch(in, first, last);
  const V ru = hn::Set(d, in.uniform_radius);
  // Lane numbers, built once: Iota inside the loop is eight scalar stores read back as one
  // vector (a failed store-to-load forwarding on every iteration).
  const VI lane_number = hn::Iota(di, 0);
  for (std::uint32_t k = first; k < last; k += static_cast<std::uint32_t>(lanes)) {
    prefetch.up_to(k + static_cast<std::uint32_t>(lanes));
    const std::size_t count = std::min<std::size_t>(last - k, lanes);
    const std::uint32_t* owners = out.list_owner + (k - first);
    // Tail lanes read the first owner against itself; they are masked out below.
    const VI i = LoadIndices(owners, count, owners[0]);
    const VI j = LoadIndices(in.partner + k, count, owners[0]);
    const M valid = hn::FirstN(d, count);
    const OwnerRun run = MakeOwnerRun(owners[0], owners[count - 1], i);
    // Per-lane loads need every lane's index: a tail's padded ones (PaddedIndices).
    V3 xi, xj;
    if (count == lanes) {
      xi = OwnerVec3(in.position, in.pebbles, run, Times3(i), owners);
      xj = GatherVec3(in.position, Times3(j), in.partner + k);
    } else {
      const PaddedIndices<std::uint32_t> ti(owners, count), tj(in.partner + k, count);
      xi = OwnerVec3(in.position, in.pebbles, run, Times3(i), ti.at);
      xj = GatherVec3(in.position, Times3(j), tj.at);
    }
    const V ri = Uniform ? ru : hn::GatherIndex(d, in.radius, i);
    const V rj = Uniform ? ru : hn::GatherIndex(d, in.radius, j);
    const V3 sep = Sub3(xi, xj);
    const V dist2 = Dot(sep, sep);
    const V rsum = hn::Add(ri, rj);
    const M touch = hn::And(valid, hn::Lt(dist2, hn::Mul(rsum, rsum)));
    // Compressed in registers by one permutation (compact_lanes) and stored whole: a compressing
    // store to memory (CompressStore on AVX-512) is microcoded and slow on AMD Zen 4, and GCC
    // copies the table of Highway's 64-bit Compress onto the stack at every call.
    if (!hn::AllFalse(d, touch)) {  // a loose bed's vectors mostly touch nowhere
      const Packer pack(touch);
      const std::uint32_t t = touching;
      hn::StoreU(pack(hn::Add(lane_number, hn::Set(di, std::int64_t{k}))), di, out.pair + t);
      hn::StoreU(pack(i), di, out.owner + t);
      hn::StoreU(pack(j), di, out.partner + t);
      hn::StoreU(pack(sep.x), d, out.dx + t);
      hn::StoreU(pack(sep.y), d, out.dy + t);
      hn::StoreU(pack(sep.z), d, out.dz + t);
      hn::StoreU(pack(dist2), d, out.dist2 + t);
      touching += pack.count;
    }
    ClearLost(in.history + k, hn::AndNot(touch, valid), count, spread.at);
  }
  out.touching = touching;
  prefetch.rest();
}

// N 3-vectors into pairs t .. t + N - 1 of a block's array (whole vectors: the tail lanes land in
// the slack).
HWY_INLINE void StoreVectors(const V3& v, PairBlock::Vectors& out, std::uint32_t t) {
  const D d;
  hn::StoreU(v.x, d, out.x + t);
  hn::StoreU(v.y, d, out.y + t);
  hn::StoreU(v.z, d, out.z + t);
}

// Pass 2, over the touching pairs: the contact law. Uniform: every pebble has the same radius and
// mass, so R* and m* are the constants of `in` (computed by the same formula, hence the same
// numbers) and need neither gathers nor a division.
template <bool Uniform>
void TouchingLaw(const PairInput& in, PairBlock& out) {
  const D d;
  const DI di;
  const std::size_t lanes = hn::Lanes(d);
  const Law law(*in.law, in.dt);
  const V one = hn::Set(d, 1.0), half = hn::Set(d, 0.5), ru = hn::Set(d, in.uniform_radius);
  const std::uint32_t touching = out.touching;
  for (std::uint32_t t = 0; t < touching; t += static_cast<std::uint32_t>(lanes)) {
    const std::size_t count = std::min<std::size_t>(touching - t, lanes);
    const M valid = hn::FirstN(d, count);
    const auto valid_i = hn::RebindMask(di, valid);
    // Tail lanes repeat the first pair (its results land in the slack).
    const VI k = hn::IfThenElse(valid_i, hn::LoadU(di, out.pair + t), hn::Set(di, out.pair[t]));
    const VI i = hn::IfThenElse(valid_i, hn::LoadU(di, out.owner + t), hn::Set(di, out.owner[t]));
    const VI j =
        hn::IfThenElse(valid_i, hn::LoadU(di, out.partner + t), hn::Set(di, out.partner[t]));
    const VI i3 = Times3(i), j3 = Times3(j);
    const V3 sep{hn::LoadU(d, out.dx + t), hn::LoadU(d, out.dy + t), hn::LoadU(d, out.dz + t)};
    const V dist2 = hn::LoadU(d, out.dist2 + t);
    const V ri = Uniform ? ru : hn::GatherIndex(d, in.radius, i);
    const V rj = Uniform ? ru : hn::GatherIndex(d, in.radius, j);
    const V rsum = hn::Add(ri, rj);

    const V dist = hn::Sqrt(dist2);
    const V3 nrm = Scale(sep, hn::Div(one, dist));  // from j to i
    const V overlap = hn::Sub(rsum, dist);
    const V ai = hn::Sub(ri, hn::Mul(half, overlap)), aj = hn::Sub(rj, hn::Mul(half, overlap));
    const OwnerRun run = MakeOwnerRun(out.owner[t], out.owner[t + count - 1], i);
    // Per-lane loads need every lane's index: a tail's padded ones (PaddedIndices).
    const bool tail = count < lanes;
    const PaddedIndices<std::int64_t> ti(out.owner + t, tail ? count : 0),
        tj(out.partner + t, tail ? count : 0), tk(out.pair + t, tail ? count : 0);
    const std::int64_t* own = tail ? ti.at : out.owner + t;
    const std::int64_t* par = tail ? tj.at : out.partner + t;
    const V3 vi = OwnerVec3(in.velocity, in.pebbles, run, i3, own);
    const V3 vj = GatherVec3(in.velocity, j3, par);
    const V3 wi = OwnerVec3(in.angular_velocity, in.pebbles, run, i3, own);
    const V3 wj = GatherVec3(in.angular_velocity, j3, par);
    const V3 vrel = Sub3(Sub3(vi, vj), Cross(Add3(Scale(wi, ai), Scale(wj, aj)), nrm));
    const V vn = Dot(vrel, nrm);
    const V3 vt = Sub3(vrel, Scale(nrm, vn));

    V3 h = GatherVec3(in.history, Times3(k), tail ? tk.at : out.pair + t);
    // R* = ri rj / (ri + rj), m* = mi mj / (mi + mj), with one division.
    V reff, meff;
    if constexpr (Uniform) {
      reff = hn::Set(d, in.uniform_effective_radius);
      meff = hn::Set(d, in.uniform_effective_mass);
    } else {
      const V mi = hn::GatherIndex(d, in.mass, i);
      const V mj = hn::GatherIndex(d, in.mass, j);
      const V msum = hn::Add(mi, mj);
      const V inv = hn::Div(one, hn::Mul(rsum, msum));
      reff = hn::Mul(hn::Mul(hn::Mul(ri, rj), msum), inv);
      meff = hn::Mul(hn::Mul(hn::Mul(mi, mj), rsum), inv);
    }
    V3 ft;
    const V fn = law.Apply(valid, nrm, overlap, vn, vt, reff, meff, h, ft);

    const V3 fpair = Add3(Scale(nrm, fn), ft);
    const V3 tq = Cross(nrm, ft);
    StoreVectors(h, out.history, t);
    StoreVectors(fpair, out.force, t);
    StoreVectors(Scale(tq, ai), out.torque_i, t);
    if constexpr (!Uniform)  // alike pebbles have a_i = a_j: torque_i serves both
      StoreVectors(Scale(tq, aj), out.torque_j, t);
  }
}

template <bool Uniform>
void Walls(const WallInput& in, WallBlock& out) {
  const D d;
  const DI di;
  const DI32 d32;
  const std::size_t lanes = hn::Lanes(d);
  const Law law(*in.law, in.dt);
  const std::size_t size = out.size();
  out.size_results();
  for (std::size_t q = 0; q < size; q += lanes) {
    const std::size_t count = std::min(size - q, lanes);
    const M valid = hn::FirstN(d, count);
    const VI i = LoadIndices(out.pebble.data() + q, count, out.pebble[q]);
    const VI i3 = Times3(i);
    const VI slot = hn::PromoteTo(di, LoadFirst(d32, out.slot.data() + q, count, -1));
    const auto has_slot_i = hn::Not(hn::Lt(slot, hn::Zero(di)));
    const M has_slot = hn::RebindMask(d, has_slot_i);
    const V overlap = LoadFirst(d, out.overlap.data() + q, count, 1.0);
    const V3 nrm{LoadFirst(d, out.nx.data() + q, count, 1.0),
                 LoadFirst(d, out.ny.data() + q, count, 0.0),
                 LoadFirst(d, out.nz.data() + q, count, 0.0)};
    // Same law as the pairs, with R* = R_i, m* = m_i.
    const V ri = Uniform ? hn::Set(d, in.uniform_radius) : hn::GatherIndex(d, in.radius, i);
    const V mi = Uniform ? hn::Set(d, in.uniform_mass) : hn::GatherIndex(d, in.mass, i);
    const V ai = hn::Sub(ri, overlap);
    // Per-lane loads, never a hardware gather (slow on AMD: microcoded on Zen 2): the pebbles
    // where they lie (a tail's padded), the history slots of the lanes (-1, none: slot 0, its
    // spring zeroed below).
    const PaddedIndices<std::uint32_t> tail(out.pebble.data() + q, count < lanes ? count : 0);
    std::int32_t slot_index[kMaxLanes];
    for (std::size_t l = 0; l < lanes; ++l)
      slot_index[l] = l < count ? std::max(out.slot[q + l], std::int32_t{0}) : 0;
    const std::uint32_t* pebbles = count == lanes ? out.pebble.data() + q : tail.at;
    const V3 vi = GatherVec3(in.velocity, i3, pebbles);
    const V3 wi = GatherVec3(in.angular_velocity, i3, pebbles);
    const V3 vrel = Sub3(vi, Cross(Scale(wi, ai), nrm));
    const V vn = Dot(vrel, nrm);
    const V3 vt = Sub3(vrel, Scale(nrm, vn));
    // A contact without a slot starts its spring afresh.
    const V3 slots =
        GatherVec3(in.history, Times3(hn::IfThenElseZero(has_slot_i, slot)), slot_index);
    V3 h{hn::IfThenElseZero(has_slot, slots.x), hn::IfThenElseZero(has_slot, slots.y),
         hn::IfThenElseZero(has_slot, slots.z)};
    V3 ft;
    const V fn = law.Apply(valid, nrm, overlap, vn, vt, ri, mi, h, ft);
    const V3 force = Add3(Scale(nrm, fn), ft);
    const V3 torque = Scale(Cross(nrm, ft), ai);
    StoreFirst(force.x, out.fx.data() + q, count);
    StoreFirst(force.y, out.fy.data() + q, count);
    StoreFirst(force.z, out.fz.data() + q, count);
    StoreFirst(torque.x, out.tx.data() + q, count);
    StoreFirst(torque.y, out.ty.data() + q, count);
    StoreFirst(torque.z, out.tz.data() + q, count);
    StoreFirst(h.x, out.hx.data() + q, count);
    StoreFirst(h.y, out.hy.data() + q, count);
    StoreFirst(h.z, out.hz.data() + q, count);
  }
}

void PairBlockKernel(const PairInput& in, std::size_t first_pebble, std::size_t last_pebble,
                     PairBlock& out) {
  const std::uint32_t first = in.offsets[first_pebble], last = in.offsets[last_pebble];
  out.target = in.target;
  FillOwners(in.offsets, first_pebble, last_pebble, out);
  if (in.uniform) {
    TouchingPairs<true>(in, first, last, out);
    TouchingLaw<true>(in, out);
  } else {
    TouchingPairs<false>(in, first, last, out);
    TouchingLaw<false>(in, out);
  }
}

void WallBlockKernel(const WallInput& in, WallBlock& out) {
  if (in.uniform)
    Walls<true>(in, out);
  else
    Walls<false>(in, out);
}

void AccumulateKernel(const PairBlock& pairs, bool uniform, Vec3* f, Vec3* t, Vec3* history) {
  // The additions of the scalar loop, in its order (list order).
  const PairBlock::Vectors& torque_j = uniform ? pairs.torque_i : pairs.torque_j;
  for (std::uint32_t q = 0; q < pairs.touching; ++q) {
    const auto i = static_cast<std::size_t>(pairs.owner[q]);
    const auto j = static_cast<std::size_t>(pairs.partner[q]);
    const Vec3 force = pairs.force.at(q);
    history[pairs.pair[q]] = pairs.history.at(q);
    f[i] += force;
    t[i] -= pairs.torque_i.at(q);
    f[j] -= force;
    t[j] -= torque_j.at(q);
  }
}

// One group of N pebbles (N lanes) at a time, their Vec3 arrays read as flat doubles: three
// vectors of interleaved x y z, updated component by component (the same operations as the
// reference kick, per component), with the per-pebble numbers spread over the components. No
// array is de-interleaved. The largest speed is bounded per axis: vmax2 = (max vx^2 + max vy^2) +
// max vz^2, at least every pebble's v^2 (rounding is monotone); the displacement bound it feeds
// only decides when the displacements are checked (docs/dem.md, "Neighbour list").
template <int HalfKicks, bool Drift, bool Drag, bool Alike>
KickResult KickLoop(const KickInput& in, std::size_t first, std::size_t last) {
  const D d;
  const std::size_t lanes = hn::Lanes(d);
  const Spread spread;
  const double half = 0.5 * in.dt;
  const V dt = hn::Set(d, in.dt), vhalf = hn::Set(d, half);
  const V cv_alike = hn::Set(d, half * in.inv_mass[0]);
  const V cw_alike = hn::Set(d, half * in.inv_inertia[0]);
  // Gravity per flat lane: lane e of the c-th vector is axis (c N + e) % 3.
  V g[3], weight_alike[3], v2max[3];
  for (std::size_t c = 0; c < 3; ++c) {
    HWY_ALIGN double axis[kMaxLanes];
    for (std::size_t e = 0; e < lanes; ++e) {
      const std::size_t a = (c * lanes + e) % 3;
      axis[e] = a == 0 ? in.gravity.x : a == 1 ? in.gravity.y : in.gravity.z;
    }
    g[c] = hn::Load(d, axis);
    weight_alike[c] = hn::Mul(g[c], hn::Set(d, in.mass[0]));
    v2max[c] = hn::Zero(d);
  }
  auto nan = hn::FirstN(d, 0);
  // The arrays as doubles, in locals: the compiler cannot tell that the stores leave `in` alone.
  auto flat = [](auto* p) { return p ? &p->x : nullptr; };
  double *const x = flat(in.position), *const vel = flat(in.velocity);
  double *const omega = flat(in.angular_velocity), *const force = flat(in.force);
  double* const torque = flat(in.torque);
  const double *const external = flat(in.external_force), *const push = flat(in.drag_push);
  const double *const shrink_of = in.drag_shrink, *const mass = in.mass;
  const double *const inv_mass = in.inv_mass, *const inv_inertia = in.inv_inertia;
  std::size_t i = first;
  for (; i + lanes <= last; i += lanes) {
    const V shrink = Drag ? hn::LoadU(d, shrink_of + i) : hn::Zero(d);
    const V cv_each = Alike ? cv_alike : hn::Mul(vhalf, hn::LoadU(d, inv_mass + i));
    const V cw_each = Alike ? cw_alike : hn::Mul(vhalf, hn::LoadU(d, inv_inertia + i));
    const V m_each = Alike ? hn::Zero(d) : hn::LoadU(d, mass + i);
    for (std::size_t c = 0; c < 3; ++c) {
      const std::size_t at = 3 * i + c * lanes;
      const V cv = Alike ? cv_alike : spread(cv_each, c);
      const V cw = Alike ? cw_alike : spread(cw_each, c);
      const V f = hn::LoadU(d, force + at), t = hn::LoadU(d, torque + at);
      V v = hn::LoadU(d, vel + at), w = hn::LoadU(d, omega + at);
      if constexpr (Drag) {  // v = (v + (f + K U) cv) s
        const V fu = hn::Add(f, hn::LoadU(d, push + at));
        const V s = spread(shrink, c);
        for (int k = 0; k < HalfKicks; ++k) {
          v = hn::Mul(hn::Add(v, hn::Mul(fu, cv)), s);
          w = hn::Add(w, hn::Mul(t, cw));
        }
      } else {
        for (int k = 0; k < HalfKicks; ++k) {
          v = hn::Add(v, hn::Mul(f, cv));
          w = hn::Add(w, hn::Mul(t, cw));
        }
      }
      hn::StoreU(v, d, vel + at);
      hn::StoreU(w, d, omega + at);
      if constexpr (Drift) {
        hn::StoreU(hn::Add(hn::LoadU(d, x + at), hn::Mul(v, dt)), d, x + at);
        const V v2 = hn::Mul(v, v);
        v2max[c] = hn::Max(v2max[c], v2);
        nan = hn::Or(nan, hn::IsNaN(v2));
        V weight = Alike ? weight_alike[c] : hn::Mul(g[c], spread(m_each, c));
        if (external) weight = hn::Add(weight, hn::LoadU(d, external + at));
        hn::StoreU(weight, d, force + at);
        hn::StoreU(hn::Zero(d), d, torque + at);
      }
    }
  }
  double axis_max[3] = {0.0, 0.0, 0.0};
  if constexpr (Drift) {
    HWY_ALIGN double lane[3 * kMaxLanes];
    for (std::size_t c = 0; c < 3; ++c) hn::Store(v2max[c], d, lane + c * lanes);
    for (std::size_t e = 0; e < 3 * lanes; ++e)
      axis_max[e % 3] = std::max(axis_max[e % 3], lane[e]);
  }
  return {i, (axis_max[0] + axis_max[1]) + axis_max[2], !hn::AllFalse(d, nan)};
}

template <int HalfKicks, bool Drift>
KickResult KickFor(const KickInput& in, std::size_t first, std::size_t last) {
  const bool drag = in.drag_shrink != nullptr;
  if (drag && in.alike) return KickLoop<HalfKicks, Drift, true, true>(in, first, last);
  if (drag) return KickLoop<HalfKicks, Drift, true, false>(in, first, last);
  if (in.alike) return KickLoop<HalfKicks, Drift, false, true>(in, first, last);
  return KickLoop<HalfKicks, Drift, false, false>(in, first, last);
}

KickResult KickKernel(const KickInput& in, int half_kicks, bool drift, std::size_t first,
                      std::size_t last) {
  if (half_kicks == 2 && drift) return KickFor<2, true>(in, first, last);
  if (half_kicks == 1 && drift) return KickFor<1, true>(in, first, last);
  if (half_kicks == 1) return KickFor<1, false>(in, first, last);
  return KickFor<2, false>(in, first, last);
}

std::int64_t CompiledTarget() {
  return HWY_TARGET;
}

}  // namespace HWY_NAMESPACE
}  // namespace pebsim::dem
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
namespace pebsim::dem {

HWY_EXPORT(PairBlockKernel);
HWY_EXPORT(WallBlockKernel);
HWY_EXPORT(AccumulateKernel);
HWY_EXPORT(KickKernel);
HWY_EXPORT(CompiledTarget);

namespace {

using PairFn = decltype(&HWY_STATIC_DISPATCH(PairBlockKernel));
using WallFn = decltype(&HWY_STATIC_DISPATCH(WallBlockKernel));
using AccumulateFn = decltype(&HWY_STATIC_DISPATCH(AccumulateKernel));
using KickFn = decltype(&HWY_STATIC_DISPATCH(KickKernel));

struct Kernels {
  SimdTarget target;
  std::int64_t hwy_target;
  PairFn pair;
  WallFn wall;
  AccumulateFn accumulate;
  KickFn kick;
};

// Best first, as they stand in SimdTarget.
constexpr SimdTarget vector_order[] = {SimdTarget::avx512, SimdTarget::avx2, SimdTarget::sse4,
                                       SimdTarget::neon, SimdTarget::emu128};

SimdTarget from_hwy(std::int64_t t) {
#if HWY_ARCH_X86
  if (t == HWY_AVX3) return SimdTarget::avx512;
  if (t == HWY_AVX2) return SimdTarget::avx2;
  if (t == HWY_SSE4) return SimdTarget::sse4;
#endif
#if HWY_ARCH_ARM
  if (t == HWY_NEON) return SimdTarget::neon;
#endif
  if (t == HWY_EMU128) return SimdTarget::emu128;
  return SimdTarget::scalar;  // a target without a name here
}

// Every compiled target the CPU runs, found by asking each entry of the dispatch tables which
// target it was compiled for (entry 0 of a multi-target table is Highway's initialiser).
const std::vector<Kernels>& kernels() {
  static const std::vector<Kernels> table = [] {
    std::vector<Kernels> found;
    const std::size_t size = std::size(HWY_DISPATCH_TABLE(CompiledTarget));
    const std::int64_t supported = hwy::SupportedTargets();
    for (std::size_t e = size > 1 ? 1 : 0; e < size; ++e) {
      if (HWY_DISPATCH_TABLE(CompiledTarget)[e] == nullptr) continue;
      const std::int64_t t = HWY_DISPATCH_TABLE(CompiledTarget)[e]();
      const SimdTarget s = from_hwy(t);
      if (s == SimdTarget::scalar || (supported & t) == 0) continue;
      if (std::any_of(found.begin(), found.end(), [&](const Kernels& k) { return k.target == s; }))
        continue;
      found.push_back({s, t, HWY_DISPATCH_TABLE(PairBlockKernel)[e],
                       HWY_DISPATCH_TABLE(WallBlockKernel)[e],
                       HWY_DISPATCH_TABLE(AccumulateKernel)[e], HWY_DISPATCH_TABLE(KickKernel)[e]});
    }
    std::vector<Kernels> ordered;
    for (SimdTarget s : vector_order)
      for (const Kernels& k : found)
        if (k.target == s) ordered.push_back(k);
    return ordered;
  }();
  return table;
}

const Kernels& kernels_for(SimdTarget target) {
  // Called per block of pairs with a resolved target: found without resolving it again.
  for (const Kernels& k : kernels())
    if (k.target == target) return k;
  const SimdTarget t = resolve_simd_target(target);
  for (const Kernels& k : kernels())
    if (k.target == t) return k;
  fail("no vector kernel for SIMD target '{}'", simd_target_name(t));
}

}  // namespace

const std::vector<SimdTarget>& supported_vector_targets() {
  static const std::vector<SimdTarget> targets = [] {
    std::vector<SimdTarget> t;
    for (const Kernels& k : kernels()) t.push_back(k.target);
    return t;
  }();
  return targets;
}

void evaluate_pair_block(const PairInput& in, std::size_t first_pebble, std::size_t last_pebble,
                         PairBlock& out) {
  kernels_for(in.target).pair(in, first_pebble, last_pebble, out);
}

void evaluate_wall_block(const WallInput& in, WallBlock& out) {
  kernels_for(in.target).wall(in, out);
}

void accumulate_pairs(const PairBlock& pairs, bool uniform, Vec3* f, Vec3* t, Vec3* history) {
  kernels_for(pairs.target).accumulate(pairs, uniform, f, t, history);
}

KickResult kick_vectors(const KickInput& in, int half_kicks, bool drift, std::size_t first,
                        std::size_t last) {
  return kernels_for(in.target).kick(in, half_kicks, drift, first, last);
}

}  // namespace pebsim::dem
#endif  // HWY_ONCE
