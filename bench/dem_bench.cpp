// DEM throughput on the dense settled bed of SPEC section 7 (30,000 pebbles, r = 3 cm, cylinder
// r = 0.9 m, LIGGGHTS hertz + tangential history law, dt = 1e-5 s), at 1 and 2 threads, and on
// 2x, 4x and 8x taller beds (stacked copies) to check the cost per particle-step stays flat
// (SizeScaling: the 1x and 8x beds in alternating bursts, for a ratio robust to a shared machine).
//
// The bed is bench/data/settled_30k.csv: the state LIGGGHTS reached settling the common initial
// lattice of ../shared/peers (converted by tools/dump_to_pebbles_csv.py), so both codes time the
// same dense bed. Counters: particle_steps_per_second, bytes_per_pebble, list_builds_per_1000_steps
// (0.25 on the settled 1x bed; the stacked copies above the first fall, so a taller bed moves,
// loses contacts and rebuilds its list more often while timed: ~2.5 at 8x). The `simd` argument is
// the dem::SimdTarget: 0 auto, 1 scalar, 2 avx512, 3 avx2, 4 sse4, 5 neon, 6 emu128 (a target this
// CPU does not run is skipped with an error).
//
//   build/bench/dem_bench                       # all
//   build/bench/dem_bench --benchmark_filter='DenseBed/threads:1/'
//   build/bench/dem_bench --benchmark_filter='DenseBed/threads:1/stack:1/simd:3'   # AVX2
//   build/bench/dem_bench --benchmark_filter='SizeScaling/threads:1/simd:3'   # AVX2, 30k->240k
#include <benchmark/benchmark.h>
#include <omp.h>

#include <algorithm>
#include <chrono>
#include <vector>

#include "core/openmp_wait.hpp"
#include "dem/dem_system.hpp"
#include "io/pebble_writers.hpp"

using namespace pebsim;

namespace {

const dem::ParticleSet& settled_bed() {
  static const dem::ParticleSet bed =
      io::read_pebbles_csv(std::string(PEBSIM_SOURCE_DIR) + "/bench/data/settled_30k.csv", 1857.0);
  return bed;
}

dem::DemSystem make_system(int stack, dem::SimdTarget simd = dem::SimdTarget::automatic) {
  const dem::ParticleSet& one = settled_bed();
  double top = 0.0;
  for (std::size_t i = 0; i < one.size(); ++i)
    top = std::max(top, one.position[i].z + one.radius[i]);
  const double lift = top + 0.005;
  geometry::Cavity cavity(geometry::WallProfile({{0.9, 0.0}, {0.9, stack * lift + 0.5}}),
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
  dem::ParticleSet p;
  for (int k = 0; k < stack; ++k)
    for (std::size_t i = 0; i < one.size(); ++i)
      p.add(one.id[i] + k * static_cast<std::int64_t>(one.size()),
            one.position[i] + Vec3{0, 0, k * lift}, one.radius[i], 1857.0, one.velocity[i]);
  return dem::DemSystem(cavity, s, p);
}

// List builds per 1000 steps of `sys` since it had `before`, over `steps` steps in all.
double builds_per_1000_steps(const dem::DemSystem& sys, std::int64_t before, double steps) {
  return 1000.0 * static_cast<double>(sys.neighbors().builds() - before) / steps;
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
  dem::DemSystem sys = make_system(stack, simd);
  // Warm up: lists built. The stacked copies start 5 mm above each other and fall: the taller
  // beds are not at rest while timed (list_builds_per_1000_steps shows it).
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
  state.counters["contacts_per_pebble"] =
      static_cast<double>(stats.pair_contacts) / sys.particles().size();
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
  dem::DemSystem small = make_system(1, simd), large = make_system(8, simd);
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
