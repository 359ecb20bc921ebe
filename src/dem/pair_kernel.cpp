#include "dem/pair_kernel.hpp"

#include <algorithm>
#include <array>

#if defined(__x86_64__) && defined(__GNUC__)
#include <immintrin.h>
#define PEBSIM_HAVE_AVX512_KERNEL 1
// GCC 12 warns on its own intrinsics' _mm512_undefined_pd() (GCC bug 105593, fixed in 13).
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#endif

namespace pebsim::dem {

#ifndef PEBSIM_HAVE_AVX512_KERNEL

bool vector_pair_kernel_available() {
  return false;
}
void evaluate_pair_block(const PairInput&, std::size_t, std::size_t, PairBlock&) {}
void evaluate_wall_block(const WallInput&, WallBlock&) {}
void accumulate_pairs(const PairBlock&, bool, Vec3*, Vec3*, std::size_t, Vec3*, Vec3*, Vec3*) {}

#else

bool vector_pair_kernel_available() {
  // libgcc checks the CPU flags and that the operating system saves the AVX-512 state.
  static const bool ok = __builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512vl");
  return ok;
}

#define PEBSIM_AVX512 __attribute__((target("avx512f,avx512vl")))

namespace {

struct V3 {
  __m512d x, y, z;
};

// Index vectors that turn eight Vec3 (three registers of interleaved x y z) into x, y and z
// registers.
alignas(64) constexpr std::int64_t de_x0[8] = {0, 3, 6, 9, 12, 15, 0, 0};
alignas(64) constexpr std::int64_t de_x1[8] = {0, 1, 2, 3, 4, 5, 10, 13};
alignas(64) constexpr std::int64_t de_y0[8] = {1, 4, 7, 10, 13, 0, 0, 0};
alignas(64) constexpr std::int64_t de_y1[8] = {0, 1, 2, 3, 4, 8, 11, 14};
alignas(64) constexpr std::int64_t de_z0[8] = {2, 5, 8, 11, 14, 0, 0, 0};
alignas(64) constexpr std::int64_t de_z1[8] = {0, 1, 2, 3, 4, 9, 12, 15};

PEBSIM_AVX512 inline __m512i index(const std::int64_t* p) {
  return _mm512_load_si512(p);
}

// Eight consecutive Vec3 starting at p (only the first `count` are read; the rest read as 0).
PEBSIM_AVX512 inline V3 load_vec3(const Vec3* p, unsigned count) {
  const double* d = &p->x;
  const std::uint32_t bits = count >= 8 ? 0xFFFFFFu : (1u << (3 * count)) - 1u;
  const __m512d a = _mm512_maskz_loadu_pd(static_cast<__mmask8>(bits), d);
  const __m512d b = _mm512_maskz_loadu_pd(static_cast<__mmask8>(bits >> 8), d + 8);
  const __m512d c = _mm512_maskz_loadu_pd(static_cast<__mmask8>(bits >> 16), d + 16);
  return {_mm512_permutex2var_pd(_mm512_permutex2var_pd(a, index(de_x0), b), index(de_x1), c),
          _mm512_permutex2var_pd(_mm512_permutex2var_pd(a, index(de_y0), b), index(de_y1), c),
          _mm512_permutex2var_pd(_mm512_permutex2var_pd(a, index(de_z0), b), index(de_z1), c)};
}

// Eight 3-vectors as padded [x y z 0] quadruples, two per register, at out[0 .. 32).
alignas(64) constexpr std::int64_t quad_xy[4][8] = {{0, 8, 0, 0, 1, 9, 0, 0},
                                                    {2, 10, 0, 0, 3, 11, 0, 0},
                                                    {4, 12, 0, 0, 5, 13, 0, 0},
                                                    {6, 14, 0, 0, 7, 15, 0, 0}};
alignas(64) constexpr std::int64_t quad_z[4][8] = {{0, 1, 8, 0, 4, 5, 9, 0},
                                                   {0, 1, 10, 0, 4, 5, 11, 0},
                                                   {0, 1, 12, 0, 4, 5, 13, 0},
                                                   {0, 1, 14, 0, 4, 5, 15, 0}};

PEBSIM_AVX512 inline void store_quads(double* out, const V3& v) {
  for (int q = 0; q < 4; ++q) {
    const __m512d xy = _mm512_permutex2var_pd(v.x, index(quad_xy[q]), v.y);
    _mm512_store_pd(out + 8 * q, _mm512_maskz_permutex2var_pd(0x77, xy, index(quad_z[q]), v.z));
  }
}

// Gathers doubles at indices `i` (the masked form: GCC 12's plain gather reads an undefined
// source register).
PEBSIM_AVX512 inline __m512d gather(const double* base, __m256i i) {
  return _mm512_mask_i32gather_pd(_mm512_setzero_pd(), 0xFF, i, base, 8);
}
// Gathers a Vec3 array at pebble indices `i3` (= 3 * index).
PEBSIM_AVX512 inline V3 gather_vec3(const Vec3* base, __m256i i3) {
  const double* d = &base->x;
  return {gather(d, i3), gather(d + 1, i3), gather(d + 2, i3)};
}

// The owners of a vector of pairs (ascending, from the half list) mostly span a few consecutive
// pebbles: then their Vec3 come from one contiguous load of eight pebbles and a permutation
// instead of a gather. `base` + [first, first + 8) is read only below `n`.
struct OwnerRun {
  bool contiguous;
  std::uint32_t first;
  __m512i lane;  // owner - first, per lane
};

PEBSIM_AVX512 inline OwnerRun owner_run(const std::uint32_t* owners, unsigned count, __m256i i) {
  const std::uint32_t lo = owners[0], hi = owners[count - 1];
  OwnerRun r{hi - lo < 8, lo, _mm512_setzero_si512()};
  if (r.contiguous)
    r.lane = _mm512_cvtepu32_epi64(_mm256_sub_epi32(i, _mm256_set1_epi32(static_cast<int>(lo))));
  return r;
}

PEBSIM_AVX512 inline V3 owner_vec3(const Vec3* base, std::size_t n, const OwnerRun& run,
                                   __m256i i3) {
  if (!run.contiguous) return gather_vec3(base, i3);
  const std::size_t avail = n - run.first;
  const V3 eight = load_vec3(base + run.first, avail < 8 ? static_cast<unsigned>(avail) : 8u);
  return {_mm512_permutexvar_pd(run.lane, eight.x), _mm512_permutexvar_pd(run.lane, eight.y),
          _mm512_permutexvar_pd(run.lane, eight.z)};
}

PEBSIM_AVX512 inline __m512d add(__m512d a, __m512d b) {
  return _mm512_add_pd(a, b);
}
PEBSIM_AVX512 inline __m512d sub(__m512d a, __m512d b) {
  return _mm512_sub_pd(a, b);
}
PEBSIM_AVX512 inline __m512d mul(__m512d a, __m512d b) {
  return _mm512_mul_pd(a, b);
}
PEBSIM_AVX512 inline __m512d negate(__m512d a) {  // flips the sign bit, as unary minus does
  return _mm512_castsi512_pd(_mm512_xor_si512(
      _mm512_castpd_si512(a), _mm512_set1_epi64(static_cast<long long>(1ULL << 63))));
}
// (a.x b.x + a.y b.y) + a.z b.z, in the order of dot() in core/vec3.hpp.
PEBSIM_AVX512 inline __m512d dot(const V3& a, const V3& b) {
  return add(add(mul(a.x, b.x), mul(a.y, b.y)), mul(a.z, b.z));
}
PEBSIM_AVX512 inline V3 cross(const V3& a, const V3& b) {
  return {sub(mul(a.y, b.z), mul(a.z, b.y)), sub(mul(a.z, b.x), mul(a.x, b.z)),
          sub(mul(a.x, b.y), mul(a.y, b.x))};
}
PEBSIM_AVX512 inline V3 scale(const V3& a, __m512d s) {
  return {mul(a.x, s), mul(a.y, s), mul(a.z, s)};
}
PEBSIM_AVX512 inline V3 sub(const V3& a, const V3& b) {
  return {sub(a.x, b.x), sub(a.y, b.y), sub(a.z, b.z)};
}
PEBSIM_AVX512 inline V3 add(const V3& a, const V3& b) {
  return {add(a.x, b.x), add(a.y, b.y), add(a.z, b.z)};
}
PEBSIM_AVX512 inline V3 select(__mmask8 m, const V3& yes, const V3& no) {
  return {_mm512_mask_blend_pd(m, no.x, yes.x), _mm512_mask_blend_pd(m, no.y, yes.y),
          _mm512_mask_blend_pd(m, no.z, yes.z)};
}

// ContactLaw::evaluate, preceded by keep_in_tangent_plane, on eight contacts: the constants
// broadcast once per block.
struct Law {
  __m512d zero, tiny, dt, elastic_factor, normal_damping, tangential_damping, tangential_stiffness,
      friction;

  PEBSIM_AVX512 Law(const ContactLaw& law, double time_step)
      : zero(_mm512_setzero_pd()),
        tiny(_mm512_set1_pd(1e-16)),
        dt(_mm512_set1_pd(time_step)),
        elastic_factor(_mm512_set1_pd((4.0 / 3.0) * law.effective_modulus)),
        normal_damping(_mm512_set1_pd(law.normal_damping_factor)),
        tangential_damping(_mm512_set1_pd(law.tangential_damping_factor)),
        tangential_stiffness(_mm512_set1_pd(law.tangential_stiffness_factor)),
        friction(_mm512_set1_pd(law.friction)) {}

  /// Updates the history h in place, returns the normal force and writes the tangential one.
  PEBSIM_AVX512 __m512d apply(const V3& nrm, __m512d overlap, __m512d vn, const V3& vt,
                              __m512d reff, __m512d meff, V3& h, V3& ft) const {
    // keep_in_tangent_plane: rotate the history into the tangent plane, keeping its length.
    const __m512d hn = dot(h, nrm);
    const __m512d h2 = dot(h, h);
    const __mmask8 turn = _mm512_cmp_pd_mask(mul(hn, hn), mul(tiny, h2), _CMP_NLE_UQ);
    const V3 h_plane = sub(h, scale(nrm, hn));
    const __m512d h2new = sub(h2, mul(hn, hn));
    const __mmask8 stretch = _mm512_mask_cmp_pd_mask(turn, h2new, zero, _CMP_GT_OQ);
    h = select(turn, h_plane, h);
    if (stretch) h = select(stretch, scale(h, _mm512_sqrt_pd(_mm512_div_pd(h2, h2new))), h);
    // ContactLaw::evaluate.
    const __m512d root = _mm512_sqrt_pd(mul(reff, overlap));
    const __m512d elastic = mul(mul(elastic_factor, root), overlap);
    const __m512d mass_root = _mm512_sqrt_pd(mul(meff, root));
    const __m512d fn = sub(elastic, mul(mul(normal_damping, mass_root), vn));
    const __m512d k_t = mul(tangential_stiffness, root);
    h = add(h, scale(vt, dt));
    const V3 spring = scale(h, negate(k_t));
    const __m512d limit = mul(friction, _mm512_max_pd(fn, zero));
    const __m512d spring2 = dot(spring, spring);
    const __mmask8 slide = _mm512_cmp_pd_mask(spring2, mul(limit, limit), _CMP_GT_OQ);
    ft = sub(spring, scale(vt, mul(tangential_damping, mass_root)));
    if (slide) {  // rare in a dense bed: most vectors skip the square root and division
      const __m512d cap = _mm512_maskz_div_pd(_mm512_cmp_pd_mask(spring2, zero, _CMP_GT_OQ), limit,
                                              _mm512_sqrt_pd(spring2));
      h = select(slide, scale(h, cap), h);
      ft = select(slide, scale(spring, cap), ft);
    }
    return fn;
  }
};

// Lane mask -> mask of the 24 doubles of eight interleaved Vec3.
constexpr std::array<std::uint32_t, 256> vec3_element_masks = [] {
  std::array<std::uint32_t, 256> m{};
  for (unsigned lanes = 0; lanes < 256; ++lanes)
    for (unsigned l = 0; l < 8; ++l)
      if (lanes & (1u << l)) m[lanes] |= 7u << (3 * l);
  return m;
}();

// The owner of each listed pair of pebbles [first_pebble, last_pebble), from the offsets: a
// block-local array in the cache instead of a list-long stream. Eight lanes per store, so a pebble
// with up to eight partners costs one store and no branch that depends on its count.
PEBSIM_AVX512 void fill_owners(const std::uint32_t* off, std::size_t first_pebble,
                               std::size_t last_pebble, PairBlock& out) {
  const std::uint32_t first = off[first_pebble];
  for (std::size_t i = first_pebble; i < last_pebble; ++i) {
    const __m256i owner = _mm256_set1_epi32(static_cast<int>(i));
    std::uint32_t k = off[i] - first;
    const std::uint32_t end = off[i + 1] - first;
    do {
      _mm256_storeu_si256(reinterpret_cast<__m256i*>(out.list_owner + k), owner);
      k += 8;
    } while (k < end);
  }
}

// Uniform: every pebble has the same radius and mass, so R* and m* are the constants of `in`
// (computed by the same formula, hence the same numbers) and need neither gathers nor a division.
template <bool Uniform>
PEBSIM_AVX512 void evaluate(const PairInput& in, std::uint32_t first, std::uint32_t last,
                            PairBlock& out) {
  const Law law(*in.law, in.dt);
  const __m512d zero = _mm512_setzero_pd();
  const __m512d one = _mm512_set1_pd(1.0);
  const __m512d half = _mm512_set1_pd(0.5);
  const __m256i three = _mm256_set1_epi32(3);
  const __m256i lane = _mm256_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7);

  // Pass 1, over the listed pairs: which touch. Their indices and separations are packed into
  // `out`; the others lose their history.
  std::uint32_t touching = 0;
  // One line of each prefetched array per iteration (the rest after the loop).
  const char* pf[5] = {reinterpret_cast<const char*>(in.position + in.prefetch_first),
                       reinterpret_cast<const char*>(in.velocity + in.prefetch_first),
                       reinterpret_cast<const char*>(in.angular_velocity + in.prefetch_first),
                       reinterpret_cast<const char*>(in.force + in.prefetch_first),
                       reinterpret_cast<const char*>(in.torque + in.prefetch_first)};
  const std::size_t pf_len = (in.prefetch_last - in.prefetch_first) * sizeof(Vec3);
  // Forces and torques only of this thread's pebbles: the next thread writes its own in place.
  const std::size_t own_last =
      std::max(in.prefetch_first, std::min(in.prefetch_last, in.prefetch_own_last));
  const std::size_t pf_len_own = (own_last - in.prefetch_first) * sizeof(Vec3);
  std::size_t pf_at = 0;
  // The next block's partners and histories (as far ahead as this block is long): the hardware
  // prefetchers fall behind on them.
  const std::uint32_t span = last - first;
  const std::uint32_t ahead_end =
      in.pairs > span + 8 ? static_cast<std::uint32_t>(in.pairs - 8) : 0;
  for (std::uint32_t k = first; k < last; k += 8) {
    if (pf_at < pf_len) {
      for (int a = 0; a < 3; ++a) __builtin_prefetch(pf[a] + pf_at);
      if (pf_at < pf_len_own)
        for (int a = 3; a < 5; ++a) __builtin_prefetch(pf[a] + pf_at);
      pf_at += 64;
    }
    if (k + span < ahead_end) {
      const char* h = reinterpret_cast<const char*>(in.history + k + span);
      __builtin_prefetch(in.partner + k + span);
      __builtin_prefetch(h, 1);
      __builtin_prefetch(h + 64, 1);
      __builtin_prefetch(h + 128, 1);
    }
    const unsigned count = last - k < 8 ? last - k : 8;
    const __mmask8 valid = static_cast<__mmask8>((1u << count) - 1u);
    // Tail lanes read pebble 0 against itself; they are masked out below.
    const __m256i j = _mm256_maskz_loadu_epi32(valid, in.partner + k);
    const __m256i i = _mm256_maskz_loadu_epi32(valid, out.list_owner + (k - first));
    const __m256i i3 = _mm256_mullo_epi32(i, three), j3 = _mm256_mullo_epi32(j, three);
    const OwnerRun run = owner_run(out.list_owner + (k - first), count, i);
    const V3 xi = owner_vec3(in.position, in.pebbles, run, i3);
    const V3 xj = gather_vec3(in.position, j3);
    const __m512d ri = Uniform ? _mm512_set1_pd(in.uniform_radius) : gather(in.radius, i);
    const __m512d rj = Uniform ? ri : gather(in.radius, j);
    const V3 d = sub(xi, xj);
    const __m512d dist2 = dot(d, d);
    const __m512d rsum = add(ri, rj);
    const __mmask8 touch = _mm512_mask_cmp_pd_mask(valid, dist2, mul(rsum, rsum), _CMP_LT_OQ);
    // Compressed in registers, stored whole (the slack of PairBlock::stride takes the rest).
    const std::uint32_t t = touching;
    _mm256_storeu_si256(reinterpret_cast<__m256i*>(out.pair + t),
                        _mm256_maskz_compress_epi32(
                            touch, _mm256_add_epi32(lane, _mm256_set1_epi32(static_cast<int>(k)))));
    _mm256_storeu_si256(reinterpret_cast<__m256i*>(out.owner + t),
                        _mm256_maskz_compress_epi32(touch, i));
    _mm256_storeu_si256(reinterpret_cast<__m256i*>(out.partner + t),
                        _mm256_maskz_compress_epi32(touch, j));
    _mm512_storeu_pd(out.dx + t, _mm512_maskz_compress_pd(touch, d.x));
    _mm512_storeu_pd(out.dy + t, _mm512_maskz_compress_pd(touch, d.y));
    _mm512_storeu_pd(out.dz + t, _mm512_maskz_compress_pd(touch, d.z));
    _mm512_storeu_pd(out.dist2 + t, _mm512_maskz_compress_pd(touch, dist2));
    touching += static_cast<std::uint32_t>(__builtin_popcount(touch));
    const std::uint32_t lost = vec3_element_masks[static_cast<__mmask8>(valid & ~touch)];
    if (lost) {
      double* h = &in.history[k].x;
      _mm512_mask_storeu_pd(h, static_cast<__mmask8>(lost), zero);
      _mm512_mask_storeu_pd(h + 8, static_cast<__mmask8>(lost >> 8), zero);
      _mm512_mask_storeu_pd(h + 16, static_cast<__mmask8>(lost >> 16), zero);
    }
  }
  out.touching = touching;

  for (; pf_at < pf_len; pf_at += 64)
    for (int a = 0; a < (pf_at < pf_len_own ? 5 : 3); ++a) __builtin_prefetch(pf[a] + pf_at);
  // Pass 2, over the touching pairs: the contact law.
  for (std::uint32_t t = 0; t < touching; t += 8) {
    const unsigned count = touching - t < 8 ? touching - t : 8;
    const __mmask8 valid = static_cast<__mmask8>((1u << count) - 1u);
    const __m256i k = _mm256_maskz_loadu_epi32(valid, out.pair + t);
    const __m256i i = _mm256_maskz_loadu_epi32(valid, out.owner + t);
    const __m256i j = _mm256_maskz_loadu_epi32(valid, out.partner + t);
    const __m256i i3 = _mm256_mullo_epi32(i, three), j3 = _mm256_mullo_epi32(j, three);
    const V3 d{_mm512_load_pd(out.dx + t), _mm512_load_pd(out.dy + t), _mm512_load_pd(out.dz + t)};
    const __m512d dist2 = _mm512_load_pd(out.dist2 + t);
    const __m512d ri = Uniform ? _mm512_set1_pd(in.uniform_radius) : gather(in.radius, i);
    const __m512d rj = Uniform ? ri : gather(in.radius, j);
    const __m512d rsum = add(ri, rj);

    const __m512d dist = _mm512_sqrt_pd(dist2);
    const V3 nrm = scale(d, _mm512_div_pd(one, dist));  // from j to i
    const __m512d overlap = sub(rsum, dist);
    const __m512d ai = sub(ri, mul(half, overlap)), aj = sub(rj, mul(half, overlap));
    const OwnerRun run = owner_run(out.owner + t, count, i);
    const V3 vi = owner_vec3(in.velocity, in.pebbles, run, i3);
    const V3 vj = gather_vec3(in.velocity, j3);
    const V3 wi = owner_vec3(in.angular_velocity, in.pebbles, run, i3);
    const V3 wj = gather_vec3(in.angular_velocity, j3);
    const V3 vrel = sub(sub(vi, vj), cross(add(scale(wi, ai), scale(wj, aj)), nrm));
    const __m512d vn = dot(vrel, nrm);
    const V3 vt = sub(vrel, scale(nrm, vn));

    V3 h = gather_vec3(in.history, _mm256_mullo_epi32(k, three));
    // R* = ri rj / (ri + rj), m* = mi mj / (mi + mj), with one division.
    __m512d reff, meff;
    if constexpr (Uniform) {
      reff = _mm512_set1_pd(in.uniform_effective_radius);
      meff = _mm512_set1_pd(in.uniform_effective_mass);
    } else {
      const __m512d mi = gather(in.mass, i);
      const __m512d mj = gather(in.mass, j);
      const __m512d msum = add(mi, mj);
      const __m512d inv = _mm512_div_pd(one, mul(rsum, msum));
      reff = mul(mul(mul(ri, rj), msum), inv);
      meff = mul(mul(mul(mi, mj), rsum), inv);
    }
    V3 ft;
    const __m512d fn = law.apply(nrm, overlap, vn, vt, reff, meff, h, ft);

    const V3 fpair = add(scale(nrm, fn), ft);
    const V3 tq = cross(nrm, ft);
    store_quads(out.history + 4 * t, h);
    store_quads(out.force + 4 * t, fpair);
    store_quads(out.torque_i + 4 * t, scale(tq, ai));
    if constexpr (!Uniform)  // alike pebbles have a_i = a_j: torque_i serves both
      store_quads(out.torque_j + 4 * t, scale(tq, aj));
  }
}

template <bool Uniform>
PEBSIM_AVX512 void evaluate_walls(const WallInput& in, WallBlock& out) {
  const Law law(*in.law, in.dt);
  const __m512d zero = _mm512_setzero_pd();
  const __m256i three = _mm256_set1_epi32(3);
  const std::uint32_t size = static_cast<std::uint32_t>(out.size());
  out.size_results();
  for (std::uint32_t q = 0; q < size; q += 8) {
    const unsigned count = size - q < 8 ? size - q : 8;
    const __mmask8 valid = static_cast<__mmask8>((1u << count) - 1u);
    const __m256i i = _mm256_maskz_loadu_epi32(valid, out.pebble.data() + q);
    const __m256i i3 = _mm256_mullo_epi32(i, three);
    const __m256i slot = _mm256_maskz_loadu_epi32(valid, out.slot.data() + q);
    const __mmask8 has_slot =
        _mm256_mask_cmp_epi32_mask(valid, slot, _mm256_setzero_si256(), _MM_CMPINT_NLT);
    const __m512d overlap = _mm512_maskz_loadu_pd(valid, out.overlap.data() + q);
    const V3 nrm{_mm512_maskz_loadu_pd(valid, out.nx.data() + q),
                 _mm512_maskz_loadu_pd(valid, out.ny.data() + q),
                 _mm512_maskz_loadu_pd(valid, out.nz.data() + q)};
    // Same law as the pairs, with R* = R_i, m* = m_i.
    const __m512d ri = Uniform ? _mm512_set1_pd(in.uniform_radius) : gather(in.radius, i);
    const __m512d mi = Uniform ? _mm512_set1_pd(in.uniform_mass) : gather(in.mass, i);
    const __m512d ai = sub(ri, overlap);
    const V3 vi = gather_vec3(in.velocity, i3), wi = gather_vec3(in.angular_velocity, i3);
    const V3 vrel = sub(vi, cross(scale(wi, ai), nrm));
    const __m512d vn = dot(vrel, nrm);
    const V3 vt = sub(vrel, scale(nrm, vn));
    // A contact without a slot starts its spring afresh.
    const __m256i s3 = _mm256_mullo_epi32(slot, three);
    const double* hb = &in.history->x;
    V3 h{_mm512_mask_i32gather_pd(zero, has_slot, s3, hb, 8),
         _mm512_mask_i32gather_pd(zero, has_slot, s3, hb + 1, 8),
         _mm512_mask_i32gather_pd(zero, has_slot, s3, hb + 2, 8)};
    V3 ft;
    const __m512d fn = law.apply(nrm, overlap, vn, vt, ri, mi, h, ft);
    const V3 force = add(scale(nrm, fn), ft);
    const V3 torque = scale(cross(nrm, ft), ai);
    _mm512_mask_storeu_pd(out.fx.data() + q, valid, force.x);
    _mm512_mask_storeu_pd(out.fy.data() + q, valid, force.y);
    _mm512_mask_storeu_pd(out.fz.data() + q, valid, force.z);
    _mm512_mask_storeu_pd(out.tx.data() + q, valid, torque.x);
    _mm512_mask_storeu_pd(out.ty.data() + q, valid, torque.y);
    _mm512_mask_storeu_pd(out.tz.data() + q, valid, torque.z);
    _mm512_mask_storeu_pd(out.hx.data() + q, valid, h.x);
    _mm512_mask_storeu_pd(out.hy.data() + q, valid, h.y);
    _mm512_mask_storeu_pd(out.hz.data() + q, valid, h.z);
  }
}

}  // namespace

void evaluate_pair_block(const PairInput& in, std::size_t first_pebble, std::size_t last_pebble,
                         PairBlock& out) {
  const std::uint32_t first = in.offsets[first_pebble], last = in.offsets[last_pebble];
  fill_owners(in.offsets, first_pebble, last_pebble, out);
  if (in.uniform)
    evaluate<true>(in, first, last, out);
  else
    evaluate<false>(in, first, last, out);
}

PEBSIM_AVX512 void accumulate_pairs(const PairBlock& pairs, bool uniform, Vec3* f, Vec3* t,
                                    std::size_t own_end, Vec3* fb, Vec3* tb, Vec3* history) {
  // The additions of the scalar loop, in its order (list order).
  const double* torque_j = uniform ? pairs.torque_i : pairs.torque_j;
  for (std::uint32_t q = 0; q < pairs.touching; ++q) {
    const std::uint32_t i = pairs.owner[q], j = pairs.partner[q];
    const double* force = pairs.force + 4 * q;
    const double* ti = pairs.torque_i + 4 * q;
    const double* tj = torque_j + 4 * q;
    const double* h = pairs.history + 4 * q;
    history[pairs.pair[q]] = Vec3{h[0], h[1], h[2]};
    f[i] += Vec3{force[0], force[1], force[2]};
    t[i] -= Vec3{ti[0], ti[1], ti[2]};
    Vec3* fj = j < own_end ? f : fb;
    Vec3* tq = j < own_end ? t : tb;
    fj[j] -= Vec3{force[0], force[1], force[2]};
    tq[j] -= Vec3{tj[0], tj[1], tj[2]};
  }
}

void evaluate_wall_block(const WallInput& in, WallBlock& out) {
  if (in.uniform)
    evaluate_walls<true>(in, out);
  else
    evaluate_walls<false>(in, out);
}

#endif

}  // namespace pebsim::dem
