#pragma once
/// The kind of a pebble drawn from its id: one reproducible draw shared by the DEM's pebble kinds
/// and the fuel's kinds, by number fraction or by exact count.
#include <cstdint>
#include <span>

namespace pebsim {

namespace kind_draw_detail {
/// splitmix64's finaliser (Steele, Lea & Flood, OOPSLA 2014).
inline std::uint64_t mix64(std::uint64_t z) {
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  return z ^ (z >> 31);
}
}  // namespace kind_draw_detail

/// The kind of pebble `id` in a mix of number fractions (summing to 1): u = splitmix64(seed, id)
/// / 2^64 (Steele, Lea & Flood, OOPSLA 2014) against the cumulative fractions; a fixed, uniform,
/// reproducible draw per id (independent of the insertion order, the same after a restart).
/// 0 for an empty mix.
inline int draw_kind(std::int64_t id, std::uint64_t seed, std::span<const double> fractions) {
  const std::uint64_t z =
      kind_draw_detail::mix64(seed * 0x9E3779B97F4A7C15ULL + static_cast<std::uint64_t>(id) + 1);
  const double u = static_cast<double>(z >> 11) * 0x1.0p-53;
  double cumulative = 0.0;
  for (std::size_t k = 0; k + 1 < fractions.size(); ++k) {
    cumulative += fractions[k];
    if (u < cumulative) return static_cast<int>(k);
  }
  return fractions.empty() ? 0 : static_cast<int>(fractions.size()) - 1;
}

/// The place of `id` in a seeded pseudo-random permutation of [0, n) (0 <= id < n): a balanced
/// 6-round Feistel network on the 2h bits with 4^h >= n, round function splitmix64 of (seed,
/// round, half), walked along its cycle until the value falls inside [0, n) (Black & Rogaway,
/// "Ciphers with arbitrary finite domains", CT-RSA 2002), so a bijection of [0, n) onto itself:
/// a pure function of (id, n, seed), nothing stored.
inline std::int64_t permuted_place(std::int64_t id, std::int64_t n, std::uint64_t seed) {
  int h = 1;
  while (h < 31 && (std::uint64_t{1} << (2 * h)) < static_cast<std::uint64_t>(n)) ++h;
  const std::uint64_t mask = (std::uint64_t{1} << h) - 1;
  auto x = static_cast<std::uint64_t>(id);
  do {
    std::uint64_t left = x >> h, right = x & mask;
    for (std::uint64_t round = 0; round < 6; ++round) {
      const std::uint64_t key = kind_draw_detail::mix64(seed + (round + 1) * 0x9E3779B97F4A7C15ULL);
      const std::uint64_t f = kind_draw_detail::mix64(key ^ right) & mask;
      const std::uint64_t next = left ^ f;
      left = right;
      right = next;
    }
    x = (left << h) | right;
  } while (x >= static_cast<std::uint64_t>(n));
  return static_cast<std::int64_t>(x);
}

/// The kind of pebble `id` in a mix of exact counts (count[k] pebbles of kind k among the ids 0
/// .. sum - 1): kind k holds the places [count[0] + ... + count[k-1], ... + count[k]) of the
/// seeded permutation permuted_place(id, sum, seed), so exactly count[k] ids get kind k, spread
/// at random over the ids (the insertion order). An id outside [0, sum) (none in a case: the
/// counts sum to [pebbles] count) falls back to the fraction draw with fractions count / sum.
/// With no counts: the fraction draw above.
inline int draw_kind(std::int64_t id, std::uint64_t seed, std::span<const double> fractions,
                     std::span<const std::int64_t> counts) {
  if (counts.empty()) return draw_kind(id, seed, fractions);
  std::int64_t n = 0;
  for (std::int64_t c : counts) n += c;
  if (id < 0 || id >= n) return draw_kind(id, seed, fractions);
  const std::int64_t place = permuted_place(id, n, seed);
  std::int64_t cumulative = 0;
  for (std::size_t k = 0; k + 1 < counts.size(); ++k) {
    cumulative += counts[k];
    if (place < cumulative) return static_cast<int>(k);
  }
  return static_cast<int>(counts.size()) - 1;
}

}  // namespace pebsim
