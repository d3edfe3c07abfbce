// Mergeable statistics: moments (Welford / Chan), the IEEE-754 bucket quantile sketch, and the
// Wilson and Clopper-Pearson binomial intervals. Expected values are derived here: moments by
// hand and by two passes, quantiles as exact order statistics (std::nth_element), intervals from
// their defining formulas and exact binomial sums.
#include <gtest/gtest.h>

#include "test_support.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <random>
#include <vector>

#include "h2vtol/engine/uq/statistics.hpp"
#include "h2vtol/models/error.hpp"

namespace h2vtol {
namespace {

using test::kRelTight;
using test::rel;

// ---------------------------------------------------------------------------------------------
// Moments
// ---------------------------------------------------------------------------------------------

Moments moments_of(const std::vector<double>& xs, size_t begin, size_t end) {
  Moments m;
  for (size_t i = begin; i < end; ++i) m.add(xs[i]);
  return m;
}

// x_i = 1000 + 10 sin(0.37 i) + 0.001 i: a large mean over a small spread, which a naive
// sum-of-squares variance would lose to cancellation.
std::vector<double> offset_series(size_t n) {
  std::vector<double> xs(n);
  for (size_t i = 0; i < n; ++i) {
    const double t = static_cast<double>(i);
    xs[i] = 1000.0 + 10.0 * std::sin(0.37 * t) + 0.001 * t;
  }
  return xs;
}

TEST(Moments, HandComputedSmallSet) {
  Moments m;
  for (double x : {2.0, 4.0, 4.0, 4.0, 5.0, 5.0, 7.0, 9.0}) m.add(x);
  // mean = 40 / 8 = 5
  // M2 = 9 + 1 + 1 + 1 + 0 + 0 + 4 + 16 = 32; s^2 = M2 / (n - 1) = 32 / 7
  EXPECT_EQ(m.count, 8u);
  EXPECT_NEAR(m.mean, 5.0, rel(5.0));
  EXPECT_NEAR(m.m2, 32.0, rel(32.0));
  EXPECT_NEAR(m.variance(), 32.0 / 7.0, rel(32.0 / 7.0));
  EXPECT_NEAR(m.std(), std::sqrt(32.0 / 7.0), rel(std::sqrt(32.0 / 7.0)));
  EXPECT_EQ(m.min, 2.0);
  EXPECT_EQ(m.max, 9.0);
}

TEST(Moments, EmptyAndSingleValue) {
  const Moments empty;
  EXPECT_EQ(empty.count, 0u);
  EXPECT_EQ(empty.variance(), 0.0);  // defined as 0 when count < 2
  EXPECT_EQ(empty.std(), 0.0);

  Moments one;
  one.add(-3.5);
  EXPECT_EQ(one.count, 1u);
  EXPECT_EQ(one.mean, -3.5);
  EXPECT_EQ(one.variance(), 0.0);
  EXPECT_EQ(one.min, -3.5);
  EXPECT_EQ(one.max, -3.5);
}

TEST(Moments, MatchesTwoPassReference) {
  const std::vector<double> xs = offset_series(1001);
  // Two-pass in long double: mean = sum x / n, M2 = sum (x - mean)^2.
  long double sum = 0.0L;
  for (double x : xs) sum += x;
  const long double mean = sum / static_cast<long double>(xs.size());
  long double m2 = 0.0L;
  for (double x : xs) m2 += (x - mean) * (x - mean);
  const Moments m = moments_of(xs, 0, xs.size());
  EXPECT_NEAR(m.mean, static_cast<double>(mean), rel(static_cast<double>(mean)));
  EXPECT_NEAR(m.m2, static_cast<double>(m2), rel(static_cast<double>(m2)));
  EXPECT_EQ(m.min, *std::min_element(xs.begin(), xs.end()));
  EXPECT_EQ(m.max, *std::max_element(xs.begin(), xs.end()));
}

TEST(Moments, MergeOfHalvesEqualsWhole) {
  const std::vector<double> xs = offset_series(1001);
  const Moments whole = moments_of(xs, 0, xs.size());
  Moments merged = moments_of(xs, 0, 500);
  merged.merge(moments_of(xs, 500, xs.size()));
  EXPECT_EQ(merged.count, whole.count);
  EXPECT_NEAR(merged.mean, whole.mean, rel(whole.mean));
  EXPECT_NEAR(merged.m2, whole.m2, rel(whole.m2));
  EXPECT_NEAR(merged.variance(), whole.variance(), rel(whole.variance()));
  EXPECT_EQ(merged.min, whole.min);
  EXPECT_EQ(merged.max, whole.max);
}

TEST(Moments, SplitPointDoesNotMatter) {
  const std::vector<double> xs = offset_series(1001);
  const Moments whole = moments_of(xs, 0, xs.size());
  for (size_t split : {size_t{1}, size_t{2}, size_t{10}, size_t{333}, size_t{999}, size_t{1000}}) {
    Moments merged = moments_of(xs, 0, split);
    merged.merge(moments_of(xs, split, xs.size()));
    EXPECT_EQ(merged.count, whole.count) << "split " << split;
    EXPECT_NEAR(merged.mean, whole.mean, rel(whole.mean)) << "split " << split;
    EXPECT_NEAR(merged.m2, whole.m2, rel(whole.m2)) << "split " << split;
    EXPECT_EQ(merged.min, whole.min) << "split " << split;
    EXPECT_EQ(merged.max, whole.max) << "split " << split;
  }
  // Many chunks (as a thread pool would produce), merged left to right.
  Moments chunks;
  for (size_t b = 0; b < xs.size(); b += 37) chunks.merge(moments_of(xs, b, std::min(b + 37, xs.size())));
  EXPECT_EQ(chunks.count, whole.count);
  EXPECT_NEAR(chunks.mean, whole.mean, rel(whole.mean));
  EXPECT_NEAR(chunks.m2, whole.m2, rel(whole.m2));
}

TEST(Moments, EmptyMergesAreNoOps) {
  const std::vector<double> xs = offset_series(20);
  const Moments a = moments_of(xs, 0, xs.size());

  Moments a_plus_empty = a;
  a_plus_empty.merge(Moments{});
  EXPECT_EQ(a_plus_empty.count, a.count);
  EXPECT_EQ(a_plus_empty.mean, a.mean);
  EXPECT_EQ(a_plus_empty.m2, a.m2);
  EXPECT_EQ(a_plus_empty.min, a.min);
  EXPECT_EQ(a_plus_empty.max, a.max);

  Moments empty_plus_a;
  empty_plus_a.merge(a);
  EXPECT_EQ(empty_plus_a.count, a.count);
  EXPECT_EQ(empty_plus_a.mean, a.mean);
  EXPECT_EQ(empty_plus_a.m2, a.m2);
  EXPECT_EQ(empty_plus_a.min, a.min);
  EXPECT_EQ(empty_plus_a.max, a.max);

  Moments both_empty;
  both_empty.merge(Moments{});
  EXPECT_EQ(both_empty.count, 0u);
  EXPECT_EQ(both_empty.variance(), 0.0);
}

// ---------------------------------------------------------------------------------------------
// QuantileSketch
// ---------------------------------------------------------------------------------------------

// The exact order statistic the sketch approximates: rank r = max(1, ceil(q n)) (at most n),
// the r-th smallest value; q = 0 is the min and q = 1 the max.
double order_statistic(std::vector<double> xs, double q) {
  const double n = static_cast<double>(xs.size());
  const size_t r = std::min(xs.size(), std::max<size_t>(1, static_cast<size_t>(std::ceil(q * n))));
  std::nth_element(xs.begin(), xs.begin() + static_cast<std::ptrdiff_t>(r - 1), xs.end());
  return xs[r - 1];
}

QuantileSketch sketch_of(const std::vector<double>& xs) {
  QuantileSketch s;
  for (double x : xs) s.add(x);
  return s;
}

// The bound. A normal double x = 2^e (1 + f), 0 <= f < 1, falls in the bucket of the
// 9 kept mantissa bits: [2^e (1 + j 2^-9), 2^e (1 + (j + 1) 2^-9)), width 2^(e-9). The sketch
// returns the bucket's midpoint m (clamped towards x into [min, max], which only moves it
// closer), so |m - x| <= 2^(e-9) / 2 = 2^(e-10) <= 2^-10 |x| since |x| >= 2^e: a relative
// error of 2^-10 = 0.098 %, half the bucket's relative width 2^-9. The comparison below is
// exact in double: m and x lie within a factor 2 of each other (Sterbenz: m - x is exact) and
// 2^-10 |x| is an exact scaling. Zero (the bucket of +-0) is returned exactly.
constexpr double kRelBound = 1.0 / 1024.0;  // 2^-10

void expect_quantiles_within_bound(const std::vector<double>& xs, const char* label) {
  const QuantileSketch s = sketch_of(xs);
  ASSERT_EQ(s.count(), xs.size()) << label;
  for (double q : {0.01, 0.05, 0.5, 0.95, 0.99}) {
    const double exact = order_statistic(xs, q);
    const double got = s.quantile(q);
    EXPECT_LE(std::abs(got - exact), kRelBound * std::abs(exact))
        << label << ": q = " << q << ", exact " << exact << ", sketch " << got;
  }
  // q = 0 and q = 1 are the exact min and max.
  EXPECT_EQ(s.quantile(0.0), *std::min_element(xs.begin(), xs.end())) << label;
  EXPECT_EQ(s.quantile(1.0), *std::max_element(xs.begin(), xs.end())) << label;
}

// z_i ~ N(0, 1) from a fixed seed (deterministic within this test binary's standard library;
// the expected values are computed from the same data, so the draws need not be portable).
std::vector<double> standard_normals(size_t n, uint64_t seed) {
  std::mt19937_64 gen(seed);
  std::normal_distribution<double> normal(0.0, 1.0);
  std::vector<double> zs(n);
  for (double& z : zs) z = normal(gen);
  return zs;
}

// x_i = exp(sigma z_i): lognormal, spanning several binades.
std::vector<double> lognormal(size_t n, double sigma, uint64_t seed) {
  std::vector<double> xs = standard_normals(n, seed);
  for (double& x : xs) x = std::exp(sigma * x);
  return xs;
}

TEST(QuantileSketch, LognormalMatchesOrderStatistics) {
  expect_quantiles_within_bound(lognormal(100000, 1.0, 1), "lognormal sigma 1");
  expect_quantiles_within_bound(lognormal(100000, 0.01, 2), "lognormal sigma 0.01");
}

TEST(QuantileSketch, UniformGridMatchesOrderStatistics) {
  // x_i = 1 + i / 1000 on [1, 101): a grid much finer than the buckets near 100.
  std::vector<double> xs(100000);
  for (size_t i = 0; i < xs.size(); ++i) xs[i] = 1.0 + static_cast<double>(i) / 1000.0;
  std::reverse(xs.begin(), xs.end());  // insertion order must not matter
  expect_quantiles_within_bound(xs, "uniform grid");
}

TEST(QuantileSketch, NegativeData) {
  std::vector<double> xs = lognormal(100000, 1.0, 3);
  for (double& x : xs) x = -x;
  expect_quantiles_within_bound(xs, "negative lognormal");
}

TEST(QuantileSketch, MixedSignData) {
  // 250 z_i: a normal crossing zero, with values of every magnitude near 0.
  std::vector<double> xs = standard_normals(100000, 4);
  for (double& x : xs) x *= 250.0;
  expect_quantiles_within_bound(xs, "mixed-sign normal");
}

TEST(QuantileSketch, ZerosAreExact) {
  // 30 % zeros (half of them -0.0), then positive lognormal values.
  std::vector<double> xs = lognormal(100000, 1.0, 5);
  for (size_t i = 0; i < 30000; ++i) xs[i] = (i % 2 == 0) ? 0.0 : -0.0;
  const QuantileSketch s = sketch_of(xs);
  // Ranks ceil(0.01 n) = 1000 and ceil(0.05 n) = 5000 fall among the 30000 zeros.
  EXPECT_EQ(s.quantile(0.01), 0.0);
  EXPECT_EQ(s.quantile(0.05), 0.0);
  EXPECT_EQ(s.quantile(0.3), 0.0);  // rank 30000: the last zero
  expect_quantiles_within_bound(xs, "zeros + lognormal");

  // Zeros between negative and positive values.
  std::vector<double> mixed = lognormal(100000, 1.0, 6);
  for (size_t i = 0; i < mixed.size(); ++i) {
    if (i % 3 == 0) mixed[i] = 0.0;
    if (i % 3 == 1) mixed[i] = -mixed[i];
  }
  const QuantileSketch m = sketch_of(mixed);
  EXPECT_EQ(m.quantile(0.5), 0.0);  // a third negative, a third zero: the median is 0
  expect_quantiles_within_bound(mixed, "negative + zeros + positive");
}

TEST(QuantileSketch, ConstantStreamIsExact) {
  // Every quantile of a constant is the constant: the bucket midpoint is clamped to [min, max].
  QuantileSketch s;
  for (int i = 0; i < 1000; ++i) s.add(3.7);
  for (double q : {0.0, 0.01, 0.5, 0.99, 1.0}) EXPECT_EQ(s.quantile(q), 3.7) << "q = " << q;

  QuantileSketch one;
  one.add(-42.0);
  EXPECT_EQ(one.count(), 1u);
  EXPECT_EQ(one.quantile(0.5), -42.0);
}

TEST(QuantileSketch, EmptyReturnsZero) {
  const QuantileSketch s;
  EXPECT_EQ(s.count(), 0u);
  EXPECT_EQ(s.quantile(0.0), 0.0);
  EXPECT_EQ(s.quantile(0.5), 0.0);
  EXPECT_EQ(s.quantile(1.0), 0.0);
}

TEST(QuantileSketch, RejectsQOutsideUnitInterval) {
  QuantileSketch s;
  s.add(1.0);
  test::expect_input_error_naming([&] { s.quantile(-0.1); }, "q");
  test::expect_input_error_naming([&] { s.quantile(1.5); }, "q");
  test::expect_input_error_naming([&] { s.quantile(std::nan("")); }, "q");
}

TEST(QuantileSketch, IgnoresNonFiniteValues) {
  const std::vector<double> xs = lognormal(1000, 1.0, 7);
  const QuantileSketch clean = sketch_of(xs);
  QuantileSketch dirty;
  for (size_t i = 0; i < xs.size(); ++i) {
    dirty.add(xs[i]);
    if (i % 100 == 0) {
      dirty.add(std::numeric_limits<double>::quiet_NaN());
      dirty.add(std::numeric_limits<double>::infinity());
      dirty.add(-std::numeric_limits<double>::infinity());
    }
  }
  EXPECT_EQ(dirty.count(), clean.count());
  for (double q : {0.0, 0.01, 0.5, 0.99, 1.0}) EXPECT_EQ(dirty.quantile(q), clean.quantile(q));

  QuantileSketch only_nan;
  only_nan.add(std::numeric_limits<double>::quiet_NaN());
  EXPECT_EQ(only_nan.count(), 0u);
  EXPECT_EQ(only_nan.quantile(0.5), 0.0);
}

TEST(QuantileSketch, ExtremeMagnitudesFoldBelowThirtyTwoBinades) {
  // Each sign keeps kMaxBuckets = 2^14 buckets, 32 binades below its largest magnitude: next to
  // DBL_MAX, the values 1e-300 and 1.0 are counted in the smallest kept bucket, whose value is
  // between DBL_MAX x 2^-33 and DBL_MAX x 2^-31. Zero and the extremes stay exact. Seven
  // values, so the k-th has rank k and q = k / 7 returns it.
  const double big = std::numeric_limits<double>::max();
  const std::vector<double> xs = {-big, -1e-300, -1.0, 0.0, 1e-300, 1.0, big};
  QuantileSketch s;
  for (int repeat = 0; repeat < 100; ++repeat)
    for (double x : xs) s.add(x);
  auto q = [&](int k) { return s.quantile(static_cast<double>(k) / 7.0); };
  EXPECT_LE(std::abs(q(1) + big), kRelBound * big);
  EXPECT_EQ(q(4), 0.0);
  EXPECT_EQ(q(7), big);
  for (int k : {2, 3, 5, 6}) {
    const double v = q(k);
    EXPECT_EQ(v < 0.0, k < 4) << "k = " << k;
    EXPECT_GE(std::abs(v), std::ldexp(big, -33)) << "k = " << k;
    EXPECT_LE(std::abs(v), std::ldexp(big, -31)) << "k = " << k;
  }
  // Within 32 binades the relative accuracy holds: 1e-3 .. 1e6 next to each other.
  QuantileSketch wide;
  const std::vector<double> ws = {1e-3, 1.0, 1e3, 1e6};
  for (double w : ws) wide.add(w);
  for (size_t k = 1; k <= ws.size(); ++k) {
    const double exact = ws[k - 1];
    EXPECT_LE(std::abs(wide.quantile(static_cast<double>(k) / 4.0) - exact), kRelBound * exact);
  }
  // The subnormal 2^-1074 lies in the bucket of zero (|x| < 2^-1031), whose value is 0.
  QuantileSketch tiny;
  tiny.add(-1.0);
  tiny.add(std::numeric_limits<double>::denorm_min());
  tiny.add(1.0);
  EXPECT_EQ(tiny.quantile(0.5), 0.0);
}

// The quantiles on a fine q grid, to compare sketches bitwise.
std::vector<double> quantile_grid(const QuantileSketch& s) {
  std::vector<double> out;
  for (int i = 0; i <= 200; ++i) out.push_back(s.quantile(i / 200.0));
  return out;
}

TEST(QuantileSketch, MergeEqualsSketchOfConcatenation) {
  const std::vector<double> xs = lognormal(100000, 1.0, 8);
  const QuantileSketch whole = sketch_of(xs);
  for (size_t split : {size_t{1}, size_t{30000}, size_t{99999}}) {
    const QuantileSketch a = sketch_of(std::vector<double>(xs.begin(), xs.begin() + split));
    const QuantileSketch b = sketch_of(std::vector<double>(xs.begin() + split, xs.end()));
    QuantileSketch ab = a;
    ab.merge(b);
    QuantileSketch ba = b;
    ba.merge(a);
    EXPECT_EQ(ab.count(), whole.count());
    EXPECT_EQ(quantile_grid(ab), quantile_grid(whole)) << "split " << split;
    EXPECT_EQ(quantile_grid(ba), quantile_grid(whole)) << "split " << split;
  }

  // Disjoint ranges (negative then positive) force the merged sketch to grow.
  std::vector<double> neg = lognormal(5000, 2.0, 9);
  for (double& x : neg) x = -x;
  const std::vector<double> pos = lognormal(5000, 0.5, 10);
  std::vector<double> all = neg;
  all.insert(all.end(), pos.begin(), pos.end());
  QuantileSketch pn = sketch_of(pos);
  pn.merge(sketch_of(neg));
  EXPECT_EQ(quantile_grid(pn), quantile_grid(sketch_of(all)));

  // Empty sides.
  QuantileSketch empty_plus = QuantileSketch{};
  empty_plus.merge(whole);
  EXPECT_EQ(quantile_grid(empty_plus), quantile_grid(whole));
  QuantileSketch plus_empty = whole;
  plus_empty.merge(QuantileSketch{});
  EXPECT_EQ(plus_empty.count(), whole.count());
  EXPECT_EQ(quantile_grid(plus_empty), quantile_grid(whole));
}

TEST(QuantileSketch, BlockInsertionCountsLikeOneByOne) {
  // add_block(x, n) keeps the same buckets as n calls of add(): every quantile and the extremes
  // agree exactly, for one sign, both signs with zeros, a single value, and a block with a value
  // that is not finite (skipped either way).
  std::vector<double> mixed = lognormal(20000, 1.5, 21);
  for (size_t i = 0; i < mixed.size(); i += 3) mixed[i] = -mixed[i];
  for (size_t i = 0; i < mixed.size(); i += 101) mixed[i] = 0.0;
  std::vector<double> with_inf = lognormal(1000, 0.5, 22);
  with_inf[17] = std::numeric_limits<double>::infinity();
  with_inf[400] = std::numeric_limits<double>::quiet_NaN();
  // add_block's paths: one sign in a narrow range (four interleaved histograms, staged 4096
  // keys at a time), a wide one (more than 1024 keys: counted directly), one key (a constant
  // output), negatives only, zeros of both signs (the extremes' sign of zero as add() keeps
  // it), and magnitudes over more than 32 binades (the lowest folded).
  std::vector<double> narrow = lognormal(20000, 0.01, 23);
  std::vector<double> negative_narrow = narrow;
  for (double& v : negative_narrow) v = -v;
  std::vector<double> signed_zeros(5000, 0.0);
  for (size_t i = 0; i < signed_zeros.size(); i += 7) signed_zeros[i] = -0.0;
  std::vector<double> zeros_first_minus = signed_zeros;
  zeros_first_minus[0] = -0.0;
  zeros_first_minus[1] = 0.0;
  std::vector<double> binades = lognormal(20000, 12.0, 24);
  for (const std::vector<double>& xs :
       {lognormal(20000, 1.0, 20), mixed, std::vector<double>{3.25}, with_inf, narrow,
        negative_narrow, std::vector<double>(9000, 0.0174179), signed_zeros, zeros_first_minus,
        binades}) {
    const QuantileSketch one = sketch_of(xs);
    // In uneven blocks, as a run's blocks of flown rows are, and in one block.
    for (size_t step : {size_t{4093}, xs.size()}) {
      QuantileSketch block;
      for (size_t first = 0; first < xs.size(); first += step) {
        block.add_block(xs.data() + first, std::min<size_t>(step, xs.size() - first));
      }
      EXPECT_EQ(block.count(), one.count());
      EXPECT_EQ(quantile_grid(block), quantile_grid(one));
      for (uint64_t r = 1; r <= one.count(); r += 97) EXPECT_EQ(block.at_rank(r), one.at_rank(r));
      EXPECT_EQ(block.quantile(0.0), one.quantile(0.0));
      EXPECT_EQ(block.quantile(1.0), one.quantile(1.0));
      EXPECT_EQ(std::signbit(block.quantile(0.0)), std::signbit(one.quantile(0.0)));
      EXPECT_EQ(std::signbit(block.quantile(1.0)), std::signbit(one.quantile(1.0)));
    }
  }
}

TEST(Moments, BlockMomentsMatchTheStreamAndDependOnTheValuesOnly) {
  // moments_of(x, n): two passes with 32 partial sums; against Welford's add() to 1e-12 on the
  // cancellation-prone offset series, exact for count, min, max; the same bits for the same
  // values (it is what makes a run's leaves independent of the chunking).
  for (size_t n : {size_t{1}, size_t{2}, size_t{7}, size_t{8}, size_t{9}, size_t{1001}, size_t{4096}}) {
    const std::vector<double> xs = offset_series(n);
    const Moments stream = moments_of(xs, 0, n);
    const Moments block = h2vtol::moments_of(xs.data(), n);
    EXPECT_EQ(block.count, stream.count);
    EXPECT_NEAR(block.mean, stream.mean, rel(stream.mean)) << n;
    EXPECT_NEAR(block.m2, stream.m2, 1e-9 * std::max(stream.m2, 1e-300) + 1e-12) << n;
    EXPECT_EQ(block.min, stream.min);
    EXPECT_EQ(block.max, stream.max);
    const std::vector<double> copy = xs;
    const Moments again = h2vtol::moments_of(copy.data(), n);
    EXPECT_EQ(again.mean, block.mean);
    EXPECT_EQ(again.m2, block.m2);
  }
  EXPECT_EQ(h2vtol::moments_of(nullptr, 0).count, 0u);
  // One value: its mean, no spread.
  const double x = 2.5;
  const Moments one = h2vtol::moments_of(&x, 1);
  EXPECT_EQ(one.mean, 2.5);
  EXPECT_EQ(one.m2, 0.0);
}

// ---------------------------------------------------------------------------------------------
// Binomial intervals
// ---------------------------------------------------------------------------------------------

// z = Phi^-1(p) by bisection on Phi(z) = erfc(-z / sqrt 2) / 2, independent of Boost.
double normal_quantile(double p) {
  double lo = -10.0, hi = 10.0;
  for (int i = 0; i < 200; ++i) {
    const double mid = 0.5 * (lo + hi);
    (0.5 * std::erfc(-mid / std::sqrt(2.0)) < p ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

// Binomial pmf C(n, k) p^k (1 - p)^(n - k), via lgamma.
double binomial_pmf(uint64_t k, uint64_t n, double p) {
  const double kk = static_cast<double>(k), nn = static_cast<double>(n);
  if (p == 0.0) return k == 0 ? 1.0 : 0.0;
  if (p == 1.0) return k == n ? 1.0 : 0.0;
  return std::exp(std::lgamma(nn + 1.0) - std::lgamma(kk + 1.0) - std::lgamma(nn - kk + 1.0) +
                  kk * std::log(p) + (nn - kk) * std::log1p(-p));
}

TEST(WilsonInterval, NormalQuantileHelper) {
  // Phi^-1(0.975) = 1.959963984540054 (tables); the helper agrees.
  EXPECT_NEAR(normal_quantile(0.975), 1.959963984540054, 1e-12);
}

TEST(WilsonInterval, HandValueEightOfTen) {
  const Interval w = wilson_interval(8, 10, 0.95);
  // z = Phi^-1(0.975) = 1.95996, p = 0.8, n = 10:
  // centre = (p + z^2 / 2n) / (1 + z^2 / n) = (0.8 + 0.19207) / 1.38415 = 0.71675
  // half = z / (1 + z^2 / n) sqrt(p (1 - p) / n + z^2 / 4n^2) = 1.41600 x 0.16001 = 0.22658
  // [0.4902, 0.9433] (the published Wilson interval for 8 / 10).
  const double z = normal_quantile(0.975), p = 0.8, n = 10.0;
  const double denom = 1.0 + z * z / n;
  const double centre = (p + z * z / (2.0 * n)) / denom;
  const double half = z / denom * std::sqrt(p * (1.0 - p) / n + z * z / (4.0 * n * n));
  EXPECT_NEAR(w.lo, centre - half, rel(centre - half));
  EXPECT_NEAR(w.hi, centre + half, rel(centre + half));
  EXPECT_NEAR(w.lo, 0.4902, 1e-4);
  EXPECT_NEAR(w.hi, 0.9433, 1e-4);
  // Both endpoints solve the score equation (p_hat - p)^2 = z^2 p (1 - p) / n.
  for (double e : {w.lo, w.hi}) EXPECT_NEAR((p - e) * (p - e), z * z * e * (1.0 - e) / n, 1e-12);
}

TEST(WilsonInterval, OtherConfidenceAndEdges) {
  // 99 %: z = Phi^-1(0.995) = 2.5758; k = 30, n = 100, p = 0.3; score equation at both ends.
  const double z = normal_quantile(0.995);
  const Interval w = wilson_interval(30, 100, 0.99);
  for (double e : {w.lo, w.hi}) EXPECT_NEAR((0.3 - e) * (0.3 - e), z * z * e * (1.0 - e) / 100.0, 1e-12);
  EXPECT_LT(w.lo, 0.3);
  EXPECT_GT(w.hi, 0.3);

  // k = 0: lo = 0, hi = z^2 / (n + z^2) (the score equation p^2 = z^2 p (1 - p) / n).
  const double z95 = normal_quantile(0.975);
  const Interval w0 = wilson_interval(0, 20);
  EXPECT_EQ(w0.lo, 0.0);
  EXPECT_NEAR(w0.hi, z95 * z95 / (20.0 + z95 * z95), rel(z95 * z95 / (20.0 + z95 * z95)));
  // k = n: by symmetry lo = n / (n + z^2), hi = 1.
  const Interval wn = wilson_interval(20, 20);
  EXPECT_NEAR(wn.lo, 20.0 / (20.0 + z95 * z95), rel(20.0 / (20.0 + z95 * z95)));
  EXPECT_EQ(wn.hi, 1.0);

  // n = 0: no information.
  const Interval none = wilson_interval(0, 0);
  EXPECT_EQ(none.lo, 0.0);
  EXPECT_EQ(none.hi, 1.0);
}

TEST(WilsonInterval, RejectsBadInput) {
  test::expect_input_error_naming([] { wilson_interval(11, 10); }, "successes");
  test::expect_input_error_naming([] { wilson_interval(5, 10, 1.0); }, "confidence");
  test::expect_input_error_naming([] { wilson_interval(5, 10, 0.0); }, "confidence");
}

TEST(ClopperPearsonInterval, ZeroAndAllSuccesses) {
  // k = 0: lo = 0, and P(X = 0 | hi) = (1 - hi)^n = alpha / 2 gives hi = 1 - (alpha / 2)^(1/n)
  // = 1 - 0.025^(1/10) = 0.30850 for n = 10.
  const Interval c0 = clopper_pearson_interval(0, 10);
  EXPECT_EQ(c0.lo, 0.0);
  const double hi0 = 1.0 - std::pow(0.025, 1.0 / 10.0);
  EXPECT_NEAR(c0.hi, hi0, rel(hi0));
  EXPECT_NEAR(c0.hi, 0.30850, 1e-5);
  // k = n: P(X = n | lo) = lo^n = alpha / 2 gives lo = (alpha / 2)^(1/n), hi = 1.
  const Interval cn = clopper_pearson_interval(10, 10);
  EXPECT_NEAR(cn.lo, std::pow(0.025, 0.1), rel(std::pow(0.025, 0.1)));
  EXPECT_EQ(cn.hi, 1.0);
  // n = 0: no information.
  const Interval none = clopper_pearson_interval(0, 0);
  EXPECT_EQ(none.lo, 0.0);
  EXPECT_EQ(none.hi, 1.0);
}

TEST(ClopperPearsonInterval, TailsAreHalfAlpha) {
  // Definition: P(X >= k | p = lo) = alpha / 2 and P(X <= k | p = hi) = alpha / 2.
  // For k = 8, n = 10 the published interval is [0.4439, 0.9748].
  const Interval c = clopper_pearson_interval(8, 10);
  EXPECT_NEAR(c.lo, 0.4439, 1e-4);
  EXPECT_NEAR(c.hi, 0.9748, 1e-4);
  for (auto [k, n, confidence] : {std::tuple<uint64_t, uint64_t, double>{8, 10, 0.95},
                                  {1, 50, 0.95}, {137, 200, 0.99}}) {
    const Interval ci = clopper_pearson_interval(k, n, confidence);
    const double half_alpha = (1.0 - confidence) / 2.0;
    double upper_tail = 0.0, lower_tail = 0.0;
    for (uint64_t j = k; j <= n; ++j) upper_tail += binomial_pmf(j, n, ci.lo);
    for (uint64_t j = 0; j <= k; ++j) lower_tail += binomial_pmf(j, n, ci.hi);
    EXPECT_NEAR(upper_tail, half_alpha, 1e-10) << k << " / " << n;
    EXPECT_NEAR(lower_tail, half_alpha, 1e-10) << k << " / " << n;
  }
}

TEST(ClopperPearsonInterval, RejectsBadInput) {
  test::expect_input_error_naming([] { clopper_pearson_interval(11, 10); }, "successes");
  test::expect_input_error_naming([] { clopper_pearson_interval(5, 10, 1.5); }, "confidence");
}

// Exact coverage: sum over k of P(X = k | p, n) for the k whose interval contains p.
template <class IntervalFn>
double exact_coverage(IntervalFn interval, double p, uint64_t n) {
  double coverage = 0.0;
  for (uint64_t k = 0; k <= n; ++k) {
    const Interval ci = interval(k, n, 0.95);
    if (ci.lo <= p && p <= ci.hi) coverage += binomial_pmf(k, n, p);
  }
  return coverage;
}

TEST(IntervalCoverage, WilsonNearNominal) {
  // Wilson's coverage oscillates about the nominal 95 % (Brown, Cai & DasGupta 2001).
  for (double p : {0.5, 0.9}) {
    const double c = exact_coverage(wilson_interval, p, 200);
    EXPECT_GE(c, 0.92) << "p = " << p;
    EXPECT_LE(c, 0.98) << "p = " << p;
  }
}

TEST(IntervalCoverage, ClopperPearsonAtLeastNominal) {
  // Clopper-Pearson is exact: coverage >= 95 % for every p.
  for (double p : {0.5, 0.9, 0.99, 0.999}) {
    EXPECT_GE(exact_coverage(clopper_pearson_interval, p, 200), 0.95) << "p = " << p;
  }
}


// ---- Intervals of means and quantiles (issue 12) ----------------------------------------------

// The order-statistic ranks: by construction P(B <= lo - 1) <= alpha/2 < P(B <= lo) and
// P(B <= hi - 2) < 1 - alpha/2 <= P(B <= hi - 1), so the coverage P(lo <= B <= hi - 1) =
// P(B <= hi - 1) - P(B <= lo - 1) >= 1 - alpha, B ~ Binomial(n, q) (the count of values below
// the true quantile).
TEST(QuantileInterval, RanksAreTheExactBinomialOnes) {
  for (uint64_t n : {20u, 59u, 100u, 1000u, 100000u}) {
    for (double q : {0.01, 0.05, 0.5, 0.95, 0.99}) {
      const RankInterval r = quantile_rank_interval(n, q);
      const int64_t lo = static_cast<int64_t>(r.lo), hi = static_cast<int64_t>(r.hi);
      if (lo > 0) {
        EXPECT_LE(binomial_cdf(lo - 1, n, q), 0.025) << n << " " << q;
        EXPECT_GT(binomial_cdf(lo, n, q), 0.025) << n << " " << q;
      } else {
        EXPECT_GT(binomial_cdf(0, n, q), 0.025) << n << " " << q;  // no rank has the tail
      }
      if (hi <= static_cast<int64_t>(n)) {
        EXPECT_GE(binomial_cdf(hi - 1, n, q), 0.975) << n << " " << q;
        EXPECT_LT(binomial_cdf(hi - 2, n, q), 0.975) << n << " " << q;
      }
      EXPECT_GE(binomial_cdf(hi - 1, n, q) - binomial_cdf(lo - 1, n, q), 0.95) << n << " " << q;
    }
  }
  // n = 20, q = 0.05: P(B <= 0) = 0.95^20 = 0.358 > 0.025: no lower rank; the upper rank is the
  // smallest u with P(B <= u - 1) >= 0.975: P(B <= 2) = 0.9245, P(B <= 3) = 0.9841 -> u = 4.
  const RankInterval r = quantile_rank_interval(20, 0.05);
  EXPECT_EQ(r.lo, 0u);
  EXPECT_EQ(r.hi, 4u);
  // The median of 100: ranks 40 and 61 (the textbook values for n = 100, 95 %).
  const RankInterval m = quantile_rank_interval(100, 0.5);
  EXPECT_EQ(m.lo, 40u);
  EXPECT_EQ(m.hi, 61u);
}

// Coverage over repeated seeds: the 5 % quantile of a lognormal and the mean of an exponential
// (skewed: the t interval is approximate at n = 200; its coverage is still near 95 %).
TEST(IntervalCoverage, QuantileAndMeanIntervalsNearNominal) {
  const double true_q05 = std::exp(-1.6448536269514722 * 0.5);  // lognormal(0, 0.5)
  const double true_mean = 2.0;                                  // exponential, mean 2
  int q_cover = 0, m_cover = 0;
  const int seeds = 400;
  for (int seed = 0; seed < seeds; ++seed) {
    std::mt19937_64 rng(1000 + seed);
    std::lognormal_distribution<double> ln(0.0, 0.5);
    std::exponential_distribution<double> ex(0.5);
    QuantileSketch sk;
    Moments m;
    for (int i = 0; i < 200; ++i) {
      sk.add(ln(rng));
      m.add(ex(rng));
    }
    const Interval qi = quantile_interval(sk, 0.05);
    if (qi.lo <= true_q05 && true_q05 <= qi.hi) ++q_cover;
    const Interval mi = mean_interval(m);
    if (mi.lo <= true_mean && true_mean <= mi.hi) ++m_cover;
  }
  // Binomial(400, 0.95) has sd 4.4: [0.92, 0.985] is 7 sd below and 8 above (the order-statistic
  // interval is conservative: its coverage at n = 200, q = 0.05 is 0.961).
  EXPECT_GE(q_cover, 368);
  EXPECT_LE(q_cover, 394);
  EXPECT_GE(m_cover, 364);
  EXPECT_LE(m_cover, 392);
}

TEST(MeanInterval, HandValueAndDegenerateCases) {
  // {1, 2, 3, 4}: mean 2.5, s = sqrt(5/3), t_{3, 0.975} = 3.182446305: half 3.1824 * 1.29099 / 2.
  Moments m;
  for (double x : {1.0, 2.0, 3.0, 4.0}) m.add(x);
  const Interval ci = mean_interval(m);
  const double half = 3.182446305284263 * std::sqrt(5.0 / 3.0) / 2.0;
  EXPECT_NEAR(ci.lo, 2.5 - half, 1e-9);
  EXPECT_NEAR(ci.hi, 2.5 + half, 1e-9);
  // One value: no spread, [x, x] (finite: results files hold no infinities); the t interval of
  // fewer than two estimates is unbounded.
  Moments one;
  one.add(3.0);
  EXPECT_EQ(mean_interval(one).lo, 3.0);
  EXPECT_EQ(mean_interval(one).hi, 3.0);
  EXPECT_TRUE(std::isinf(t_interval(3.0, 0.0, 1).lo));
  const Interval empty = quantile_interval(QuantileSketch{}, 0.5);
  EXPECT_EQ(empty.lo, 0.0);
  EXPECT_EQ(empty.hi, 0.0);
  // n = 20, q = 0.05: no lower rank (see above): the lower end is the sample minimum.
  QuantileSketch s20;
  for (int i = 1; i <= 20; ++i) s20.add(static_cast<double>(i));
  EXPECT_EQ(quantile_interval(s20, 0.05).lo, s20.at_rank(1));
  EXPECT_EQ(quantile_interval(s20, 0.05).hi, s20.at_rank(4));
}
}  // namespace
}  // namespace h2vtol
