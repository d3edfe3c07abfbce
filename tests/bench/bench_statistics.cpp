// Issue 13: the statistics of a run's block, per value: QuantileSketch::add_block and
// moments_of on columns shaped like the baseline study's outputs (a narrow normal, a wide
// lognormal, a constant, zeros, values of both signs), at the run's block size.
//   build/tests/bench/h2vtol_bench_statistics --benchmark_repetitions=5
//       --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>

#include <cmath>
#include <random>
#include <vector>

#include "h2vtol/engine/uq/statistics.hpp"

namespace {

constexpr size_t kBlock = 4096;  // rows per block, as run's default chunk gives

std::vector<double> column(int shape, size_t n) {
  std::mt19937_64 rng(42);
  std::normal_distribution<double> z(0.0, 1.0);
  std::vector<double> x(n);
  for (double& v : x) {
    switch (shape) {
      case 0: v = 9.95 + 0.2 * z(rng); break;            // takeoff mass: narrow
      case 1: v = std::exp(-6.0 + 1.5 * z(rng)); break;  // wide, many binades
      case 2: v = 0.0174179; break;                       // a constant output
      case 3: v = 0.0; break;                             // battery energy: zeros
      default: v = 0.003 + 0.004 * z(rng); break;         // margin: both signs
    }
  }
  return x;
}
const char* kShapeName[] = {"narrow", "wide", "constant", "zeros", "signed"};

void BM_SketchAddBlock(benchmark::State& state) {
  const int shape = static_cast<int>(state.range(0));
  const std::vector<double> x = column(shape, kBlock);
  h2vtol::QuantileSketch sketch;
  for (auto _ : state) {
    sketch.clear();
    sketch.add_block(x.data(), x.size());
    benchmark::DoNotOptimize(sketch);
  }
  state.counters["ns_per_value"] = benchmark::Counter(
      static_cast<double>(state.iterations()) * kBlock,
      benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
  state.SetLabel(kShapeName[shape]);
}
BENCHMARK(BM_SketchAddBlock)->DenseRange(0, 4);

// A block's sketch merged into a run's (what the reduction does after each block).
void BM_SketchMerge(benchmark::State& state) {
  const int shape = static_cast<int>(state.range(0));
  const std::vector<double> x = column(shape, kBlock);
  h2vtol::QuantileSketch block, total;
  block.add_block(x.data(), x.size());
  for (auto _ : state) {
    total.merge(block);
    benchmark::DoNotOptimize(total);
  }
  state.counters["ns_per_value"] = benchmark::Counter(
      static_cast<double>(state.iterations()) * kBlock,
      benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
  state.SetLabel(kShapeName[shape]);
}
BENCHMARK(BM_SketchMerge)->DenseRange(0, 4);

void BM_MomentsOf(benchmark::State& state) {
  const int shape = static_cast<int>(state.range(0));
  const std::vector<double> x = column(shape, kBlock);
  for (auto _ : state) {
    h2vtol::Moments m = h2vtol::moments_of(x.data(), x.size());
    benchmark::DoNotOptimize(m);
  }
  state.counters["ns_per_value"] = benchmark::Counter(
      static_cast<double>(state.iterations()) * kBlock,
      benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
  state.SetLabel(kShapeName[shape]);
}
BENCHMARK(BM_MomentsOf)->DenseRange(0, 4);

}  // namespace

BENCHMARK_MAIN();
