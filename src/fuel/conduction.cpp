#include "fuel/conduction.hpp"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <numbers>

#include "core/constants.hpp"

namespace pebsim::fuel {

namespace {
/// Intervals per zone: proportional to its thickness, at least 2, summing to `total` where the
/// minimum allows.
std::vector<int> zone_intervals(const PebbleStructure& s, int total) {
  const double R = s.radius();
  std::vector<int> n;
  for (std::size_t k = 0; k < s.zones.size(); ++k) {
    const double t = s.zones[k].outer_radius - s.inner_radius(k);
    n.push_back(std::max(2, static_cast<int>(std::lround(total * t / R))));
  }
  int sum = 0;
  for (int v : n) sum += v;
  auto thickest = std::max_element(n.begin(), n.end());
  *thickest = std::max(2, *thickest + total - sum);
  return n;
}

bool is_linear(const Material& m) {
  return m.conductivity.is_constant() && m.heat_capacity.law == HeatCapacityLaw::constant;
}

/// Solves the tridiagonal system lower[i] x[i-1] + diag[i] x[i] + upper[i] x[i+1] = rhs[i].
void thomas(std::vector<double>& lower, std::vector<double>& diag, std::vector<double>& upper,
            std::vector<double>& rhs, std::span<double> x) {
  const std::size_t n = diag.size();
  for (std::size_t i = 1; i < n; ++i) {
    const double w = lower[i] / diag[i - 1];
    diag[i] -= w * upper[i - 1];
    rhs[i] -= w * rhs[i - 1];
  }
  x[n - 1] = rhs[n - 1] / diag[n - 1];
  for (std::size_t i = n - 1; i-- > 0;) x[i] = (rhs[i] - upper[i] * x[i + 1]) / diag[i];
}
}  // namespace

PebbleConduction::PebbleConduction(PebbleStructure structure, int nodes)
    : s_(std::move(structure)) {
  s_.check();
  assert(nodes >= 3);
  const std::vector<int> n = zone_intervals(s_, nodes - 1);
  r_.push_back(0.0);
  for (std::size_t k = 0; k < s_.zones.size(); ++k) {
    const double a = s_.inner_radius(k), b = s_.zones[k].outer_radius;
    for (int m = 1; m <= n[k]; ++m) {
      r_.push_back(m == n[k] ? b : a + (b - a) * m / n[k]);
      face_zone_.push_back(static_cast<int>(k));
    }
    linear_ = linear_ && is_linear(s_.zones[k].material);
  }
  const std::size_t nn = r_.size();
  std::vector<double> face(nn - 1);
  for (std::size_t i = 0; i + 1 < nn; ++i) {
    face[i] = 0.5 * (r_[i] + r_[i + 1]);
    face_geom_.push_back(4.0 * std::numbers::pi * face[i] * face[i] / (r_[i + 1] - r_[i]));
  }
  for (std::size_t i = 0; i < nn; ++i) {
    const double lo = i == 0 ? 0.0 : face[i - 1], hi = i + 1 == nn ? r_[i] : face[i];
    zone_in_.push_back(face_zone_[i == 0 ? 0 : i - 1]);
    zone_out_.push_back(face_zone_[std::min(i, nn - 2)]);
    vol_in_.push_back(sphere_volume(r_[i]) - sphere_volume(lo));
    vol_out_.push_back(sphere_volume(hi) - sphere_volume(r_[i]));
    double fuel = 0.0;
    if (s_.zones[zone_in_[i]].role == ZoneRole::fuel) fuel += vol_in_[i];
    if (s_.zones[zone_out_[i]].role == ZoneRole::fuel) fuel += vol_out_[i];
    fuel_vol_.push_back(fuel);
    fuel_volume_ += fuel;
  }
}

double PebbleConduction::power_density(double power) const {
  return fuel_volume_ > 0.0 ? power / fuel_volume_ : 0.0;
}

double PebbleConduction::capacity(int i, double T, double old) const {
  double c = 0.0;
  for (const auto& [zone, vol] :
       {std::pair{zone_in_[i], vol_in_[i]}, {zone_out_[i], vol_out_[i]}}) {
    const Material& m = s_.zones[zone].material;
    const double cp =
        std::abs(T - old) > 1e-9 * std::max(1.0, std::abs(old))
            ? (m.heat_capacity.enthalpy(T) - m.heat_capacity.enthalpy(old)) / (T - old)
            : m.heat_capacity.at(0.5 * (T + old));
    c += m.density * vol * cp;
  }
  return c;
}

double PebbleConduction::storage(int i, double T, double old) const {
  double e = 0.0;
  for (const auto& [zone, vol] :
       {std::pair{zone_in_[i], vol_in_[i]}, {zone_out_[i], vol_out_[i]}}) {
    const Material& m = s_.zones[zone].material;
    e += m.density * vol * (m.heat_capacity.enthalpy(T) - m.heat_capacity.enthalpy(old));
  }
  return e;
}

void PebbleConduction::solve(std::span<double> T, double dt, std::span<const double> old,
                             double surface, double power) const {
  const int n = nodes();
  assert(static_cast<int>(T.size()) == n);
  const double q = power_density(power);
  std::vector<double> lower(n), diag(n), upper(n), rhs(n), guess(T.begin(), T.end());
  for (int it = 0; it < 200; ++it) {
    std::fill(lower.begin(), lower.end(), 0.0);
    std::fill(upper.begin(), upper.end(), 0.0);
    for (int i = 0; i < n - 1; ++i) {
      diag[i] = 0.0;
      rhs[i] = q * fuel_vol_[i];
      if (dt > 0.0) {
        const double c = capacity(i, guess[i], old[i]) / dt;
        diag[i] += c;
        rhs[i] += c * old[i];
      }
    }
    for (int f = 0; f < n - 1; ++f) {
      const double g = face_geom_[f] *
                       s_.zones[face_zone_[f]].material.conductivity.mean(guess[f], guess[f + 1]);
      diag[f] += g;
      upper[f] -= g;
      if (f + 1 < n - 1) diag[f + 1] += g, lower[f + 1] -= g;
    }
    diag[n - 1] = 1.0, lower[n - 1] = 0.0, rhs[n - 1] = surface;
    thomas(lower, diag, upper, rhs, T);
    double change = 0.0;
    for (int i = 0; i < n; ++i) change = std::max(change, std::abs(T[i] - guess[i]));
    if (linear_ || change < 1e-10) return;
    std::copy(T.begin(), T.end(), guess.begin());
  }
}

void PebbleConduction::solve_steady(std::span<double> T, double surface, double power) const {
  solve(T, 0.0, T, surface, power);
}

void PebbleConduction::step(std::span<double> T, double dt, double surface, double power) const {
  assert(dt > 0.0);
  const std::vector<double> old(T.begin(), T.end());
  solve(T, dt, old, surface, power);
}

void PebbleConduction::step(std::span<double> T, std::span<const double> old, double dt,
                            double surface, double power) const {
  assert(dt > 0.0 && T.size() == old.size());
  solve(T, dt, old, surface, power);
}

double PebbleConduction::heat_content(std::span<const double> T, double reference) const {
  double e = 0.0;
  for (int i = 0; i < nodes(); ++i) e += storage(i, T[i], reference);
  return e;
}

double PebbleConduction::surface_heat_flow(std::span<const double> T, std::span<const double> old,
                                           double dt, double power) const {
  const int s = nodes() - 1, f = s - 1;
  const Conductivity& k = s_.zones[face_zone_[f]].material.conductivity;
  double q = face_geom_[f] * (k.kirchhoff(T[f]) - k.kirchhoff(T[s]));
  q += power_density(power) * fuel_vol_[s];
  if (dt > 0.0) q -= storage(s, T[s], old[s]) / dt;
  return q;
}

double PebbleConduction::max_fuel_temperature(std::span<const double> T) const {
  double m = -1e300;
  for (int i = 0; i < nodes(); ++i)
    if (fuel_vol_[i] > 0.0) m = std::max(m, T[i]);
  return m > -1e300 ? m : T[nodes() - 1];
}

}  // namespace pebsim::fuel
