// DEM throughput on the dense settled bed of SPEC section 7 (30,000 pebbles, r = 3 cm, cylinder
// r = 0.9 m, LIGGGHTS hertz + tangential history law, dt = 1e-5 s), at 1 and 2 threads, and on
// 2x, 4x and 8x taller settled beds to check the cost per particle-step stays flat (SizeScaling:
// the 1x and 8x beds in alternating bursts, for a ratio robust to a shared machine).
//
// The bed is bench/data/settled_30k.csv: the state LIGGGHTS reached settling the common initial
// lattice of ../shared/peers (converted by tools/dump_to_pebbles_csv.py), so both codes time the
// same dense bed. The taller beds are settled from it once, by doubling (settled_state below: ~20
// minutes on 2 cores the first time, kept in build/bench/cache). Counters:
// particle_steps_per_second, bytes_per_pebble, contacts_per_pebble (2.50 at 1x, 2.60 at 8x: a
// taller bed has fewer pebbles at its free surface), list_builds_per_1000_steps (0.25-0.6 at 1x,
// 0-2.2 at 8x, i.e. at most one build in a SizeScaling run: at rest while timed). The `simd`
// argument is the dem::SimdTarget: 0 auto, 1 scalar, 2 avx512, 3 avx2, 4 sse4, 5 neon, 6 emu128
// (a target this CPU does not run is skipped with an error).
//
//   build/bench/dem_bench                       # all
//   build/bench/dem_bench --benchmark_filter='DenseBed/threads:1/'
//   build/bench/dem_bench --benchmark_filter='DenseBed/threads:1/stack:1/simd:3'   # AVX2
//   build/bench/dem_bench --benchmark_filter='SizeScaling/threads:1/simd:3'   # AVX2, 30k->240k
#include <benchmark/benchmark.h>
#include <fmt/core.h>
#include <omp.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "core/error.hpp"
#include "core/openmp_wait.hpp"
#include "dem/dem_system.hpp"
#include "io/pebble_writers.hpp"

using namespace pebsim;

namespace {

// The 1x bed, as LIGGGHTS has it (without tangential histories).
const dem::ParticleSet& first_bed() {
  static const dem::ParticleSet bed =
      io::read_pebbles_csv(std::string(PEBSIM_SOURCE_DIR) + "/bench/data/settled_30k.csv", 1857.0);
  return bed;
}

double bed_top(const dem::ParticleSet& p) {
  double top = 0.0;
  for (std::size_t i = 0; i < p.size(); ++i) top = std::max(top, p.position[i].z + p.radius[i]);
  return top;
}

// The benchmark's cavity for the `stack` times taller bed: the cylinder r = 0.9 m, 0.5 m higher
// than `stack` copies of the 1x bed 5 mm apart (the settled taller beds are lower), and its
// contact law.
dem::DemSystem make_system(int stack, const dem::ParticleSet& p,
                           dem::SimdTarget simd = dem::SimdTarget::automatic) {
  const double height = stack * (bed_top(first_bed()) + 0.005) + 0.5;
  geometry::Cavity cavity(geometry::WallProfile({{0.9, 0.0}, {0.9, height}}),
                          geometry::HorizontalPlane{0.0, true}, std::nullopt,
                          geometry::ActiveCore{});
  dem::DemSettings s;
  s.pebble_contact.damping = s.wall_contact.damping = dem::DampingModel::liggghts;
  s.pebble_contact.tangential = s.wall_contact.tangential = dem::TangentialModel::mindlin;
  s.pebble_contact.restitution = s.wall_contact.restitution = 0.5;
  s.pebble_contact.friction = s.wall_contact.friction = 0.2;
  s.time_step = 1e-5;
  s.skin = 0.006;
  s.simd = simd;
  return dem::DemSystem(cavity, s, p);
}

// List builds per 1000 steps of `sys` since it had `before`, over `steps` steps in all.
double builds_per_1000_steps(const dem::DemSystem& sys, std::int64_t before, double steps) {
  return 1000.0 * static_cast<double>(sys.neighbors().builds() - before) / steps;
}

// Touching pebble-pebble pairs per pebble now.
double contacts_per_pebble(const dem::DemSystem& sys) {
  return static_cast<double>(sys.contact_stats().pair_contacts) / sys.particles().size();
}

// Two copies of `bed`, the second 5 mm above the first's highest pebble.
dem::ParticleSet doubled(const dem::ParticleSet& bed) {
  const double lift = bed_top(bed) + 0.005;
  dem::ParticleSet p;
  for (int k = 0; k < 2; ++k)
    for (std::size_t i = 0; i < bed.size(); ++i)
      p.add(bed.id[i] + k * static_cast<std::int64_t>(bed.size()),
            bed.position[i] + Vec3{0, 0, k * lift}, bed.radius[i], 1857.0, bed.velocity[i]);
  return p;
}

// The `stack` times taller bed (2, 4, 8) from the half as tall `half`: a copy of it on top, let
// fall onto it and settled under a drag towards rest (K = m / 0.1 s: at most 1 m/s while
// falling) until the kinetic energy is below 1e-8 J per pebble (the 1x bed's own is 1e-7-5e-7 J:
// its surface pebbles rattle). The copy sinks ~10 cm (its flat bottom layer nests into the rough
// top below): ~0.9 s simulated. Progress on stderr. Returns the pebbles without their contacts'
// histories: it came to rest sliding, so many of its springs are at the Coulomb limit, which
// makes a step ~10 % dearer than in a bed whose springs built up from zero, as the 1x bed's did.
dem::ParticleSet settle_doubled(int stack, const dem::ParticleSet& half) {
  dem::DemSystem sys = make_system(stack, doubled(half));
  const dem::ParticleSet& p = sys.particles();
  std::vector<double> drag(p.size());
  for (std::size_t i = 0; i < p.size(); ++i) drag[i] = p.mass[i] / 0.1;
  sys.set_drag(drag, std::vector<Vec3>(p.size()));
  const auto start = std::chrono::steady_clock::now();
  for (;;) {
    const std::int64_t builds = sys.neighbors().builds();
    sys.run(2000);
    double vmax = 0.0;
    for (const Vec3& v : p.velocity) vmax = std::max(vmax, norm(v));
    const double kinetic = sys.energy().translational / static_cast<double>(p.size());
    const std::chrono::duration<double> wall = std::chrono::steady_clock::now() - start;
    fmt::print(stderr,
               "  t = {:.2f} s: {:.1e} J per pebble, fastest {:.1e} m/s, {:.2f} contacts per "
               "pebble, {:.1f} list builds per 1000 steps ({:.0f} s)\n",
               sys.time(), kinetic, vmax, contacts_per_pebble(sys),
               builds_per_1000_steps(sys, builds, 2000), wall.count());
    if (kinetic < 1e-8) break;
    if (sys.time() > 10.0)
      throw Error(fmt::format("the {}-pebble bench bed did not settle in 10 s", p.size()));
  }
  return p;
}

dem::DemSystem restore(int stack, dem::SimdTarget simd = dem::SimdTarget::automatic);

std::string read_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

// The checkpoint (DemSystem::write_state, with the contact histories) of the settled bed `stack`
// times as tall (1, 2, 4 or 8), prepared alike for every size: the pebbles without their contact
// histories (the 1x bed bench/data/settled_30k.csv, a taller one the half as tall doubled by
// settle_doubled), then 20,000 steps, in which the springs build up from zero and the bed comes
// to rest again (a taller bed slides more in them: the 240,000-pebble bed's steps cost ~10 % more
// in its first 10,000 steps, the 30,000-pebble bed's do not change). Settling the 2x, 4x and 8x
// beds takes ~20 minutes on 2 cores (2025), so each checkpoint is kept in the build tree
// (PEBSIM_BENCH_CACHE_DIR/settled_<n>k.state) and read from there by later runs: delete them to
// settle again (after a change of the contact law or of the checkpoint format).
std::string state_path(int stack) {
  return fmt::format("{}/settled_{}k.state", PEBSIM_BENCH_CACHE_DIR, 30 * stack);
}

const std::string& settled_state(int stack) {
  static std::map<int, std::string> states;
  if (const auto found = states.find(stack); found != states.end()) return found->second;
  const std::string path = state_path(stack);
  std::string bytes;
  if (std::filesystem::exists(path)) {
    bytes = read_file(path);
  } else {
    dem::ParticleSet half;
    if (stack > 1) half = restore(stack / 2).particles();
    const int threads = omp_get_max_threads();
    omp_set_num_threads(omp_get_num_procs());  // every core for it, whatever the benchmark times
    fmt::print(stderr, "settling the {}x bed ({} pebbles) once, kept in {}\n", stack, 30000 * stack,
               path);
    dem::DemSystem sys = make_system(stack, stack == 1 ? first_bed() : settle_doubled(stack, half));
    sys.run(20000);
    omp_set_num_threads(threads);
    std::ostringstream os;
    sys.write_state(os);
    bytes = os.str();
    std::filesystem::create_directories(PEBSIM_BENCH_CACHE_DIR);
    std::ofstream out(path + ".part", std::ios::binary);
    out << bytes;
    out.close();
    if (!out) throw Error(fmt::format("cannot write {}.part (disk full?)", path));
    std::filesystem::rename(path + ".part", path);
  }
  return states.emplace(stack, std::move(bytes)).first->second;
}

// The settled bed `stack` times as tall, friction mobilised (settled_state).
dem::DemSystem restore(int stack, dem::SimdTarget simd) {
  dem::DemSystem sys = make_system(stack, {}, simd);
  std::istringstream is(settled_state(stack));
  try {
    sys.read_state(is);
  } catch (const std::exception& e) {
    throw Error(
        fmt::format("{}: {} (delete it to settle the bed again)", state_path(stack), e.what()));
  }
  return sys;
}

void DenseBed(benchmark::State& state) {
  const int threads = static_cast<int>(state.range(0));
  const int stack = static_cast<int>(state.range(1));
  omp_set_num_threads(threads);
  const auto simd = static_cast<dem::SimdTarget>(state.range(2));
  if (!dem::simd_target_runs(simd)) {
    state.SkipWithError("this CPU does not run that SIMD target");
    return;
  }
  // The 1x bed as LIGGGHTS times it; the taller ones settled, friction mobilised.
  dem::DemSystem sys = stack == 1 ? make_system(1, first_bed(), simd) : restore(stack, simd);
  // Warm up: lists built.
  sys.run(500);
  const std::int64_t steps_per_iteration = 200;
  const std::int64_t builds_before = sys.neighbors().builds();
  for (auto _ : state) sys.run(steps_per_iteration);
  state.counters["list_builds_per_1000_steps"] = builds_per_1000_steps(
      sys, builds_before, static_cast<double>(state.iterations()) * steps_per_iteration);
  const double particle_steps =
      static_cast<double>(state.iterations()) * steps_per_iteration * sys.particles().size();
  state.counters["particle_steps_per_second"] =
      benchmark::Counter(particle_steps, benchmark::Counter::kIsRate);
  const dem::ContactStats stats = sys.contact_stats();
  state.counters["contacts_per_pebble"] = contacts_per_pebble(sys);
  state.counters["wall_contacts_per_pebble"] =
      static_cast<double>(stats.wall_contacts) / sys.particles().size();
  state.counters["vector_kernel"] = sys.uses_vector_kernel() ? 1 : 0;
  state.SetLabel(dem::simd_target_name(sys.simd_target()));
  state.counters["pebbles"] = static_cast<double>(sys.particles().size());
  state.counters["bytes_per_pebble"] = sys.memory_bytes_per_pebble();
  state.counters["pairs_per_pebble"] =
      static_cast<double>(sys.neighbors().pair_count()) / sys.particles().size();
}

// Cost per particle-step of the 8x bed (240,000 pebbles) over the 1x bed (30,000), measured in
// alternating bursts of the same particle-steps (240 steps of the small bed, 30 of the large), so
// that both sizes see the same phases of a shared machine; counters: the median cost of each size
// [ns per particle-step] and the median of the per-round ratios.
void SizeScaling(benchmark::State& state) {
  const int threads = static_cast<int>(state.range(0));
  omp_set_num_threads(threads);
  const auto simd = static_cast<dem::SimdTarget>(state.range(1));
  if (!dem::simd_target_runs(simd)) {
    state.SkipWithError("this CPU does not run that SIMD target");
    return;
  }
  dem::DemSystem small = restore(1, simd), large = restore(8, simd);
  small.run(500);
  large.run(500);
  auto cost = [](dem::DemSystem& sys, int steps) {
    const auto t0 = std::chrono::steady_clock::now();
    sys.run(steps);
    const std::chrono::duration<double, std::nano> t = std::chrono::steady_clock::now() - t0;
    return t.count() / (static_cast<double>(steps) * sys.particles().size());
  };
  std::vector<double> cost_small, cost_large, ratio;
  const std::int64_t builds_small = small.neighbors().builds(),
                     builds_large = large.neighbors().builds();
  for (auto _ : state) {
    const double a = cost(small, 240), b = cost(large, 30);
    cost_small.push_back(a);
    cost_large.push_back(b);
    ratio.push_back(b / a);
  }
  auto median = [](std::vector<double> v) {
    std::sort(v.begin(), v.end());
    return v[v.size() / 2];
  };
  state.counters["ns_per_particle_step_30k"] = median(cost_small);
  state.counters["ns_per_particle_step_240k"] = median(cost_large);
  state.counters["cost_ratio_240k_over_30k"] = median(ratio);
  const double rounds = static_cast<double>(state.iterations());
  state.counters["list_builds_per_1000_steps_30k"] =
      builds_per_1000_steps(small, builds_small, rounds * 240);
  state.counters["list_builds_per_1000_steps_240k"] =
      builds_per_1000_steps(large, builds_large, rounds * 30);
  // The taller bed has more touching pairs per pebble (fewer at its free surface): the ratio per
  // touching pair takes that part of the work out.
  const double contacts_small = contacts_per_pebble(small),
               contacts_large = contacts_per_pebble(large);
  state.counters["contacts_per_pebble_30k"] = contacts_small;
  state.counters["contacts_per_pebble_240k"] = contacts_large;
  state.counters["cost_ratio_per_contact"] = median(ratio) * contacts_small / contacts_large;
}

}  // namespace

BENCHMARK(SizeScaling)
    ->ArgNames({"threads", "simd"})
    ->Args({1, 0})
    ->Args({2, 0})
    ->Args({1, 3})
    ->Args({2, 3})
    ->Args({1, 4})
    ->Args({2, 4})
    ->Args({1, 1})
    ->Args({2, 1})
    ->Iterations(15)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

BENCHMARK(DenseBed)
    ->ArgNames({"threads", "stack", "simd"})
    ->Args({1, 1, 0})
    ->Args({2, 1, 0})
    ->Args({1, 1, 1})
    ->Args({2, 1, 1})
    ->Args({1, 1, 3})
    ->Args({2, 1, 3})
    ->Args({1, 1, 4})
    ->Args({2, 1, 4})
    ->Args({1, 2, 0})
    ->Args({1, 4, 0})
    ->Args({1, 8, 0})
    ->Args({2, 8, 0})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->MinTime(3.0);

// As pebsim: OpenMP threads wait passively unless OMP_WAIT_POLICY or GOMP_SPINCOUNT says otherwise.
int main(int argc, char** argv) {
  pebsim::use_passive_openmp_wait(argv);
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
