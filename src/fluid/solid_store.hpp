#pragma once
/// The solid's heat of a transient step supplied from outside the coolant solver (docs/fuel.md,
/// "The profiles as the store"): in a coupled run with temperature profiles inside the pebbles,
/// the pebbles' own heat content after the step, which the coupler gives per cell as an affine
/// function of the cell's solid temperature,
///   E_s,c = a_c + b_c (T_s,c - T_in)   [J],
/// linearised at the step's first iterate and re-linearised where T_s has moved (the pebbles'
/// conductivity and heat capacity may depend on temperature: the energy iteration converges on
/// one linearisation, then asks the store to refresh it at the converged T_s and goes on until
/// nothing changes). It replaces the lumped
/// (1 - eps) rho_s h_s(T_s) V of the new level; the old level's solid heat still comes from
/// FlowSolver::set_old_solid_energy.
#include <vector>

#include "fluid/fields.hpp"

namespace pebsim::fluid {

class SolidStore {
 public:
  virtual ~SolidStore() = default;
  /// a [J] and b [J/K] of every cell (cell_count each; 0 where a cell has no solid phase) of the
  /// current linearisation; the first call makes it at the solid temperatures of `f` (the step's
  /// first iterate; its power is the step's).
  virtual void linearise(const Fields& f, std::vector<double>& a, std::vector<double>& b) = 0;
  /// Re-linearises where the solid temperatures of `f` have moved from the linearisation's;
  /// whether anything changed (false: a + b T_s is the solid's heat at f to the store's accuracy).
  virtual bool refresh(const Fields& f) = 0;
};

}  // namespace pebsim::fluid
