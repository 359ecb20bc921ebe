#pragma once
/// The drag of the porous bed on the coolant: the one place where the momentum exchange
/// coefficient beta is evaluated, on a momentum face (from its cells' porosity, properties and the
/// slip between coolant and pebbles) and at a cell centre (outputs, and the force on the pebbles).
#include <vector>

#include "fluid/closures/coolant_properties.hpp"
#include "fluid/closures/ergun_drag.hpp"
#include "fluid/network.hpp"

namespace pebsim::fluid {

/// beta and d beta / d|slip| of the chosen law at porosity eps (zero in clear fluid, eps >= 1).
DragCoefficient drag(DragLaw law, double eps, double slip, double rho, double mu, double d);

/// The drag law of each cell: FlowSettings::drag, or the law `drag_regions` gives the cell's
/// region (cell_region). Empty when no region names a law (every cell then uses `drag`).
std::vector<DragLaw> cell_drag_laws(const Grid& g, const FlowSettings& s);

/// The drag on one face for the current velocities: beta of the two half-cells in series (each at
/// its own porosity, law and coolant properties; beta_f = eps_f^2 mean(beta_c / eps_c^2), see
/// face_drag.cpp), with eps_f and rho the face means of the two cells.
struct FaceDrag {
  DragCoefficient drag;
  double eps = 0.0;            ///< face porosity
  double rho = 0.0;            ///< face coolant density [kg/m^3]
  double slip_normal = 0.0;    ///< u - v normal to the face [m/s]
  double slip = 0.0;           ///< |u - v| with the tangential part from the cell centres [m/s]
  double pebble_normal = 0.0;  ///< v normal to the face [m/s]
  /// The share of the face's drag pressure drop (dn beta slip_normal / eps) across the half-cell
  /// of link cell p (its beta_c / eps_c^2 of the sum; 1/2 on a boundary face or without drag):
  /// how update_derived places the face pressure between the two cell centres.
  double share_p = 0.5;
};

/// Reads f's face velocities, cell-centre velocities, porosity and pebble velocities. laws: per
/// cell (cell_drag_laws; null or empty: s.flow.drag); on a face between cells of different laws
/// each half-cell resists with its own law.
FaceDrag face_drag(const Link& l, const Fields& f, const std::vector<CoolantState>& props,
                   const FluidSettings& s, const std::vector<DragLaw>* laws = nullptr);

/// beta at the centre of active cell c from the cell-centre slip.
double cell_drag_coefficient(int c, const Fields& f, const std::vector<CoolantState>& props,
                             const FluidSettings& s, const std::vector<DragLaw>* laws = nullptr);

}  // namespace pebsim::fluid
