#pragma once
/// Steady and implicit-transient solver of porous coolant flow and two-temperature heat transfer
/// (paper Eq. 1-9 with the SPEC's corrected exchange signs) on an r-z staggered cut-cell Grid.
///
/// Momentum on each face, eps rho [du/dt + (u.grad)u] = -eps grad p - beta (u - v) + eps rho g,
/// (+ eps mu_eff lap(u) when FlowSettings::effective_viscosity > 0: no-slip side walls, own
/// coefficient implicit, neighbouring faces lagged) is Newton-linearised in the drag and solved
/// with its pressure-gradient coefficient D_f (u_f = D_f (p_P - p_N)/dn + u_hat_f, a SIMPLE-family
/// momentum interpolation in which the only implicit momentum coupling is the face's own drag).
/// Continuity then gives one SPD pressure equation per outer iteration (CG preconditioned by a kept
/// SimplicialLDLT factorisation); the inertia term is lagged. Energy: both phases in one sparse
/// system, upwind or TVD (van Albada, upstream-only correction with the lagged psi(r)/r)
/// convection, implicit conduction, implicit exchange h_fs (T_s - T_f), wall loss through the
/// reflector; the non-linear closures iterated by an Anderson-accelerated fixed point whose steps
/// are ILUT-preconditioned BiCGSTAB solves. Factorisations are kept between solve_steady() calls
/// (warm starts in the coupled run).
///
/// Use: construct with a Grid and FluidSettings, set_porosity (and set_pebble_velocity in a
/// coupled run), then solve_steady() or step(dt) repeatedly; read fields() and summary().
///
/// In parts along the physics, each owning its state: network.hpp (faces, unknowns),
/// momentum.hpp (momentum + pressure; face drag in face_drag.hpp, Brinkman and inertia terms in
/// momentum_terms.hpp), energy.hpp (both energy equations; closures in heat_coefficients.hpp),
/// power_shape.hpp (the power map), flow_summary.hpp (integral numbers). This class holds the
/// fields and the previous time level and runs the outer iteration between the parts.
#include <memory>
#include <string>
#include <vector>

#include "fluid/fields.hpp"
#include "fluid/flow_summary.hpp"
#include "fluid/grid.hpp"
#include "fluid/settings.hpp"
#include "fluid/solve_report.hpp"

namespace pebsim::fluid {

class FlowSolver {
 public:
  /// Contract: the settings are valid (io/flow_config.cpp validates the user's values); throws
  /// pebsim::Error when they are not, e.g. a non-positive mass flow or coolant property.
  FlowSolver(Grid grid, FluidSettings settings);
  ~FlowSolver();
  FlowSolver(FlowSolver&&) noexcept;
  FlowSolver& operator=(FlowSolver&&) noexcept;

  const Grid& grid() const { return grid_; }
  const FluidSettings& settings() const { return settings_; }
  const Fields& fields() const { return fields_; }

  /// Per-cell porosity; active cells must be in (0, 1] (1: no pebbles). Recomputes the power map.
  /// solid_fraction: per cell, the true (unclamped) solid fraction >= 0 where `porosity` is
  /// clamped (the coupled run's cell map; above 1 where overlapping pebbles fill a cell smaller
  /// than a pebble); empty: 1 - porosity. A cell with less solid than
  /// min_solid_fraction (fields.hpp) has no solid phase: no power, exchange or T_s there.
  void set_porosity(std::vector<double> porosity, std::vector<double> solid_fraction = {});
  /// Replaces the power map's cell powers [W] (>= 0, none in inactive cells) by `power`, e.g. the
  /// mapped powers of the pebbles (coupling::cell_power), until the next set_porosity.
  void set_power(std::vector<double> power);
  /// Per-cell pebble diameter of the closures [m] (> 0; a bed of kinds of different radii: each
  /// cell's Sauter mean diameter); empty (the default): the settings' pebble diameter.
  void set_pebble_diameter(std::vector<double> diameter);
  /// Per-cell pebble velocity (pebble-volume weighted) [m/s]; zero by default.
  void set_pebble_velocity(std::vector<double> velocity_r, std::vector<double> velocity_z);

  /// Solves flow and heat to the settings' tolerances. Throws pebsim::Error with the last
  /// residuals when it does not converge within max_iterations.
  SolveReport solve_steady();
  /// Advances flow and heat by dt [s] (implicit Euler), iterating the non-linearities.
  SolveReport step(double dt);

  /// The solid's heat at the previous level [J per cell, relative to T_in] for the next step()
  /// only, in place of (1 - eps_old) rho_s h_s(T_s,old) V: in a coupled run the pebbles' heat
  /// mapped to the cells at their new positions (coupler.hpp), so moving pebbles carry it.
  void set_old_solid_energy(std::vector<double> energy);
  /// The new level's solid heat for the next step() (and this solver's books of it, until the
  /// step after) from `store` (solid_store.hpp; not owned, must outlive them), in place of
  /// (1 - eps) rho_s h_s(T_s) V: in a coupled run with pebble profiles, their heat content.
  void set_solid_store(SolidStore* store);
  /// The previous level's porosity and true solid fraction for the next step() only, in place of
  /// the last solve's: in a coupled run, the pebbles inserted since then counted in at the old
  /// level too, so that their appearance is not a displacement of coolant (docs/coupling.md,
  /// "Insertion in a transient run"). Both the mass and the fluid heat storage use it.
  void set_old_porosity(std::vector<double> porosity, std::vector<double> solid_fraction);
  /// The heat stored in each cell now (energy.hpp's stored_heat at the current porosity).
  StoredHeat stored_heat() const;

  /// Integral results of the current fields (after a step(): with its stored-heat rate).
  FlowSummary summary() const;

 private:
  struct Impl;
  Grid grid_;
  FluidSettings settings_;
  Fields fields_;
  std::unique_ptr<Impl> impl_;
};

}  // namespace pebsim::fluid
