#include "dem/dem_system.hpp"

#include <gtest/gtest.h>
#include <omp.h>

#include <algorithm>
#include <cstring>
#include <sstream>

#include "core/error.hpp"
#include "dem/dem_error.hpp"
#include "dem/insertion.hpp"
#include "dem_test_support.hpp"

using namespace pebsim;
using namespace pebsim::dem;

namespace {
DemSystem small_bed() {
  geometry::Cavity cavity = geometry::Cavity::htr10_upright();
  DemSystem sys(cavity, pebsim::testing::paper_settings(0.5, 0.2));
  std::mt19937_64 rng(3);
  sys.add(insert_lattice(cavity, {-0.57, 0.2, 0.3}, 400, PebbleSpec{}, rng, 0));
  return sys;
}

bool same_bits(double a, double b) {
  return std::memcmp(&a, &b, sizeof(double)) == 0;
}

// A bed of `make` run `first` steps, checkpointed, read into a fresh system of the same case and
// run `then` more steps.
template <class Make>
DemSystem restarted(Make make, std::int64_t first, std::int64_t then) {
  DemSystem b = make();
  b.run(first);
  std::stringstream state;
  b.write_state(state);
  DemSystem c = make();  // a fresh system of the same case
  c.read_state(state);
  c.run(then);
  return c;
}
}  // namespace

TEST(DemSystem, RestartFromAStateContinuesBitForBit) {
  DemSystem a = small_bed();
  a.run(3000);
  DemSystem c = restarted(small_bed, 1500, 1500);
  ASSERT_EQ(a.steps(), c.steps());
  EXPECT_TRUE(same_bits(a.time(), c.time()));
  ASSERT_EQ(a.particles().size(), c.particles().size());
  int differing = 0;
  for (std::size_t i = 0; i < a.particles().size(); ++i) {
    differing += !same_bits(a.particles().position[i].z, c.particles().position[i].z);
    differing +=
        !same_bits(a.particles().angular_velocity[i].x, c.particles().angular_velocity[i].x);
    differing += a.particles().id[i] != c.particles().id[i];
  }
  EXPECT_EQ(differing, 0);
}

TEST(DemSystem, RejectsACorruptState) {
  DemSystem a = small_bed();
  std::stringstream junk("not a checkpoint at all");
  EXPECT_THROW(a.read_state(junk), Error);
}

TEST(DemSystem, UnstableTimeStepIsAnErrorNamingTheLimit) {
  DemSettings s = pebsim::testing::paper_settings(0.5, 0.2);
  s.time_step = 1e-4;  // Rayleigh step of the paper's pebble is 2.24e-4 s, limit 0.3 x that
  ParticleSet p;
  p.add(0, {0, 0, 1}, 0.03, 1857.0);
  try {
    DemSystem sys(pebsim::testing::big_box(), s, p);
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("6.713e-05"), std::string::npos) << e.what();
  }
}

// The engine says what is wrong in physics terms and names no case-file key (issue 10): the
// simulation layer names the key (tests/simulation/user_message_test.cpp).
TEST(DemSystem, UnstableTimeStepIsATypedErrorNamingNoCaseKey) {
  DemSettings s = pebsim::testing::paper_settings(0.5, 0.2);
  s.time_step = 1e-4;
  ParticleSet p;
  p.add(0, {0, 0, 1}, 0.03, 1857.0);
  try {
    DemSystem sys(pebsim::testing::big_box(), s, p);
    FAIL() << "no error";
  } catch (const DemError& e) {
    EXPECT_EQ(e.cause(), DemError::Cause::time_step_above_limit);
    EXPECT_DOUBLE_EQ(e.value(), 1e-4);
    EXPECT_NEAR(e.expected(), 6.713e-5, 1e-8);
    EXPECT_EQ(std::string(e.what()).find("dem."), std::string::npos) << e.what();
  }
}

TEST(DemSystem, ACheckpointOfAnotherTimeStepIsATypedError) {
  DemSystem a = small_bed();
  std::stringstream state;
  a.write_state(state);
  DemSettings s = pebsim::testing::paper_settings(0.5, 0.2);
  s.time_step = 0.5 * a.time_step();
  DemSystem b(geometry::Cavity::htr10_upright(), s);
  try {
    b.read_state(state);
    FAIL() << "no error";
  } catch (const DemError& e) {
    EXPECT_EQ(e.cause(), DemError::Cause::checkpoint_time_step);
    EXPECT_EQ(e.value(), a.time_step());
    EXPECT_EQ(std::string(e.what()).find("dem."), std::string::npos) << e.what();
  }
}

TEST(DemSystem, RayleighStepOfThePaperPebble) {
  EXPECT_NEAR(rayleigh_time_step(0.03, 1857.0, Material{1e9, 0.3}), 2.24e-4, 0.005e-4);
}

TEST(DemSystem, PebbleOutsideTheWallIsAnError) {
  ParticleSet p;
  p.add(7, {0.95, 0, 1}, 0.03, 1857.0);
  try {
    DemSystem sys(geometry::Cavity::htr10_flipped(), pebsim::testing::paper_settings(0.5, 0.2), p);
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("pebble id 7"), std::string::npos) << e.what();
  }
}

namespace {
// 2,500 pebbles (above the parallel threshold) thrown about at up to 1 m/s in a cylinder, falling
// onto the floor: fast motion, many list rebuilds. The pair and wall loops on `target`.
DemSystem falling_bed(SimdTarget target = SimdTarget::automatic) {
  geometry::Cavity cavity(geometry::WallProfile({{0.6, 0.0}, {0.6, 2.0}}),
                          geometry::HorizontalPlane{0.0, true}, std::nullopt,
                          geometry::ActiveCore{});
  DemSettings settings = pebsim::testing::paper_settings(0.5, 0.3);
  settings.simd = target;
  DemSystem sys(cavity, settings);
  std::mt19937_64 rng(5);
  sys.add(insert_lattice(cavity, {0.035, 1.9, 1.0}, 2500, PebbleSpec{}, rng, 0));
  return sys;
}
}  // namespace

TEST(DemSystem, SameThreadCountGivesIdenticalRuns) {
  // Two threads on a bed above the parallel threshold (a smaller one would run serially), with
  // pairs across the thread split: two runs agree bit for bit.
  const int saved = omp_get_max_threads();
  omp_set_num_threads(2);
  DemSystem a = falling_bed(), b = falling_bed();
  ASSERT_GE(a.particles().size(), parallel_threshold);
  a.run(800);
  b.run(800);
  omp_set_num_threads(saved);
  for (std::size_t i = 0; i < a.particles().size(); ++i) {
    ASSERT_TRUE(same_bits(a.particles().velocity[i].x, b.particles().velocity[i].x)) << i;
    ASSERT_TRUE(same_bits(a.particles().position[i].z, b.particles().position[i].z)) << i;
  }
}

// The runs call DemSystem::run(n) (one fused kick per step) where they stepped one by one: the
// same numbers, bit for bit, with an external force and a drag, on one and two threads.
TEST(DemSystem, RunOfNStepsIsNSingleStepsBitForBit) {
  const auto with_fluid = [](DemSystem sys) {
    const std::size_t n = sys.particles().size();
    std::vector<Vec3> lift(n, Vec3{0.0, 0.0, 1.0});  // a buoyancy: the fall slows
    sys.set_external_forces(lift);
    std::vector<double> k(n, 3.0);
    std::vector<Vec3> u(n, Vec3{0.01, 0.0, 0.05});
    sys.set_drag(k, u);
    return sys;
  };
  const int saved = omp_get_max_threads();
  for (int threads : {1, 2}) {
    omp_set_num_threads(threads);
    DemSystem a = with_fluid(falling_bed()), b = with_fluid(falling_bed());
    a.run(2000);
    for (int k = 0; k < 2000; ++k) b.step();
    ASSERT_EQ(a.steps(), b.steps());
    EXPECT_TRUE(same_bits(a.time(), b.time()));
    int differing = 0;
    for (std::size_t i = 0; i < a.particles().size(); ++i) {
      const auto& pa = a.particles();
      const auto& pb = b.particles();
      differing += !same_bits(pa.position[i].x, pb.position[i].x);
      differing += !same_bits(pa.position[i].z, pb.position[i].z);
      differing += !same_bits(pa.velocity[i].y, pb.velocity[i].y);
      differing += !same_bits(pa.angular_velocity[i].x, pb.angular_velocity[i].x);
    }
    EXPECT_EQ(differing, 0) << threads << " threads";
    EXPECT_GT(a.contact_stats().pair_contacts, 100);  // the bed has landed: contacts count
  }
  omp_set_num_threads(saved);
}

TEST(DemSystem, OpenMPsDynamicTeamsChangeNoNumber) {
  // With OMP_DYNAMIC=true libgomp sizes teams by the load average; the sweep gives each of its
  // threads one block of pebbles, so a smaller team would skip pebbles. The engine switches the
  // adjustment off (team_size): the same numbers as without it.
  const int saved = omp_get_max_threads();
  omp_set_num_threads(2);
  DemSystem a = falling_bed(), b = falling_bed();
  a.run(300);
  omp_set_dynamic(1);
  b.run(300);
  EXPECT_FALSE(omp_get_dynamic());
  omp_set_dynamic(0);
  omp_set_num_threads(saved);
  int differing = 0;
  for (std::size_t i = 0; i < a.particles().size(); ++i)
    differing += !same_bits(a.particles().position[i].z, b.particles().position[i].z);
  EXPECT_EQ(differing, 0);
}

TEST(DemSystem, NeighbourListIsValidAfterEveryStep) {
  // The drift bounds the displacements by the largest speed and checks them only near the skin:
  // after every step no pebble may be farther than skin / 2 from where the list was built.
  DemSystem sys = falling_bed();
  const NeighborList& list = sys.neighbors();
  double closest = 0.0;
  for (int k = 0; k < 3000; ++k) {
    sys.step();
    const double d2 = list.max_displacement2(sys.particles().position);
    ASSERT_LE(d2, list.rebuild_distance2()) << "step " << k;
    closest = std::max(closest, d2 / list.rebuild_distance2());
  }
  EXPECT_GT(list.builds(), 10);  // the pebbles moved: the list was rebuilt many times
  EXPECT_GT(closest, 0.8);       // and some rebuilds came only just in time
}

namespace {
// The bed of falling_bed on `target`, from `state` (empty: the start) run `steps` steps on
// `threads` threads with the work split in `shares` (empty: the measured speeds').
ParticleSet run_split(const std::string& state, SimdTarget target, int threads,
                      const std::vector<double>& shares, std::int64_t steps) {
  DemSystem sys = falling_bed(target);
  if (!state.empty()) {
    std::stringstream in(state);
    sys.read_state(in);
  }
  const int saved = omp_get_max_threads();
  omp_set_num_threads(threads);
  sys.set_thread_shares(shares);
  sys.run(steps);
  omp_set_num_threads(saved);
  return sys.particles();
}

int differing_bits(const ParticleSet& a, const ParticleSet& b) {
  int differing = 0;
  for (std::size_t i = 0; i < a.size(); ++i)
    for (const auto& v :
         {&ParticleSet::position, &ParticleSet::velocity, &ParticleSet::angular_velocity,
          &ParticleSet::force, &ParticleSet::torque})
      differing += !same_bits((a.*v)[i].x, (b.*v)[i].x) + !same_bits((a.*v)[i].y, (b.*v)[i].y) +
                   !same_bits((a.*v)[i].z, (b.*v)[i].z);
  return differing;
}
}  // namespace

TEST(DemSystem, EveryThreadCountAndSplitGivesTheSameBits) {
  // Each thread logs what its pairs add to the pebbles of deferred zones, and those pebbles add
  // the logs in thread order: every pebble sums its pairs in list order, whatever the split. So
  // one thread, two, three and four, and uneven splits, give the same bits, on the vector
  // kernel and on the scalar loop; in the fall (fast, many list builds) and in the packed bed.
  DemSystem settled = falling_bed();
  settled.run(4000);  // a packed bed at the floor, with contacts across every split
  ASSERT_GT(settled.contact_stats().pair_contacts, 1000);
  std::stringstream packed;
  settled.write_state(packed);
  const std::vector<std::pair<int, std::vector<double>>> splits = {
      {2, {}}, {3, {}}, {4, {}}, {2, {0.1, 0.9}}, {2, {0.8, 0.2}}, {3, {0.6, 0.05, 0.35}}};
  for (const SimdTarget target : {SimdTarget::automatic, SimdTarget::scalar})
    for (const std::string& state : {std::string{}, packed.str()}) {
      const std::int64_t steps = state.empty() ? 1500 : 300;
      const ParticleSet one = run_split(state, target, 1, {}, steps);
      for (const auto& [threads, shares] : splits)
        EXPECT_EQ(differing_bits(one, run_split(state, target, threads, shares, steps)), 0)
            << threads << " threads, " << shares.size() << " shares, "
            << simd_target_name(resolve_simd_target(target)) << (state.empty() ? ", fall" : "");
    }
}

TEST(DemSystem, StepsBetweenListBuildsRunInOneParallelRegion) {
  // run_team: on two threads most steps run in the team's region; on one, none does.
  const int saved = omp_get_max_threads();
  for (int threads : {1, 2}) {
    omp_set_num_threads(threads);
    DemSystem sys = falling_bed();
    sys.run(1000);
    if (threads == 1)
      EXPECT_EQ(sys.team_steps(), 0);
    else
      EXPECT_GT(sys.team_steps(), 800)
          << "of " << sys.steps() << " steps, in " << sys.neighbors().builds() << " list builds";
  }
  omp_set_num_threads(saved);
}

namespace {
/// One paper pebble on the floor of big_box() at its resting overlap (6.4 um: m g = Hertz force),
/// sliding at `v` m/s without spin.
DemSystem sliding_pebble(double v, FrictionCap cap) {
  DemSettings s = pebsim::testing::paper_settings(0.5, 0.2);
  s.pebble_contact.friction_cap = s.wall_contact.friction_cap = cap;
  s.sort_interval = 0;
  ParticleSet p;
  p.add(0, {0.0, 0.0, 0.03 - 6.4e-6}, 0.03, 1857.0, {v, 0.0, 0.0});
  return DemSystem(pebsim::testing::big_box(), s, p);
}
}  // namespace

// Issue 11 item 7: an insertion batch does not evaluate the contacts of the pebbles already in a
// second time (it added v_t dt to their histories twice): the sliding pebble goes on bit for bit
// as without the batch.
TEST(DemSystem, InsertionDoesNotEvaluateTheContactsOfPebblesAlreadyInAgain) {
  DemSystem a = sliding_pebble(0.1, FrictionCap::spring);
  DemSystem b = sliding_pebble(0.1, FrictionCap::spring);
  a.run(200);
  b.run(100);
  ASSERT_GT(b.wall_force().z, 1.0);  // touching the floor
  ParticleSet far;
  far.add(1, {1.0, 0.0, 3.0}, 0.03, 1857.0);
  b.add(far);
  b.run(100);
  const auto& pa = a.particles();
  const auto& pb = b.particles();
  const std::size_t k = pb.id[0] == 0 ? 0 : 1;
  EXPECT_TRUE(same_bits(pa.position[0].x, pb.position[k].x));
  EXPECT_TRUE(same_bits(pa.velocity[0].x, pb.velocity[k].x));
  EXPECT_TRUE(same_bits(pa.angular_velocity[0].y, pb.angular_velocity[k].y));
  EXPECT_GT(std::abs(pa.angular_velocity[0].y), 0.0);  // friction acted
}

// Pebbles added to a bed come at the end of the arrays; the list build after the addition sorts
// them into cell order (not only every sort_interval builds), or their partners would lie a
// whole bed of indices away and the threads' deferred zones span the bed. A restart between
// the addition and that build sorts there too, bit for bit.
TEST(DemSystem, AddedPebblesAreSortedIntoTheBedAtTheNextListBuild) {
  const geometry::Cavity cavity = geometry::Cavity::htr10_upright();
  const auto make = [&] {
    DemSystem sys(cavity, pebsim::testing::paper_settings(0.5, 0.2));
    std::mt19937_64 rng(5);
    sys.add(insert_lattice(cavity, {0.5, 1.2, 0.0}, 1800, PebbleSpec{}, rng, 0));
    return sys;
  };
  // One lattice layer just below the bed (1.04 d apart: every pebble a list partner of one
  // above it), added after the first builds.
  std::mt19937_64 rng(6);
  const ParticleSet layer =
      insert_lattice(cavity, {0.4376, 0.44, 0.0}, 600, PebbleSpec{}, rng, 1800);
  DemSystem a = make();
  a.run(20);
  const std::int64_t builds = a.neighbors().builds();
  ASSERT_LT(builds % 20, 19);  // the next build is not a periodic sort
  const std::size_t gap_before = a.neighbors().max_partner_gap();
  a.add(layer);
  std::stringstream state;  // written between the addition and the build
  a.write_state(state);
  a.run(1);
  ASSERT_EQ(a.neighbors().builds(), builds + 1);
  // The layer's pebbles sorted in: the list gap is about a layer of the bed, not the bed.
  EXPECT_LT(a.neighbors().max_partner_gap(), 2 * gap_before);
  EXPECT_LT(a.neighbors().max_partner_gap(), 1200u);
  DemSystem c = make();
  c.read_state(state);
  c.run(1);
  a.run(300);
  c.run(300);
  ASSERT_EQ(a.particles().size(), c.particles().size());
  int differing = 0;
  for (std::size_t i = 0; i < a.particles().size(); ++i) {
    differing += a.particles().id[i] != c.particles().id[i];
    differing += !same_bits(a.particles().position[i].z, c.particles().position[i].z);
    differing += !same_bits(a.particles().velocity[i].x, c.particles().velocity[i].x);
  }
  EXPECT_EQ(differing, 0);
}

// The same for an exchange: new external forces change the step's force by the difference only.
// invalidate() (what an exchange did before) re-evaluates the contacts and changes the run.
TEST(DemSystem, NewExternalForcesDoNotEvaluateTheContactsAgain) {
  DemSystem a = sliding_pebble(0.1, FrictionCap::spring);
  DemSystem b = a, c = a;
  a.run(200);
  b.run(100);
  ASSERT_GT(b.wall_force().z, 1.0);  // touching the floor
  b.set_external_forces(std::vector<Vec3>(1, Vec3{}));
  b.run(100);
  c.run(100);
  c.invalidate();
  c.run(100);
  EXPECT_TRUE(same_bits(a.particles().velocity[0].x, b.particles().velocity[0].x));
  EXPECT_TRUE(same_bits(a.particles().position[0].z, b.particles().position[0].z));
  EXPECT_FALSE(same_bits(a.particles().velocity[0].x, c.particles().velocity[0].x));
  // A changed force enters the step's force at once.
  DemSystem d = a;
  const Vec3 f0 = d.particles().force[0];
  d.set_external_forces(std::vector<Vec3>(1, Vec3{0.0, 0.0, 1.0}));
  EXPECT_NEAR(d.particles().force[0].z, f0.z + 1.0, 1e-12);
}

// A sphere launched sliding without spin on a plane keeps its angular momentum about the contact
// point: it ends rolling at 5/7 of its launch speed, whichever Coulomb cap.
TEST(DemSystem, ASlidingSphereEndsRollingAtFiveSeventhsOfItsSpeed) {
  for (const FrictionCap cap : {FrictionCap::spring, FrictionCap::total}) {
    DemSystem sys = sliding_pebble(0.5, cap);
    EXPECT_EQ(sys.uses_vector_kernel(),
              cap == FrictionCap::spring && !supported_vector_targets().empty());
    // Sliding lasts 2 v0 / (7 mu g) = 0.073 s; run 0.15 s.
    sys.run(static_cast<std::int64_t>(0.15 / sys.time_step()));
    const auto& p = sys.particles();
    EXPECT_NEAR(p.velocity[0].x / 0.5, 5.0 / 7.0, 5e-3) << static_cast<int>(cap);
    EXPECT_NEAR(p.angular_velocity[0].y * 0.03 / p.velocity[0].x, 1.0, 1e-2);  // rolling
  }
}

// Added mass: a pebble rising under buoyancy in still liquid accelerates at
// g (rho_f - rho_p) / (rho_p + C_a rho_f), not g (rho_f - rho_p) / rho_p.
TEST(DemSystem, AddedMassSlowsTheAccelerationOfAFloatingPebble) {
  const double rho_f = 1950.0, rho_p = 1857.0, g = 9.81, ca = 0.5;
  for (const double c : {0.0, ca}) {
    DemSettings s = pebsim::testing::paper_settings(0.5, 0.2);
    s.added_mass_density = c * rho_f;
    ParticleSet p;
    p.add(0, {0.0, 0.0, 1.0}, 0.03, rho_p);
    DemSystem sys(pebsim::testing::big_box(), s, p);
    sys.set_external_forces({Vec3{0.0, 0.0, rho_f * sphere_volume(0.03) * g}});
    sys.run(2000);
    const double t = sys.time();
    const double a = g * (rho_f - rho_p) / (rho_p + c * rho_f);
    EXPECT_NEAR((sys.particles().position[0].z - 1.0) / (0.5 * a * t * t), 1.0, 1e-9) << c;
    EXPECT_NEAR(sys.particles().velocity[0].z / (a * t), 1.0, 1e-9) << c;
  }
}

TEST(DemSystem, RestartOnTwoThreadsContinuesBitForBit) {
  // The split after the restart follows speeds measured afresh, and the sums do not depend on
  // it: a run checkpointed on two threads continues on one, two or three as the uninterrupted
  // one.
  const int saved = omp_get_max_threads();
  omp_set_num_threads(2);
  DemSystem a = falling_bed();
  a.run(1600);
  DemSystem b = falling_bed();
  b.run(1000);
  std::stringstream state;
  b.write_state(state);
  ASSERT_GT(a.neighbors().builds(), 2);
  for (int threads : {1, 2, 3}) {
    omp_set_num_threads(threads);
    DemSystem c = falling_bed();
    state.seekg(0);
    c.read_state(state);
    c.run(600);
    ASSERT_EQ(a.particles().size(), c.particles().size());
    int differing = 0;
    for (std::size_t i = 0; i < a.particles().size(); ++i) {
      differing += !same_bits(a.particles().position[i].z, c.particles().position[i].z);
      differing += !same_bits(a.particles().velocity[i].x, c.particles().velocity[i].x);
    }
    EXPECT_EQ(differing, 0) << "restarted on " << threads << " threads";
  }
  omp_set_num_threads(saved);
}

TEST(WorkSplit, GivesTheDensePartOfABedFewerPebbles) {
  // Pebbles 0-999 in a touching cubic lattice (six touching neighbours inside), pebbles 1000-2999
  // far apart: two threads split where each has about half of the work, not half of the pebbles.
  const double r = 0.03;
  std::vector<Vec3> x;
  for (int i = 0; i < 10; ++i)
    for (int j = 0; j < 10; ++j)
      for (int k = 0; k < 10; ++k) x.push_back(Vec3{1.0 * i, 1.0 * j, 1.0 * k} * (1.99 * r));
  for (int i = 0; i < 2000; ++i) x.push_back(Vec3{1.0 + 0.1 * (i % 20), 0.1 * (i / 20), 2.0});
  const std::vector<double> radius(x.size(), r);
  NeighborList list(0.1 * 2 * r, Vec3{-0.1, -0.1, -0.1}, Vec3{3.1, 10.1, 2.2});
  list.build(x, radius);
  const std::vector<std::size_t> split = work_split(list, radius, 2);
  ASSERT_EQ(split.size(), 3u);
  EXPECT_EQ(split[0], 0u);
  EXPECT_EQ(split[2], x.size());
  // Work: the lattice ~1000 x (10 + 16 x ~3 pairs listed under each pebble), the loose ones 10.
  EXPECT_LT(split[1], 800u);
  EXPECT_GT(split[1], 400u);
  // Three threads, and one: ordered, complete.
  const std::vector<std::size_t> three = work_split(list, radius, 3);
  EXPECT_TRUE(std::is_sorted(three.begin(), three.end()));
  EXPECT_EQ(three.back(), x.size());
  EXPECT_EQ(work_split(list, radius, 1), (std::vector<std::size_t>{0, x.size()}));
  // A list not built for these pebbles: equal blocks.
  const std::vector<double> more(x.size() + 10, r);
  EXPECT_EQ(work_split(list, more, 2)[1], more.size() / 2);
  // Shares: a quarter of the work, then three quarters; and the blocks' work reported.
  std::vector<double> work;
  const std::vector<std::size_t> uneven = work_split(list, radius, 2, {0.25, 0.75}, &work);
  ASSERT_EQ(work.size(), 2u);
  EXPECT_NEAR(work[0] / (work[0] + work[1]), 0.25, 0.01);
  EXPECT_LT(uneven[1], split[1]);
  std::vector<double> even;
  work_split(list, radius, 2, {}, &even);
  EXPECT_NEAR(even[0] / (even[0] + even[1]), 0.5, 0.01);
}

TEST(ThreadSpeeds, GivesTheFasterThreadMoreWorkAndFollowsAChange) {
  ThreadSpeeds speeds;
  speeds.prepare(2);
  // Nothing measured yet: equal shares.
  EXPECT_EQ(speeds.next_shares(2), (std::vector<double>{0.5, 0.5}));
  // Thread 1 got through the same work in twice the time (its core shared with another
  // process): half its speed. Averaged with the equal start, then followed.
  speeds.record(0, 100.0, 1.0);
  speeds.record(1, 100.0, 2.0);
  std::vector<double> s = speeds.next_shares(2);
  EXPECT_NEAR(s[0], 0.5 * 0.5 + 0.5 * 2.0 / 3.0, 1e-12);
  for (int k = 0; k < 20; ++k) {
    speeds.record(0, 100.0, 1.0);
    speeds.record(1, 100.0, 2.0);
    s = speeds.next_shares(2);
  }
  EXPECT_NEAR(s[0], 2.0 / 3.0, 1e-6);
  EXPECT_NEAR(s[0] + s[1], 1.0, 1e-12);
  // The core became free again: back to equal shares within a few list builds.
  for (int k = 0; k < 8; ++k) {
    speeds.record(0, 100.0, 1.0);
    speeds.record(1, 100.0, 1.0);
    s = speeds.next_shares(2);
  }
  EXPECT_NEAR(s[0], 0.5, 0.01);
  // A thread not measured (no time): the speeds stay as they were.
  speeds.record(0, 100.0, 1.0);
  EXPECT_NEAR(speeds.next_shares(2)[0], s[0], 1e-12);
  // A thread that hardly ran still gets a fifth of an equal share, so it is measured again.
  for (int k = 0; k < 30; ++k) {
    speeds.record(0, 100.0, 1.0);
    speeds.record(1, 100.0, 1e6);
    s = speeds.next_shares(2);
  }
  EXPECT_NEAR(s[1], 0.1 / 1.1, 2e-3);  // (1, 0.1) normalised
  // Between list builds a new split is due only once 50 ms are measured and a share would move
  // by more than 0.02.
  ThreadSpeeds between;
  between.prepare(2);
  between.next_shares(2);
  between.record(0, 100.0, 0.06);
  between.record(1, 100.0, 0.061);
  EXPECT_FALSE(between.resplit_due());  // balanced
  between.next_shares(2);
  between.record(0, 100.0, 0.03);
  between.record(1, 100.0, 0.06);
  EXPECT_FALSE(between.resplit_due());  // not yet 50 ms
  between.record(0, 100.0, 0.03);
  between.record(1, 100.0, 0.06);
  EXPECT_TRUE(between.resplit_due());  // thread 1 at half speed: its share would fall to ~0.42
  // After a check that found the shares in place, the next comes 50 ms of sweeps later.
  ThreadSpeeds later;
  later.prepare(2);
  later.next_shares(2);
  later.record(0, 100.0, 0.06);
  later.record(1, 100.0, 0.06);
  EXPECT_FALSE(later.resplit_due());  // balanced at 60 ms: next look at 110 ms
  later.record(0, 100.0, 0.03);
  later.record(1, 100.0, 0.12);
  EXPECT_FALSE(later.resplit_due());  // 90 ms: not looked at
  later.record(0, 100.0, 0.03);
  later.record(1, 100.0, 0.12);
  EXPECT_TRUE(later.resplit_due());  // 120 ms: thread 1 now at a third of the speed
  ThreadSpeeds balanced;
  balanced.prepare(2);
  balanced.next_shares(2);
  for (int k = 0; k < 10; ++k) {
    balanced.record(0, 100.0, 0.06);
    balanced.record(1, 100.0, 0.06);
  }
  EXPECT_TRUE(balanced.resplit_due());  // 0.6 s measured: folded in, so the tallies stay recent
  // Fixed shares win over the measured ones.
  speeds.fix({0.3, 0.7});
  EXPECT_EQ(speeds.next_shares(2), (std::vector<double>{0.3, 0.7}));
}

// A blown-up bed (here 200 pebbles crammed into a 2 cm cube, each listing all the others) is a
// typed error after the first sweep, on the vector kernel and on the scalar loop, instead of a
// sweep that reads past its buffers.
TEST(DemSystem, APebbleWithMoreListPartnersThanABedAllowsIsATypedError) {
  for (const SimdTarget simd : {SimdTarget::automatic, SimdTarget::scalar}) {
    DemSettings s = pebsim::testing::paper_settings(0.5, 0.2);
    s.simd = simd;
    ParticleSet p;
    std::mt19937_64 rng(5);
    std::uniform_real_distribution<double> u(-0.01, 0.01);
    for (int i = 0; i < 200; ++i) p.add(i, {u(rng), u(rng), 1.0 + u(rng)}, 0.03, 1857.0);
    DemSystem sys(pebsim::testing::big_box(), s, p);
    try {
      sys.run(1);
      ADD_FAILURE() << "no error, simd " << static_cast<int>(simd);
    } catch (const DemError& e) {
      EXPECT_EQ(e.cause(), DemError::Cause::too_many_neighbours);
      EXPECT_NE(std::string(e.what()).find("more than 128 neighbours"), std::string::npos)
          << e.what();
    }
  }
}
