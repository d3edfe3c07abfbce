// Throughput of one deterministic evaluation (the unit the Monte Carlo engine will repeat):
// a mission flown at a given mass, and a full sizing loop, on the seed example.
// Run: ./build/tests/bench/h2vtol_bench_sizing --benchmark_repetitions=5
#include <benchmark/benchmark.h>

#include "h2vtol/engine/evaluation/audit.hpp"
#include "h2vtol/models/mission.hpp"
#include "h2vtol/models/sizing.hpp"

namespace {

void BM_FlyMission(benchmark::State& state) {
  const h2vtol::Study s = h2vtol::seed_example_study();
  const h2vtol::Air air = h2vtol::study_air(s);
  double mass = 9.78;
  for (auto _ : state) {
    benchmark::DoNotOptimize(mass);
    const h2vtol::MissionResult r = h2vtol::fly_mission(s.aircraft, s.mission, mass, air);
    benchmark::DoNotOptimize(r.energy_J);
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_FlyMission);

void BM_SizeAircraft(benchmark::State& state) {
  h2vtol::Study s = h2vtol::seed_example_study();
  if (state.range(0) == 1) s.aircraft.fuel_cell.model = h2vtol::FuelCellModel::polarization;
  const h2vtol::Air air = h2vtol::study_air(s);
  for (auto _ : state) {
    benchmark::DoNotOptimize(s.aircraft.wing.area_m2);
    const h2vtol::SizingResult r = h2vtol::size_aircraft(s.aircraft, s.mission, s.sizing, air);
    benchmark::DoNotOptimize(r.masses.total_kg);
  }
  state.SetItemsProcessed(state.iterations());
  state.SetLabel(state.range(0) == 1 ? "polarization fuel cell" : "constant efficiency (seed)");
}
BENCHMARK(BM_SizeAircraft)->Arg(0)->Arg(1);

}  // namespace

BENCHMARK_MAIN();
