// The vector building blocks of the pair and wall kernels (pair_kernel.cpp), for every Highway
// target: 3-vectors of lanes and their arithmetic in the reference contact's order, loads of
// pebble data per lane, the packing of touching pairs, and the contact law on a vector of
// contacts. Included by pair_kernel.cpp once per target (foreach_target), hence the toggled guard
// instead of #pragma once.
#if defined(PEBSIM_DEM_PAIR_KERNEL_INL_H_) == defined(HWY_TARGET_TOGGLE)
#ifdef PEBSIM_DEM_PAIR_KERNEL_INL_H_
#undef PEBSIM_DEM_PAIR_KERNEL_INL_H_
#else
#define PEBSIM_DEM_PAIR_KERNEL_INL_H_
#endif

#include <hwy/highway.h>

#include <algorithm>
#include <array>
#include <cstdint>
#include <cstring>

#include "dem/pair_kernel.hpp"

HWY_BEFORE_NAMESPACE();
namespace pebsim::dem {
namespace HWY_NAMESPACE {
namespace hn = hwy::HWY_NAMESPACE;

using D = hn::ScalableTag<double>;
using DI = hn::RebindToSigned<D>;          // int64 lanes, one per double lane
using DI32 = hn::Rebind<std::int32_t, D>;  // int32 lanes, one per double lane
using V = hn::Vec<D>;
using VI = hn::Vec<DI>;
using M = hn::Mask<D>;
using Index = decltype(hn::IndicesFromVec(D(), hn::Zero(DI())));
constexpr std::size_t kMaxLanes = hn::MaxLanes(D());

struct V3 {
  V x, y, z;
};

HWY_INLINE V3 Sub3(const V3& a, const V3& b) {
  return {hn::Sub(a.x, b.x), hn::Sub(a.y, b.y), hn::Sub(a.z, b.z)};
}
HWY_INLINE V3 Add3(const V3& a, const V3& b) {
  return {hn::Add(a.x, b.x), hn::Add(a.y, b.y), hn::Add(a.z, b.z)};
}
HWY_INLINE V3 Scale(const V3& a, V s) {
  return {hn::Mul(a.x, s), hn::Mul(a.y, s), hn::Mul(a.z, s)};
}
// (a.x b.x + a.y b.y) + a.z b.z, in the order of dot() in core/vec3.hpp.
HWY_INLINE V Dot(const V3& a, const V3& b) {
  return hn::Add(hn::Add(hn::Mul(a.x, b.x), hn::Mul(a.y, b.y)), hn::Mul(a.z, b.z));
}
HWY_INLINE V3 Cross(const V3& a, const V3& b) {
  return {hn::Sub(hn::Mul(a.y, b.z), hn::Mul(a.z, b.y)),
          hn::Sub(hn::Mul(a.z, b.x), hn::Mul(a.x, b.z)),
          hn::Sub(hn::Mul(a.x, b.y), hn::Mul(a.y, b.x))};
}
HWY_INLINE V3 Select(M m, const V3& yes, const V3& no) {
  return {hn::IfThenElse(m, yes.x, no.x), hn::IfThenElse(m, yes.y, no.y),
          hn::IfThenElse(m, yes.z, no.z)};
}
HWY_INLINE V Negate(V a) {  // flips the sign bit, as unary minus does
  return hn::Xor(a, hn::SignBit(D()));
}
HWY_INLINE VI Times3(VI i) {
  return hn::Add(hn::ShiftLeft<1>(i), i);
}

// The first `count` elements at p as a vector, the others `pad`; never reads past p + count.
template <class DT, typename T>
HWY_INLINE hn::Vec<DT> LoadFirst(DT dt, const T* p, std::size_t count, T pad) {
  if (count == hn::Lanes(dt)) return hn::LoadU(dt, p);
  HWY_ALIGN T buf[hn::MaxLanes(DT())];
  std::fill(buf, buf + hn::MaxLanes(DT()), pad);
  std::memcpy(buf, p, count * sizeof(T));
  return hn::Load(dt, buf);
}
// The pebble indices of a list (uint32) as int64 lanes; lanes past `count` get `pad`.
HWY_INLINE VI LoadIndices(const std::uint32_t* p, std::size_t count, std::uint32_t pad) {
  static_assert(sizeof(std::int32_t) == sizeof(std::uint32_t));
  const DI32 d32;
  return hn::PromoteTo(DI(), LoadFirst(d32, reinterpret_cast<const std::int32_t*>(p), count,
                                       static_cast<std::int32_t>(pad)));
}
// Writes the first `count` lanes of v to p.
HWY_INLINE void StoreFirst(V v, double* p, std::size_t count) {
  const D d;
  if (count == hn::Lanes(d)) return hn::StoreU(v, d, p);
  HWY_ALIGN double buf[kMaxLanes];
  hn::Store(v, d, buf);
  std::memcpy(p, buf, count * sizeof(double));
}

// Gathers a Vec3 array at pebble indices `i3` (= 3 * index).
HWY_INLINE V3 GatherVec3(const Vec3* base, VI i3) {
  const D d;
  const double* p = &base->x;
  return {hn::GatherIndex(d, p, i3), hn::GatherIndex(d, p + 1, i3), hn::GatherIndex(d, p + 2, i3)};
}

#if HWY_TARGET != HWY_SCALAR
// Two doubles at base + 3 index[l] + shift for lanes l = s, s + 2, s + 4, ...: 128-bit block b of
// the result holds those of lane 2 b + s.
template <class DT, typename T>
HWY_INLINE hn::Vec<DT> LanePairs(DT d, const double* base, const T* index, std::size_t s,
                                 std::size_t shift) {
  auto at = [&](std::size_t l) { return base + 3 * static_cast<std::size_t>(index[l]) + shift; };
  constexpr std::size_t n = hn::MaxLanes(DT());
  if constexpr (n == 2) {
    return hn::LoadU(d, at(s));
  } else if constexpr (n == 4) {
    const hn::Half<DT> dh;
    return hn::Combine(d, hn::LoadU(dh, at(2 + s)), hn::LoadU(dh, at(s)));
  } else {  // eight lanes
    const hn::Half<DT> dh;
    const hn::Half<decltype(dh)> dq;
    return hn::Combine(d, hn::Combine(dh, hn::LoadU(dq, at(6 + s)), hn::LoadU(dq, at(4 + s))),
                       hn::Combine(dh, hn::LoadU(dq, at(2 + s)), hn::LoadU(dq, at(s))));
  }
}
#endif

// The Vec3 at the pebble indices index[0, lanes) of a whole vector, by two 128-bit loads per
// lane ((x, y) and (y, z), never past the element) and three shuffles: a hardware gather of
// 64-bit lanes costs two to three times as much on AMD Zen 4 (three AVX2 gathers of four Vec3:
// 5.6 ns, these loads: 2.3 ns). `index` null (a tail) or one-lane vectors: the gather.
template <typename T>
HWY_INLINE V3 GatherVec3(const Vec3* base, VI i3, const T* index) {
#if HWY_TARGET != HWY_SCALAR
  static_assert(kMaxLanes == 2 || kMaxLanes == 4 || kMaxLanes == 8);
  if (index != nullptr) {
    const D d;
    const double* p = &base->x;
    const V a0 = LanePairs(d, p, index, 0, 0), a1 = LanePairs(d, p, index, 1, 0);
    const V b0 = LanePairs(d, p, index, 0, 1), b1 = LanePairs(d, p, index, 1, 1);
    return {hn::InterleaveLower(d, a0, a1), hn::InterleaveUpper(d, a0, a1),
            hn::InterleaveUpper(d, b0, b1)};
  }
#else
  (void)index;
#endif
  return GatherVec3(base, i3);
}

// The indices p[0, count) padded with p[0] to a whole vector, for the per-lane loads of a tail:
// written element by element (a vector store read back lane by lane waits for the store), none
// for count 0 (a whole vector reads its indices where they lie).
template <typename T>
struct PaddedIndices {
  PaddedIndices(const T* p, std::size_t count) {
    if (count > 0)
      for (std::size_t l = 0; l < kMaxLanes; ++l) at[l] = p[l < count ? l : 0];
  }
  T at[kMaxLanes];
};

// The owners of a vector of pairs (ascending, from the half list) mostly span fewer pebbles than
// lanes: then their Vec3 come from one contiguous load and a permutation instead of a gather.
struct OwnerRun {
  bool contiguous;
  std::size_t first;
  Index lane;  // owner - first, per lane
};

HWY_INLINE OwnerRun MakeOwnerRun(std::int64_t lo, std::int64_t hi, VI i) {
  const D d;
  const bool contiguous = hi - lo < static_cast<std::int64_t>(hn::Lanes(d));
  const VI lane = contiguous ? hn::Sub(i, hn::Set(DI(), lo)) : hn::Zero(DI());
  return {contiguous, static_cast<std::size_t>(lo), hn::IndicesFromVec(d, lane)};
}

// The Vec3 of the owners; base[first, first + lanes) is read only below pebble n.
template <typename T>
HWY_INLINE V3 OwnerVec3(const Vec3* base, std::size_t n, const OwnerRun& run, VI i3,
                        const T* index) {
  if (!run.contiguous) return GatherVec3(base, i3, index);
  const D d;
  const std::size_t lanes = hn::Lanes(d), avail = n - run.first;
  V3 e;
  if (avail >= lanes) {
    hn::LoadInterleaved3(d, &base[run.first].x, e.x, e.y, e.z);
  } else {
    HWY_ALIGN double buf[3 * kMaxLanes] = {};
    std::memcpy(buf, &base[run.first].x, avail * sizeof(Vec3));
    hn::LoadInterleaved3(d, buf, e.x, e.y, e.z);
  }
  return {hn::TableLookupLanes(e.x, run.lane), hn::TableLookupLanes(e.y, run.lane),
          hn::TableLookupLanes(e.z, run.lane)};
}

// ContactLaw::evaluate, preceded by keep_in_tangent_plane, on a vector of contacts: the constants
// broadcast once per block.
struct Law {
  V zero, tiny, dt, elastic_factor, normal_damping, tangential_damping, tangential_stiffness,
      friction;

  Law(const ContactLaw& law, double time_step)
      : zero(hn::Zero(D())),
        tiny(hn::Set(D(), 1e-16)),
        dt(hn::Set(D(), time_step)),
        elastic_factor(hn::Set(D(), (4.0 / 3.0) * law.effective_modulus)),
        normal_damping(hn::Set(D(), law.normal_damping_factor)),
        tangential_damping(hn::Set(D(), law.tangential_damping_factor)),
        tangential_stiffness(hn::Set(D(), law.tangential_stiffness_factor)),
        friction(hn::Set(D(), law.friction)) {}

  /// Updates the history h in place, returns the normal force and writes the tangential one.
  /// Lanes outside `valid` take no part in the branches.
  HWY_INLINE V Apply(M valid, const V3& nrm, V overlap, V vn, const V3& vt, V reff, V meff, V3& h,
                     V3& ft) const {
    const D d;
    // keep_in_tangent_plane: rotate the history into the tangent plane, keeping its length.
    const V hn_ = Dot(h, nrm);
    const V h2 = Dot(h, h);
    const M turn = hn::Not(hn::Le(hn::Mul(hn_, hn_), hn::Mul(tiny, h2)));
    const V3 h_plane = Sub3(h, Scale(nrm, hn_));
    const V h2new = hn::Sub(h2, hn::Mul(hn_, hn_));
    const M stretch = hn::And(hn::And(turn, valid), hn::Gt(h2new, zero));
    h = Select(turn, h_plane, h);
    if (!hn::AllFalse(d, stretch)) h = Select(stretch, Scale(h, hn::Sqrt(hn::Div(h2, h2new))), h);
    // ContactLaw::evaluate.
    const V root = hn::Sqrt(hn::Mul(reff, overlap));
    const V elastic = hn::Mul(hn::Mul(elastic_factor, root), overlap);
    const V mass_root = hn::Sqrt(hn::Mul(meff, root));
    const V fn = hn::Sub(elastic, hn::Mul(hn::Mul(normal_damping, mass_root), vn));
    const V k_t = hn::Mul(tangential_stiffness, root);
    h = Add3(h, Scale(vt, dt));
    const V3 spring = Scale(h, Negate(k_t));
    // friction * (fn > 0 ? fn : 0), as the scalar law writes it (also for -0 and NaN).
    const V limit = hn::Mul(friction, hn::IfThenElseZero(hn::Gt(fn, zero), fn));
    const V spring2 = Dot(spring, spring);
    const M slide = hn::And(valid, hn::Gt(spring2, hn::Mul(limit, limit)));
    ft = Sub3(spring, Scale(vt, hn::Mul(tangential_damping, mass_root)));
    if (!hn::AllFalse(d, slide)) {  // rare in a dense bed: most vectors skip sqrt and division
      const V cap = hn::IfThenElseZero(hn::Gt(spring2, zero), hn::Div(limit, hn::Sqrt(spring2)));
      h = Select(slide, Scale(h, cap), h);
      ft = Select(slide, Scale(spring, cap), ft);
    }
    return fn;
  }
};

// The owner of each listed pair of pebbles [first_pebble, last_pebble), from the offsets: a
// block-local array in the cache instead of a list-long stream. Eight entries per store, so a
// pebble with up to eight partners costs one store and no branch that depends on its count.
void FillOwners(const std::uint32_t* off, std::size_t first_pebble, std::size_t last_pebble,
                PairBlock& out) {
  // Whole vectors of eight or four lanes: element by element, GCC 12 writes eight scalar stores,
  // each with its own address computation.
  const hn::CappedTag<std::uint32_t, 8> d8;
  const std::size_t lanes = hn::Lanes(d8);
  const std::uint32_t first = off[first_pebble];
  for (std::size_t i = first_pebble; i < last_pebble; ++i) {
    const auto owner = hn::Set(d8, static_cast<std::uint32_t>(i));
    std::uint32_t k = off[i] - first;
    const std::uint32_t end = off[i + 1] - first;
    do {
      for (std::size_t l = 0; l < 8; l += lanes) hn::StoreU(owner, d8, out.list_owner + k + l);
      k += 8;
    } while (k < end);
  }
}

// For each mask of up to eight lanes, the lanes that are set, in order (then zeros): the
// permutation that packs them to the front.
static_assert(kMaxLanes <= 8, "compact_lanes covers vectors of up to eight doubles");
constexpr auto compact_lanes = [] {
  std::array<std::array<std::int64_t, 8>, 256> table{};
  for (unsigned m = 0; m < 256; ++m) {
    unsigned n = 0;
    for (unsigned l = 0; l < 8; ++l)
      if (m & (1u << l)) table[m][n++] = l;
  }
  return table;
}();

// Moves the lanes of `touch` to the front of a vector, in order (the lanes after them are
// unspecified), in registers: AVX-512 has an instruction for it (the register form of
// vcompresspd; the memory form is microcoded on Zen 4); the other targets take one permutation
// from compact_lanes.
#if HWY_ARCH_X86 && HWY_TARGET == HWY_AVX3
struct Packer {
  __mmask8 mask;
  std::uint32_t count;
  explicit Packer(M touch)
      : mask(touch.raw), count(static_cast<std::uint32_t>(__builtin_popcount(touch.raw))) {}
  V operator()(V v) const { return V{_mm512_maskz_compress_pd(mask, v.raw)}; }
  VI operator()(VI v) const { return VI{_mm512_maskz_compress_epi64(mask, v.raw)}; }
};
#else
struct Packer {
  Index to_d;
  decltype(hn::IndicesFromVec(DI(), hn::Zero(DI()))) to_i;
  std::uint32_t count;
  explicit Packer(M touch) : Packer(LaneBits(touch)) {}
  explicit Packer(unsigned bits)
      : to_d(hn::IndicesFromVec(D(), hn::LoadU(DI(), compact_lanes[bits].data()))),
        to_i(hn::IndicesFromVec(DI(), hn::LoadU(DI(), compact_lanes[bits].data()))),
        count(static_cast<std::uint32_t>(__builtin_popcount(bits))) {}
  static unsigned LaneBits(M touch) {
    std::uint8_t bits[8] = {0};
    hn::StoreMaskBits(D(), touch, bits);
    return bits[0];
  }
  V operator()(V v) const { return hn::TableLookupLanes(v, to_d); }
  VI operator()(VI v) const { return hn::TableLookupLanes(v, to_i); }
};
#endif

// The history lanes of listed pairs that do not touch are zeroed (`lost`: a mask of pairs).
HWY_INLINE void ClearLost(Vec3* history, M lost, std::size_t count, const Index* spread) {
  const D d;
  const std::size_t lanes = hn::Lanes(d);
  if (hn::AllFalse(d, lost)) return;
  if (count == lanes) {  // the three vectors of the lanes' interleaved x y z
    const V lost_v = hn::VecFromMask(d, lost);
    double* h = &history->x;
    for (std::size_t c = 0; c < 3; ++c) {
      const M zero = hn::MaskFromVec(hn::TableLookupLanes(lost_v, spread[c]));
#if HWY_ARCH_X86 && HWY_TARGET == HWY_AVX3
      hn::BlendedStore(hn::Zero(d), zero, d, h + c * lanes);  // a masked store is one instruction
#else
      // Loaded, blended and stored whole (the lines are this thread's own): AVX2's masked store
      // (vmaskmovpd) is slow on AMD Zen 2, +5 % DenseBed on one thread without it.
      hn::StoreU(hn::IfThenZeroElse(zero, hn::LoadU(d, h + c * lanes)), d, h + c * lanes);
#endif
    }
    return;
  }
  HWY_ALIGN std::int64_t bits[kMaxLanes];
  hn::Store(hn::BitCast(DI(), hn::VecFromMask(d, lost)), DI(), bits);
  for (std::size_t l = 0; l < count; ++l)
    if (bits[l] != 0) history[l] = Vec3{};
}

}  // namespace HWY_NAMESPACE
}  // namespace pebsim::dem
HWY_AFTER_NAMESPACE();

#endif  // PEBSIM_DEM_PAIR_KERNEL_INL_H_ toggle
