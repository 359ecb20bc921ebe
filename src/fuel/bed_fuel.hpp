#pragma once
/// The temperature profiles of every pebble of a bed (docs/fuel.md), kept by pebble id (the DEM
/// reorders its arrays), each solved by its kind's PebbleConduction. A pebble's kind is drawn
/// once from its id and a fixed seed (kind_of): the mix is random, reproducible, and the same
/// in a restarted run.
#include <cstdint>
#include <span>
#include <unordered_map>
#include <utility>
#include <vector>

#include "fuel/conduction.hpp"
#include "fuel/triso.hpp"

namespace pebsim::fuel {

struct FuelSettings {
  int nodes = 41;  ///< radial nodes per pebble (centre and surface included)
  /// The pebble kinds (the standard pebble by default, see io) and their number fractions
  /// (same size, summing to 1).
  std::vector<PebbleStructure> kinds = {PebbleStructure{}};
  std::vector<double> fractions = {1.0};
  /// Exact pebbles per kind (the DEM's [pebbles.kindN] count; fractions = counts / sum); empty:
  /// the kinds are drawn by fraction.
  std::vector<std::int64_t> counts;
  std::uint64_t seed = 1;  ///< of the kind mix
  /// Per kind, the relative power density of its pebbles against share-1 fuel pebbles in the
  /// same cell (0 for a kind without fuel); empty: 1 for every fuel kind.
  std::vector<double> power_shares;
  /// The kinds are the DEM's [pebbles.kindN] (same draw: the DEM's fractions or counts and
  /// kind_seed), so
  /// pebble i's kind is also ParticleSet::kind[i] (checked by the coupled run).
  bool dem_kinds = false;
  TrisoParticle particle;  ///< for the kernel temperature
};

/// One pebble's temperatures [K] and power [W].
struct PebbleTemperatures {
  double surface = 0.0, centre = 0.0, max_fuel = 0.0, max_kernel = 0.0, power = 0.0;
};

/// The kind of pebble `id`: u = splitmix64(seed, id) / 2^64 against the cumulative fractions,
/// or with counts its place in a seeded permutation of the ids (core/kind_draw.hpp).
int kind_of(std::int64_t id, std::uint64_t seed, std::span<const double> fractions,
            std::span<const std::int64_t> counts = {});

class BedFuel {
 public:
  explicit BedFuel(const FuelSettings& settings);

  /// Steady profiles of the pebbles `id` at their surface temperatures and powers (same order).
  /// `only_new`: keep the profiles of pebbles already known.
  void solve_steady(std::span<const std::int64_t> id, std::span<const double> surface,
                    std::span<const double> power, bool only_new = false);
  /// One implicit step of dt for every pebble (a pebble not known yet starts from its steady
  /// profile at the new values).
  void step(std::span<const std::int64_t> id, std::span<const double> surface,
            std::span<const double> power, double dt);

  int kind(std::int64_t id) const { return kind_of(id, seed_, fractions_, counts_); }
  bool is_fuel(std::int64_t id) const { return models_[kind(id)].structure().has_fuel(); }
  /// The weight of pebble `id` in its cells' power share: its kind's power share (0: no fuel).
  double power_weight(std::int64_t id) const;
  bool has(std::int64_t id) const { return slot_.count(id) > 0; }
  PebbleTemperatures temperatures(std::int64_t id) const;
  std::span<const double> profile(std::int64_t id) const;
  const PebbleConduction& model(int kind = 0) const { return models_[kind]; }
  int kinds() const { return static_cast<int>(models_.size()); }
  const TrisoParticle& particle() const { return particle_; }
  /// Sum of the heat contents of the pebbles `id` [J].
  double heat_content(std::span<const std::int64_t> id) const;
  /// Heat content of pebble `id` relative to a uniform `reference` temperature [K] [J].
  double heat_content(std::int64_t id, double reference) const;
  /// The same after one implicit step of dt from its profile now with the surface held at
  /// `surface` and power `power`, and after the same step at `surface2` (its Picard iteration
  /// started from the first's result); the profile itself is unchanged (thread-safe).
  std::pair<double, double> trial_step_heats(std::int64_t id, double surface, double surface2,
                                             double power, double dt, double reference) const;
  /// Every kind has constant properties: a step's heat content is affine in the surface
  /// temperature.
  bool linear() const;

 private:
  struct Slot {
    int kind = 0;
    std::size_t offset = 0;  ///< into T_
    double power = 0.0;
  };
  Slot& slot(std::int64_t id);
  /// The slots of `id` (added where new); `fresh[i]`: pebble i was not known before.
  std::vector<Slot*> slots(std::span<const std::int64_t> id, std::vector<char>& fresh);

  std::vector<PebbleConduction> models_;
  std::vector<double> fractions_, shares_;
  std::vector<std::int64_t> counts_;
  std::uint64_t seed_;
  TrisoParticle particle_;
  std::unordered_map<std::int64_t, Slot> slot_;
  std::vector<double> T_;
};

}  // namespace pebsim::fuel
