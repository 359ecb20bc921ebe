// One insertion batch into the paper's empty core (case 1's fill region, z in [-0.56, 2.0] m,
// r = 3 cm): random sequential insertion stopped after 20,000 misses (`random`) against the same
// insertion carried on to saturation (`saturated`). Counter: pebbles (the batch's count).
//
//   build/bench/insertion_bench
#include <benchmark/benchmark.h>

#include <random>

#include "dem/insertion.hpp"

using namespace pebsim;

namespace {

void FirstBatch(benchmark::State& state) {
  const auto cavity = geometry::Cavity::htr10_flipped();
  const dem::InsertionRegion region{-0.56, 2.0, 0.0};
  const bool saturated = state.range(0) == 1;
  std::size_t placed = 0;
  for (auto _ : state) {
    std::mt19937_64 rng(2026);
    const dem::ParticleSet p = saturated
                                   ? dem::insert_saturated(cavity, region, 30000, {}, {}, rng, 0)
                                   : dem::insert_random(cavity, region, 30000, {}, {}, rng, 0);
    placed = p.size();
    benchmark::DoNotOptimize(placed);
  }
  state.counters["pebbles"] = static_cast<double>(placed);
}

}  // namespace

BENCHMARK(FirstBatch)
    ->ArgNames({"saturated"})
    ->Args({0})
    ->Args({1})
    ->Iterations(3)
    ->Unit(benchmark::kMillisecond);

BENCHMARK_MAIN();
