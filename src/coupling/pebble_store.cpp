#include "coupling/pebble_store.hpp"

#include <cmath>

namespace pebsim::coupling {

ProfileSolidStore::ProfileSolidStore(PebbleStore& store, const CellMap& m,
                                     const dem::ParticleSet& p, std::vector<double> power,
                                     double dt, double t_in, int cells)
    : store_(store), dt_(dt), t_in_(t_in), cells_(cells) {
  offset_.push_back(0);
  for (std::size_t i = 0; i < p.size(); ++i) {
    const double weight = heat_volume(m, i);
    if (!(weight > 0.0)) continue;  // a lone pebble: out of the solve, its profile kept
    for (auto k = m.offset[i]; k < m.offset[i + 1]; ++k)
      if (const double w = heat_weight(m, k); w > 0.0) {
        cell_.push_back(m.cell[k]);
        share_.push_back(w / weight);
      }
    offset_.push_back(cell_.size());
    id_.push_back(p.id[i]);
    power_.push_back(power[i]);
  }
  alpha_.assign(id_.size(), 0.0);
  beta_.assign(id_.size(), 0.0);
  at_.assign(id_.size(), 0.0);
}

std::vector<double> ProfileSolidStore::surfaces(const fluid::Fields& f) const {
  std::vector<double> t(id_.size(), 0.0);
  for (std::size_t i = 0; i < id_.size(); ++i)
    for (auto k = offset_[i]; k < offset_[i + 1]; ++k)
      t[i] += share_[k] * f.solid_temperature[cell_[k]];
  return t;
}

std::int64_t ProfileSolidStore::relinearise(const fluid::Fields& f, double moved) {
  const std::vector<double> surface = surfaces(f);
  // Affine (constant properties): one secant per step is exact, wide against rounding.
  const double step = store_.affine() ? kAffineSecant : kSecantStep;
  const auto n = static_cast<std::int64_t>(id_.size());
  std::int64_t count = 0;
#pragma omp parallel for schedule(dynamic, 64) reduction(+ : count) if (n > 512)
  for (std::int64_t i = 0; i < n; ++i) {
    if (moved >= 0.0 && std::abs(surface[i] - at_[i]) <= moved) continue;
    const double t0 = surface[i], t1 = t0 + step;
    const auto [h0, h1] = store_.trial_heats(id_[i], t0, t1, power_[i], dt_, t_in_);
    beta_[i] = (h1 - h0) / step;
    alpha_[i] = h0 - beta_[i] * (t0 - t_in_);
    at_[i] = t0;
    ++count;
  }
  linearisations_ += count;
  return count;
}

bool ProfileSolidStore::refresh(const fluid::Fields& f) {
  if (store_.affine() || !linearised_) return false;
  return relinearise(f, kRelinearise) > 0;
}

void ProfileSolidStore::linearise(const fluid::Fields& f, std::vector<double>& a,
                                  std::vector<double>& b) {
  if (!linearised_) relinearise(f, -1.0);
  linearised_ = true;
  a.assign(static_cast<std::size_t>(cells_), 0.0);
  b.assign(static_cast<std::size_t>(cells_), 0.0);
  for (std::size_t i = 0; i < id_.size(); ++i)
    for (auto k = offset_[i]; k < offset_[i + 1]; ++k) {
      a[cell_[k]] += share_[k] * alpha_[i];
      b[cell_[k]] += share_[k] * beta_[i];
    }
}

}  // namespace pebsim::coupling
