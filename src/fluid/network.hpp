#pragma once
/// The flow network of FlowSolver on a staggered Grid: one Link per open face that carries flow
/// (interior, inlet, outlet), the numbering of the active cells' unknowns, the previous time level
/// of a transient step, and the small helpers that the momentum, energy and summary parts share.
#include <vector>

#include "fluid/closures/coolant_properties.hpp"
#include "fluid/fields.hpp"
#include "fluid/grid.hpp"
#include "fluid/settings.hpp"
#include "fluid/solid_store.hpp"

namespace pebsim::fluid {

enum class LinkKind { interior, inlet, outlet };

/// One face that carries flow: between cells p and n (normal from p to n), or a boundary face.
struct Link {
  /// Axial links always point up (p below n). A boundary link has one cell: p = -1 on the floor,
  /// n = -1 at the top (inlet on the floor and outlet at the top for upward flow, the reverse
  /// for downward flow).
  int p = -1, n = -1;
  LinkKind kind = LinkKind::interior;
  bool axial = false;  ///< u_z face (else u_r)
  int face = 0;        ///< index into velocity_z (axial) or velocity_r
  double area = 0.0;   ///< open area [m^2]
  double dn = 0.0;     ///< centre-to-centre (or centre-to-face) distance [m]
};

/// The links and unknown numbering of a Grid, built once per solver.
struct Network {
  std::vector<Link> links;   ///< radial faces (row by row), then axial faces (floor to top)
  std::vector<int> unknown;  ///< cell -> pressure / temperature unknown (-1: dead cell)
  int unknowns = 0;
  double inlet_area = 0.0;                      ///< open area of the inlet plane [m^2]
  FlowDirection direction = FlowDirection::up;  ///< up: inlet on the floor; down: at the top
  /// Per cell, the drag law (face_drag.hpp's cell_drag_laws); empty: FlowSettings::drag everywhere.
  std::vector<DragLaw> drag_law;
};

/// Contract: the grid has an open floor and top face; throws pebsim::Error if not. `up`: inlet on
/// the floor, outlet at the top; `down`: the reverse (unknowns then numbered from the top row).
Network build_network(const Grid& grid, FlowDirection direction = FlowDirection::up);

/// The one cell of a boundary link (either cell of an interior one: p).
inline int link_cell(const Link& l) {
  return l.p >= 0 ? l.p : l.n;
}
/// +1 when the link's positive direction points into the domain (a floor link, p = -1), -1 when
/// it points out (a top link, n = -1): the inflow through a boundary link is inward(l) x its flux.
inline double inward(const Link& l) {
  return l.p < 0 ? 1.0 : -1.0;
}

/// What every part of the solver reads: the grid, the settings and the network (not owned).
struct Problem {
  const Grid& grid;
  const FluidSettings& settings;
  const Network& network;
};

/// The previous time level of an implicit-Euler step (empty in a steady solve).
struct TimeLevel {
  std::vector<double> velocity_r, velocity_z;                ///< faces [m/s]
  std::vector<double> fluid_temperature, solid_temperature;  ///< cells [K]
  std::vector<double> porosity, density;                     ///< cells; density of the coolant
  std::vector<double> solid_fraction;  ///< cells: the true solid fraction (Fields's; may be empty)
  /// Cells: the heat stored at this level relative to T_in [J] (energy.hpp's stored_heat; the
  /// solid's may instead be the pebbles' heat mapped to their new positions, coupler.hpp).
  std::vector<double> fluid_energy, solid_energy;
  /// The new level's solid heat from outside (solid_store.hpp; the coupler's pebble profiles),
  /// in place of (1 - eps) rho_s h_s(T_s) V; null: that lumped heat.
  SolidStore* solid_store = nullptr;
};

/// Heat stored per cell relative to the inlet temperature [J] (energy.hpp's stored_heat).
struct StoredHeat {
  std::vector<double> fluid, solid;
};

/// Mean of a cell field over the link's two cells (the one cell of a boundary link).
double link_mean(const Link& l, const std::vector<double>& v);
/// Coolant properties at each cell's fluid temperature.
std::vector<CoolantState> cell_properties(const Grid& g, const FluidSettings& s, const Fields& f);
/// Interstitial cell-centre velocities from the faces: the open-area weighted mean of the faces'
/// superficial velocities eps_f u_f (eps_f the face porosity, link_mean's) over the cell's eps, so
/// that across a porosity step each cell moves at its own U / eps_c (the mean of u_f where eps is
/// uniform).
void update_cell_velocities(const Grid& g, Fields& f);

}  // namespace pebsim::fluid
