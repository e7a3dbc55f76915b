// Speed of the reference solver: one collision at the default tolerance, a
// 1000-point e(St) table and one critical-St search, single thread; the closed form beside
// them as the baseline measured in the same run. Timings belong here, never in tests.
#include <benchmark/benchmark.h>

#include "sweep/critical.hpp"
#include "sweep/sweep.hpp"
#include "src/presets.hpp"

using namespace pendular;

namespace {

void collision(benchmark::State& state, SolverKind solver, double rtol) {
  Case c = preset("stainless-steel-smooth");
  c.solver.rtol = rtol;
  long steps = 0;
  for (auto _ : state) {
    const Outcome o = solve(c, 0.205, solver);
    steps += o.stats.steps;
    benchmark::DoNotOptimize(o.e);
  }
  state.counters["steps"] = benchmark::Counter(static_cast<double>(steps), benchmark::Counter::kAvgIterations);
  state.counters["rtol"] = rtol;
}

void table_1000(benchmark::State& state, SolverKind solver) {
  const Case& c = preset("stainless-steel-smooth");
  std::vector<double> speeds;
  for (double St : parse_values("0.5:20:1000", false, "--St")) speeds.push_back(impact_speed(c, St));
  for (auto _ : state) benchmark::DoNotOptimize(sweep(c, speeds, solver).size());
}

void critical_search(benchmark::State& state, SolverKind solver) {
  const Case& c = preset("stainless-steel-smooth");
  int solves = 0;
  for (auto _ : state) {
    const CriticalResult r = find_critical(c, solver);
    solves = r.solves;
    benchmark::DoNotOptimize(r.St_c);
  }
  state.counters["solves"] = solves;
}

}  // namespace

// the second argument is the benchmark's name, spelled as tokens: kept as written
// clang-format off
BENCHMARK_CAPTURE(collision, reference_rtol_1e-12, SolverKind::reference, 1e-12)->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(collision, reference_rtol_1e-10, SolverKind::reference, 1e-10)->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(collision, reference_rtol_1e-8, SolverKind::reference, 1e-8)->Unit(benchmark::kMicrosecond);
// clang-format on
BENCHMARK_CAPTURE(collision, closed_form, SolverKind::closed_form, 1e-12)->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(table_1000, reference, SolverKind::reference)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(table_1000, closed_form, SolverKind::closed_form)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(critical_search, reference, SolverKind::reference)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(critical_search, closed_form, SolverKind::closed_form)->Unit(benchmark::kMillisecond);

BENCHMARK_MAIN();
