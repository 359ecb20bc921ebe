#pragma once
/// Pebble contact law composed of independently chosen parts (SPEC section 3):
///   normal:     Hertz, F_n = (4/3) E* sqrt(R*) delta^(3/2)            (Johnson 1985, ch. 4)
///   damping:    F_d = -c sqrt(m* S_n) v_n, S_n = 2 E* sqrt(R* delta)  (Tsuji et al. 1992 form)
///               "restitution": c calibrated so that a binary collision rebounds with exactly e;
///               "liggghts":    c = 2 sqrt(5/6) |ln e| / sqrt(ln^2 e + pi^2) (LIGGGHTS hertz model)
///   tangential: spring with history, Coulomb-limited to mu F_n, stiffness either
///               "stiffness_ratio": k_t = S_n / ratio (paper Table I: k_n/k_t = 7/2), or
///               "mindlin":         k_t = 8 G* sqrt(R* delta)                   (Mindlin 1949)
///               damped like the normal direction with S_t = k_t; the Coulomb cap either
///               "spring": caps the spring alone at mu F_n, no damping while sliding (LIGGGHTS
///                         tangential_model_history), or
///               "total":  caps the total tangential force, spring plus damping, at mu F_n and
///                         sets the history so the spring gives the capped force less the
///                         damping part (LAMMPS pair gran/hertz/history, Silbert et al. 2001).
///   friction:   mu constant, or mu(T) of a table of (T, mu) points, linear between them and flat
///               outside, T the contact temperature: the mean of the two pebbles' temperatures,
///               the pebble's own at a wall (docs/dem.md, "Temperature-dependent friction").
/// Pebble-wall contacts use the same law with R* = R_i and m* = m_i.
/// The law has no rolling resistance (no rolling torque): the table acts on mu alone.
#include <array>
#include <cmath>
#include <string>
#include <vector>

#include "core/named_choices.hpp"
#include "core/vec3.hpp"

namespace pebsim::dem {

enum class DampingModel { restitution, liggghts };
enum class TangentialModel { stiffness_ratio, mindlin };
enum class FrictionCap { spring, total };
/// How an unlike pair of pebble kinds a, b gets its restitution and friction from the kinds' own
/// (docs/dem.md, "Pebble kinds"): the arithmetic mean (Project Chrono's composite DEM material,
/// ChMaterialSurfaceDEM::CompositeMaterial) or the smaller one (Yade's friction angle,
/// Ip2_FrictMat_FrictMat_FrictPhys). LIGGGHTS instead takes a per-pair matrix from the user.
enum class KindPairRule { mean, minimum };

/// Elastic constants of one material.
struct Material {
  double youngs_modulus = 1e9;  ///< E [Pa]
  double poisson_ratio = 0.3;   ///< nu [-]
};

/// What a case chooses for one kind of contact (pebble-pebble or pebble-wall).
struct ContactSettings {
  DampingModel damping = DampingModel::restitution;
  TangentialModel tangential = TangentialModel::stiffness_ratio;
  double restitution = 0.5;      ///< coefficient of restitution e, (0, 1]
  double friction = 0.2;         ///< Coulomb coefficient mu
  double stiffness_ratio = 3.5;  ///< k_n / k_t for TangentialModel::stiffness_ratio
  FrictionCap friction_cap = FrictionCap::spring;
  /// mu(T) points (T [K], mu [-]), T strictly increasing, mu >= 0; empty: mu = friction.
  std::vector<std::array<double, 2>> friction_table;
};

/// The friction coefficient as a function of the contact temperature: linear interpolation of
/// (T, mu) points, flat outside them.
class FrictionTable {
 public:
  FrictionTable() = default;
  /// Throws std::invalid_argument unless T is finite and strictly increasing and mu >= 0
  /// (the case reader names the key first).
  explicit FrictionTable(const std::vector<std::array<double, 2>>& points);
  bool empty() const { return temperature_.empty(); }
  /// mu(T) [-]; T [K].
  double operator()(double temperature) const;

 private:
  std::vector<double> temperature_, friction_;
};

/// The contact temperature of a pebble pair: the mean of the pebbles' temperatures [K].
inline double pair_contact_temperature(double ti, double tj) {
  return 0.5 * (ti + tj);
}
/// The contact temperature of a pebble on a wall: the pebble's [K].
inline double wall_contact_temperature(double ti) {
  return ti;
}

/// The registry of the contact-law choices (core/named_choices.hpp), and its names.
const NamedChoices<DampingModel>& damping_models();
const NamedChoices<TangentialModel>& tangential_models();
const NamedChoices<FrictionCap>& friction_caps();
const NamedChoices<KindPairRule>& kind_pair_rules();
/// The pair value of two kinds' values under `rule` (a == b gives a).
inline double kind_pair_value(KindPairRule rule, double a, double b) {
  if (a == b) return a;
  return rule == KindPairRule::mean ? 0.5 * (a + b) : (a < b ? a : b);
}
/// Valid names, for case-file parsing and error messages.
const std::vector<std::string>& damping_model_names();
const std::vector<std::string>& tangential_model_names();
DampingModel damping_model_from_name(const std::string& name);
TangentialModel tangential_model_from_name(const std::string& name);

/// Normal-damping coefficient c of the Tsuji form that gives restitution e for the Hertz law
/// (solves the dimensionless collision s'' = -s^1.5 - c sqrt(3/2) s^0.25 s'; exact to ~1e-6).
double calibrated_damping_coefficient(double restitution);
/// Restitution of that dimensionless collision for damping coefficient c (the forward problem).
double hertz_restitution(double damping_coefficient);

/// The evaluated constants of one contact pairing; `evaluate` is the pure per-contact kernel.
struct ContactLaw {
  double effective_modulus = 0.0;        ///< E* = 1 / ((1-nu1^2)/E1 + (1-nu2^2)/E2)
  double effective_shear_modulus = 0.0;  ///< G* = 1 / (2(2-nu1)(1+nu1)/E1 + 2(2-nu2)(1+nu2)/E2)
  double damping_coefficient = 0.0;      ///< c, normal and tangential
  double friction = 0.0;
  double tangential_stiffness_factor = 0.0;  ///< k_t = factor * sqrt(R* delta)
  double restitution = 1.0;
  /// FrictionCap::total: the Coulomb cap bounds spring plus damping (the vector kernel of
  /// dem/pair_kernel.hpp has only the spring cap: DemSystem runs the scalar loop for this one).
  bool cap_total = false;
  /// A friction table is given: DemSystem sets `friction` per contact from the contact
  /// temperature, in the scalar loop (the vector kernel has constant friction only).
  bool friction_tabled = false;
  // Derived: c sqrt(m* S_n) = normal_damping_factor sqrt(m* sqrt(R* delta)), likewise tangential.
  double normal_damping_factor = 0.0;      ///< c sqrt(2 E*)
  double tangential_damping_factor = 0.0;  ///< c sqrt(tangential_stiffness_factor)

  static ContactLaw make(const Material& a, const Material& b, const ContactSettings& s);

  /// Hertz tangent stiffness S_n = 2 E* sqrt(R* delta) [N/m].
  double normal_stiffness(double effective_radius, double overlap) const;

  /// One contact. `overlap` > 0, `normal_speed` = v_rel . n (negative when approaching),
  /// `tangential_velocity` the tangential relative velocity of the contact points, `history` the
  /// accumulated tangential displacement (updated in place). Returns the normal force magnitude
  /// (along n, on the first body) and writes the tangential force on the first body.
  double evaluate(double effective_radius, double effective_mass, double overlap,
                  double normal_speed, const Vec3& tangential_velocity, double dt, Vec3& history,
                  Vec3& tangential_force) const;

  /// Elastic energy stored in the normal spring, (8/15) E* sqrt(R*) delta^(5/2) [J].
  double normal_energy(double effective_radius, double overlap) const;
  /// Elastic energy stored in the tangential spring of history xi, k_t |xi|^2 / 2 [J].
  double tangential_energy(double effective_radius, double overlap, const Vec3& history) const {
    return 0.5 * tangential_stiffness_factor * std::sqrt(effective_radius * overlap) *
           norm2(history);
  }
  /// Hertz collision time of a head-on impact at relative speed v [s] (Johnson 1985).
  double hertz_contact_time(double effective_radius, double effective_mass, double speed) const;
};

inline double ContactLaw::normal_stiffness(double effective_radius, double overlap) const {
  return 2.0 * effective_modulus * std::sqrt(effective_radius * overlap);
}

inline double ContactLaw::evaluate(double effective_radius, double effective_mass, double overlap,
                                   double normal_speed, const Vec3& tangential_velocity, double dt,
                                   Vec3& history, Vec3& tangential_force) const {
  const double root = std::sqrt(effective_radius * overlap);
  const double elastic =
      (4.0 / 3.0) * effective_modulus * root * overlap;  // (4/3) E* sqrt(R*) d^1.5
  // One square root serves both dampings: sqrt(m* S_n) and sqrt(m* k_t) share sqrt(m* root).
  const double mass_root = std::sqrt(effective_mass * root);
  const double normal = elastic - normal_damping_factor * mass_root * normal_speed;

  const double k_t = tangential_stiffness_factor * root;
  history += tangential_velocity * dt;
  Vec3 spring = history * (-k_t);
  const double limit = friction * (normal > 0.0 ? normal : 0.0);
  if (cap_total) {
    const Vec3 damping = tangential_velocity * (tangential_damping_factor * mass_root);
    const Vec3 total = spring - damping;
    const double total2 = norm2(total);
    if (total2 > limit * limit) {  // sliding: |F_t| = mu F_n, -k_t xi - damping = F_t
      tangential_force = total * (total2 > 0.0 ? limit / std::sqrt(total2) : 0.0);
      history = k_t > 0.0 ? (tangential_force + damping) * (-1.0 / k_t) : Vec3{};
    } else {
      tangential_force = total;
    }
    return normal;
  }
  const double spring2 = norm2(spring);
  if (spring2 > limit * limit) {  // sliding: spring capped at mu F_n, no tangential damping
    const double scale = spring2 > 0.0 ? limit / std::sqrt(spring2) : 0.0;
    history *= scale;
    tangential_force = spring * scale;
  } else {
    tangential_force = spring - tangential_velocity * (tangential_damping_factor * mass_root);
  }
  return normal;
}

}  // namespace pebsim::dem
