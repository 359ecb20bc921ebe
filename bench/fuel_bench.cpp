// Conduction inside 30,000 pebbles (the paper's case 1 bed; docs/fuel.md): the steady profiles
// written at the end of a steady run, and one transient step per exchange with k(T) and the
// Butland-Maddison c_p (Picard iterations), and a transient exchange with the profiles as the
// solid's heat store (store_exchange). Target (issue 12): < 5 % of a case-1 exchange
// interval, i.e. < 5 % of 1000 DEM steps at ~150 steps/s on 2 threads = 0.33 s.
#include <benchmark/benchmark.h>

#include <random>

#include "fuel/bed_fuel.hpp"

using namespace pebsim;
using namespace pebsim::fuel;

namespace {

constexpr int pebbles = 30000;

FuelSettings settings(bool nonlinear) {
  Material m;
  m.conductivity =
      nonlinear ? Conductivity::table({500.0, 1500.0}, {30.0, 15.0}) : Conductivity::constant(8.0);
  if (nonlinear) m.heat_capacity.law = HeatCapacityLaw::butland_maddison;
  FuelSettings s;
  s.kinds = {standard_pebble(0.03, 0.025, m, m)};
  return s;
}

struct Bed {
  std::vector<std::int64_t> id;
  std::vector<double> surface, power;
  Bed() {
    std::mt19937_64 rng(7);
    std::uniform_real_distribution<double> t(780.0, 850.0), p(300.0, 1000.0);
    for (int i = 0; i < pebbles; ++i)
      id.push_back(i), surface.push_back(t(rng)), power.push_back(p(rng));
  }
};

void steady(benchmark::State& state) {
  const Bed b;
  BedFuel fuel(settings(state.range(0) != 0));
  for (auto _ : state) fuel.solve_steady(b.id, b.surface, b.power);
  state.counters["pebbles"] = pebbles;
  state.counters["centre_K"] = fuel.temperatures(0).centre;
}

void transient_step(benchmark::State& state) {
  Bed b;
  BedFuel fuel(settings(state.range(0) != 0));
  fuel.solve_steady(b.id, b.surface, b.power);
  for (auto _ : state) {
    for (double& t : b.surface) t += 0.5;
    fuel.step(b.id, b.surface, b.power, 0.05);  // one case-1 exchange interval
  }
  state.counters["pebbles"] = pebbles;
}

/// One transient exchange with the profiles as the store (docs/fuel.md, "The profiles as the
/// store"): `refreshes` linearisations of every pebble (two trial steps each, in parallel as
/// coupling::ProfileSolidStore does; 1 for constant properties, ~3 for k(T) and c_p(T)), then the
/// step itself.
void store_exchange(benchmark::State& state) {
  Bed b;
  const bool nonlinear = state.range(0) != 0;
  const auto refreshes = state.range(1);
  BedFuel fuel(settings(nonlinear));
  fuel.solve_steady(b.id, b.surface, b.power);
  double sink = 0.0;
  for (auto _ : state) {
    for (double& t : b.surface) t += 0.5;
    for (std::int64_t r = 0; r < refreshes; ++r) {
#pragma omp parallel for schedule(dynamic, 64) reduction(+ : sink)
      for (int i = 0; i < pebbles; ++i) {
        const auto [h0, h1] = fuel.trial_step_heats(b.id[i], b.surface[i], b.surface[i] + 1e-3,
                                                    b.power[i], 0.05, 773.0);
        sink += h1 - h0;
      }
    }
    fuel.step(b.id, b.surface, b.power, 0.05);
  }
  benchmark::DoNotOptimize(sink);
  state.counters["pebbles"] = pebbles;
}

}  // namespace

BENCHMARK(store_exchange)
    ->ArgNames({"nonlinear", "refreshes"})
    ->Args({0, 1})
    ->Args({1, 3})
    ->Unit(benchmark::kMillisecond);
BENCHMARK(steady)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);
BENCHMARK(transient_step)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

BENCHMARK_MAIN();
