#pragma once
// Shared by the transient heat-books tests: a loose lattice of buoyant pebbles in the mini core
// and the coolant's stored heat.
#include <cmath>

#include "coupling/coupler.hpp"
#include "dem/particle_set.hpp"

namespace pebsim::testing {

/// A loose lattice of pebbles in the mini core's cylinder (r = 0.24 m, z from -0.1 m): 8 layers
/// of ~37, well apart, so that the buoyant pebbles rise and cross cells during the transient.
inline dem::ParticleSet lattice(double radius, double density) {
  dem::ParticleSet p;
  std::int64_t id = 0;
  for (int layer = 0; layer < 8; ++layer)
    for (int i = -3; i <= 3; ++i)
      for (int j = -3; j <= 3; ++j) {
        const double x = 0.064 * i + 0.01 * (layer % 2), y = 0.064 * j;
        if (std::hypot(x, y) > 0.24 - radius - 0.005) continue;
        p.add(id++, {x, y, -0.065 + 0.066 * layer}, radius, density);
      }
  return p;
}

/// The coolant's stored heat relative to the inlet temperature [J].
inline double fluid_heat(const coupling::Coupler& cp) {
  double e = 0.0;
  for (double v : cp.solver().stored_heat().fluid) e += v;
  return e;
}

}  // namespace pebsim::testing
