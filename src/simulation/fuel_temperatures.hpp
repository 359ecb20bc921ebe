#pragma once
/// The temperatures inside the pebbles of a coupled run (docs/fuel.md): each pebble's power (its
/// share of its cells' power) and surface temperature (the exact-volume weighted cell T_s) from
/// the coupled solution, its profile by fuel::BedFuel, and the outputs (pebbles.csv columns,
/// summary.json keys, fuel_temperature_profile.csv).
#include <string>
#include <unordered_map>
#include <vector>

#include "coupling/cell_map.hpp"
#include "coupling/coupler.hpp"
#include "dem/particle_set.hpp"
#include "fluid/fields.hpp"
#include "fuel/bed_fuel.hpp"
#include "io/fuel_config.hpp"
#include "io/pebble_writers.hpp"
#include "io/run_summary.hpp"

namespace pebsim::simulation {

/// P_i = w_i sum_c V_ic q_c a_c / sum_j w_j V_jc: each cell's power shared by volume among its
/// fuel pebbles (w: the kind's power share, 1 by default; graphite pebbles w = 0; `weight` empty:
/// all are fuel of share 1). a_c = solid
/// fraction / (1 - clamped porosity): in a cell whose porosity the coupler clamped (a few
/// pebbles at the bed's edge), the pebbles get the solver's power density per unit solid
/// volume, not the clamp's token share (which stays unassigned). A cell without fuel pebbles
/// keeps its power unassigned.
std::vector<double> pebble_powers(const coupling::CellMap& m, const fluid::Fields& f,
                                  const std::vector<double>& weight = {});

/// In a transient run it is also the solid's heat store of the coupler (coupling::PebbleStore,
/// docs/fuel.md "The profiles as the store"): the coupler starts and steps the profiles.
class FuelTemperatures : public coupling::PebbleStore {
 public:
  /// `powers`: the pebbles' powers by id ([fuel] pebble_power; may be empty), scaled to
  /// `total_power` [W] when `powers.normalise`; they replace the cell share of the pebbles listed.
  /// Throws pebsim::Error (naming the file) for a listed graphite pebble with power or powers
  /// that sum to 0 W.
  FuelTemperatures(const fuel::FuelSettings& settings, bool transient,
                   const io::PebblePowerFile& powers = {}, double total_power = 0.0);

  /// As the coolant fields were updated: steady: steady profiles of every pebble; forces_only
  /// (or advance by dt <= 0): steady profiles of the pebbles not seen yet, the others keep theirs;
  /// advance: one implicit step of dt [s] of every pebble.
  void update(const dem::ParticleSet& p, const coupling::CellMap& m, const fluid::Fields& f,
              coupling::FieldUpdate how, double dt = 0.0);
  bool transient() const { return transient_; }
  /// The file's powers (scaled) by id 0 .. count - 1, 0 W for ids not listed; empty without a
  /// file. The coupler maps them onto the coolant's cells (Coupler::set_pebble_power).
  std::vector<double> listed_power_by_id(std::int64_t count) const;

  // coupling::PebbleStore (the powers as update() gives them; the kinds checked against the DEM's)
  std::vector<double> powers(const dem::ParticleSet& p, const coupling::CellMap& m,
                             const fluid::Fields& f) override;
  void start(std::span<const std::int64_t> id, std::span<const double> surface,
             std::span<const double> power, bool all) override {
    bed_.solve_steady(id, surface, power, !all);
  }
  double heat(std::int64_t id, double t_ref) const override { return bed_.heat_content(id, t_ref); }
  std::pair<double, double> trial_heats(std::int64_t id, double surface, double surface2,
                                        double power, double dt, double t_ref) const override {
    return bed_.trial_step_heats(id, surface, surface2, power, dt, t_ref);
  }
  bool affine() const override { return bed_.linear(); }
  void step(std::span<const std::int64_t> id, std::span<const double> surface,
            std::span<const double> power, double dt) override {
    bed_.step(id, surface, power, dt);
  }

  /// The per-pebble columns, in particle order (after update with the same pebbles).
  io::PebbleFuelColumns columns(const dem::ParticleSet& p) const;
  io::FuelSummary summary(const dem::ParticleSet& p, const fluid::Fields& f) const;
  /// r_m,temperature_k,zone of the pebble with the hottest fuel.
  void write_profile_csv(const std::string& path, const dem::ParticleSet& p) const;

 private:
  fuel::BedFuel bed_;
  bool transient_;
  bool dem_kinds_;  ///< FuelSettings::dem_kinds: each pebble's kind is checked against the DEM's
  std::unordered_map<std::int64_t, double> listed_;  ///< id -> power [W], scaled
};

}  // namespace pebsim::simulation
