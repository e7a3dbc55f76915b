// Speed of the fixed-step DEM: ns per step of the plain scheme for two spheres, and
// the wall time of one collision run to 0.2 s at dt = 1e-8 s (2e7 steps, an agglomerate, so
// that it runs the whole time), beside the event-aware scheme as the baseline measured in the
// same run. LIGGGHTS' own loop time per step is printed by validation/peers/liggghts/run_peer.py.
#include <benchmark/benchmark.h>

#include "dem/dem.hpp"
#include "src/presets.hpp"

using namespace pendular;

namespace {

void dem_rebound(benchmark::State& state, DemScheme scheme) {
  Case c = preset("stainless-steel-smooth");
  c.solver.dem.scheme = scheme;
  c.solver.dem.readout = DemReadout::film_exit;
  long steps = 0;
  for (auto _ : state) {
    const Outcome o = solve_dem(c, 0.205);
    steps += o.stats.steps;
    benchmark::DoNotOptimize(o.e);
  }
  state.counters["ns_per_step"] =
      benchmark::Counter(static_cast<double>(steps), benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
  state.counters["ns_per_step"].value *= 1e-9;  // kInvert of a rate: time / (steps 1e-9) = ns per step
  state.counters["steps"] = benchmark::Counter(static_cast<double>(steps), benchmark::Counter::kAvgIterations);
}

void dem_full_run(benchmark::State& state, DemScheme scheme) {
  Case c = preset("stainless-steel-smooth");
  c.solver.dem.scheme = scheme;
  c.solver.dem.readout = DemReadout::paper;  // an agglomerate runs to t_end = 0.2 s
  const double v0 = impact_speed(c, 2.0);
  long steps = 0;
  for (auto _ : state) {
    const Outcome o = solve_dem(c, v0);
    steps += o.stats.steps;
    benchmark::DoNotOptimize(o.e);
  }
  state.counters["steps"] = benchmark::Counter(static_cast<double>(steps), benchmark::Counter::kAvgIterations);
  state.counters["ns_per_step"] =
      benchmark::Counter(static_cast<double>(steps), benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
  state.counters["ns_per_step"].value *= 1e-9;  // kInvert of a rate: time / (steps 1e-9) = ns per step
}

}  // namespace

BENCHMARK_CAPTURE(dem_rebound, plain, DemScheme::plain)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(dem_rebound, event_aware, DemScheme::event_aware)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(dem_full_run, plain_0_2s, DemScheme::plain)->Unit(benchmark::kMillisecond)->Iterations(3);
BENCHMARK_CAPTURE(dem_full_run, event_aware_0_2s, DemScheme::event_aware)->Unit(benchmark::kMillisecond)->Iterations(3);

BENCHMARK_MAIN();
