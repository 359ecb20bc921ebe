// The drag coefficient of a momentum face and of a cell centre (fluid/face_drag.hpp).
#include "fluid/face_drag.hpp"

#include <gtest/gtest.h>

#include "fluid/closures/kta_drag.hpp"

using namespace pebsim;
using namespace pebsim::fluid;

TEST(FaceDrag, InteriorFaceUsesTheMeanOfItsCellsAndTheFullSlip) {
  const geometry::Cavity cylinder(
      geometry::WallProfile({{0.9, 0.0}, {0.9, 1.8}}), geometry::HorizontalPlane{0.0, true},
      geometry::HorizontalPlane{1.8, false}, geometry::ActiveCore{0.9, 0.0, 1.8});
  const Grid g(cylinder, GridSpec{0.9, 0.9});  // 1 x 2 cells: one interior axial face
  const Network net = build_network(g);
  Fields f;
  f.porosity = {0.38, 0.40};
  f.pebble_velocity_r = {0.0, 0.0};
  f.pebble_velocity_z = {0.01, 0.03};
  f.cell_velocity_r = {0.04, 0.06};
  f.cell_velocity_z = {0.0, 0.0};
  f.velocity_r.assign(g.radial_face_count(), 0.0);
  f.velocity_z.assign(g.axial_face_count(), 0.0);
  FluidSettings s;
  const std::vector<CoolantState> props(2, s.coolant.constants);
  const CoolantState& c = s.coolant.constants;
  for (const Link& l : net.links) {
    if (l.kind != LinkKind::interior) continue;
    f.velocity_z[l.face] = 0.14;
    const FaceDrag d = face_drag(l, f, props, s);
    EXPECT_DOUBLE_EQ(d.eps, 0.39);
    EXPECT_NEAR(d.pebble_normal, 0.02, 1e-15);
    EXPECT_NEAR(d.slip_normal, 0.12, 1e-15);
    EXPECT_NEAR(d.slip, 0.13, 1e-15);  // hypot(0.12, 0.05 mean tangential)
    // The two half-cells in series (face_drag.cpp): eps_f^2 mean(beta_c / eps_c^2), each at the
    // interstitial slip of its own porosity.
    auto series = [&](auto law) {
      double sum = 0.0;
      for (double e : {0.38, 0.40}) sum += 0.5 * law(e, d.slip * 0.39 / e).beta / (e * e);
      return 0.39 * 0.39 * sum;
    };
    const double ergun = series([&](double e, double u) {
      return ErgunDrag::evaluate({}, e, u, c.density, c.viscosity, s.pebble.diameter);
    });
    EXPECT_NEAR(d.drag.beta, ergun, 1e-12 * ergun);
    s.flow.drag = DragLaw::kta;
    const double kta = series([&](double e, double u) {
      return KtaDrag::evaluate({}, e, u, c.density, c.viscosity, 0.06);
    });
    EXPECT_NEAR(face_drag(l, f, props, s).drag.beta, kta, 1e-12 * kta);
  }
  // Clear fluid: no drag.
  f.porosity = {1.0, 1.0};
  EXPECT_EQ(cell_drag_coefficient(0, f, props, s), 0.0);
}

// Two half-cells of different porosity (a packed bed under a nearly empty plenum): the face
// resistance is the series sum of the halves' beta/eps^2 per unit superficial velocity, not beta
// at the mean porosity (issue 11, item 2). Computed here from Ergun's pressure gradient directly.
TEST(FaceDrag, HalfCellsOfDifferentPorosityResistInSeries) {
  const geometry::Cavity cylinder(
      geometry::WallProfile({{0.9, 0.0}, {0.9, 1.8}}), geometry::HorizontalPlane{0.0, true},
      geometry::HorizontalPlane{1.8, false}, geometry::ActiveCore{0.9, 0.0, 1.8});
  const Grid g(cylinder, GridSpec{0.9, 0.9});
  const Network net = build_network(g);
  Fields f;
  const double eps_a = 0.39, eps_b = 0.95, eps_f = 0.5 * (eps_a + eps_b);
  f.porosity = {eps_a, eps_b};
  f.pebble_velocity_r = {0.0, 0.0};
  f.pebble_velocity_z = {0.0, 0.0};
  f.cell_velocity_r = {0.0, 0.0};
  f.cell_velocity_z = {0.0, 0.0};
  f.velocity_r.assign(g.radial_face_count(), 0.0);
  f.velocity_z.assign(g.axial_face_count(), 0.0);
  FluidSettings s;
  const std::vector<CoolantState> props(2, s.coolant.constants);
  const double mu = s.coolant.constants.viscosity, rho = s.coolant.constants.density, d = 0.06;
  // Ergun (1952): dp/dx = 150 mu (1-eps)^2 U / (eps^3 d^2) + 1.75 rho (1-eps) U^2 / (eps^3 d).
  auto gradient = [&](double eps, double U) {
    return 150.0 * mu * (1 - eps) * (1 - eps) * U / (eps * eps * eps * d * d) +
           1.75 * rho * (1 - eps) * U * U / (eps * eps * eps * d);
  };
  for (const Link& l : net.links) {
    if (l.kind != LinkKind::interior) continue;
    const double u_f = 0.1, U = eps_f * u_f;  // interstitial at the face, superficial
    f.velocity_z[l.face] = u_f;
    const FaceDrag fd = face_drag(l, f, props, s);
    // Pressure drop centre to centre: half a cell (0.45 m) of each bed.
    const double dp = 0.45 * gradient(eps_a, U) + 0.45 * gradient(eps_b, U);
    // The face momentum balance eps_f dp/dn = beta_f u_f.
    const double expected = eps_f * (dp / l.dn) / u_f;
    EXPECT_NEAR(l.dn, 0.9, 1e-12);
    EXPECT_NEAR(fd.drag.beta, expected, 1e-10 * expected);
    // beta at the mean porosity (the former rule) is several times smaller here.
    const double mean_rule = ErgunDrag::evaluate({}, eps_f, fd.slip, rho, mu, d).beta;
    EXPECT_GT(fd.drag.beta, 2.0 * mean_rule);
    // d beta / d slip consistent with beta's slip dependence (finite difference).
    f.velocity_z[l.face] = u_f * (1 + 1e-6);
    const double beta2 = face_drag(l, f, props, s).drag.beta;
    EXPECT_NEAR(fd.drag.dbeta_dslip, (beta2 - fd.drag.beta) / (u_f * 1e-6),
                1e-4 * fd.drag.dbeta_dslip);
  }
}
