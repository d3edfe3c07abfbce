// Global sensitivity estimators (engine/uq/sensitivity.hpp): Saltelli indices of the Ishigami
// and Sobol g functions against their closed forms, bootstrap coverage and thread-count
// determinism, the given-data measures on a linear Gaussian model, the binning index on
// Ishigami, failure attribution on a truncated normal, and the degenerate cases (constant
// output or input, no failures, all failures). Every sample comes from a fixed seed, so each
// outcome is deterministic; each tolerance is stated with the formula it comes from.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <functional>
#include <limits>
#include <numbers>
#include <vector>

#include <tbb/task_arena.h>

#include "h2vtol/engine/uq/sampler.hpp"
#include "h2vtol/engine/uq/sensitivity.hpp"
#include "h2vtol/models/error.hpp"
#include "h2vtol/numerics/inverse_normal.hpp"

namespace h2vtol {
namespace {

constexpr double kPi = std::numbers::pi;

// ---------------------------------------------------------------------------------------------
// Closed forms
// ---------------------------------------------------------------------------------------------

// Ishigami: f = sin x1 + a sin^2 x2 + b x3^4 sin x1, x_i ~ U(-pi, pi) (T. Ishigami, T. Homma,
// ISUMA 1990; the decomposition in Saltelli et al., "Sensitivity analysis in practice", 2004,
// sec. 3.5, and Sobol' and Levitan 1999). With E sin^2 = 1/2, Var sin^2 x = 1/8,
// E x^4 = pi^4 / 5, E x^8 = pi^8 / 9 for x ~ U(-pi, pi):
//   V1  = Var E[f | x1] = Var((1 + b pi^4 / 5) sin x1) = (1 + b pi^4 / 5)^2 / 2
//   V2  = a^2 Var sin^2 x2 = a^2 / 8,   V3 = 0 (E[f | x3] has E sin x1 = 0 as factor)
//   V13 = b^2 Var(x3^4) E sin^2 x1 = b^2 (pi^8/9 - pi^8/25) / 2 = 8 b^2 pi^8 / 225
//   V   = V1 + V2 + V13 = a^2/8 + b pi^4/5 + b^2 pi^8/18 + 1/2
// a = 7, b = 0.1: V = 13.8446, S = (0.3139, 0.4424, 0), ST = (V1 + V13, V2, V13) / V
// = (0.5576, 0.4424, 0.2437).
constexpr double kIshigamiA = 7.0, kIshigamiB = 0.1;

double ishigami(const double* x) {
  return std::sin(x[0]) + kIshigamiA * std::sin(x[1]) * std::sin(x[1]) +
         kIshigamiB * std::pow(x[2], 4) * std::sin(x[0]);
}

struct TrueIndices {
  std::vector<double> first, total;
};

TrueIndices ishigami_indices() {
  const double a = kIshigamiA, b = kIshigamiB;
  const double pi4 = std::pow(kPi, 4), pi8 = std::pow(kPi, 8);
  const double v1 = 0.5 * std::pow(1.0 + b * pi4 / 5.0, 2);
  const double v2 = a * a / 8.0;
  const double v13 = 8.0 * b * b * pi8 / 225.0;
  const double v = a * a / 8.0 + b * pi4 / 5.0 + b * b * pi8 / 18.0 + 0.5;
  EXPECT_NEAR(v, v1 + v2 + v13, 1e-12);  // the two forms of V agree
  return {{v1 / v, v2 / v, 0.0}, {(v1 + v13) / v, v2 / v, v13 / v}};
}

// Sobol' g-function: g = prod_i (|4 u_i - 2| + a_i) / (1 + a_i), u_i ~ U(0, 1) (Saltelli and
// Sobol' 1995). Each factor has mean 1 and variance V_i = 1 / (3 (1 + a_i)^2) (|4u - 2| is
// U(0, 2): variance 1/3), so with independent factors V = prod (1 + V_i) - 1,
// S_i = V_i / V and ST_i = V_i prod_{j != i} (1 + V_j) / V.
const std::vector<double> kGA = {0.0, 1.0, 4.5, 9.0, 99.0, 99.0};

double g_function(const double* u) {
  double g = 1.0;
  for (std::size_t i = 0; i < kGA.size(); ++i) g *= (std::fabs(4.0 * u[i] - 2.0) + kGA[i]) / (1.0 + kGA[i]);
  return g;
}

TrueIndices g_indices() {
  std::vector<double> vi;
  double prod = 1.0;
  for (double a : kGA) {
    vi.push_back(1.0 / (3.0 * (1.0 + a) * (1.0 + a)));
    prod *= 1.0 + vi.back();
  }
  const double v = prod - 1.0;
  TrueIndices t;
  for (double x : vi) {
    t.first.push_back(x / v);
    t.total.push_back(x * (prod / (1.0 + x)) / v);
  }
  return t;
}

// ---------------------------------------------------------------------------------------------
// Designs
// ---------------------------------------------------------------------------------------------

struct SaltelliValues {
  std::vector<double> f_a, f_b, f_ab;
};

// The model on the N (d + 2) rows of a Saltelli design of N points of `sampler` (2d uniform
// dimensions), each uniform mapped to an input by `to_input`.
SaltelliValues evaluate_design(const Sampler& sampler, std::size_t n, int d,
                               const std::function<double(double)>& to_input,
                               const std::function<double(const double*)>& model) {
  const auto du = static_cast<std::size_t>(d);
  SaltelliValues v{std::vector<double>(n), std::vector<double>(n), std::vector<double>(n * du)};
  std::vector<double> u(2 * du), rows((du + 2) * du);
  for (std::size_t j = 0; j < n; ++j) {
    sampler.uniforms(j, u.data());
    for (double& x : u) x = to_input(x);
    saltelli_rows(u.data(), d, rows.data());
    v.f_a[j] = model(rows.data());
    v.f_b[j] = model(rows.data() + du);
    for (std::size_t i = 0; i < du; ++i) v.f_ab[i * n + j] = model(rows.data() + (2 + i) * du);
  }
  return v;
}

double to_ishigami_input(double u) { return -kPi + 2.0 * kPi * u; }

SobolIndices ishigami_saltelli(const Sampler& sampler, std::size_t n, const BootstrapOptions& opt) {
  const SaltelliValues v = evaluate_design(sampler, n, 3, to_ishigami_input, ishigami);
  return saltelli_indices(v.f_a.data(), v.f_b.data(), v.f_ab.data(), n, 3, opt);
}

bool all_finite(const std::vector<double>& v) {
  for (double x : v) {
    if (!std::isfinite(x)) return false;
  }
  return true;
}

bool all_finite(const std::vector<Interval>& v) {
  for (const Interval& x : v) {
    if (!std::isfinite(x.lo) || !std::isfinite(x.hi)) return false;
  }
  return true;
}

// Columns x[i n + j] of n samples of d independent standard normals (inverse CDF of Monte Carlo
// uniforms).
std::vector<double> normal_columns(std::uint64_t seed, std::size_t n, int d) {
  const Sampler s(SamplerKind::monte_carlo, seed, n, d, 1);
  const auto du = static_cast<std::size_t>(d);
  std::vector<double> x(n * du), u(du);
  for (std::size_t j = 0; j < n; ++j) {
    s.uniforms(j, u.data());
    for (std::size_t i = 0; i < du; ++i) x[i * n + j] = vm::inverse_normal(u[i]);
  }
  return x;
}

// ---------------------------------------------------------------------------------------------
// Saltelli scheme
// ---------------------------------------------------------------------------------------------

TEST(SensitivitySaltelli, RowsAreABAndTheColumnSwaps) {
  // d = 3, A = (1, 2, 3), B = (10, 20, 30): rows A, B, then A with column i from B.
  const double ab[6] = {1, 2, 3, 10, 20, 30};
  double rows[15];
  saltelli_rows(ab, 3, rows);
  const double expected[15] = {1, 2, 3, 10, 20, 30, 10, 2, 3, 1, 20, 3, 1, 2, 30};
  for (int k = 0; k < 15; ++k) EXPECT_EQ(rows[k], expected[k]) << "k = " << k;
  EXPECT_EQ(saltelli_evaluations(8192, 3), 8192u * 5u);  // N (d + 2)
}

// Tolerance for the Sobol designs: the bootstrap interval measures the error of the estimators
// for iid rows; the scrambled Sobol rows' error is smaller, so the true value lies well inside
// it. The check: |estimate - true| <= the interval's half-width (a 95 % Monte Carlo interval, so
// a 2-sigma bound on a smaller-than-Monte-Carlo error), and, against a wide interval hiding a bad
// estimate, that half-width below 0.04 (1.96 sd(f_B (f_ABi - f_A)) / (sqrt(N) V) at N = 2^13 is
// about 0.03 for Ishigami's largest indices).
void expect_within_intervals(const SobolIndices& r, const TrueIndices& t, double max_half_width) {
  for (std::size_t i = 0; i < t.first.size(); ++i) {
    const double half_s = 0.5 * (r.first_order_ci[i].hi - r.first_order_ci[i].lo);
    const double half_t = 0.5 * (r.total_ci[i].hi - r.total_ci[i].lo);
    EXPECT_NEAR(r.first_order[i], t.first[i], half_s) << "S_" << i;
    EXPECT_NEAR(r.total[i], t.total[i], half_t) << "ST_" << i;
    EXPECT_LT(half_s, max_half_width) << "S_" << i;
    EXPECT_LT(half_t, max_half_width) << "ST_" << i;
    EXPECT_LE(r.first_order_ci[i].lo, r.first_order[i] + 1e-12);
    EXPECT_GE(r.first_order_ci[i].hi, r.first_order[i] - 1e-12);
  }
}

TEST(SensitivitySaltelli, IshigamiMatchesClosedForm) {
  const std::size_t n = std::size_t{1} << 13;
  const Sampler sampler(SamplerKind::sobol, 2026, n, 6, 1);  // A: dims 0-2, B: dims 3-5
  const SobolIndices r = ishigami_saltelli(sampler, n, {});
  const TrueIndices t = ishigami_indices();
  EXPECT_FALSE(r.constant);
  EXPECT_EQ(r.evaluations, n * 5);
  EXPECT_EQ(r.resamples, 500);
  // V = 13.8446 (above); the pooled variance of 2N = 16384 values is within a few percent
  // (its relative sd for Monte Carlo rows is sqrt((kurtosis - 1) / 2N), about 1 %).
  EXPECT_NEAR(r.variance, 13.8446, 0.03 * 13.8446);
  EXPECT_NEAR(r.mean, 3.5, 0.05);  // E f = a / 2 = 3.5
  expect_within_intervals(r, t, 0.04);
}

TEST(SensitivitySaltelli, GFunctionMatchesClosedForm) {
  const std::size_t n = std::size_t{1} << 13;
  const int d = 6;
  const Sampler sampler(SamplerKind::sobol, 7, n, 2 * d, 1);
  const SaltelliValues v = evaluate_design(sampler, n, d, [](double u) { return u; }, g_function);
  const SobolIndices r = saltelli_indices(v.f_a.data(), v.f_b.data(), v.f_ab.data(), n, d, {});
  // a = (0, 1, 4.5, 9, 99, 99): V_i = (1/3, 1/12, 0.01102, 0.00333, 3.3e-5, 3.3e-5),
  // V = prod (1 + V_i) - 1 = 0.4653, S = (0.7163, 0.1791, 0.0237, 0.0072, 0.0001, 0.0001),
  // ST = (0.7873, 0.2422, 0.0343, 0.0105, 0.0001, 0.0001).
  const TrueIndices t = g_indices();
  EXPECT_NEAR(t.first[0], 0.7163, 5e-5);
  EXPECT_NEAR(t.total[1], 0.2422, 5e-5);
  expect_within_intervals(r, t, 0.04);
}

// Over 60 independent plain Monte Carlo designs (seeds 1..60) of N = 512 on Ishigami, the 95 %
// percentile intervals of the 6 indices cover the true values. If each covers with probability
// 0.95 the 360 intervals' coverage count is Binomial(360, 0.95): mean 342, sd 4.1, so >= 90 %
// (324) is 4.4 sd below the mean; per index, Binomial(60, 0.95) has mean 57, sd 1.7, and >= 49
// (82 %) is 4.7 sd below it. (Percentile bootstrap intervals undercover a little at small N.)
// S_3 = 0 and the small ST_3 are the hard cases: at N = 512 their estimates are skewed.
TEST(SensitivitySaltelli, BootstrapIntervalsCoverAtNinetyFivePercent) {
  const std::size_t n = 512;
  const TrueIndices t = ishigami_indices();
  const int seeds = 60;
  std::vector<int> covered_s(3, 0), covered_t(3, 0);
  for (int s = 1; s <= seeds; ++s) {
    const Sampler sampler(SamplerKind::monte_carlo, static_cast<std::uint64_t>(s), n, 6, 1);
    BootstrapOptions opt;
    opt.seed = static_cast<std::uint64_t>(1000 + s);
    const SobolIndices r = ishigami_saltelli(sampler, n, opt);
    for (std::size_t i = 0; i < 3; ++i) {
      covered_s[i] += r.first_order_ci[i].lo <= t.first[i] && t.first[i] <= r.first_order_ci[i].hi;
      covered_t[i] += r.total_ci[i].lo <= t.total[i] && t.total[i] <= r.total_ci[i].hi;
    }
  }
  int total = 0;
  for (std::size_t i = 0; i < 3; ++i) {
    EXPECT_GE(covered_s[i], 49) << "S_" << i << " covered " << covered_s[i] << " / 60";
    EXPECT_GE(covered_t[i], 49) << "ST_" << i << " covered " << covered_t[i] << " / 60";
    total += covered_s[i] + covered_t[i];
  }
  EXPECT_GE(total, 324) << "covered " << total << " / 360";
  RecordProperty("coverage_of_360", total);
}

// Each resample's rows are Philox outputs of (seed, resample, row): the intervals are the same
// bits with 1 thread or 2, and with another seed they differ.
TEST(SensitivitySaltelli, IntervalsBitIdenticalAtAnyThreadCount) {
  const std::size_t n = 1024;
  const Sampler sampler(SamplerKind::monte_carlo, 5, n, 6, 1);
  const SaltelliValues v = evaluate_design(sampler, n, 3, to_ishigami_input, ishigami);
  BootstrapOptions opt;
  opt.seed = 99;
  const auto run = [&](int threads, const BootstrapOptions& o) {
    tbb::task_arena arena(threads);
    SobolIndices r;
    arena.execute([&] { r = saltelli_indices(v.f_a.data(), v.f_b.data(), v.f_ab.data(), n, 3, o); });
    return r;
  };
  const SobolIndices one = run(1, opt), two = run(2, opt);
  ASSERT_EQ(one.first_order_ci.size(), 3u);
  EXPECT_EQ(std::memcmp(one.first_order_ci.data(), two.first_order_ci.data(), 3 * sizeof(Interval)), 0);
  EXPECT_EQ(std::memcmp(one.total_ci.data(), two.total_ci.data(), 3 * sizeof(Interval)), 0);
  EXPECT_EQ(std::memcmp(one.first_order.data(), two.first_order.data(), 3 * sizeof(double)), 0);
  BootstrapOptions other = opt;
  other.seed = 100;
  const SobolIndices three = run(2, other);
  EXPECT_NE(three.first_order_ci[0].lo, one.first_order_ci[0].lo);
  EXPECT_EQ(three.first_order[0], one.first_order[0]);  // the point estimate has no randomness

  // The given-data bootstrap too.
  const std::vector<double> x = normal_columns(3, n, 2);
  std::vector<double> y(n);
  for (std::size_t j = 0; j < n; ++j) y[j] = x[j] + 0.5 * x[n + j] * x[n + j];
  BinnedFirstOrder b1, b2;
  tbb::task_arena(1).execute([&] { b1 = binned_first_order(x.data(), n, 2, y.data()); });
  tbb::task_arena(2).execute([&] { b2 = binned_first_order(x.data(), n, 2, y.data()); });
  EXPECT_EQ(std::memcmp(b1.first_order_ci.data(), b2.first_order_ci.data(), 2 * sizeof(Interval)), 0);
}

TEST(SensitivitySaltelli, ConstantOutputGivesZerosAndTheFlag) {
  const std::size_t n = 64;
  const std::vector<double> f(n, 2.5), f_ab(3 * n, 2.5);
  const SobolIndices r = saltelli_indices(f.data(), f.data(), f_ab.data(), n, 3, {});
  EXPECT_TRUE(r.constant);
  EXPECT_EQ(r.variance, 0.0);
  EXPECT_EQ(r.mean, 2.5);
  for (std::size_t i = 0; i < 3; ++i) {
    EXPECT_EQ(r.first_order[i], 0.0);
    EXPECT_EQ(r.total[i], 0.0);
    EXPECT_EQ(r.first_order_ci[i].lo, 0.0);
    EXPECT_EQ(r.total_ci[i].hi, 0.0);
  }
}

// f = x1 (d = 2): f_AB1 = f_A (x2 does not matter), f_AB0 = f_B. Then exactly, with m the
// pooled mean and V the pooled variance, ST_1 = 0, S_1 = 0 and ST_0 = (1/2N) sum (f_A - f_B)^2 / V,
// S_0 = (1/N) sum (f_B - m)(f_B - f_A) / V: both near 1.
TEST(SensitivitySaltelli, AnInputThatDoesNotMatterIsExactlyZero) {
  const std::size_t n = 256;
  const Sampler sampler(SamplerKind::monte_carlo, 11, n, 4, 1);
  const SaltelliValues v = evaluate_design(sampler, n, 2, [](double u) { return u; },
                                           [](const double* x) { return x[0]; });
  const SobolIndices r = saltelli_indices(v.f_a.data(), v.f_b.data(), v.f_ab.data(), n, 2, {});
  EXPECT_EQ(r.total[1], 0.0);
  EXPECT_NEAR(r.first_order[1], 0.0, 1e-15);
  EXPECT_EQ(r.total_ci[1].lo, 0.0);
  EXPECT_EQ(r.total_ci[1].hi, 0.0);
  EXPECT_NEAR(r.first_order[0], 1.0, 0.1);
  EXPECT_NEAR(r.total[0], 1.0, 0.1);
}

TEST(SensitivitySaltelli, BadInputIsRefused) {
  const std::vector<double> f = {1.0, 2.0, std::nan(""), 4.0};
  const std::vector<double> ok = {1.0, 2.0, 3.0, 4.0};
  EXPECT_THROW(saltelli_indices(f.data(), ok.data(), ok.data(), 4, 1, {}), InputError);
  EXPECT_THROW(saltelli_indices(ok.data(), ok.data(), ok.data(), 1, 1, {}), InputError);
  EXPECT_THROW(saltelli_indices(ok.data(), ok.data(), ok.data(), 4, 0, {}), InputError);
  BootstrapOptions bad;
  bad.resamples = 0;
  EXPECT_THROW(validate(bad), InputError);
  bad.resamples = 10;
  bad.confidence = 1.0;
  EXPECT_THROW(validate(bad), InputError);
  EXPECT_THROW(failure_attribution(f.data(), 4, 1, std::vector<std::uint8_t>(4, 0).data()),
               InputError);
}

// ---------------------------------------------------------------------------------------------
// Given data
// ---------------------------------------------------------------------------------------------

// y = sum c_i x_i, x ~ N(0, I), c = (3, 2, 1, 0), |c| = sqrt(14). Pearson rho_i = c_i / |c|
// = (0.8018, 0.5345, 0.2673, 0); SRC_i = rho_i; S_i = SRC_i^2 = c_i^2 / 14; for a bivariate
// normal, Spearman's rho_S = (6 / pi) asin(rho / 2) (K. Pearson 1907; Kruskal 1958)
// = (0.7878, 0.5167, 0.2560, 0).
TEST(SensitivityGivenData, LinearGaussianModel) {
  const std::size_t n = std::size_t{1} << 14;
  const int d = 4;
  const std::vector<double> c = {3.0, 2.0, 1.0, 0.0};
  const std::vector<double> x = normal_columns(17, n, d);
  std::vector<double> y(n, 0.0);
  for (std::size_t i = 0; i < 4; ++i) {
    for (std::size_t j = 0; j < n; ++j) y[j] += c[i] * x[i * n + j];
  }
  const double norm = std::sqrt(14.0);

  // SRC: the fit is exact (R^2 = 1), so SRC_i = c_i s_i / s_y with the sample deviations, and
  // those are near the population's c_i / |c|: the relative sd of s_i / s_y is below
  // sqrt(1 / n) = 0.008, so 0.03 is four of those.
  const RegressionCoefficients src = standardised_regression(x.data(), n, d, y.data());
  EXPECT_NEAR(src.r_squared, 1.0, 1e-12);
  EXPECT_FALSE(src.rank_deficient);
  EXPECT_FALSE(src.constant_output);
  const auto sample_sd = [n](const double* v) {
    double m = 0.0, ss = 0.0;
    for (std::size_t j = 0; j < n; ++j) m += v[j];
    m /= static_cast<double>(n);
    for (std::size_t j = 0; j < n; ++j) ss += (v[j] - m) * (v[j] - m);
    return std::sqrt(ss / static_cast<double>(n - 1));
  };
  const double s_y = sample_sd(y.data());
  double sum_src2 = 0.0;
  for (std::size_t i = 0; i < 4; ++i) {
    EXPECT_NEAR(src.src[i], c[i] * sample_sd(x.data() + i * n) / s_y, 1e-10) << i;
    EXPECT_NEAR(src.src[i], c[i] / norm, 0.03) << i;
    sum_src2 += src.src[i] * src.src[i];
  }
  // sum SRC^2 = R^2 = 1 up to the sample correlations of the inputs (O(1/sqrt(n)) = 0.008).
  EXPECT_NEAR(sum_src2, 1.0, 0.03);

  // Spearman: within 4 standard errors on the Fisher z scale, 4 sqrt(1.06 / (n - 3)) = 0.032.
  const RankCorrelations sp = spearman_correlations(x.data(), n, d, y.data());
  const double z_tol = 4.0 * std::sqrt(1.06 / static_cast<double>(n - 3));
  for (std::size_t i = 0; i < 4; ++i) {
    const double rho_s = 6.0 / kPi * std::asin(c[i] / norm / 2.0);
    EXPECT_NEAR(std::atanh(sp.spearman[i]), std::atanh(rho_s), z_tol) << i;
    EXPECT_LT(sp.spearman_ci[i].lo, sp.spearman[i]);
    EXPECT_GT(sp.spearman_ci[i].hi, sp.spearman[i]);
  }
  EXPECT_NEAR(6.0 / kPi * std::asin(3.0 / norm / 2.0), 0.7878, 1e-4);

  // Binning: S_i = c_i^2 / 14 = (0.6429, 0.2857, 0.0714, 0). E[y | x_i] = c_i x_i is smooth, so
  // with 128 bins the discretisation bias is of order 1/128^2 of S_i; the sampling sd of the
  // correlation ratio is about 2 sqrt(S (1 - S)) / sqrt(n) <= 0.008: 0.03 is four of those.
  const BinnedFirstOrder bin = binned_first_order(x.data(), n, d, y.data());
  for (std::size_t i = 0; i < 4; ++i) {
    EXPECT_NEAR(bin.first_order[i], c[i] * c[i] / 14.0, 0.03) << i;
    EXPECT_EQ(bin.bins[i], 128);  // floor(sqrt(2^14))
    EXPECT_EQ(bin.constant_input[i], 0);
  }
}

// Binning on Ishigami, n = 2^15 plain Monte Carlo: S = (0.3139, 0.4424, 0). With 181 bins the
// bias of x2's index (the variation of a sin^2 x2 inside a bin of width 2 pi / 181, lost to the
// within-bin sum: (w^2 / 12) E(a sin 2 x2)^2 / V = 0.0001 / V ...) is about -0.0003; the
// bootstrap half-width is about 0.01 (checked): |S_hat - S| <= 0.025 is over 4 sd.
TEST(SensitivityGivenData, BinningFirstOrderOnIshigami) {
  const std::size_t n = std::size_t{1} << 15;
  const Sampler s(SamplerKind::monte_carlo, 31, n, 3, 1);
  std::vector<double> x(3 * n), y(n), u(3), xi(3);
  for (std::size_t j = 0; j < n; ++j) {
    s.uniforms(j, u.data());
    for (std::size_t i = 0; i < 3; ++i) {
      xi[i] = to_ishigami_input(u[i]);
      x[i * n + j] = xi[i];
    }
    y[j] = ishigami(xi.data());
  }
  const BinnedFirstOrder r = binned_first_order(x.data(), n, 3, y.data());
  const TrueIndices t = ishigami_indices();
  for (std::size_t i = 0; i < 3; ++i) {
    EXPECT_EQ(r.bins[i], 181);  // floor(sqrt(32768))
    EXPECT_NEAR(r.first_order[i], t.first[i], 0.025) << i;
    EXPECT_LT(r.first_order_ci[i].hi - r.first_order_ci[i].lo, 0.04) << i;
    EXPECT_LE(r.first_order_ci[i].lo, r.first_order[i]);
    EXPECT_GE(r.first_order_ci[i].hi, r.first_order[i]);
  }
}

// The binning interval over 60 independent Ishigami samples of n = 2048 (45 bins): the shifted
// percentile interval (sensitivity.hpp) covers S = (0.3139, 0.4424, 0). Unshifted, it would sit
// (M - 1) SS_w / ((n - M) SS_t) ~ 44 / 2048 (1 - S) = 0.012-0.021 too high, against half-widths
// of about 0.03 (S_1, S_2) and 0.018 (S_3, measured): S_3 = 0 would mostly fall below them. As in the Saltelli coverage test, >= 49 of
// 60 per index is 4.7 sd below a 95 % coverage's mean of 57 and >= 162 of 180 is 4 sd below 171.
// The discretisation bias at 45 bins (x2: (w^2 / 12) E(a sin 2 x2)^2 / V = -0.003 for
// w = 2 pi / 45) is a tenth of the sampling sd.
TEST(SensitivityGivenData, BinningIntervalsCoverAtNinetyFivePercent) {
  const std::size_t n = 2048;
  const TrueIndices t = ishigami_indices();
  std::vector<int> covered(3, 0);
  std::vector<double> x(3 * n), y(n), u(3), xi(3);
  for (int seed = 1; seed <= 60; ++seed) {
    const Sampler s(SamplerKind::monte_carlo, static_cast<std::uint64_t>(500 + seed), n, 3, 1);
    for (std::size_t j = 0; j < n; ++j) {
      s.uniforms(j, u.data());
      for (std::size_t i = 0; i < 3; ++i) {
        xi[i] = to_ishigami_input(u[i]);
        x[i * n + j] = xi[i];
      }
      y[j] = ishigami(xi.data());
    }
    BinningOptions opt;
    opt.bootstrap.seed = static_cast<std::uint64_t>(seed);
    const BinnedFirstOrder r = binned_first_order(x.data(), n, 3, y.data(), opt);
    for (std::size_t i = 0; i < 3; ++i) {
      covered[i] += r.first_order_ci[i].lo <= t.first[i] && t.first[i] <= r.first_order_ci[i].hi;
    }
  }
  for (std::size_t i = 0; i < 3; ++i) EXPECT_GE(covered[i], 49) << "S_" << i << ": " << covered[i];
  EXPECT_GE(covered[0] + covered[1] + covered[2], 162);
}

// Failure = x1 > 1, x ~ N(0, I_3), n = 2^15. Truncated normal moments (phi, Phi the standard
// normal density and CDF; lambda = phi(1) / (1 - Phi(1)) = 1.5251, kappa = phi(1) / Phi(1)
// = 0.2876):
//   failed mean of x1 E[x | x > 1] = lambda = 1.5251, successful mean E[x | x < 1] = -kappa;
//   Var[x | x > 1] = 1 + lambda - lambda^2 = 0.1991, Var[x | x < 1] = 1 - kappa - kappa^2 = 0.6297;
//   pooled s_p^2 = p 0.1991 + (1 - p) 0.6297 with p = 1 - Phi(1) = 0.1587: s_p = 0.7493;
//   standardised difference (1.5251 + 0.2876) / 0.7493 = 2.419; x2, x3: means 0, difference 0.
// Tolerances: the failed mean of x1 has sd sqrt(0.1991 / (n p)) = 0.006 (0.03 is five); the
// others sqrt(1 / (n p)) = 0.014 (0.07 is five); the standardised difference's sd is about
// sqrt(1/(n p) + 1/(n (1-p))) / ... = 0.016 in s_p units (0.08 is five).
TEST(SensitivityGivenData, FailureAttributionOnTruncatedNormal) {
  const std::size_t n = std::size_t{1} << 15;
  const std::vector<double> x = normal_columns(41, n, 3);
  std::vector<std::uint8_t> failed(n);
  for (std::size_t j = 0; j < n; ++j) failed[j] = x[j] > 1.0 ? 1 : 0;
  const FailureAttribution r = failure_attribution(x.data(), n, 3, failed.data());

  const double phi1 = std::exp(-0.5) / std::sqrt(2.0 * kPi);
  const double upper = 0.5 * std::erfc(1.0 / std::sqrt(2.0));  // 1 - Phi(1)
  const double lambda = phi1 / upper, kappa = phi1 / (1.0 - upper);
  const double var_f = 1.0 + lambda - lambda * lambda, var_s = 1.0 - kappa - kappa * kappa;
  const double s_p = std::sqrt(upper * var_f + (1.0 - upper) * var_s);
  const double d1 = (lambda + kappa) / s_p;
  EXPECT_NEAR(lambda, 1.5251, 1e-4);
  EXPECT_NEAR(d1, 2.419, 1e-3);

  EXPECT_TRUE(r.contrast);
  EXPECT_EQ(r.failures + r.successes, n);
  // Failures ~ Binomial(n, 0.1587): mean 5199, sd 66.
  EXPECT_NEAR(static_cast<double>(r.failures), upper * static_cast<double>(n), 4 * 66.0);
  EXPECT_NEAR(r.failed_mean[0], lambda, 0.03);
  EXPECT_NEAR(r.successful_mean[0], -kappa, 0.03);
  EXPECT_NEAR(r.standardised_difference[0], d1, 0.08);
  EXPECT_LT(r.standardised_difference_ci[0].lo, r.standardised_difference[0]);
  EXPECT_GT(r.standardised_difference_ci[0].hi, r.standardised_difference[0]);
  for (std::size_t i = 1; i < 3; ++i) {
    EXPECT_NEAR(r.failed_mean[i], 0.0, 0.07) << i;
    EXPECT_NEAR(r.successful_mean[i], 0.0, 0.03) << i;
    EXPECT_NEAR(r.standardised_difference[i], 0.0, 0.08) << i;
    // Half-width about 1.96 sqrt(1/(n p) + 1/(n (1-p))) = 0.030 in s_p units.
    const double half = 0.5 * (r.standardised_difference_ci[i].hi - r.standardised_difference_ci[i].lo);
    EXPECT_NEAR(half, 1.96 * std::sqrt(1.0 / 5199.0 + 1.0 / 27569.0), 0.005) << i;
  }
  EXPECT_EQ(r.ranking[0], 0);
}

TEST(SensitivityGivenData, ConstantInputAndConstantOutput) {
  const std::size_t n = 400;
  std::vector<double> x = normal_columns(5, n, 3);
  for (std::size_t j = 0; j < n; ++j) x[n + j] = 1.25;  // input 1 constant
  std::vector<double> y(n);
  std::vector<std::uint8_t> failed(n);
  for (std::size_t j = 0; j < n; ++j) {
    y[j] = x[j] + 0.3 * x[2 * n + j];
    failed[j] = y[j] > 1.0;
  }

  const BinnedFirstOrder bin = binned_first_order(x.data(), n, 3, y.data());
  EXPECT_EQ(bin.constant_input[1], 1);
  EXPECT_EQ(bin.first_order[1], 0.0);
  EXPECT_TRUE(all_finite(bin.first_order) && all_finite(bin.first_order_ci));
  const RankCorrelations sp = spearman_correlations(x.data(), n, 3, y.data());
  EXPECT_EQ(sp.constant_input[1], 1);
  EXPECT_EQ(sp.spearman[1], 0.0);
  EXPECT_TRUE(all_finite(sp.spearman) && all_finite(sp.spearman_ci));
  const RegressionCoefficients src = standardised_regression(x.data(), n, 3, y.data());
  EXPECT_EQ(src.constant_input[1], 1);
  EXPECT_EQ(src.src[1], 0.0);
  EXPECT_NEAR(src.r_squared, 1.0, 1e-12);  // y is linear in the other two
  EXPECT_TRUE(all_finite(src.src));
  const FailureAttribution fa = failure_attribution(x.data(), n, 3, failed.data());
  EXPECT_EQ(fa.constant_input[1], 1);
  EXPECT_EQ(fa.standardised_difference[1], 0.0);
  EXPECT_EQ(fa.failed_mean[1], 1.25);
  EXPECT_EQ(fa.ranking.back(), 1);
  EXPECT_TRUE(all_finite(fa.standardised_difference) && all_finite(fa.standardised_difference_ci));

  // Constant output.
  const std::vector<double> flat(n, -3.0);
  const BinnedFirstOrder bin0 = binned_first_order(x.data(), n, 3, flat.data());
  const RankCorrelations sp0 = spearman_correlations(x.data(), n, 3, flat.data());
  const RegressionCoefficients src0 = standardised_regression(x.data(), n, 3, flat.data());
  EXPECT_TRUE(bin0.constant_output && sp0.constant_output && src0.constant_output);
  for (std::size_t i = 0; i < 3; ++i) {
    EXPECT_EQ(bin0.first_order[i], 0.0);
    EXPECT_EQ(bin0.first_order_ci[i].lo, 0.0);
    EXPECT_EQ(sp0.spearman[i], 0.0);
    EXPECT_EQ(src0.src[i], 0.0);
  }
  EXPECT_EQ(src0.r_squared, 0.0);
}

TEST(SensitivityGivenData, NoFailuresAllFailuresAndASeparatingInput) {
  const std::size_t n = 100;
  std::vector<double> x = normal_columns(8, n, 2);
  for (const std::uint8_t all : {std::uint8_t{0}, std::uint8_t{1}}) {
    const std::vector<std::uint8_t> failed(n, all);
    const FailureAttribution r = failure_attribution(x.data(), n, 2, failed.data());
    EXPECT_FALSE(r.contrast);
    EXPECT_EQ(r.failures, all ? n : 0u);
    EXPECT_EQ(r.successes, all ? 0u : n);
    EXPECT_TRUE(all_finite(r.failed_mean) && all_finite(r.successful_mean));
    EXPECT_TRUE(all_finite(r.standardised_difference) && all_finite(r.standardised_difference_ci));
    EXPECT_EQ(r.standardised_difference[0], 0.0);
    EXPECT_EQ((all ? r.successful_mean : r.failed_mean)[0], 0.0);  // the empty group
    EXPECT_NE((all ? r.failed_mean : r.successful_mean)[0], 0.0);
    EXPECT_EQ(r.ranking, (std::vector<int>{0, 1}));
  }
  // Input 1 takes 0 or 1 and decides the failure: s_p = 0, separating, ranked first.
  std::vector<std::uint8_t> failed(n);
  for (std::size_t j = 0; j < n; ++j) {
    failed[j] = j % 3 == 0;
    x[n + j] = failed[j] ? 1.0 : 0.0;
  }
  const FailureAttribution r = failure_attribution(x.data(), n, 2, failed.data());
  EXPECT_TRUE(r.contrast);
  EXPECT_EQ(r.failures, 34u);
  EXPECT_EQ(r.separating[1], 1);
  EXPECT_EQ(r.standardised_difference[1], std::numeric_limits<double>::infinity());
  EXPECT_EQ(r.ranking[0], 1);
  EXPECT_TRUE(std::isfinite(r.standardised_difference[0]));
  // One failure: the pooled interval (a group of one has no variance of its own).
  std::vector<std::uint8_t> one(n, 0);
  one[7] = 1;
  const FailureAttribution r1 = failure_attribution(x.data(), n, 1, one.data());
  EXPECT_EQ(r1.failures, 1u);
  EXPECT_TRUE(all_finite(r1.standardised_difference_ci));
  EXPECT_LT(r1.standardised_difference_ci[0].lo, r1.standardised_difference_ci[0].hi);
}

}  // namespace
}  // namespace h2vtol
