#pragma once
/// The coupled fluid and solid energy equations of the coolant solver.
///
/// Both phases in one sparse system with theta = T - T_in interleaved (fluid 2k, solid 2k + 1):
/// upwind or TVD (van Albada, upstream-only correction with the lagged psi(r)/r) convection with
/// the momentum part's mass fluxes, implicit conduction with the effective conductivities of
/// heat_coefficients.hpp, implicit exchange h_fs (T_s - T_f), the power into the solid, wall loss
/// through the reflector, implicit-Euler storage in conservative form (E_new - E_old) / dt in a
/// transient step. The non-linear closures are
/// iterated by an Anderson-accelerated fixed point whose steps are BiCGSTAB solves preconditioned
/// by a kept (possibly stale) ILUT factorisation. The state owned here: that factorisation and the
/// Anderson history.
#include <Eigen/IterativeLinearSolvers>
#include <Eigen/SparseCore>
#include <vector>

#include "fluid/iterative.hpp"
#include "fluid/network.hpp"
#include "fluid/solve_report.hpp"

namespace pebsim::fluid {

class EnergySolver {
 public:
  /// Solves the energy equations to `limits.energy_tolerance` for the mass fluxes of the links:
  /// the fixed point theta <- theta + M^-1 (b(theta) - A(theta) theta), M a factorisation of A at
  /// some earlier iterate, accelerated by Anderson mixing. With M = A this step is exactly a
  /// Picard iteration (deferred TVD correction, lagged k_eff and properties), so the converged
  /// answer is the same; M is reused while it converges well and refreshed when it does not.
  /// Updates f's temperatures and heat transfer coefficient; returns the last max |dT| [K] (also
  /// in r.temperature_change) and counts iterations into `iterations` (at most
  /// limits.max_iterations). Throws pebsim::Error when the linear solve fails or diverges.
  double solve(const Problem& p, Fields& f, const std::vector<double>& mass_flux, double dt,
               const TimeLevel& old, const SolverSettings& limits, int& iterations, Residuals& r);

  int factorizations() const { return factorizations_; }

 private:
  using SparseMatrix = Eigen::SparseMatrix<double>;
  void refresh(const SparseMatrix& a);

  Eigen::IncompleteLUT<double> ilu_;
  bool ilu_valid_ = false;
  AndersonMixer anderson_{12};
  int factorizations_ = 0;
};

/// h_s(T) = int_{T_ref}^{T} c_s(T') dT' of the pebble material [J/kg] (exact for a constant c_s,
/// 8-point Gauss-Legendre for the graphite law).
double solid_enthalpy(const PebbleMaterial& m, double T, double T_ref);

/// The heat stored in each cell relative to the inlet temperature [J]: fluid eps rho c (T_f -
/// T_in) V (coolant properties at f's T_f), solid (1 - eps) rho_s h_s(T_s) V where the cell has a
/// solid phase (fields.hpp has_solid: the true `solid_fraction`, or 1 - eps where it is empty),
/// for `porosity` and `solid_fraction` (f's or an earlier level's); 0 outside the unknowns. The
/// books of the transient energy equations (docs/flow.md, "Transient"). With `store`, the solid's
/// is instead the store's a + b (T_s - T_in) (solid_store.hpp).
StoredHeat stored_heat(const Problem& p, const Fields& f, const std::vector<double>& porosity,
                       const std::vector<double>& solid_fraction, SolidStore* store = nullptr);

/// The energy equations linearised at the current temperatures, A theta = b (exposed for tests).
struct EnergySystem {
  Eigen::SparseMatrix<double> a;
  Eigen::VectorXd rhs;
};

/// Also sets f's cell-centre velocities and heat transfer coefficient.
EnergySystem assemble_energy(const Problem& p, Fields& f, const std::vector<double>& mass_flux,
                             double dt, const TimeLevel& old);

}  // namespace pebsim::fluid
