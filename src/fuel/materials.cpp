#include "fuel/materials.hpp"

#include <algorithm>
#include <cassert>
#include <cmath>

#include "fluid/closures/graphite_properties.hpp"

namespace pebsim::fuel {

const NamedChoices<ConductivityLaw>& conductivity_laws() {
  static const NamedChoices<ConductivityLaw> c{
      "conductivity law",
      {{ConductivityLaw::constant, "constant"}, {ConductivityLaw::table, "table"}}};
  return c;
}

const NamedChoices<GraphiteCorrelation>& graphite_correlations() {
  static const NamedChoices<GraphiteCorrelation> c{
      "graphite conductivity law",
      {{GraphiteCorrelation::gontard_nabielek, "gontard-nabielek"},
       {GraphiteCorrelation::thermix_htr10, "thermix-htr10"}}};
  return c;
}

const NamedChoices<HeatCapacityLaw>& heat_capacity_laws() {
  static const NamedChoices<HeatCapacityLaw> c{
      "heat capacity law",
      {{HeatCapacityLaw::constant, "constant"},
       {HeatCapacityLaw::butland_maddison, "butland-maddison"}}};
  return c;
}

const NamedChoices<MixingRule>& mixing_rules() {
  static const NamedChoices<MixingRule> c{"fuel-zone mixing rule",
                                          {{MixingRule::given, "given"},
                                           {MixingRule::maxwell_eucken, "maxwell-eucken"},
                                           {MixingRule::chiew_glandt, "chiew-glandt"}}};
  return c;
}

Conductivity Conductivity::constant(double k) {
  assert(k > 0.0);
  Conductivity c;
  c.value = k;
  return c;
}

Conductivity Conductivity::table(std::vector<double> temperature, std::vector<double> k) {
  assert(temperature.size() == k.size() && !k.empty());
  Conductivity c;
  c.law = ConductivityLaw::table;
  c.temperature = std::move(temperature);
  c.k = std::move(k);
  return c;
}

double gontard_nabielek_k(double T) {
  const double t = T - 273.15;  // the fit is in degrees C
  return 47.4 * (1.0 - 9.7556e-4 * (t - 100.0) * std::exp(-6.0360e-4 * t));
}

Conductivity Conductivity::gontard_nabielek() {
  std::vector<double> T, k;
  for (int n = 0; n <= 200; ++n) {
    T.push_back(273.15 + 10.0 * n);
    k.push_back(gontard_nabielek_k(T.back()));
  }
  return table(std::move(T), std::move(k));
}

double thermix_htr10_k(double T, double fast_fluence) {
  // KFA/THERMIX fuel-element matrix graphite (IAEA-TECDOC-1694 Tab. 2.9; Gao & Shi 2002).
  const double t = std::clamp(T - 273.15, 450.0, 1300.0);  // [C]; 450 held as printed
  const double D = std::min(fast_fluence / 1e25, 2.5);     // [1e21 cm^-2]; 2.5 held as printed
  const double w_per_cm_k =
      ((-0.3906e-4 * t + 0.06829) / (D + 1.931e-4 * t + 0.105) + 1.228e-4 * t + 0.042) * 1.2768;
  return 100.0 * w_per_cm_k;
}

Conductivity Conductivity::thermix_htr10(double fast_fluence) {
  std::vector<double> T, k;
  for (int n = 0; n <= 85; ++n) {
    T.push_back(723.15 + 10.0 * n);
    k.push_back(thermix_htr10_k(T.back(), fast_fluence));
  }
  return table(std::move(T), std::move(k));
}

double Conductivity::at(double T) const {
  if (is_constant()) return value;
  const auto& t = temperature;
  if (T <= t.front()) return k.front();
  if (T >= t.back()) return k.back();
  const auto j = static_cast<std::size_t>(std::upper_bound(t.begin(), t.end(), T) - t.begin());
  const double w = (T - t[j - 1]) / (t[j] - t[j - 1]);
  return k[j - 1] + w * (k[j] - k[j - 1]);
}

double Conductivity::kirchhoff(double T) const {
  if (is_constant()) return value * T;
  const auto& t = temperature;
  if (T <= t.front()) return k.front() * (T - t.front());
  double u = 0.0;
  for (std::size_t j = 1; j < t.size(); ++j) {
    const double b = std::min(T, t[j]);
    // Trapezoid of the linear piece from t[j-1] to b (exact for piecewise linear k).
    u += 0.5 * (k[j - 1] + at(b)) * (b - t[j - 1]);
    if (T <= t[j]) return u;
  }
  return u + k.back() * (T - t.back());
}

double Conductivity::inverse_kirchhoff(double u) const {
  if (is_constant()) return u / value;
  // K is strictly increasing (k > 0): bracket and bisect to rounding.
  double lo = temperature.front() - 1.0, hi = temperature.back() + 1.0;
  while (kirchhoff(lo) > u) lo -= 2.0 * (hi - lo);
  while (kirchhoff(hi) < u) hi += 2.0 * (hi - lo);
  for (int it = 0; it < 200 && hi - lo > 1e-13 * std::max(1.0, std::abs(hi)); ++it) {
    const double mid = 0.5 * (lo + hi);
    (kirchhoff(mid) < u ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

double Conductivity::mean(double a, double b) const {
  if (is_constant()) return value;
  if (std::abs(b - a) < 1e-9 * std::max(1.0, std::abs(a))) return at(0.5 * (a + b));
  return (kirchhoff(b) - kirchhoff(a)) / (b - a);
}

double HeatCapacity::at(double T) const {
  return law == HeatCapacityLaw::butland_maddison ? fluid::GraphiteSpecificHeat::evaluate({}, T)
                                                  : value;
}

namespace {
/// int c_p dT of Butland & Maddison's polynomial (graphite_properties.hpp), up to a constant.
double butland_maddison_antiderivative(double t) {
  return 4184.0 * (0.54212 * t - 0.5 * 2.42667e-6 * t * t - 90.2725 * std::log(t) + 43449.3 / t -
                   0.5 * 1.59309e7 / (t * t) + 1.43688e9 / (3.0 * t * t * t));
}
double butland_maddison_enthalpy(double T) {
  using G = fluid::GraphiteSpecificHeat;
  const double t = std::clamp(T, G::t_min, G::t_max);
  // Outside the validity range c_p is held at its end value (as G::evaluate clamps).
  return butland_maddison_antiderivative(t) - butland_maddison_antiderivative(300.0) +
         G::evaluate({}, t) * (T - t);
}
}  // namespace

double HeatCapacity::enthalpy(double T) const {
  return law == HeatCapacityLaw::butland_maddison ? butland_maddison_enthalpy(T)
                                                  : value * (T - 300.0);
}

double maxwell_eucken(double km, double kp, double phi) {
  return km * (2.0 * km + kp - 2.0 * phi * (km - kp)) / (2.0 * km + kp + phi * (km - kp));
}

double chiew_glandt(double km, double kp, double phi) {
  const double b = (kp - km) / (kp + 2.0 * km);
  const double num = 1.0 + 2.0 * b * phi + (2.0 * b * b * b - 0.1 * b) * phi * phi +
                     0.05 * phi * phi * phi * std::exp(4.5 * b);
  return km * num / (1.0 - b * phi);
}

Conductivity mixed_conductivity(MixingRule rule, const Conductivity& matrix, double k_particle,
                                double phi) {
  if (rule == MixingRule::given) return matrix;
  auto mix = [&](double km) {
    return rule == MixingRule::maxwell_eucken ? maxwell_eucken(km, k_particle, phi)
                                              : chiew_glandt(km, k_particle, phi);
  };
  Conductivity c = matrix;
  c.value = mix(matrix.value);
  for (double& k : c.k) k = mix(k);
  return c;
}

}  // namespace pebsim::fuel
