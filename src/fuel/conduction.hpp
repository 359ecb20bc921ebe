#pragma once
/// Conduction inside one pebble (docs/fuel.md): 1D spherical, vertex-centred finite volumes,
/// implicit (Euler) in time, Dirichlet at the surface.
///
/// Nodes at r_0 = 0 < r_1 < ... < r_{n-1} = R, uniform within each zone, every zone boundary a
/// node; node i owns the control volume between the face radii r_{i -+ 1/2} (midpoints), cut
/// exactly by the zone boundaries (a boundary node owns two half volumes of two materials). The
/// flux through face i+1/2, which lies inside one zone, is
///   Q = 4 pi r_{i+1/2}^2 (K(T_i) - K(T_{i+1})) / (r_{i+1} - r_i),
/// with the zone's Kirchhoff integral K(T) = int k dT: the conductivity enters as the exact mean
/// of k(T) between the two node temperatures, and for constant k this is the usual two-point
/// flux. With a uniform source in a solid sphere the scheme is exact (the flux through r_{i+1/2}
/// is q 4/3 pi r_{i+1/2}^3 exactly); elsewhere second order (tests/fuel/conduction_test.cpp).
/// Time: m_i (h(T_i) - h(T_i^old)) / dt in enthalpy form, so the heat content changes by exactly
/// (power - surface heat flow) dt; k(T) and c_p(T) by Picard iteration to 1e-10 K.
#include <span>
#include <vector>

#include "fuel/pebble_structure.hpp"

namespace pebsim::fuel {

class PebbleConduction {
 public:
  /// `nodes` >= 3 (about; every zone gets at least 2 intervals).
  PebbleConduction(PebbleStructure structure, int nodes);

  const PebbleStructure& structure() const { return s_; }
  int nodes() const { return static_cast<int>(r_.size()); }
  const std::vector<double>& radii() const { return r_; }
  /// Uniform power density of the fuel zones for a pebble power [W/m^3] (0 without fuel).
  double power_density(double power) const;

  /// Steady profile (T holds the initial guess for k(T), size nodes()).
  void solve_steady(std::span<double> T, double surface_temperature, double power) const;
  /// One implicit step of dt from T (overwritten) with the surface held at surface_temperature.
  void step(std::span<double> T, double dt, double surface_temperature, double power) const;
  /// The same step from the profile `old`, with T (overwritten) as the first guess of the
  /// Picard iteration for k(T) and c_p(T) (e.g. the same step at a nearby surface temperature).
  void step(std::span<double> T, std::span<const double> old, double dt, double surface_temperature,
            double power) const;

  /// Heat content sum m h(T) [J] relative to a uniform `reference` temperature [K] (h from
  /// 300 K by default, materials.hpp).
  double heat_content(std::span<const double> T, double reference = 300.0) const;
  /// Constant k and c_p in every zone: a step is linear in the surface temperature.
  bool linear() const { return linear_; }
  /// Heat leaving the surface [W]: in a steady state the power; after step(), the power minus
  /// the rate of change of the heat content (old: the temperatures before the step).
  double surface_heat_flow(std::span<const double> T, std::span<const double> old, double dt,
                           double power) const;
  /// Largest temperature of a node whose control volume holds fuel (the surface without fuel).
  double max_fuel_temperature(std::span<const double> T) const;

 private:
  void solve(std::span<double> T, double dt, std::span<const double> old, double surface,
             double power) const;
  /// m c over the step (secant of the enthalpy) of node i, both half volumes [J/K].
  double capacity(int i, double T, double old) const;
  double storage(int i, double T, double old) const;

  PebbleStructure s_;
  std::vector<double> r_;          ///< node radii
  std::vector<double> face_geom_;  ///< 4 pi r_{i+1/2}^2 / (r_{i+1} - r_i), face i between i, i+1
  std::vector<int> face_zone_;     ///< zone of face i
  std::vector<int> zone_in_, zone_out_;   ///< zones of node i's inner / outer half volume
  std::vector<double> vol_in_, vol_out_;  ///< their volumes [m^3]
  std::vector<double> fuel_vol_;          ///< fuel volume of node i [m^3]
  double fuel_volume_ = 0.0;
  bool linear_ = true;  ///< constant k and c_p everywhere: one solve, no iteration
};

}  // namespace pebsim::fuel
