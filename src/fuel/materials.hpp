#pragma once
/// Materials of the zones inside a pebble (docs/fuel.md): conductivity k(T), heat capacity c_p(T)
/// with its enthalpy, density, and the rules that mix a fuel zone's conductivity from its matrix
/// graphite and its TRISO particles.
#include <string>
#include <vector>

#include "core/named_choices.hpp"

namespace pebsim::fuel {

enum class ConductivityLaw { constant, table };
/// "constant", "table".
const NamedChoices<ConductivityLaw>& conductivity_laws();

/// The named graphite k correlations (`[fuel] graphite_conductivity_law`, docs/fuel.md).
enum class GraphiteCorrelation { gontard_nabielek, thermix_htr10 };
/// "gontard-nabielek", "thermix-htr10".
const NamedChoices<GraphiteCorrelation>& graphite_correlations();

/// k(T) of one material: a constant, or piecewise linear through (T, k) points (held constant
/// beyond the first and last point). The conduction solver uses it through the Kirchhoff
/// integral K(T) = int_0^T k dT', exact for both laws.
struct Conductivity {
  ConductivityLaw law = ConductivityLaw::constant;
  double value = 8.0;                  ///< [W/(m K)] (constant)
  std::vector<double> temperature, k;  ///< [K], [W/(m K)] (table; increasing temperatures)

  static Conductivity constant(double k);
  static Conductivity table(std::vector<double> temperature, std::vector<double> k);
  /// Unirradiated A3-27 matrix graphite (the fuel element's matrix) after Gontard & Nabielek
  /// (1990), gontard_nabielek_k: tabulated every 10 K over 273.15-2273.15 K (within 3e-5 of the
  /// formula between the points; held constant beyond).
  static Conductivity gontard_nabielek();
  /// Irradiated fuel-element matrix graphite at the fast fluence `fast_fluence` [n/m^2],
  /// thermix_htr10_k: tabulated every 10 K over 723.15-1573.15 K (450-1300 C, the correlation's
  /// range; within 3.3e-5 of the formula between the points), held constant beyond.
  static Conductivity thermix_htr10(double fast_fluence);
  bool is_constant() const { return law == ConductivityLaw::constant; }
  double at(double T) const;
  /// K(T) = int_{T_ref}^T k dT' (T_ref: the first table point, or 0) [W/m].
  double kirchhoff(double T) const;
  /// T with kirchhoff(T) = u.
  double inverse_kirchhoff(double u) const;
  /// (K(b) - K(a)) / (b - a): the exact mean of k over [a, b] (k(a) when a == b).
  double mean(double a, double b) const;
};

/// k(T) of unirradiated A3-27 matrix graphite [W/(m K)], T in K: k = 47.4 (1 - 9.7556e-4
/// (t - 100) exp(-6.0360e-4 t)), t in degrees C (Gontard & Nabielek, KFA Juelich report
/// HTA-IB-05/90, 1990): 47.4 at 100 C, ~25 at 1000 C.
double gontard_nabielek_k(double T);

/// k(T, fluence) of the fuel element's matrix graphite [W/(m K)], T in K, fast fluence Gamma in
/// n/m^2: k = 1.2768 ((0.06829 - 0.3906e-4 t) / (D + 1.931e-4 t + 0.105) + 1.228e-4 t + 0.042)
/// W/(cm K), t in C held in [450, 1300], D = Gamma / 1e25 (the sources' 1e21 per cm^2) held at
/// 2.5 above 2.5: the KFA/THERMIX correlation of the HTR-10 benchmark (IAEA-TECDOC-1694, 2013,
/// Tab. 2.9; Gao & Shi, Nucl. Eng. Des. 218 (2002) 51, sec. 3.3.4): 46.16 W/(m K) at 450 C
/// unirradiated, 33.56 at 1000 C, 22.38 at 1000 C and 2.5e25 n/m^2.
double thermix_htr10_k(double T, double fast_fluence);

enum class HeatCapacityLaw { constant, butland_maddison };
/// "constant", "butland-maddison".
const NamedChoices<HeatCapacityLaw>& heat_capacity_laws();

/// c_p(T): a constant, or nuclear graphite after Butland & Maddison (fluid/closures/
/// graphite_properties.hpp, the same formula as the coolant solver's pebble_model = "graphite").
struct HeatCapacity {
  HeatCapacityLaw law = HeatCapacityLaw::constant;
  double value = 1800.0;  ///< [J/(kg K)] (constant)
  double at(double T) const;
  /// h(T) = int_{300 K}^T c_p dT' [J/kg], exact (the Butland-Maddison polynomial integrated).
  double enthalpy(double T) const;
};

/// One zone's material.
struct Material {
  Conductivity conductivity;
  double density = 1857.0;  ///< [kg/m^3]
  HeatCapacity heat_capacity;
};

enum class MixingRule { given, maxwell_eucken, chiew_glandt };
/// "given", "maxwell-eucken", "chiew-glandt".
const NamedChoices<MixingRule>& mixing_rules();

/// Maxwell (1873) / Eucken (1932) for dispersed spheres of conductivity k_p at volume fraction
/// phi in a matrix k_m: k = k_m (2 k_m + k_p - 2 phi (k_m - k_p)) / (2 k_m + k_p + phi (k_m -
/// k_p)).
double maxwell_eucken(double k_matrix, double k_particle, double phi);
/// Chiew & Glandt, Chem. Eng. Sci. 38 (1983) 1839: k / k_m = (1 + 2 b phi + (2 b^3 - 0.1 b) phi^2
/// + 0.05 phi^3 exp(4.5 b)) / (1 - b phi), b = (k_p - k_m) / (k_p + 2 k_m); fitted to phi <= 0.64.
double chiew_glandt(double k_matrix, double k_particle, double phi);
/// The fuel zone's conductivity from its matrix: `rule` applied at every table point (the
/// constant when the matrix is constant); `given` returns the matrix unchanged.
Conductivity mixed_conductivity(MixingRule rule, const Conductivity& matrix, double k_particle,
                                double phi);

}  // namespace pebsim::fuel
