#include "fuel/bed_fuel.hpp"

#include <cassert>
#include <cmath>

#include "core/kind_draw.hpp"

namespace pebsim::fuel {

int kind_of(std::int64_t id, std::uint64_t seed, std::span<const double> fractions,
            std::span<const std::int64_t> counts) {
  return draw_kind(id, seed, fractions, counts);  // core/kind_draw.hpp, shared with the DEM's
}

BedFuel::BedFuel(const FuelSettings& s)
    : fractions_(s.fractions),
      shares_(s.power_shares),
      counts_(s.counts),
      seed_(s.seed),
      particle_(s.particle) {
  assert(!s.kinds.empty() && s.kinds.size() == s.fractions.size());
  assert(shares_.empty() || shares_.size() == s.kinds.size());
  for (const PebbleStructure& k : s.kinds) models_.emplace_back(k, s.nodes);
}

double BedFuel::power_weight(std::int64_t id) const {
  const int k = kind(id);
  if (!models_[k].structure().has_fuel()) return 0.0;
  return shares_.empty() ? 1.0 : shares_[k];
}

BedFuel::Slot& BedFuel::slot(std::int64_t id) {
  const auto [it, added] = slot_.emplace(id, Slot{});
  if (added) {
    it->second.kind = kind(id);
    it->second.offset = T_.size();
    T_.resize(T_.size() + models_[it->second.kind].nodes(), 0.0);
  }
  return it->second;
}

std::vector<BedFuel::Slot*> BedFuel::slots(std::span<const std::int64_t> id,
                                           std::vector<char>& fresh) {
  fresh.assign(id.size(), 0);
  std::vector<Slot*> s(id.size());
  for (std::size_t i = 0; i < id.size(); ++i) {
    fresh[i] = !has(id[i]);
    s[i] = &slot(id[i]);  // unordered_map references stay valid on insertion
  }
  return s;
}

void BedFuel::solve_steady(std::span<const std::int64_t> id, std::span<const double> surface,
                           std::span<const double> power, bool only_new) {
  assert(id.size() == surface.size() && id.size() == power.size());
  std::vector<char> fresh;
  const std::vector<Slot*> s = slots(id, fresh);
  const auto n = static_cast<std::int64_t>(id.size());
#pragma omp parallel for schedule(static) if (n > 512)
  for (std::int64_t i = 0; i < n; ++i) {
    if (only_new && !fresh[i]) continue;
    const PebbleConduction& m = models_[s[i]->kind];
    const std::span<double> T(T_.data() + s[i]->offset, m.nodes());
    std::fill(T.begin(), T.end(), surface[i]);
    m.solve_steady(T, surface[i], power[i]);
    s[i]->power = power[i];
  }
}

void BedFuel::step(std::span<const std::int64_t> id, std::span<const double> surface,
                   std::span<const double> power, double dt) {
  assert(id.size() == surface.size() && id.size() == power.size() && dt > 0.0);
  std::vector<char> fresh;
  const std::vector<Slot*> s = slots(id, fresh);
  const auto n = static_cast<std::int64_t>(id.size());
#pragma omp parallel for schedule(static) if (n > 512)
  for (std::int64_t i = 0; i < n; ++i) {
    const PebbleConduction& m = models_[s[i]->kind];
    const std::span<double> T(T_.data() + s[i]->offset, m.nodes());
    if (fresh[i]) {
      std::fill(T.begin(), T.end(), surface[i]);
      m.solve_steady(T, surface[i], power[i]);
    } else {
      m.step(T, dt, surface[i], power[i]);
    }
    s[i]->power = power[i];
  }
}

PebbleTemperatures BedFuel::temperatures(std::int64_t id) const {
  const Slot& s = slot_.at(id);
  const PebbleConduction& m = models_[s.kind];
  const std::span<const double> T = profile(id);
  PebbleTemperatures t;
  t.surface = T.back();
  t.centre = T.front();
  t.power = s.power;
  t.max_fuel = m.max_fuel_temperature(T);
  t.max_kernel = m.structure().has_fuel()
                     ? t.max_fuel + particle_.kernel_rise(m.power_density(t.power))
                     : t.max_fuel;
  return t;
}

std::span<const double> BedFuel::profile(std::int64_t id) const {
  const Slot& s = slot_.at(id);
  return {T_.data() + s.offset, static_cast<std::size_t>(models_[s.kind].nodes())};
}

double BedFuel::heat_content(std::span<const std::int64_t> id) const {
  double e = 0.0;
  for (const std::int64_t i : id) e += models_[slot_.at(i).kind].heat_content(profile(i));
  return e;
}

double BedFuel::heat_content(std::int64_t id, double reference) const {
  return models_[slot_.at(id).kind].heat_content(profile(id), reference);
}

std::pair<double, double> BedFuel::trial_step_heats(std::int64_t id, double surface,
                                                    double surface2, double power, double dt,
                                                    double reference) const {
  const PebbleConduction& m = models_[slot_.at(id).kind];
  const std::span<const double> now = profile(id);
  std::vector<double> T(now.begin(), now.end());
  m.step(T, now, dt, surface, power);
  const double first = m.heat_content(T, reference);
  m.step(T, now, dt, surface2, power);  // from the first's result: a few Picard iterations
  return {first, m.heat_content(T, reference)};
}

bool BedFuel::linear() const {
  for (const PebbleConduction& m : models_)
    if (!m.linear()) return false;
  return true;
}

}  // namespace pebsim::fuel
