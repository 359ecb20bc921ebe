#include "fluid/network.hpp"

#include "core/error.hpp"

namespace pebsim::fluid {

Network build_network(const Grid& grid, FlowDirection direction) {
  Network m;
  const int nr = grid.nr(), nz = grid.nz(), nc = grid.cell_count();
  const bool up = direction == FlowDirection::up;
  m.direction = direction;
  m.unknown.assign(nc, -1);
  // Unknowns numbered along the flow, row by row from the inlet (the ILU of the energy equations
  // likes the upwind ordering).
  for (int jj = 0; jj < nz; ++jj)
    for (int i = 0; i < nr; ++i) {
      const int c = grid.cell(i, up ? jj : nz - 1 - jj);
      if (grid.active(c)) m.unknown[c] = m.unknowns++;
    }
  for (int j = 0; j < nz; ++j)
    for (int i = 1; i < nr; ++i) {
      const int face = grid.radial_face(i, j);
      if (grid.radial_area(face) > 0.0)
        m.links.push_back({grid.cell(i - 1, j), grid.cell(i, j), LinkKind::interior, false, face,
                           grid.radial_area(face), grid.dr()});
    }
  for (int j = 0; j <= nz; ++j)
    for (int i = 0; i < nr; ++i) {
      const int face = grid.axial_face(i, j);
      const double a = grid.axial_area(face);
      if (a <= 0.0) continue;
      if (j == 0 || j == nz) {
        const bool inlet = (j == 0) == up;
        const Link l{j == 0 ? -1 : grid.cell(i, nz - 1),
                     j == 0 ? grid.cell(i, 0) : -1,
                     inlet ? LinkKind::inlet : LinkKind::outlet,
                     true,
                     face,
                     a,
                     0.5 * grid.dz()};
        m.links.push_back(l);
        if (inlet) m.inlet_area += a;
      } else {
        m.links.push_back(
            {grid.cell(i, j - 1), grid.cell(i, j), LinkKind::interior, true, face, a, grid.dz()});
      }
    }
  bool has_outlet = false;
  for (const Link& l : m.links) has_outlet |= l.kind == LinkKind::outlet;
  if (m.inlet_area <= 0.0 || !has_outlet)
    fail("fluid grid: the {} plane of the cavity has no open face",
         m.inlet_area <= 0.0 ? "inlet" : "outlet");
  return m;
}

double link_mean(const Link& l, const std::vector<double>& v) {
  if (l.p >= 0 && l.n >= 0) return 0.5 * (v[l.p] + v[l.n]);
  return v[l.p >= 0 ? l.p : l.n];
}

std::vector<CoolantState> cell_properties(const Grid& g, const FluidSettings& s, const Fields& f) {
  std::vector<CoolantState> props(g.cell_count());
  for (int c = 0; c < g.cell_count(); ++c) props[c] = s.coolant.at(f.fluid_temperature[c]);
  return props;
}

void update_cell_velocities(const Grid& g, Fields& f) {
  const auto& eps = f.porosity;
  for (int j = 0; j < g.nz(); ++j)
    for (int i = 0; i < g.nr(); ++i) {
      const int c = g.cell(i, j);
      // Face porosities: the mean with the neighbour across the face (the cell's own on the
      // grid's boundary; a closed face has no area and no weight).
      const double er0 = i > 0 ? 0.5 * (eps[c] + eps[g.cell(i - 1, j)]) : eps[c];
      const double er1 = i + 1 < g.nr() ? 0.5 * (eps[c] + eps[g.cell(i + 1, j)]) : eps[c];
      const double ez0 = j > 0 ? 0.5 * (eps[c] + eps[g.cell(i, j - 1)]) : eps[c];
      const double ez1 = j + 1 < g.nz() ? 0.5 * (eps[c] + eps[g.cell(i, j + 1)]) : eps[c];
      const int r0 = g.radial_face(i, j), r1 = g.radial_face(i + 1, j);
      const double a0 = g.radial_area(r0), a1 = g.radial_area(r1);
      f.cell_velocity_r[c] =
          a0 + a1 > 0.0
              ? (a0 * er0 * f.velocity_r[r0] + a1 * er1 * f.velocity_r[r1]) / ((a0 + a1) * eps[c])
              : 0.0;
      const int z0 = g.axial_face(i, j), z1 = g.axial_face(i, j + 1);
      const double b0 = g.axial_area(z0), b1 = g.axial_area(z1);
      f.cell_velocity_z[c] =
          b0 + b1 > 0.0
              ? (b0 * ez0 * f.velocity_z[z0] + b1 * ez1 * f.velocity_z[z1]) / ((b0 + b1) * eps[c])
              : 0.0;
    }
}

}  // namespace pebsim::fluid
