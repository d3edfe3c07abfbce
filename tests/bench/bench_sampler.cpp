// Throughput of the sampler's uniforms: nanoseconds per sample (1e9 / items_per_second) of an
// 8-dimensional point, drawn one sample at a time (Sampler::uniforms) and as a block
// (Sampler::uniforms_block); argument 0: monte_carlo, 1: latin_hypercube, 2: sobol (R = 8).
// Run: ./build/tests/bench/h2vtol_bench_sampler --benchmark_repetitions=5
#include <benchmark/benchmark.h>

#include <vector>

#include "h2vtol/engine/uq/sampler.hpp"

namespace {

constexpr int kDims = 8;

// One sample at a time: u[d] of sample i, for `block` consecutive samples per iteration.
void BM_UniformsPerSample(benchmark::State& state) {
  const auto kind = static_cast<h2vtol::SamplerKind>(state.range(0));
  const uint64_t block = 4096;
  const h2vtol::Sampler s(kind, 12345, uint64_t{1} << 20, kDims, 8);
  std::vector<double> u(block * kDims);
  uint64_t first = 0;
  for (auto _ : state) {
    for (uint64_t j = 0; j < block; ++j) s.uniforms(first + j, u.data() + j * kDims);
    benchmark::DoNotOptimize(u.data());
    benchmark::ClobberMemory();
    first = (first + block) & ((uint64_t{1} << 20) - 1);
  }
  state.SetItemsProcessed(state.iterations() * static_cast<int64_t>(block));
}
BENCHMARK(BM_UniformsPerSample)
    ->Arg(static_cast<int>(h2vtol::SamplerKind::monte_carlo))
    ->Arg(static_cast<int>(h2vtol::SamplerKind::latin_hypercube))
    ->Arg(static_cast<int>(h2vtol::SamplerKind::sobol));

// A block of `block` samples at once, structure-of-arrays (u[d * block + j]).
void BM_UniformsBlock(benchmark::State& state) {
  const auto kind = static_cast<h2vtol::SamplerKind>(state.range(0));
  const uint64_t block = static_cast<uint64_t>(state.range(1));
  const h2vtol::Sampler s(kind, 12345, uint64_t{1} << 20, kDims, 8);
  std::vector<double> u(block * kDims);
  uint64_t first = 0;
  for (auto _ : state) {
    s.uniforms_block(first, block, u.data(), block);
    benchmark::DoNotOptimize(u.data());
    benchmark::ClobberMemory();
    first = (first + block) & ((uint64_t{1} << 20) - 1);
  }
  state.SetItemsProcessed(state.iterations() * static_cast<int64_t>(block));
}
BENCHMARK(BM_UniformsBlock)
    ->Args({static_cast<int>(h2vtol::SamplerKind::monte_carlo), 4096})
    ->Args({static_cast<int>(h2vtol::SamplerKind::monte_carlo), 256})
    ->Args({static_cast<int>(h2vtol::SamplerKind::latin_hypercube), 4096})
    ->Args({static_cast<int>(h2vtol::SamplerKind::sobol), 4096});

}  // namespace

BENCHMARK_MAIN();
