// The fluid force on pebbles, model A (issue tests 1 and 2, and Newton's third law).
#include "coupling/fluid_force.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <utility>

#include "core/constants.hpp"
#include "coupling/coupler.hpp"
#include "dem/insertion.hpp"
#include "fluid/closures/ergun_drag.hpp"
#include "geometry/cavity.hpp"

using namespace pebsim;

namespace {

/// A plain cylinder r = 0.3 m, 0 <= z <= 0.6 m (inlet at the floor, outlet at the top).
geometry::Cavity cylinder() {
  return geometry::Cavity(geometry::WallProfile({{0.3, 0.0}, {0.3, 0.6}}), {0.0, true},
                          geometry::HorizontalPlane{0.6, false}, {0.3, 0.0, 0.6});
}

fluid::FluidSettings salt(double mass_flow) {
  fluid::FluidSettings s;
  s.flow.mass_flow_rate = mass_flow;
  s.heat.enabled = false;
  s.solver.tolerance = 1e-7;
  s.solver.max_iterations = 2000;
  return s;
}

dem::DemSettings dem_settings() {
  dem::DemSettings d;
  d.pebble_material = {1e9, 0.3};
  d.wall_material = d.pebble_material;
  return d;
}

}  // namespace

// Test 1: one pebble in still salt feels rho_f V_p g upward (buoyancy, from -V_p grad p) and rises.
TEST(FluidForce, OnePebbleInStillSaltFeelsItsBuoyancyAndRises) {
  const auto g = fluid::Grid(cylinder(), {0.075, 0.075, 0.0});
  dem::ParticleSet p;
  p.add(0, {0.1, 0.05, 0.2}, 0.03, 1857.0);
  const double buoyancy = 1950.0 * sphere_volume(0.03) * 9.81;
  // Exactly still salt: u = 0, p hydrostatic (dp/dz = -rho g), the fields a solver would give.
  fluid::Fields still;
  const auto nc = static_cast<std::size_t>(g.cell_count());
  still.cell_velocity_r.assign(nc, 0.0), still.cell_velocity_z.assign(nc, 0.0);
  still.pressure_gradient_r.assign(nc, 0.0), still.pressure_gradient_z.assign(nc, -1950.0 * 9.81);
  still.drag_coefficient.assign(nc, 500.0), still.solid_temperature.assign(nc, 773.0);
  const auto m = coupling::map_pebbles(g, p, 0.2, 0.99);
  const auto ff = coupling::fluid_forces(m, p, still);
  EXPECT_NEAR((ff.drag[0] + ff.pressure[0]).z / buoyancy, 1.0, 1e-12);
  EXPECT_EQ(ff.drag[0].z, 0.0);

  // The same through the coolant solver with a creeping inflow (it needs some; 0.01 kg/s,
  // U = 2e-5 m/s, adds a drag ~1e-6 of the buoyancy) and then in the DEM: the pebble rises.
  // The solver converges slowly in nearly clear fluid (beta -> 0), so the empty cells are
  // handed porosity 0.6 (max_porosity): the hydrostatic pressure, hence the buoyancy, is the same.
  coupling::CouplingSettings cs;
  cs.max_porosity = 0.6;
  auto settings = salt(1e-2);
  settings.solver.tolerance = 1e-6;
  coupling::Coupler cp(g, settings, cs);
  dem::DemSystem sys(cylinder(), dem_settings(), p);
  cp.exchange(sys, coupling::FieldUpdate::steady);
  const Vec3 f = sys.particles().external_force[0];
  const auto held = coupling::fluid_forces(
      cp.map(), sys.particles(), cp.solver().fields(),
      coupling::pebble_drag_coefficients(cp.map(), cp.solver().fields(), settings, 0.2));
  EXPECT_NEAR(f.z / buoyancy, 1.0, 1e-4);
  EXPECT_NEAR(std::hypot(f.x, f.y) / buoyancy, 0.0, 1e-4);
  const double z0 = sys.particles().position[0].z;
  for (int k = 0; k < 2000; ++k) sys.step();
  const double mass = 1857.0 * sphere_volume(0.03);
  const double a = f.z / mass - 9.81;  // net upward acceleration of the pressure force and gravity
  ASSERT_GT(a, 0.4);
  // The drag K (U - v) acts at the pebble's current velocity every step (K, U frozen): the
  // analytic motion m v' = m a + K (U - v), v(0) = 0.
  const double k_drag = sys.drag_coefficient()[0], u = held.drag_velocity[0].z;
  ASSERT_GT(k_drag, 0.0);
  EXPECT_EQ(k_drag, held.drag_coefficient[0]);
  const double tau = mass / k_drag, v_end = a * tau + u, t = sys.time();
  const double z_exact = v_end * (t - tau * (1.0 - std::exp(-t / tau)));
  EXPECT_NEAR((sys.particles().position[0].z - z0) / z_exact, 1.0, 1e-6);
  EXPECT_LT(sys.particles().position[0].z - z0, 0.5 * a * t * t);  // the drag slows the rise
}

namespace {
/// A jittered lattice bed filling the cylinder (packing ~0.45), with the given pebble velocity.
dem::ParticleSet random_bed(std::size_t count, const Vec3& v) {
  std::mt19937_64 rng(11);
  dem::InsertionRegion region{0.035, 0.565, 0.0};
  auto p = dem::insert_lattice(cylinder(), region, static_cast<std::int64_t>(count),
                               {0.03, 0.0, 1857.0}, rng, 0);
  for (auto& x : p.velocity) x = v;
  return p;
}
}  // namespace

// Newton's third law: the drag the pebbles receive is the coolant's momentum sink, cell by cell.
TEST(FluidForce, PebbleDragEqualsTheCoolantMomentumSink) {
  const auto g = fluid::Grid(cylinder(), {0.075, 0.075, 0.0});
  fluid::FlowSolver solver(g, salt(113.0));  // U = 0.2 m/s
  const auto p = random_bed(400, {0.01, -0.02, 0.03});
  const auto m = coupling::map_pebbles(g, p, 0.2, 0.99);
  solver.set_porosity(m.porosity);
  solver.set_pebble_velocity(m.pebble_velocity_r, m.pebble_velocity_z);
  solver.solve_steady();
  const auto ff = coupling::fluid_forces(m, p, solver.fields());
  double drag_z = 0.0;
  for (const auto& d : ff.drag) drag_z += d.z;
  const Vec3 sink = coupling::coolant_drag_total(g, m, solver.fields());
  ASSERT_GT(std::abs(sink.z), 1.0);
  EXPECT_NEAR(drag_z / sink.z, 1.0, 1e-12);
}

// Test 2: a fixed packed bed in up-flow: the summed fluid force is the frictional pressure drop
// times the area plus the pebbles' buoyancy (momentum consistency of coolant and pebbles).
TEST(FluidForce, FixedBedCarriesFrictionalPressureDropTimesAreaPlusBuoyancy) {
  const auto g = fluid::Grid(cylinder(), {0.075, 0.05, 0.0});
  fluid::FlowSolver solver(g, salt(113.0));  // U = 0.2 m/s
  const auto p = random_bed(400, {});
  const auto m = coupling::map_pebbles(g, p, 0.2, 0.99);
  ASSERT_EQ(m.clamped_cells, 0);
  solver.set_porosity(m.porosity);
  solver.solve_steady();
  const auto ff = coupling::fluid_forces(m, p, solver.fields());
  double fz = 0.0, buoyancy = 0.0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    fz += ff.drag[i].z + ff.pressure[i].z;
    buoyancy += 1950.0 * 9.81 * sphere_volume(p.radius[i]);
  }
  const auto s = solver.summary();
  const double area = pi * 0.3 * 0.3;
  const double friction = s.frictional_pressure_drop_pa * area;
  ASSERT_GT(friction, 0.3 * buoyancy);  // the test sees the drag, not only the buoyancy
  // 0.35 % with the series face drag and the face-pressure gradient (0.45 % with beta at the mean
  // porosity and the mean of the face gradients): the rest is the cell- against face-evaluated
  // non-linear drag where the wall channel bends the flow.
  EXPECT_NEAR(fz, friction + buoyancy, 5e-3 * friction) << "friction " << friction << " N";
}

// Issue 11 item 2: a column of two beds, eps = 0.39 below z = 0.3 m and 0.6 above, one cell wide
// (no radial flow). Each cell, also the two at the porosity step, carries its own bed's Ergun
// gradient dp/dz = -(beta_c / eps_c^2) U - rho g (Ergun 1952, superficial U), and the column's
// frictional drop is the sum of the two beds', to the solver's tolerance. Before:
// beta at the mean porosity on the step face and the mean of the face gradients mixed the beds'
// gradients in the two cells beside it (30 % low below it, 63 % high above it; the column's
// frictional drop 2.6 % low).
TEST(FluidForce, EachCellOfALayeredBedCarriesItsOwnGradient) {
  const auto g = fluid::Grid(cylinder(), {0.3, 0.05, 0.0});
  ASSERT_EQ(g.nr(), 1);
  fluid::FlowSolver solver(g, salt(113.0));
  std::vector<double> eps(g.cell_count());
  for (int j = 0; j < g.nz(); ++j) eps[g.cell(0, j)] = g.z_centre(j) < 0.3 ? 0.39 : 0.6;
  solver.set_porosity(eps);
  solver.solve_steady();
  const fluid::Fields& f = solver.fields();
  const double rho = 1950.0, mu = fluid::FluidSettings{}.coolant.constants.viscosity, d = 0.06;
  const double area = pi * 0.3 * 0.3, U = 113.0 / (rho * area);
  auto ergun = [&](double e) {  // frictional dp/dx of a bed at superficial U [Pa/m]
    return 150.0 * mu * (1 - e) * (1 - e) * U / (e * e * e * d * d) +
           1.75 * rho * (1 - e) * U * U / (e * e * e * d);
  };
  double expected_drop = 0.0;
  for (int j = 0; j < g.nz(); ++j) {
    const int c = g.cell(0, j);
    EXPECT_NEAR(f.cell_velocity_z[c], U / eps[c], 1e-9 * U) << "row " << j;
    EXPECT_NEAR(-f.pressure_gradient_z[c] - rho * 9.81, ergun(eps[c]), 1e-6 * ergun(0.39))
        << "row " << j << " at z = " << g.z_centre(j);
    expected_drop += ergun(eps[c]) * g.dz();
  }
  EXPECT_NEAR(solver.summary().frictional_pressure_drop_pa, expected_drop, 1e-6 * expected_drop);
}

namespace {
/// Uniform coolant: interstitial up-flow `u` m/s, drag coefficient `beta`, hydrostatic pressure.
fluid::Fields uniform_upflow(const fluid::Grid& g, double u, double beta) {
  fluid::Fields f;
  const auto nc = static_cast<std::size_t>(g.cell_count());
  f.cell_velocity_r.assign(nc, 0.0), f.cell_velocity_z.assign(nc, u);
  f.pressure_gradient_r.assign(nc, 0.0), f.pressure_gradient_z.assign(nc, -1950.0 * 9.81);
  f.drag_coefficient.assign(nc, beta), f.solid_temperature.assign(nc, 773.0);
  return f;
}

/// The largest relative overshoot of v_z past `v_terminal` and the final v_z / v_terminal of a
/// pebble released at rest with an exchange every `interval` steps (`implicit`: the drag of
/// set_drag, else the drag held as an external force as before issue 11).
std::pair<double, double> release(std::int64_t interval, bool implicit, double& tau,
                                  double& v_terminal) {
  const auto g = fluid::Grid(cylinder(), {0.075, 0.075, 0.0});
  dem::ParticleSet p;
  p.add(0, {0.1125, 0.0, 0.1875}, 0.03, 1857.0);  // inside one cell
  dem::DemSystem sys(cylinder(), dem_settings(), p);
  const double volume = sphere_volume(0.03), mass = 1857.0 * volume;
  const double cell = pi * (0.15 * 0.15 - 0.075 * 0.075) * 0.075;
  tau = 20.0 * sys.time_step();           // m / K: 20 DEM steps
  const double beta = mass / tau / cell;  // K = V_p beta / (V_p / V_cell)
  const auto f = uniform_upflow(g, 0.01, beta);
  v_terminal = 0.01 + (1950.0 - 1857.0) * volume * 9.81 * tau / mass;  // K (U - v) = m g - F_b
  double overshoot = 0.0;
  const std::int64_t steps = static_cast<std::int64_t>(30.0 * tau / sys.time_step());
  while (sys.steps() < steps) {
    const auto m = coupling::map_pebbles(g, sys.particles(), 0.2, 0.99);
    const auto ff = coupling::fluid_forces(m, sys.particles(), f);
    if (implicit) {
      sys.set_external_forces(ff.pressure);
      sys.set_drag(ff.drag_coefficient, ff.drag_velocity);
    } else {
      sys.set_external_forces({ff.drag[0] + ff.pressure[0]});
    }
    for (std::int64_t k = 0; k < interval && sys.steps() < steps; ++k) {
      sys.step();
      overshoot = std::max(overshoot, sys.particles().velocity[0].z / v_terminal - 1.0);
    }
  }
  return {overshoot, sys.particles().velocity[0].z / v_terminal};
}
}  // namespace

// Issue 11 item 5: the drag re-evaluated every DEM step from the pebble's current velocity (frozen
// coolant and K between exchanges, implicit in the kicks) brings a released pebble to the
// analytic terminal velocity U + (F_b - m g)/K without overshoot, for an exchange every step as
// for one every 200 relaxation times. The drag held over the interval (before) overshoots once
// the interval exceeds the relaxation time, and diverges past twice it.
TEST(FluidForce, APebbleReleasedInUpflowReachesItsTerminalVelocityForAnyExchangeInterval) {
  double tau = 0.0, vt = 0.0;
  for (const std::int64_t n : {2, 10, 50, 4000}) {
    const auto [overshoot, end] = release(n, true, tau, vt);
    EXPECT_LT(overshoot, 1e-12) << n;
    EXPECT_NEAR(end, 1.0, 1e-9) << n;
  }
  EXPECT_GT(vt, 0.01);                            // rises faster than the coolant: buoyant
  const auto held = release(30, false, tau, vt);  // 1.5 tau
  EXPECT_GT(held.first, 0.1);
}

namespace {
/// A symmetric field: outward u_r = 0.05 m/s and dp/dr = 200 Pa/m in every cell (what the
/// solver hands the axis ring: the values of the face r = dr), up-flow 0.1 m/s, hydrostatic dp/dz.
fluid::Fields swirl_free_field(const fluid::Grid& g, double beta) {
  fluid::Fields f = uniform_upflow(g, 0.1, beta);
  f.cell_velocity_r.assign(f.cell_velocity_r.size(), 0.05);
  f.pressure_gradient_r.assign(f.pressure_gradient_r.size(), 200.0);
  return f;
}

/// The fluid force on one pebble at rest at (x, 0, z) in `f`.
Vec3 force_at(const fluid::Grid& g, const fluid::Fields& f, double x, double z) {
  dem::ParticleSet p;
  p.add(0, {x, 0.0, z}, 0.03, 1857.0);
  const auto m = coupling::map_pebbles(g, p, 0.2, 0.99);
  const auto ff = coupling::fluid_forces(m, p, f);
  return ff.drag[0] + ff.pressure[0];
}
}  // namespace

// Issue 11 item 1: the radial components go to zero on the axis, so the radial force is zero at
// r = 0 and continuous across the axis (it was the full face value, flipping direction there).
TEST(FluidForce, RadialForceVanishesOnTheAxisAndIsContinuousAcrossIt) {
  const auto g = fluid::Grid(cylinder(), {0.075, 0.075, 0.0});
  const auto f = swirl_free_field(g, 0.0);  // the pressure force alone: V_p dp/dr
  const double z = 0.3;
  EXPECT_EQ(force_at(g, f, 0.0, z).x, 0.0);
  const double away = force_at(g, f, 0.0375, z).x;  // halfway to the face r = dr
  const double full = force_at(g, f, 0.1125, z).x;  // the next ring's centre: the field's value
  ASSERT_GT(std::abs(full), 0.0);
  EXPECT_NEAR(away / full, 0.5, 1e-9);  // linear in r inside the axis ring
  EXPECT_NEAR(full, -sphere_volume(0.03) * 200.0, 1e-12);
  for (const double d : {1e-3, 1e-5}) {
    // F_x = c x through the axis (it jumped from +F to -F there).
    const double plus = force_at(g, f, d, z).x, minus = force_at(g, f, -d, z).x;
    EXPECT_NEAR(plus, -minus, 1e-12 * std::abs(full)) << d;
    EXPECT_NEAR(plus / full, d / 0.075, 1e-9) << d;
  }
  // With drag as well (u_r = 0.05 m/s): linear in x through the axis.
  const auto fd = swirl_free_field(g, 5e4);
  const double a = force_at(g, fd, 1e-3, z).x, b = force_at(g, fd, 1e-5, z).x;
  EXPECT_NEAR(a / b, 100.0, 1e-6);
  EXPECT_NEAR(force_at(g, fd, -1e-3, z).x, -a, 1e-12 * std::abs(a));
  // Zero at the impermeable side wall r = 0.3, linear over the outer ring from its inner face.
  const double near_wall = force_at(g, f, 0.27, z).x;
  EXPECT_NEAR(near_wall / full, (0.3 - 0.27) / 0.075, 1e-9);
}

// Issue 11 item 2: a pebble poking out of the bed's free surface into a nearly empty cell feels
// there the Ergun drag at that cell's true porosity, beta(eps)/(1 - eps) per solid volume, not the
// whole cell's drag V_c beta(0.99) (the weight beta / (1 - eps_true) at the clamped porosity).
TEST(FluidForce, SurfacePebblesFeelTheErgunDragOfTheirOwnPorosity) {
  const auto g = fluid::Grid(cylinder(), {0.075, 0.075, 0.0});
  dem::ParticleSet p;
  p.add(0, {0.1125, 0.0, 0.205}, 0.03, 1857.0);  // a 1 cm cap above z = 0.225, in an empty cell
  const auto m = coupling::map_pebbles(g, p, 0.2, 0.99);
  auto settings = salt(50.0);
  fluid::Fields f = uniform_upflow(g, 0.1, 0.0);
  f.pebble_velocity_r.assign(f.cell_velocity_r.size(), 0.0);
  f.pebble_velocity_z.assign(f.cell_velocity_r.size(), 0.0);
  f.fluid_temperature.assign(f.cell_velocity_r.size(), 773.0);
  const auto props = settings.coolant.at(773.0);
  const double d = settings.pebble.diameter;
  for (std::size_t c = 0; c < f.drag_coefficient.size(); ++c)  // what the solver gives
    f.drag_coefficient[c] =
        fluid::ErgunDrag::evaluate({}, m.porosity[c], 0.1, props.density, props.viscosity, d).beta;
  const int top = g.cell(1, 3), bottom = g.cell(1, 2);
  ASSERT_LT(m.solid_fraction[top], 0.01);  // clamped to 0.99
  ASSERT_GT(m.solid_fraction[bottom], 0.01);
  double expected = 0.0, before = 0.0;
  for (auto k = m.offset[0]; k < m.offset[1]; ++k) {
    const int c = m.cell[k];
    const double eps = 1.0 - m.solid_fraction[c];
    expected += m.volume[k] *
                fluid::ErgunDrag::evaluate({}, eps, 0.1, props.density, props.viscosity, d).beta /
                (1.0 - eps) * 0.1;
    before += m.volume[k] * f.drag_coefficient[c] / m.solid_fraction[c] * 0.1;
  }
  const auto k = coupling::pebble_drag_coefficients(m, f, settings, 0.2);
  const auto ff = coupling::fluid_forces(m, p, f, k);
  EXPECT_NEAR(ff.drag[0].z / expected, 1.0, 1e-12);
  EXPECT_GT(before / expected, 1.05);  // the old weights over-drag the surface pebble
  EXPECT_NEAR(k[bottom], f.drag_coefficient[bottom] / m.solid_fraction[bottom], 0.0);
}
