// The reference contact (dem/contact.hpp): its kinematics against docs/dem.md, the symmetry of a
// pair, the wall as a body at rest, the torques at the lever arms.
#include "dem/contact.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "core/constants.hpp"

using namespace pebsim;
using namespace pebsim::dem;

namespace {

ContactLaw paper_law(double friction = 0.2) {
  ContactSettings s;
  s.friction = friction;
  return ContactLaw::make(Material{}, Material{}, s);
}

ContactBody pebble(const Vec3& x, double r, const Vec3& v = {}, const Vec3& w = {}) {
  return {x, v, w, r, 1857.0 * sphere_volume(r)};
}

void expect_same(const Vec3& a, const Vec3& b) {
  EXPECT_EQ(a.x, b.x);
  EXPECT_EQ(a.y, b.y);
  EXPECT_EQ(a.z, b.z);
}

constexpr double dt = 3e-5;

}  // namespace

TEST(ReferenceContact, SeparatedSpheresDoNotTouch) {
  EXPECT_TRUE(spheres_touch({0, 0, 0}, 0.03, {0.059, 0, 0}, 0.03));
  EXPECT_FALSE(spheres_touch({0, 0, 0}, 0.03, {0.06, 0, 0}, 0.03));
  EXPECT_FALSE(spheres_touch({0, 0, 0}, 0.03, {0.05, 0.04, 0}, 0.03));
}

TEST(ReferenceContact, HeadOnPairIsTheLawAlongTheNormal) {
  const ContactLaw law = paper_law();
  // j 1 mm into i along x, approaching at 0.5 m/s; radii 3 and 2 cm.
  const ContactBody i = pebble({0, 0, 0}, 0.03, {0.25, 0, 0});
  const ContactBody j = pebble({0.049, 0, 0}, 0.02, {-0.25, 0, 0});
  const ContactKinematics k = pair_kinematics(i, j);
  EXPECT_NEAR(k.normal.x, -1.0, 1e-15);  // from j to i
  EXPECT_NEAR(k.overlap, 1e-3, 1e-15);
  EXPECT_NEAR(k.effective_radius, 0.03 * 0.02 / 0.05, 1e-15);
  EXPECT_NEAR(k.effective_mass, i.mass * j.mass / (i.mass + j.mass), 1e-15);
  EXPECT_NEAR(k.arm_i, 0.0295, 1e-15);
  EXPECT_NEAR(k.arm_j, 0.0195, 1e-15);
  EXPECT_NEAR(k.normal_speed, -0.5, 1e-15);  // approaching
  EXPECT_EQ(norm(k.tangential_velocity), 0.0);
  const ContactResult c = pair_contact(law, i, j, Vec3{}, dt);
  const double elastic =
      4.0 / 3.0 * law.effective_modulus * std::sqrt(k.effective_radius) * std::pow(k.overlap, 1.5);
  const double damping =
      law.damping_coefficient *
      std::sqrt(k.effective_mass * law.normal_stiffness(k.effective_radius, 1e-3));
  EXPECT_NEAR(c.normal_force, elastic + damping * 0.5, 1e-9 * elastic);
  EXPECT_NEAR(c.force.x, -c.normal_force, 1e-12 * elastic);  // pushes i away from j
  EXPECT_EQ(norm(c.torque_i), 0.0);
  EXPECT_EQ(norm(c.history), 0.0);
}

TEST(ReferenceContact, SwappingTheBodiesNegatesForceAndHistoryExactly) {
  const ContactLaw law = paper_law();
  const ContactBody i = pebble({0.01, 0.02, 0.3}, 0.031, {0.3, -0.2, 0.1}, {4, -2, 7});
  const ContactBody j = pebble({0.05, 0.045, 0.31}, 0.028, {-0.1, 0.4, 0.0}, {-3, 5, 1});
  ASSERT_TRUE(spheres_touch(i.position, i.radius, j.position, j.radius));
  const Vec3 h{2e-5, -1e-5, 3e-6};
  const ContactResult a = pair_contact(law, i, j, h, dt);
  const ContactResult b = pair_contact(law, j, i, -h, dt);  // the list renames it so (permute)
  expect_same(b.force, -a.force);
  expect_same(b.history, -a.history);
  expect_same(b.torque_i, a.torque_j);
  expect_same(b.torque_j, a.torque_i);
  EXPECT_EQ(a.normal_force, b.normal_force);
}

TEST(ReferenceContact, TorquesAreTheTangentialForceAtTheLeverArms) {
  const ContactLaw law = paper_law();
  const ContactBody i = pebble({0, 0, 0}, 0.03, {0, 0.2, 0}, {0, 0, 3});
  const ContactBody j = pebble({0.0595, 0, 0}, 0.03, {0, -0.1, 0}, {1, 0, -2});
  const ContactKinematics k = pair_kinematics(i, j);
  const ContactResult c = pair_contact(law, i, j, Vec3{0, 1e-6, 0}, dt);
  const Vec3 ft = c.force - k.normal * c.normal_force;
  ASSERT_GT(norm(ft), 0.0);
  // M_i = -a_i n x F_t, M_j = -a_j n x F_t (F_t on j is -F_t, applied at +a_j n).
  const Vec3 mi = cross(k.normal, ft) * (-k.arm_i), mj = cross(k.normal, ft) * (-k.arm_j);
  for (auto m : {&Vec3::x, &Vec3::y, &Vec3::z}) {
    EXPECT_NEAR(c.torque_i.*m, mi.*m, 1e-12 * norm(mi));
    EXPECT_NEAR(c.torque_j.*m, mj.*m, 1e-12 * norm(mj));
  }
  // The tangential force opposes the sliding of i's contact point relative to j's (+y).
  EXPECT_LT(ft.y, 0.0);
}

TEST(ReferenceContact, WallIsARigidBodyAtRestWithRStarRi) {
  const ContactLaw law = paper_law();
  const double r = 0.03, delta = 2e-4, u = 0.4;
  // Rolling without slip on a floor (normal +z): the contact point at a = R - delta is at rest.
  const double a = r - delta;
  const ContactBody i = pebble({0, 0, a}, r, {u, 0, -0.1}, {0, u / a, 0});
  const WallBody floor{{0, 0, 1}, delta};
  const ContactKinematics k = wall_kinematics(i, floor);
  EXPECT_EQ(k.effective_radius, r);
  EXPECT_EQ(k.effective_mass, i.mass);
  EXPECT_EQ(k.arm_i, a);
  EXPECT_EQ(k.arm_j, 0.0);
  EXPECT_NEAR(norm(k.tangential_velocity), 0.0, 1e-15);
  EXPECT_EQ(k.normal_speed, -0.1);
  const ContactResult c = wall_contact(law, i, floor, Vec3{}, dt);
  Vec3 h, ft;
  const double fn = law.evaluate(r, i.mass, delta, -0.1, k.tangential_velocity, dt, h, ft);
  EXPECT_EQ(c.normal_force, fn);
  EXPECT_NEAR(c.force.z, fn, 1e-12 * fn);
  EXPECT_NEAR(std::hypot(c.force.x, c.force.y), 0.0, 1e-9 * fn);
  expect_same(c.torque_j, Vec3{});
}

TEST(ReferenceContact, HistoryIsTurnedIntoTheTangentPlaneKeepingItsLength) {
  const ContactLaw law = paper_law(10.0);  // no sliding: the history is only turned
  const ContactBody i = pebble({0, 0, 0}, 0.03);
  const ContactBody j = pebble({0, 0, -0.0598}, 0.03);  // normal +z
  const Vec3 h{3e-6, 0, 4e-6};                          // 5 um, tilted out of the plane
  const ContactResult c = pair_contact(law, i, j, h, dt);
  EXPECT_NEAR(c.history.z, 0.0, 1e-21);
  EXPECT_NEAR(norm(c.history), 5e-6, 1e-18);
  EXPECT_GT(c.history.x, 0.0);
}
