// SPH throughput: particle-steps per second (fluid + boundary particles, as PySPH
// counts them) on one and two threads, planar 2D, r-z and 3D, and at growing particle counts
// (O(N): the rate must stay flat). Each case runs from a settled flow; one "iteration" is a step.
#include <omp.h>

#include <benchmark/benchmark.h>

#include "sph/setups.hpp"
#include "sph/solver.hpp"

using namespace pendular::sph;

namespace {

FluidProperties fluid(double dx) {
  const double nu = 1e-3;
  return {1000.0, 1.0, 2.0 * nu / (1.3 * dx)};
}

template <int D>
Solver<D> poiseuille(int across, int along) {
  ChannelSpec spec;
  spec.numerics.spacing = 1e-3 / across;
  spec.fluid = fluid(spec.numerics.spacing);
  spec.across = across;
  spec.along = along;
  spec.body_acceleration = 8.0 * 1e-3 * 0.1 * spec.fluid.sound_speed / 1e-6;
  Solver<D> s(channel<D>(spec));
  for (int i = 0; i < 200; ++i) s.step();
  return s;
}

Solver<2> pipe_flow(int across, int along) {
  PipeSpec spec;
  spec.numerics.spacing = 1e-3 / across;
  spec.fluid = fluid(spec.numerics.spacing);
  spec.across = across;
  spec.along = along;
  spec.body_acceleration = 4.0 * 1e-3 * 0.1 * spec.fluid.sound_speed / 1e-6;
  Solver<2> s(pipe(spec));
  for (int i = 0; i < 200; ++i) s.step();
  return s;
}

template <class S>
void run(benchmark::State& state, S& s) {
  const long before = s.statistics().steps;
  for (auto _ : state) s.step();
  const double steps = static_cast<double>(s.statistics().steps - before);
  state.counters["particles"] = static_cast<double>(s.particle_count());
  state.counters["particle_steps_per_s"] =
      benchmark::Counter(steps * static_cast<double>(s.particle_count()), benchmark::Counter::kIsRate);
}

// args: threads, particles across (the periodic length is twice that)
void BM_Planar(benchmark::State& state) {
  omp_set_num_threads(static_cast<int>(state.range(0)));
  auto s = poiseuille<2>(static_cast<int>(state.range(1)), 2 * static_cast<int>(state.range(1)));
  run(state, s);
}
void BM_Axisymmetric(benchmark::State& state) {
  omp_set_num_threads(static_cast<int>(state.range(0)));
  auto s = pipe_flow(static_cast<int>(state.range(1)), 2 * static_cast<int>(state.range(1)));
  run(state, s);
}
void BM_Spatial(benchmark::State& state) {
  omp_set_num_threads(static_cast<int>(state.range(0)));
  auto s = poiseuille<3>(static_cast<int>(state.range(1)), static_cast<int>(state.range(1)));
  run(state, s);
}

}  // namespace

BENCHMARK(BM_Planar)->ArgsProduct({{1, 2}, {20, 40, 80, 160}})->Unit(benchmark::kMicrosecond)->UseRealTime();
BENCHMARK(BM_Axisymmetric)->ArgsProduct({{1, 2}, {20, 40, 80}})->Unit(benchmark::kMicrosecond)->UseRealTime();
BENCHMARK(BM_Spatial)->ArgsProduct({{1, 2}, {10, 20, 30}})->Unit(benchmark::kMicrosecond)->UseRealTime();
BENCHMARK_MAIN();
