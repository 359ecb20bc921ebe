#pragma once
/// Coolant -> pebbles: the fluid force of SPEC section 3 ("model A") and the surface temperature.
///
///   F_i = sum_c V_ic [ beta_c (u_c - v_i) / (1 - eps_c) - grad p_c ]
///
/// V_ic: the volume of pebble i in cell c (coupling/cell_map.hpp); u_c, grad p_c, beta_c: the
/// solver's cell-centre interstitial velocity, pressure gradient (hydrostatics included) and drag
/// coefficient; 1 - eps_c the cell's (unclamped) solid fraction. For a pebble inside one cell this
/// is V_p beta (u - v)/(1 - eps) - V_p grad p exactly; buoyancy is the hydrostatic part of
/// -V_p grad p and is never added separately.
///
/// Why the exact-volume weights rather than the pebble-centre cell or a trilinear interpolation:
/// (1) summed over the pebbles of a cell, sum_i V_ic (u_c - v_i) = (1 - eps_c) V_c (u_c - v_c),
/// so the pebbles receive exactly the drag V_c beta_c (u_c - v_c) the coolant loses in that cell
/// (Newton's third law to rounding, tested), and likewise the pressure force; (2) the force varies
/// continuously as a pebble crosses a cell face (no jump every ~2 d that would shake the bed);
/// (3) the weights are already computed for the porosity map, so it costs nothing extra.
/// The slip uses the pebble's own velocity v_i (its drag damps its own motion relative to the
/// coolant); the cell sum still equals the coolant's beta (u_c - v_c) because it is linear in v.
#include <vector>

#include "core/vec3.hpp"
#include "coupling/cell_map.hpp"
#include "dem/particle_set.hpp"
#include "fluid/fields.hpp"
#include "fluid/grid.hpp"
#include "fluid/settings.hpp"

namespace pebsim::coupling {

/// The two parts of the fluid force on each pebble [N].
/// The drag is linear in the pebble velocity: drag_i = K_i (U_i - v_i) with
/// K_i = sum_c V_ic beta_c / (1 - eps_c) and U_i the K-weighted coolant velocity at the pebble.
/// The DEM re-evaluates it every step from the pebble's current velocity with K_i and U_i frozen
/// between exchanges (dem::DemSystem::set_drag; docs/coupling.md, "Drag between exchanges").
struct FluidForces {
  std::vector<Vec3> drag;      ///< sum_c V_ic beta_c (u_c - v_i) / (1 - eps_c), at v_i now
  std::vector<Vec3> pressure;  ///< -sum_c V_ic grad p_c (buoyancy + frictional pressure force)
  std::vector<double> drag_coefficient;  ///< K_i [kg/s]
  std::vector<Vec3> drag_velocity;       ///< U_i [m/s] (no azimuthal part: u_theta = 0)
};

/// Per cell, the drag coefficient per unit solid volume, beta(eps) / (1 - eps), at the cell's
/// true porosity eps = 1 - solid_fraction (bounded below by `min_porosity`): the solver's
/// beta_c / (1 - eps_c) where it used that porosity, the drag law of `fluid` evaluated at the
/// true porosity where the solver's was clamped (a nearly empty cell at the bed's free surface,
/// an over-full cut cell); 0 without solid [kg/(m^3 s)].
std::vector<double> pebble_drag_coefficients(const CellMap& map, const fluid::Fields& f,
                                             const fluid::FluidSettings& fluid,
                                             double min_porosity);

/// Fluid force on every pebble from the fields, with the weights of `map` (made from `p`) and
/// the per-solid-volume drag coefficients `pebble_drag` (pebble_drag_coefficients).
FluidForces fluid_forces(const CellMap& map, const dem::ParticleSet& p, const fluid::Fields& f,
                         const std::vector<double>& pebble_drag);
/// The same with beta_c / (1 - eps_c) of the solver's fields (exact where no porosity was clamped).
FluidForces fluid_forces(const CellMap& map, const dem::ParticleSet& p, const fluid::Fields& f);

/// The coolant's momentum sink per cell, V_c beta_c (u_c - v_c) (r, z components) [N], summed
/// over all cells: what the drag parts above must add up to.
Vec3 coolant_drag_total(const fluid::Grid& g, const CellMap& map, const fluid::Fields& f);

/// Pebble surface temperature: the T_s of the cells the pebble overlaps, weighted by its heat
/// weights (cell_map.hpp heat_weight) [K].
std::vector<double> pebble_temperatures(const CellMap& map, const fluid::Fields& f);

}  // namespace pebsim::coupling
