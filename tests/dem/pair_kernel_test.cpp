// The vector kernels, on every target this CPU runs (AVX-512, AVX2 and SSE4 here), against
// the reference contact (dem/contact.hpp): contact by contact, pairs and walls, for every option
// of dem/contact_law.hpp; and whole trajectories against the scalar loop, bit for bit (the kernel
// repeats the scalar arithmetic operation for operation), for alike and polydisperse pebbles, on
// 1 and 2 threads, with collisions, sliding, wall contacts and list rebuilds; and the vector kick
// against the reference kick, and over a run with the drag and external forces.
#include "dem/pair_kernel.hpp"

#include <gtest/gtest.h>
#include <omp.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <memory>
#include <random>
#include <string>
#include <tuple>
#include <vector>

#include "core/constants.hpp"
#include "core/error.hpp"
#include "dem/contact.hpp"
#include "dem/dem_system.hpp"
#include "dem/insertion.hpp"
#include "dem_test_support.hpp"

using namespace pebsim;
using namespace pebsim::dem;

namespace {

DemSystem colliding_bed(double radius_spread, SimdTarget simd) {
  // A cylinder of radius 0.6 m; 2,500 pebbles thrown about at up to 1 m/s, falling onto the floor.
  geometry::Cavity cavity(geometry::WallProfile({{0.6, 0.0}, {0.6, 2.0}}),
                          geometry::HorizontalPlane{0.0, true}, std::nullopt,
                          geometry::ActiveCore{});
  DemSettings s = pebsim::testing::paper_settings(0.5, 0.3);
  s.simd = simd;
  DemSystem sys(cavity, s);
  std::mt19937_64 rng(11);
  PebbleSpec spec;
  spec.radius_spread = radius_spread;
  sys.add(insert_lattice(cavity, {0.035, 1.9, 1.0}, 2500, spec, rng, 0));
  return sys;
}

// Exact agreement needs both paths free of fused multiply-adds; a -march=native build may fuse in
// the scalar loop, and then the paths agree to rounding.
bool agree(double a, double b) {
#ifdef __FMA__
  return std::abs(a - b) <= 1e-9 * (1.0 + std::abs(a));
#else
  return std::memcmp(&a, &b, sizeof(double)) == 0 || (a == 0.0 && b == 0.0);
#endif
}

void expect_same_state(const DemSystem& a, const DemSystem& b) {
  const ParticleSet &p = a.particles(), &q = b.particles();
  ASSERT_EQ(p.size(), q.size());
  std::size_t differing = 0;
  for (std::size_t i = 0; i < p.size(); ++i)
    for (auto member : {&ParticleSet::position, &ParticleSet::velocity,
                        &ParticleSet::angular_velocity, &ParticleSet::force})
      for (auto c : {&Vec3::x, &Vec3::y, &Vec3::z})
        if (!agree((p.*member)[i].*c, (q.*member)[i].*c)) ++differing;
  EXPECT_EQ(differing, 0u);
  const auto &ha = a.neighbors().history(), &hb = b.neighbors().history();
  ASSERT_EQ(ha.size(), hb.size());
  std::size_t histories = 0, nonzero = 0;
  for (std::size_t k = 0; k < ha.size(); ++k) {
    if (!agree(ha[k].x, hb[k].x) || !agree(ha[k].y, hb[k].y) || !agree(ha[k].z, hb[k].z))
      ++histories;
    if (norm2(ha[k]) > 0.0) ++nonzero;
  }
  EXPECT_EQ(histories, 0u);
  EXPECT_GT(nonzero, p.size() / 4);  // the comparison covers many live tangential springs
}

// The scalar loop against every vector target this CPU runs but EMU128 (Highway's portable
// fallback, which `auto` never picks; the contact-by-contact tests below cover it). On 2 threads
// only the best target: the split between threads is the same code for every target, and every
// target runs the 1-thread comparisons.
void compare_kernels(double radius_spread, int threads) {
  if (supported_vector_targets().empty()) GTEST_SKIP() << "no vector target runs here";
  const int saved = omp_get_max_threads();
  omp_set_num_threads(threads);
  DemSystem scalar = colliding_bed(radius_spread, SimdTarget::scalar);
  EXPECT_FALSE(scalar.uses_vector_kernel());
  scalar.run(6000);
  EXPECT_GT(scalar.neighbors().builds(), 3);  // rebuilds (and re-sorts) happened on the way
  EXPECT_GT(scalar.contact_stats().wall_contacts, 100);
  for (SimdTarget target : supported_vector_targets()) {
    if (target == SimdTarget::emu128 || (threads > 1 && target != supported_vector_targets()[0]))
      continue;
    SCOPED_TRACE(simd_target_name(target));
    DemSystem vector = colliding_bed(radius_spread, target);
    EXPECT_TRUE(vector.uses_vector_kernel());
    EXPECT_EQ(vector.simd_target(), target);
    vector.run(6000);
    expect_same_state(scalar, vector);
  }
  omp_set_num_threads(saved);
}

}  // namespace

namespace {

constexpr double law_dt = 3e-5;

/// A named contact-law choice.
struct LawOption {
  std::string name;
  ContactSettings settings;
};

// Every combination of the options of dem/contact_law.hpp, taken from their registered names (so a
// new option is covered once it has a name), with restitutions and friction coefficients that
// give sticking and sliding contacts, undamped and frictionless ones.
std::vector<LawOption> every_law_option() {
  std::vector<LawOption> options;
  for (const std::string& damping : damping_model_names())
    for (const std::string& tangential : tangential_model_names())
      for (const auto& [e, mu, ratio] :
           {std::tuple{0.5, 0.2, 3.5}, std::tuple{0.1, 0.6, 2.0}, std::tuple{1.0, 0.0, 3.5}}) {
        ContactSettings s;
        s.damping = damping_model_from_name(damping);
        s.tangential = tangential_model_from_name(tangential);
        s.restitution = e;
        s.friction = mu;
        s.stiffness_ratio = ratio;
        options.push_back({damping + "/" + tangential + " e=" + std::to_string(e) +
                               " mu=" + std::to_string(mu) + " ratio=" + std::to_string(ratio),
                           s});
      }
  return options;
}

// Bit for bit: the kernel is compiled with -ffp-contract=off and this file, for a target without
// fused multiply-adds, cannot fuse either. A -march=native build may fuse the reference's
// arithmetic; then both agree to 1e-9 of the vector's magnitude.
bool same_bits(double a, double b, double scale) {
#ifdef __FMA__
  return std::abs(a - b) <= 1e-9 * scale;
#else
  (void)scale;
  return std::memcmp(&a, &b, sizeof(double)) == 0;
#endif
}
bool same_vec(const Vec3& a, const Vec3& b) {
  const double scale = std::max(norm(a), norm(b));
  return same_bits(a.x, b.x, scale) && same_bits(a.y, b.y, scale) && same_bits(a.z, b.z, scale);
}

/// Random pebbles (velocities, spins), a half list of partners and random histories: about half
/// the listed pairs touch, with overlaps up to a radius.
struct RandomPebbles {
  std::vector<Vec3> x, v, w;
  std::vector<double> r, m;
  std::vector<std::uint32_t> offsets, partners;
  std::vector<Vec3> history;  // per listed pair
  std::vector<Vec3> slots;    // wall-contact histories, four per pebble

  RandomPebbles(bool alike, std::uint64_t seed) {
    std::mt19937_64 rng(seed);
    std::uniform_real_distribution<double> u(-1.0, 1.0), unit(0.0, 1.0);
    const std::size_t n = 48;
    for (std::size_t i = 0; i < n; ++i) {
      x.push_back(Vec3{unit(rng), unit(rng), unit(rng)} * 0.1);
      v.push_back(Vec3{u(rng), u(rng), u(rng)});
      w.push_back(Vec3{u(rng), u(rng), u(rng)} * 30.0);
      r.push_back(alike ? 0.03 : 0.03 * (1.0 + 0.1 * u(rng)));
      m.push_back(1857.0 * sphere_volume(r.back()));
    }
    // A displacement of random direction and a length from 10 nm to 3 cm; one in five zero.
    auto random_history = [&]() {
      if (unit(rng) < 0.2) return Vec3{};
      const Vec3 d{u(rng), u(rng), u(rng)};
      return d * (std::pow(10.0, -8.0 + 6.5 * unit(rng)) / norm(d));
    };
    offsets.push_back(0);
    for (std::size_t i = 0; i < n; ++i) {
      for (std::size_t j = i + 1; j < std::min(n, i + 14); ++j)
        if (unit(rng) < 0.8) {
          partners.push_back(static_cast<std::uint32_t>(j));
          Vec3 h = random_history();
          // Of the touching ones, one in four already in the tangent plane (no turn), one in
          // four nearly so (normal part 1e-9 to 1e-7 of the length: around the turn threshold).
          const double pick = unit(rng);
          if (spheres_touch(x[i], r[i], x[j], r[j]) && pick < 0.5) {
            const Vec3 nrm = (x[i] - x[j]) * (1.0 / norm(x[i] - x[j]));
            const double length = norm(h);
            h -= nrm * dot(h, nrm);
            if (pick > 0.25) h += nrm * (length * std::pow(10.0, -9.0 + 2.0 * unit(rng)));
          }
          history.push_back(h);
        }
      offsets.push_back(static_cast<std::uint32_t>(partners.size()));
    }
    for (std::size_t s = 0; s < 4 * n; ++s) slots.push_back(random_history());
  }
  std::size_t size() const { return x.size(); }
  ContactBody body(std::size_t i) const { return {x[i], v[i], w[i], r[i], m[i]}; }
};

/// Counts of the regimes a comparison went through.
struct Regimes {
  int contacts = 0, sliding = 0, sticking = 0, turned = 0;
  void count(const ContactKinematics& k, const Vec3& before, const Vec3& after) {
    ++contacts;
    Vec3 h = before;
    keep_in_tangent_plane(h, k.normal);
    turned += h != before ? 1 : 0;
    // Sticking leaves history + v_t dt; sliding scales it down to the Coulomb cap.
    (after == h + k.tangential_velocity * law_dt ? sticking : sliding) += 1;
  }
  void expect_covered(const ContactSettings& s, const std::string& what) const {
    EXPECT_GT(contacts, 300) << what;
    EXPECT_GT(turned, 30) << what;
    EXPECT_GT(sliding, 20) << what;
    if (s.friction > 0.0) {
      EXPECT_GT(sticking, 30) << what;
    }
  }
};

// A history that puts a contact at the edge of sliding: |k_t (xi + v_t dt)| = (1 + eps) mu F_n.
Vec3 near_coulomb_limit(const ContactLaw& law, const ContactKinematics& k, double eps) {
  Vec3 none, ft;
  const double fn = law.evaluate(k.effective_radius, k.effective_mass, k.overlap, k.normal_speed,
                                 k.tangential_velocity, law_dt, none, ft);
  const double k_t = law.tangential_stiffness_factor * std::sqrt(k.effective_radius * k.overlap);
  Vec3 tangent = cross(k.normal, Vec3{0.6, 0.0, 0.8});
  tangent = tangent * (1.0 / norm(tangent));
  return tangent * (law.friction * std::max(fn, 0.0) / k_t * (1.0 + eps)) -
         k.tangential_velocity * law_dt;
}

// +-1e-12 to +-1e-6.
double random_eps(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  return (unit(rng) < 0.5 ? -1.0 : 1.0) * std::pow(10.0, -12.0 + 6.0 * unit(rng));
}

// Every listed pair of `p` through evaluate_pair_block and accumulate_pairs, in blocks of pebbles
// as DemSystem makes them; each touching pair against pair_contact, the sums against the
// reference's sums in list order.
void compare_pair_blocks(SimdTarget target, const RandomPebbles& p, bool alike,
                         const ContactLaw& law, const LawOption& option, Regimes& regimes) {
  const std::size_t n = p.size();
  // One in five touching pairs starts at the edge of sliding.
  std::vector<Vec3> start = p.history;
  std::mt19937_64 rng(5);
  for (std::size_t i = 0; i < n; ++i)
    for (std::uint32_t k = p.offsets[i]; k < p.offsets[i + 1]; k += 5) {
      const std::uint32_t j = p.partners[k];
      if (spheres_touch(p.x[i], p.r[i], p.x[j], p.r[j]))
        start[k] = near_coulomb_limit(law, pair_kinematics(p.body(i), p.body(j)), random_eps(rng));
    }
  std::vector<Vec3> hist = start;
  std::vector<Vec3> f(n), t(n), f_ref(n), t_ref(n);
  PairInput in;
  in.position = p.x.data(), in.velocity = p.v.data(), in.angular_velocity = p.w.data();
  in.radius = p.r.data(), in.mass = p.m.data(), in.pebbles = n;
  in.offsets = p.offsets.data(), in.partner = p.partners.data(), in.pairs = p.partners.size();
  in.history = hist.data(), in.law = &law, in.dt = law_dt;
  in.force = f.data(), in.torque = t.data();
  in.target = target;
  if (alike) {
    const EffectiveBody e = effective_body(p.r[0], p.m[0], p.r[0], p.m[0]);
    in.uniform = true;
    in.uniform_radius = p.r[0];
    in.uniform_effective_radius = e.radius, in.uniform_effective_mass = e.mass;
  }
  auto block = std::make_unique<PairBlock>();
  int differing = 0, lost = 0;
  for (std::size_t i0 = 0; i0 < n; i0 += 12) {
    const std::size_t i1 = std::min(n, i0 + 12);
    evaluate_pair_block(in, i0, i1, *block);
    std::uint32_t q = 0;
    for (std::size_t i = i0; i < i1; ++i)
      for (std::uint32_t k = p.offsets[i]; k < p.offsets[i + 1]; ++k) {
        const std::uint32_t j = p.partners[k];
        if (!spheres_touch(p.x[i], p.r[i], p.x[j], p.r[j])) {
          lost += hist[k] == Vec3{} ? 0 : 1;
          continue;
        }
        ASSERT_LT(q, block->touching) << option.name;
        ASSERT_EQ(block->pair[q], static_cast<std::int64_t>(k));
        ASSERT_EQ(block->owner[q], static_cast<std::int64_t>(i));
        ASSERT_EQ(block->partner[q], static_cast<std::int64_t>(j));
        const ContactResult c = pair_contact(law, p.body(i), p.body(j), start[k], law_dt);
        regimes.count(pair_kinematics(p.body(i), p.body(j)), start[k], c.history);
        const PairBlock::Vectors& torque_j = alike ? block->torque_i : block->torque_j;
        // The block holds a n x F_t, minus the torques on the bodies.
        differing += same_vec(block->force.at(q), c.force) ? 0 : 1;
        differing += same_vec(block->torque_i.at(q), -c.torque_i) ? 0 : 1;
        differing += same_vec(torque_j.at(q), -c.torque_j) ? 0 : 1;
        differing += same_vec(block->history.at(q), c.history) ? 0 : 1;
        f_ref[i] += c.force;
        t_ref[i] += c.torque_i;
        f_ref[j] -= c.force;
        t_ref[j] += c.torque_j;
        ++q;
      }
    EXPECT_EQ(q, block->touching) << option.name;
    accumulate_pairs(*block, alike, f.data(), t.data(), hist.data());
  }
  EXPECT_EQ(differing, 0) << option.name;
  EXPECT_EQ(lost, 0) << option.name << ": separated pairs keep no history";
  int sums = 0;
  for (std::size_t i = 0; i < n; ++i)
    sums += (same_vec(f[i], f_ref[i]) ? 0 : 1) + (same_vec(t[i], t_ref[i]) ? 0 : 1);
  EXPECT_EQ(sums, 0) << option.name;
}

// Wall contacts of random pebbles (normals of any direction, overlaps up to 2 mm, one in six
// without a history slot) through evaluate_wall_block, each against wall_contact.
void compare_wall_block(SimdTarget target, const RandomPebbles& p, bool alike,
                        const ContactLaw& law, const LawOption& option, Regimes& regimes) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0), unit(0.0, 1.0);
  WallBlock hits;
  for (std::uint32_t i = 0; i < p.size(); ++i)
    for (std::int32_t s = 0; s < 4; ++s)
      if (unit(rng) < 0.6) {
        const Vec3 d{u(rng), u(rng), u(rng)};
        const std::int32_t slot = unit(rng) < 1.0 / 6.0 ? -1 : static_cast<std::int32_t>(4 * i) + s;
        hits.add(i, slot, 2e-3 * unit(rng) + 1e-9, d * (1.0 / norm(d)));
      }
  // One in five with a slot starts at the edge of sliding.
  std::vector<Vec3> slots = p.slots;
  for (std::size_t q = 0; q < hits.size(); q += 5)
    if (hits.slot[q] >= 0) {
      const WallBody wall{{hits.nx[q], hits.ny[q], hits.nz[q]}, hits.overlap[q]};
      slots[hits.slot[q]] =
          near_coulomb_limit(law, wall_kinematics(p.body(hits.pebble[q]), wall), random_eps(rng));
    }
  WallInput in{p.v.data(), p.w.data(), p.r.data(), p.m.data(), slots.data(), &law,
               law_dt,     alike,      p.r[0],     p.m[0],     target};
  evaluate_wall_block(in, hits);
  ASSERT_EQ(hits.fx.size(), hits.size());
  int differing = 0;
  for (std::size_t q = 0; q < hits.size(); ++q) {
    const WallBody wall{{hits.nx[q], hits.ny[q], hits.nz[q]}, hits.overlap[q]};
    const Vec3 h = hits.slot[q] >= 0 ? slots[hits.slot[q]] : Vec3{};
    const ContactBody pebble = p.body(hits.pebble[q]);
    const ContactResult c = wall_contact(law, pebble, wall, h, law_dt);
    regimes.count(wall_kinematics(pebble, wall), h, c.history);
    differing += same_vec({hits.fx[q], hits.fy[q], hits.fz[q]}, c.force) ? 0 : 1;
    differing += same_vec({hits.tx[q], hits.ty[q], hits.tz[q]}, -c.torque_i) ? 0 : 1;
    differing += same_vec({hits.hx[q], hits.hy[q], hits.hz[q]}, c.history) ? 0 : 1;
  }
  EXPECT_EQ(differing, 0) << option.name;
}

void compare_with_reference(bool alike, bool walls) {
  if (supported_vector_targets().empty()) GTEST_SKIP() << "no vector target runs here";
  const Material pebble_material{1e9, 0.3}, wall_material{2e9, 0.25};
  const std::vector<RandomPebbles> beds{{alike, 1}, {alike, 2}, {alike, 3}};
  for (SimdTarget target : supported_vector_targets()) {
    SCOPED_TRACE(simd_target_name(target));
    for (const LawOption& option : every_law_option()) {
      const ContactLaw law = ContactLaw::make(
          pebble_material, walls ? wall_material : pebble_material, option.settings);
      Regimes regimes;
      for (const RandomPebbles& p : beds) {
        if (walls)
          compare_wall_block(target, p, alike, law, option, regimes);
        else
          compare_pair_blocks(target, p, alike, law, option, regimes);
      }
      regimes.expect_covered(option.settings, option.name);
    }
  }
}

}  // namespace

TEST(PairKernel, PairBlockMatchesTheReferenceContactForEveryLawOptionAlikePebbles) {
  compare_with_reference(true, false);
}

TEST(PairKernel, PairBlockMatchesTheReferenceContactForEveryLawOptionPolydisperse) {
  compare_with_reference(false, false);
}

TEST(PairKernel, WallBlockMatchesTheReferenceContactForEveryLawOptionAlikePebbles) {
  compare_with_reference(true, true);
}

TEST(PairKernel, WallBlockMatchesTheReferenceContactForEveryLawOptionPolydisperse) {
  compare_with_reference(false, true);
}

TEST(PairKernel, VectorPairLoopMatchesScalarForAlikePebbles) {
  compare_kernels(0.0, 1);
}

TEST(PairKernel, VectorPairLoopMatchesScalarForPolydispersePebbles) {
  compare_kernels(0.1, 1);
}

TEST(PairKernel, VectorPairLoopMatchesScalarOnTwoThreads) {
  compare_kernels(0.1, 2);
}

TEST(PairKernel, AutomaticUsesTheBestVectorTargetTheCpuRuns) {
  DemSystem sys = colliding_bed(0.0, SimdTarget::automatic);
  const auto& targets = supported_vector_targets();
  const bool vector = !targets.empty() && targets.front() != SimdTarget::emu128;
  EXPECT_EQ(sys.uses_vector_kernel(), vector);
  EXPECT_EQ(sys.simd_target(), vector ? targets.front() : SimdTarget::scalar);
#if defined(__x86_64__)
  // Every x86-64 CPU of the last fifteen years runs SSE4 (Highway's SSE4 target: SSE4.2, CLMUL,
  // AES), and this build compiles it.
  EXPECT_TRUE(simd_target_runs(SimdTarget::sse4));
#endif
}

TEST(PairKernel, ATargetThisCpuDoesNotRunIsAnErrorListingTheOnesItRuns) {
  const std::vector<std::string> names = runnable_simd_target_names();
  ASSERT_GE(names.size(), 2u);
  EXPECT_EQ(names[0], "auto");
  EXPECT_EQ(names[1], "scalar");
  for (const std::string& name : simd_targets().names()) {
    const SimdTarget t = simd_targets().from_name(name);
    const bool runs = std::find(names.begin(), names.end(), name) != names.end();
    EXPECT_EQ(simd_target_runs(t), runs) << name;
    if (runs) continue;
    try {
      resolve_simd_target(t);
      ADD_FAILURE() << name << " resolved on a CPU that does not run it";
    } catch (const Error& e) {
      const std::string what = e.what();
      EXPECT_NE(what.find("'" + name + "'"), std::string::npos) << what;
      EXPECT_NE(what.find("valid here: auto, scalar"), std::string::npos) << what;
    }
  }
#if defined(__x86_64__)
  EXPECT_FALSE(simd_target_runs(SimdTarget::neon));  // at least one target is refused here
#endif
}

namespace {

// The kick of DemSystem's scalar loop, written out here as the test's reference: `half_kicks`
// half kicks (with the implicit drag), then with `drift` the drift and the body forces.
struct KickArrays {
  std::vector<Vec3> x, v, w, f, t, ext, push;
  std::vector<double> shrink, m, inv_m, inv_i;
};

KickArrays random_kick_arrays(std::size_t n, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0), pos(0.5, 2.0);
  auto vec = [&](double s) { return Vec3{s * u(rng), s * u(rng), s * u(rng)}; };
  KickArrays a;
  for (std::size_t i = 0; i < n; ++i) {
    a.x.push_back(vec(1.0)), a.v.push_back(vec(0.5)), a.w.push_back(vec(10.0));
    a.f.push_back(vec(20.0)), a.t.push_back(vec(0.3)), a.ext.push_back(vec(2.0));
    a.push.push_back(vec(1.0));
    a.shrink.push_back(1.0 / (1.0 + 1e-3 * pos(rng)));
    a.m.push_back(0.2 * pos(rng));
    a.inv_m.push_back(1.0 / a.m.back());
    a.inv_i.push_back(1.0 / (0.4 * a.m.back() * 9e-4));
  }
  return a;
}

void reference_kick(KickArrays& a, const KickInput& in, int half_kicks, bool drift,
                    std::size_t first, std::size_t last) {
  const double half = 0.5 * in.dt;
  for (std::size_t i = first; i < last; ++i) {
    const std::size_t e = in.alike ? 0 : i;
    const double cv = half * a.inv_m[e], cw = half * a.inv_i[e];
    for (int k = 0; k < half_kicks; ++k) {
      if (in.drag_shrink)
        a.v[i] = (a.v[i] + (a.f[i] + a.push[i]) * cv) * a.shrink[i];
      else
        a.v[i] += a.f[i] * cv;
      a.w[i] += a.t[i] * cw;
    }
    if (!drift) continue;
    a.x[i] += a.v[i] * in.dt;
    a.f[i] = in.gravity * a.m[e] + (in.external_force ? a.ext[i] : Vec3{});
    a.t[i] = Vec3{};
  }
}

KickInput kick_input_of(KickArrays& a, SimdTarget target, bool alike, bool drag, bool external) {
  KickInput in;
  in.position = a.x.data(), in.velocity = a.v.data(), in.angular_velocity = a.w.data();
  in.force = a.f.data(), in.torque = a.t.data();
  in.external_force = external ? a.ext.data() : nullptr;
  in.drag_push = drag ? a.push.data() : nullptr;
  in.drag_shrink = drag ? a.shrink.data() : nullptr;
  in.mass = a.m.data(), in.inv_mass = a.inv_m.data(), in.inv_inertia = a.inv_i.data();
  in.alike = alike;
  in.gravity = {0.0, 0.0, -9.81};
  in.dt = 6.25e-5;
  in.target = target;
  return in;
}

}  // namespace

TEST(PairKernel, VectorKickMatchesTheReferenceKickOnEveryTarget) {
  // 37 pebbles from pebble 3: whole vectors up to the last one that fits, nothing past it; the
  // largest v^2 bounded per axis, (max vx^2 + max vy^2) + max vz^2.
  constexpr std::size_t n = 37, first = 3;
  const std::vector<SimdTarget>& targets = supported_vector_targets();
  if (targets.empty()) GTEST_SKIP() << "no vector target runs here";
  int cases = 0;
  for (SimdTarget target : targets)
    for (bool alike : {true, false})
      for (bool drag : {true, false})
        for (bool external : {true, false})
          for (auto [half_kicks, drift] : {std::pair{2, true}, {1, true}, {1, false}}) {
            SCOPED_TRACE(::testing::Message()
                         << simd_target_name(target) << " alike " << alike << " drag " << drag
                         << " external " << external << " half kicks " << half_kicks << " drift "
                         << drift);
            KickArrays vector = random_kick_arrays(n, 5), reference = vector;
            const KickInput in = kick_input_of(vector, target, alike, drag, external);
            const KickResult r = kick_vectors(in, half_kicks, drift, first, n);
            EXPECT_LE(r.end, n);
            EXPECT_GT(r.end + 8, n);  // at most 8 lanes: less than a vector left
            EXPECT_FALSE(r.nan);
            reference_kick(reference, in, half_kicks, drift, first, r.end);
            int differing = 0;
            double vmax2 = 0.0;
            Vec3 axis_max;  // of vx^2, vy^2, vz^2: the kick's bound on v^2
            for (std::size_t i = 0; i < n; ++i) {
              for (auto member :
                   {&KickArrays::x, &KickArrays::v, &KickArrays::w, &KickArrays::f, &KickArrays::t})
                differing += (vector.*member)[i] == (reference.*member)[i] ? 0 : 1;
              if (i < first || i >= r.end) continue;
              const Vec3 v = reference.v[i];
              vmax2 = std::max(vmax2, norm2(v));
              axis_max = {std::max(axis_max.x, v.x * v.x), std::max(axis_max.y, v.y * v.y),
                          std::max(axis_max.z, v.z * v.z)};
            }
            EXPECT_EQ(differing, 0);
            EXPECT_EQ(r.vmax2, drift ? (axis_max.x + axis_max.y) + axis_max.z : 0.0);
            EXPECT_GE(r.vmax2, drift ? vmax2 : 0.0);
            ++cases;
          }
  EXPECT_EQ(cases, 24 * static_cast<int>(targets.size()));
}

TEST(PairKernel, VectorKickReportsANaNVelocity) {
  const std::vector<SimdTarget>& targets = supported_vector_targets();
  if (targets.empty()) GTEST_SKIP() << "no vector target runs here";
  for (SimdTarget target : targets) {
    KickArrays a = random_kick_arrays(16, 9);
    a.f[5].y = std::nan("");
    const KickResult r = kick_vectors(kick_input_of(a, target, true, true, false), 2, true, 0, 16);
    EXPECT_EQ(r.end, 16u) << simd_target_name(target);
    EXPECT_TRUE(r.nan) << simd_target_name(target);
  }
}

TEST(PairKernel, VectorKickMatchesScalarWithDragAndExternalForcesOverARun) {
  // The whole system, scalar against every vector target (the kick runs on the case's target),
  // with the drag and an external force on every pebble.
  auto with_fluid = [](DemSystem sys) {
    const std::size_t n = sys.particles().size();
    std::vector<Vec3> ext(n);
    for (std::size_t i = 0; i < n; ++i)
      ext[i] = 9.81 * sys.particles().mass[i] * Vec3{0.3, 0.0, -0.2};
    sys.set_external_forces(ext);
    sys.set_drag(std::vector<double>(n, 0.5), std::vector<Vec3>(n, Vec3{0.1, 0.0, -0.3}));
    return sys;
  };
  for (double spread : {0.0, 0.1}) {
    DemSystem scalar = with_fluid(colliding_bed(spread, SimdTarget::scalar));
    scalar.run(6000);
    for (SimdTarget target : supported_vector_targets()) {
      SCOPED_TRACE(::testing::Message() << simd_target_name(target) << " spread " << spread);
      DemSystem vector = with_fluid(colliding_bed(spread, target));
      vector.run(6000);
      expect_same_state(scalar, vector);
    }
  }
}
