// Transitions per second per core (seed 6.2): the default study's hover-to-cruise transition of
// the sized seed aircraft, 6-DOF RK4 at a 1 ms step (and 2 and 5 ms), controller and two
// bounded allocations at 100 Hz, with and without Dryden turbulence.
// Run: ./build/tests/bench/h2vtol_bench_transition --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>

#include "h2vtol/engine/evaluation/audit.hpp"
#include "h2vtol/engine/evaluation/design.hpp"

namespace {

void BM_Transition(benchmark::State& state) {
  h2vtol::Study s = h2vtol::seed_example_study();
  s.flight.step_s = static_cast<double>(state.range(0)) * 1e-3;
  if (state.range(1) == 1) s.flight.turbulence_wind_at_20ft_m_s = 7.7;
  const h2vtol::FlightDesign d = h2vtol::size_for_flight(s);
  long steps = 0;
  for (auto _ : state) {
    const h2vtol::TransitionResult r = h2vtol::simulate_transition(d.model, d.transition);
    steps += r.steps;
    benchmark::DoNotOptimize(r.energy_J);
  }
  state.SetItemsProcessed(state.iterations());  // items/s = transitions per second
  state.counters["steps"] = benchmark::Counter(static_cast<double>(steps), benchmark::Counter::kAvgIterations);
  state.SetLabel(state.range(1) == 1 ? "Dryden W20 7.7 m/s" : "calm air");
}
BENCHMARK(BM_Transition)->Args({1, 0})->Args({1, 1})->Args({2, 0})->Args({5, 0})->Unit(benchmark::kMillisecond);

}  // namespace
BENCHMARK_MAIN();
