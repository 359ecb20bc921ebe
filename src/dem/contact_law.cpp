#include "dem/contact_law.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <mutex>
#include <stdexcept>

#include "core/constants.hpp"
#include "core/error.hpp"

namespace pebsim::dem {

const NamedChoices<DampingModel>& damping_models() {
  static const NamedChoices<DampingModel> c{
      "damping model",
      {{DampingModel::restitution, "restitution"}, {DampingModel::liggghts, "liggghts"}}};
  return c;
}
const NamedChoices<TangentialModel>& tangential_models() {
  static const NamedChoices<TangentialModel> c{
      "tangential model",
      {{TangentialModel::stiffness_ratio, "stiffness_ratio"},
       {TangentialModel::mindlin, "mindlin"}}};
  return c;
}
const NamedChoices<FrictionCap>& friction_caps() {
  static const NamedChoices<FrictionCap> c{
      "friction cap", {{FrictionCap::spring, "spring"}, {FrictionCap::total, "total"}}};
  return c;
}
const NamedChoices<KindPairRule>& kind_pair_rules() {
  static const NamedChoices<KindPairRule> c{
      "kind pair rule", {{KindPairRule::mean, "mean"}, {KindPairRule::minimum, "minimum"}}};
  return c;
}
const std::vector<std::string>& damping_model_names() {
  return damping_models().names();
}
const std::vector<std::string>& tangential_model_names() {
  return tangential_models().names();
}
DampingModel damping_model_from_name(const std::string& name) {
  return damping_models().from_name(name);
}
TangentialModel tangential_model_from_name(const std::string& name) {
  return tangential_models().from_name(name);
}

FrictionTable::FrictionTable(const std::vector<std::array<double, 2>>& points) {
  for (std::size_t k = 0; k < points.size(); ++k) {
    const double t = points[k][0], mu = points[k][1];
    if (!std::isfinite(t) || (k > 0 && !(t > points[k - 1][0])))
      throw std::invalid_argument(
          fmt::format("point {} has temperature {} K: temperatures must be finite and strictly "
                      "increasing",
                      k + 1, t));
    if (!(std::isfinite(mu) && mu >= 0.0))
      throw std::invalid_argument(
          fmt::format("point {} has friction {}: friction must be a finite value >= 0", k + 1, mu));
    temperature_.push_back(t);
    friction_.push_back(mu);
  }
}

double FrictionTable::operator()(double temperature) const {
  const std::size_t n = temperature_.size();
  if (temperature <= temperature_[0]) return friction_[0];
  if (temperature >= temperature_[n - 1]) return friction_[n - 1];
  const auto hi = static_cast<std::size_t>(
      std::upper_bound(temperature_.begin(), temperature_.end(), temperature) -
      temperature_.begin());
  const std::size_t lo = hi - 1;
  const double w = (temperature - temperature_[lo]) / (temperature_[hi] - temperature_[lo]);
  return friction_[lo] + w * (friction_[hi] - friction_[lo]);
}

double hertz_restitution(double c) {
  // s'' = -s^1.5 - C s^0.25 s', s(0) = 0, s'(0) = 1; e = -s'(t_end) where s returns to 0.
  // C = c sqrt(3/2) because sqrt(m S_n) = sqrt(3/2 m K) delta^(1/4) with K = (4/3) E* sqrt(R*).
  const double C = c * std::sqrt(1.5);
  auto accel = [C](double s, double v) {
    const double sp = s > 0.0 ? s : 0.0;
    return -sp * std::sqrt(sp) - C * std::sqrt(std::sqrt(sp)) * v;
  };
  double s = 0.0, v = 1.0;
  const double h = 2e-4;
  for (int step = 0; step < 1000000; ++step) {
    const double k1s = v, k1v = accel(s, v);
    const double k2s = v + 0.5 * h * k1v, k2v = accel(s + 0.5 * h * k1s, v + 0.5 * h * k1v);
    const double k3s = v + 0.5 * h * k2v, k3v = accel(s + 0.5 * h * k2s, v + 0.5 * h * k2v);
    const double k4s = v + h * k3v, k4v = accel(s + h * k3s, v + h * k3v);
    const double s_new = s + h / 6.0 * (k1s + 2 * k2s + 2 * k3s + k4s);
    const double v_new = v + h / 6.0 * (k1v + 2 * k2v + 2 * k3v + k4v);
    if (s_new <= 0.0 && step > 0) {
      // Linear interpolation of v at the crossing s = 0.
      const double f = s / (s - s_new);
      return -(v + f * (v_new - v));
    }
    s = s_new, v = v_new;
  }
  return 0.0;
}

double calibrated_damping_coefficient(double restitution) {
  if (!(restitution > 0.0 && restitution <= 1.0))
    fail("restitution coefficient {} must be in (0, 1]", restitution);
  if (restitution == 1.0) return 0.0;
  static std::mutex mutex;
  static std::map<double, double> cache;
  std::lock_guard lock(mutex);
  if (auto it = cache.find(restitution); it != cache.end()) return it->second;
  double lo = 0.0, hi = 1.0;
  while (hertz_restitution(hi) > restitution) hi *= 2.0;
  for (int it = 0; it < 50; ++it) {
    const double mid = 0.5 * (lo + hi);
    (hertz_restitution(mid) > restitution ? lo : hi) = mid;
  }
  return cache[restitution] = 0.5 * (lo + hi);
}

ContactLaw ContactLaw::make(const Material& a, const Material& b, const ContactSettings& s) {
  ContactLaw law;
  law.effective_modulus = 1.0 / ((1.0 - a.poisson_ratio * a.poisson_ratio) / a.youngs_modulus +
                                 (1.0 - b.poisson_ratio * b.poisson_ratio) / b.youngs_modulus);
  law.effective_shear_modulus =
      1.0 / (2.0 * (2.0 - a.poisson_ratio) * (1.0 + a.poisson_ratio) / a.youngs_modulus +
             2.0 * (2.0 - b.poisson_ratio) * (1.0 + b.poisson_ratio) / b.youngs_modulus);
  law.friction = s.friction;
  law.restitution = s.restitution;
  law.cap_total = s.friction_cap == FrictionCap::total;
  law.friction_tabled = !s.friction_table.empty();
  if (s.damping == DampingModel::restitution) {
    law.damping_coefficient = calibrated_damping_coefficient(s.restitution);
  } else {
    const double l = std::log(s.restitution);
    law.damping_coefficient = 2.0 * std::sqrt(5.0 / 6.0) * std::abs(l) / std::sqrt(l * l + pi * pi);
  }
  law.tangential_stiffness_factor = s.tangential == TangentialModel::mindlin
                                        ? 8.0 * law.effective_shear_modulus
                                        : 2.0 * law.effective_modulus / s.stiffness_ratio;
  law.normal_damping_factor = law.damping_coefficient * std::sqrt(2.0 * law.effective_modulus);
  law.tangential_damping_factor =
      law.damping_coefficient * std::sqrt(law.tangential_stiffness_factor);
  return law;
}

double ContactLaw::normal_energy(double effective_radius, double overlap) const {
  return 8.0 / 15.0 * effective_modulus * std::sqrt(effective_radius) * std::pow(overlap, 2.5);
}

double ContactLaw::hertz_contact_time(double effective_radius, double effective_mass,
                                      double speed) const {
  return 2.868 * std::pow(effective_mass * effective_mass /
                              (effective_radius * effective_modulus * effective_modulus * speed),
                          0.2);
}

}  // namespace pebsim::dem
