// Cost of one inverse CDF draw (issue 13, item 2), per kind: the old formulas (Boost.Math's normal
// quantile, std::exp / std::pow / std::log1p, copied here as they were in distributions.cpp)
// against quantile() (AS 241 and h2vtol/numerics/vmath.hpp, one call per u) and quantile_block()
// (the same kernels in a vectorised loop), each over the same 4096 uniforms. The counter
// ns_per_quantile is the time of one draw.
// Run (a shared machine is noisy: repetitions, and read the medians):
//   ./build/tests/bench/h2vtol_bench_distributions --benchmark_repetitions=7
//       --benchmark_report_aggregates_only=true
// (ns_per_quantile prints with the unit "s" of an inverted rate; its value is nanoseconds.)
#include <benchmark/benchmark.h>

#include <algorithm>
#include <boost/math/distributions/normal.hpp>
#include <boost/math/policies/policy.hpp>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "h2vtol/engine/uq/distributions.hpp"
#include "h2vtol/numerics/random.hpp"

namespace {

using h2vtol::Distribution;
using h2vtol::DistributionKind;

// The policy distributions.cpp used (engine/uq/src/math_policy.hpp): no throwing, no long double.
namespace bmp = boost::math::policies;
using OldPolicy =
    bmp::policy<bmp::domain_error<bmp::ignore_error>, bmp::pole_error<bmp::ignore_error>,
                bmp::overflow_error<bmp::ignore_error>, bmp::underflow_error<bmp::ignore_error>,
                bmp::evaluation_error<bmp::ignore_error>, bmp::rounding_error<bmp::ignore_error>,
                bmp::promote_float<false>, bmp::promote_double<false>>;
double old_phi_inv(double p) {
  return boost::math::quantile(boost::math::normal_distribution<double, OldPolicy>(), p);
}

// quantile() as it was before issue 13 (continuous kinds).
double old_quantile(const Distribution& d, double u) {
  switch (d.kind) {
    case DistributionKind::uniform:
      return d.min + u * (d.max - d.min);
    case DistributionKind::normal:
      return d.mean + d.std * old_phi_inv(u);
    case DistributionKind::truncated_normal: {
      double z;
      if (d.min > d.mean) {
        z = -old_phi_inv(d.cdf_min_ - u * (d.cdf_min_ - d.cdf_max_));
      } else {
        z = old_phi_inv(d.cdf_min_ + u * (d.cdf_max_ - d.cdf_min_));
      }
      return std::fmin(std::fmax(d.mean + d.std * z, d.min), d.max);
    }
    case DistributionKind::lognormal:
      return std::exp(d.mu + d.sigma * old_phi_inv(u));
    case DistributionKind::triangular: {
      const double width = d.max - d.min;
      const double f_mode = (d.mode - d.min) / width;
      if (u < f_mode) return d.min + std::sqrt(u * width * (d.mode - d.min));
      return d.max - std::sqrt((1.0 - u) * width * (d.max - d.mode));
    }
    case DistributionKind::weibull:
      return d.min + d.scale * std::pow(-std::log1p(-u), 1.0 / d.shape);
    default:
      return 0.0;
  }
}

constexpr std::size_t kBlock = 4096;

Distribution make(int which) {
  Distribution d;
  switch (which) {
    case 0:
      d.kind = DistributionKind::normal;
      d.mean = 10.0;
      d.std = 2.0;
      break;
    case 1:
      d.kind = DistributionKind::truncated_normal;
      d.mean = 1.0;
      d.std = 2.0;
      d.min = 0.0;
      d.max = 4.0;
      break;
    case 2:
      d.kind = DistributionKind::lognormal;
      d.mu = 0.5;
      d.sigma = 0.4;
      break;
    case 3:
      d.kind = DistributionKind::weibull;
      d.shape = 2.0;
      d.scale = 8.0;
      break;
    case 4:
      d.kind = DistributionKind::triangular;
      d.min = 1.0;
      d.mode = 2.0;
      d.max = 5.0;
      break;
    default:
      d.kind = DistributionKind::uniform;
      d.min = 2.0;
      d.max = 4.0;
      break;
  }
  h2vtol::prepare(d, "bench");
  return d;
}

// 4096 uniforms in (0, 1): (k + 1/2) 2^-53 from xoshiro256**.
std::vector<double> uniforms() {
  h2vtol::Xoshiro256StarStar g(20250613);
  std::vector<double> u(kBlock);
  for (double& v : u) v = (static_cast<double>(g.next() >> 11) + 0.5) * 0x1.0p-53;
  return u;
}

void finish(benchmark::State& state, const Distribution& d) {
  state.SetLabel(h2vtol::distribution_kind_name(d.kind));
  state.counters["ns_per_quantile"] = benchmark::Counter(
      static_cast<double>(state.iterations()) * kBlock * 1e-9,
      benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}

void BM_OldBoost(benchmark::State& state) {
  const Distribution d = make(static_cast<int>(state.range(0)));
  const std::vector<double> u = uniforms();
  std::vector<double> x(kBlock);
  for (auto _ : state) {
    for (std::size_t j = 0; j < kBlock; ++j) x[j] = old_quantile(d, u[j]);
    benchmark::DoNotOptimize(x.data());
    benchmark::ClobberMemory();
  }
  finish(state, d);
}

void BM_Quantile(benchmark::State& state) {
  const Distribution d = make(static_cast<int>(state.range(0)));
  const std::vector<double> u = uniforms();
  std::vector<double> x(kBlock);
  for (auto _ : state) {
    for (std::size_t j = 0; j < kBlock; ++j) x[j] = h2vtol::quantile(d, u[j]);
    benchmark::DoNotOptimize(x.data());
    benchmark::ClobberMemory();
  }
  finish(state, d);
}

void BM_QuantileBlock(benchmark::State& state) {
  const Distribution d = make(static_cast<int>(state.range(0)));
  const std::vector<double> u = uniforms();
  std::vector<double> x(kBlock);
  for (auto _ : state) {
    h2vtol::quantile_block(d, u.data(), x.data(), kBlock);
    benchmark::DoNotOptimize(x.data());
    benchmark::ClobberMemory();
  }
  finish(state, d);
}

// 0 normal, 1 truncated_normal, 2 lognormal, 3 weibull, 4 triangular, 5 uniform.
BENCHMARK(BM_OldBoost)->DenseRange(0, 5);
BENCHMARK(BM_Quantile)->DenseRange(0, 5);
BENCHMARK(BM_QuantileBlock)->DenseRange(0, 5);

}  // namespace

BENCHMARK_MAIN();
