#pragma once
/// The pebbles' own heat as the solid's store of a transient coupled run (docs/fuel.md, "The
/// profiles as the store"; docs/coupling.md, "Transient heat books").
///
/// With temperature profiles inside the pebbles (the fuel model, simulation/fuel_temperatures),
/// each pebble's heat content after one implicit step of dt is, for given power and old profile,
/// a function of its surface temperature alone, and affine in it for constant properties:
///   H_i = alpha_i + beta_i (T_surf,i - T_in).
/// The surface temperature is the heat-weighted mean of its cells' T_s,
/// T_surf,i = sum_c (w_ic / W_i) T_s,c (cell_map.hpp heat_weight, W_i = sum_c w_ic), so giving
/// cell c the solid heat E_s,c = sum_i (w_ic / W_i)(alpha_i + beta_i (T_s,c - T_in)) makes the
/// cells' solid heat sum to exactly sum_i H_i, with no coupling between cells. With k(T) or
/// c_p(T) H_i is not affine: once the energy iteration has converged, every pebble whose surface
/// temperature has moved more than kRelinearise from its linearisation is re-linearised (a
/// secant over kSecantStep) and the iteration goes on, until none has (a secant iteration: two
/// or three refreshes), so the books close to ~1e-10 of the step's heat. (Affine: one secant over
/// kAffineSecant per step, wide so that the rounding of the two heat contents, ~1e-9 J, makes
/// beta exact to ~1e-10 J/K.)
#include <cstdint>
#include <span>
#include <utility>
#include <vector>

#include "coupling/cell_map.hpp"
#include "dem/particle_set.hpp"
#include "fluid/solid_store.hpp"

namespace pebsim::coupling {

/// What the coupler needs of the pebbles' temperature profiles (implemented by the fuel model).
class PebbleStore {
 public:
  virtual ~PebbleStore() = default;
  /// The pebbles' powers [W], particle order of `p` and `m`, for the fields `f` (their power).
  virtual std::vector<double> powers(const dem::ParticleSet& p, const CellMap& m,
                                     const fluid::Fields& f) = 0;
  /// Steady profiles at these surface temperatures [K] and powers [W]: for every pebble of `id`
  /// (`all`), or only those without a profile yet.
  virtual void start(std::span<const std::int64_t> id, std::span<const double> surface,
                     std::span<const double> power, bool all) = 0;
  /// Heat content of pebble `id` relative to a uniform `t_ref` [J] (it has a profile).
  virtual double heat(std::int64_t id, double t_ref) const = 0;
  /// Heat content relative to `t_ref` [J] after one implicit step of dt [s] from its profile now
  /// with the surface held at `surface` [K], and after the same step at `surface2` (the profile
  /// itself unchanged; called from several threads at once).
  virtual std::pair<double, double> trial_heats(std::int64_t id, double surface, double surface2,
                                                double power, double dt, double t_ref) const = 0;
  /// Whether every profile's heat after a step is exactly affine in its surface temperature
  /// (constant conductivities and heat capacities).
  virtual bool affine() const = 0;
  /// The step itself, at the converged surface temperatures.
  virtual void step(std::span<const std::int64_t> id, std::span<const double> surface,
                    std::span<const double> power, double dt) = 0;
};

/// The cells' solid heat of one transient step from the pebbles' profiles (fluid::SolidStore).
/// Made for one step from the map and powers of that step; the pebbles it holds are those with
/// a solid phase in some cell (a lone pebble keeps its heat out of the solve).
class ProfileSolidStore : public fluid::SolidStore {
 public:
  /// Kelvin: the secant step of a re-linearisation and the surface change that triggers one.
  static constexpr double kSecantStep = 1e-3, kRelinearise = 1e-4, kAffineSecant = 10.0;

  ProfileSolidStore(PebbleStore& store, const CellMap& m, const dem::ParticleSet& p,
                    std::vector<double> power, double dt, double t_in, int cells);

  void linearise(const fluid::Fields& f, std::vector<double>& a, std::vector<double>& b) override;
  bool refresh(const fluid::Fields& f) override;

  /// The pebbles held (not lone), their powers, and their surface temperatures in `f`.
  const std::vector<std::int64_t>& ids() const { return id_; }
  const std::vector<double>& power() const { return power_; }
  std::vector<double> surfaces(const fluid::Fields& f) const;
  /// Re-linearisations of single pebbles so far (the first linearisation of each counted too).
  std::int64_t linearisations() const { return linearisations_; }

 private:
  /// Linearises the pebbles whose surface temperature in `f` is more than `moved` from their
  /// linearisation's (all with a negative `moved`); how many.
  std::int64_t relinearise(const fluid::Fields& f, double moved);
  PebbleStore& store_;
  double dt_, t_in_;
  int cells_;
  std::vector<std::int64_t> id_;
  std::vector<double> power_;
  std::vector<std::size_t> offset_;  ///< into cell_, share_ per held pebble
  std::vector<int> cell_;
  std::vector<double> share_;              ///< w_ic / W_i
  std::vector<double> alpha_, beta_, at_;  ///< the linearisation and its surface temperature
  bool linearised_ = false;
  std::int64_t linearisations_ = 0;
};

}  // namespace pebsim::coupling
