// Issue 13, item 2: the vectorisable elementary functions (h2vtol/numerics/vmath.hpp), the AS 241
// inverse normal (inverse_normal.hpp) and the inverse CDFs built on them (quantile and
// quantile_block, engine/uq/src/distributions.cpp), against Boost.Math and the x87 long double
// functions over the whole open interval (0, 1), tails included; quantile_block against quantile
// bit for bit; monotonicity in u. Every bound is derived beside its assertion.
#include <gtest/gtest.h>

#include <algorithm>
#include <bit>
#include <boost/math/distributions/beta.hpp>
#include <boost/math/distributions/lognormal.hpp>
#include <boost/math/distributions/normal.hpp>
#include <boost/math/distributions/triangular.hpp>
#include <boost/math/distributions/uniform.hpp>
#include <boost/math/distributions/weibull.hpp>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <functional>
#include <limits>
#include <numbers>
#include <random>
#include <string>
#include <vector>

#include "h2vtol/engine/uq/distributions.hpp"
#include "h2vtol/numerics/inverse_normal.hpp"
#include "h2vtol/numerics/vmath.hpp"

namespace h2vtol {
namespace {

constexpr double kEps = std::numeric_limits<double>::epsilon();  // 2^-52
constexpr double kInf = std::numeric_limits<double>::infinity();

// ---------------------------------------------------------------------------------------------
// Elementary functions
// ---------------------------------------------------------------------------------------------

// Error of `got` in ulps of the double nearest to `ref` (the ulp of a subnormal is 2^-1074).
double ulp_error(double got, long double ref) {
  const double r = static_cast<double>(ref);
  if (std::isinf(r) || got == r) return got == r ? 0.0 : 1e300;
  const double a = std::fabs(r);
  const double ulp = a < 0x1p-1022 ? 0x1p-1074 : std::nextafter(a, kInf) - a;
  return static_cast<double>(std::fabs(static_cast<long double>(got) - ref) / ulp);
}
// Distance in representable doubles between two finite doubles of the same sign.
double ulp_distance(double a, double b) {
  const auto ia = std::bit_cast<std::int64_t>(a), ib = std::bit_cast<std::int64_t>(b);
  return static_cast<double>(ia > ib ? ia - ib : ib - ia);
}

struct Sweep {
  double worst_ulp = 0.0, worst_at = 0.0, worst_std = 0.0;
  void add(double x, double got, long double ref, double std_value) {
    const double e = ulp_error(got, ref);
    if (e > worst_ulp) {
      worst_ulp = e;
      worst_at = x;
    }
    if (std::isfinite(got) && std::isfinite(std_value)) {
      worst_std = std::max(worst_std, ulp_distance(got, std_value));
    }
  }
};

std::string text(double v) {
  char buffer[40];
  std::snprintf(buffer, sizeof buffer, "%.3g", v);
  return buffer;
}

// The reference is the x87 long double function (64-bit significand: 11 bits beyond double, so
// its own error is below 2^-11 of a double ulp). fdlibm states < 1 ulp for log, log1p and exp;
// pow adds |y log x| 2^-66 < 2^-56 ulp for |y log x| < 709 (vmath.hpp), so every bound is 1 ulp.
// Measured (dense + random sweeps below): log 0.84, log1p 0.84, exp 0.87, pow 0.85 ulp; and at
// most 1 ulp from glibc's std:: functions (both within 1 ulp of the truth, and their distance is
// an integer number of doubles: 0 or 1 wherever the two errors do not exceed 1 together).
TEST(VMath, AccuracyAgainstLongDouble) {
  std::mt19937_64 g(13);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  Sweep log_s, log1p_s, exp_s, pow_s;
  // log: dense over [1/2, 2] (the reduction's seams at sqrt(2)/2 and sqrt(2)), then x = 2^t with
  // t uniform on [-1074, 1024): every binade, subnormals included.
  for (int i = 0; i < 400000; ++i) {
    const double x = 0.5 + 1.5 * i / 400000.0;
    log_s.add(x, vm::log(x), logl(static_cast<long double>(x)), std::log(x));
  }
  for (int i = 0; i < 400000; ++i) {
    const double x = std::exp2(-1074.0 + 2098.0 * unit(g));
    if (!(x > 0.0) || std::isinf(x)) continue;
    log_s.add(x, vm::log(x), logl(static_cast<long double>(x)), std::log(x));
  }
  // log1p: dense over (-1, 1), then -2^t (t in [-1074, 0)) and 2^t (t in [-1074, 1000)).
  for (int i = 0; i < 400000; ++i) {
    const double x = -1.0 + 2.0 * (i + 0.5) / 400000.0;
    log1p_s.add(x, vm::log1p(x), log1pl(static_cast<long double>(x)), std::log1p(x));
  }
  for (int i = 0; i < 400000; ++i) {
    const double t = unit(g);
    const double x = i % 2 ? -std::exp2(-1074.0 * t) : std::exp2(-1074.0 + 2074.0 * t);
    if (!(x > -1.0)) continue;
    log1p_s.add(x, vm::log1p(x), log1pl(static_cast<long double>(x)), std::log1p(x));
  }
  // exp: dense over [-745, 709.7] (gradual underflow included), random on [-1, 1].
  for (int i = 0; i < 400000; ++i) {
    const double x = -745.0 + 1454.7 * i / 400000.0;
    exp_s.add(x, vm::exp(x), expl(static_cast<long double>(x)), std::exp(x));
  }
  for (int i = 0; i < 400000; ++i) {
    const double x = -1.0 + 2.0 * unit(g);
    exp_s.add(x, vm::exp(x), expl(static_cast<long double>(x)), std::exp(x));
  }
  // pow: the Weibull use, x in (0, 37.4] (-log1p(-u) for u in (0, 1)) from 2^-1074 on, and
  // exponents 1/k for shapes k in [0.2, 100], then x in [1e-3, 40] with y in [e^-3, e^5]; points
  // whose result leaves [1e-300, 1e300] are skipped (under/overflow checked separately).
  for (int i = 0; i < 400000; ++i) {
    double x, y;
    if (i % 2) {
      x = std::exp2(-1074.0 + 1079.2 * unit(g));
      y = 1.0 / (0.2 + 99.8 * unit(g));
    } else {
      x = 1e-3 + 40.0 * unit(g);
      y = std::exp(-3.0 + 8.0 * unit(g));
    }
    const long double ref = powl(static_cast<long double>(x), static_cast<long double>(y));
    if (!(ref > 1e-300L && ref < 1e300L)) continue;
    pow_s.add(x, vm::pow(x, y), ref, std::pow(x, y));
  }
  for (const auto& [name, s] : {std::pair<const char*, Sweep>{"log", log_s}, {"log1p", log1p_s},
                                {"exp", exp_s}, {"pow", pow_s}}) {
    EXPECT_LT(s.worst_ulp, 1.0) << name << " at x = " << s.worst_at;
    EXPECT_LE(s.worst_std, 1.0) << name;
    RecordProperty(std::string(name) + "_max_ulp", text(s.worst_ulp));
    RecordProperty(std::string(name) + "_max_ulp_from_std", text(s.worst_std));
  }
}

TEST(VMath, SpecialValues) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double denorm = std::numeric_limits<double>::denorm_min();
  EXPECT_EQ(vm::log(1.0), 0.0);
  EXPECT_EQ(vm::log(0.0), -kInf);
  EXPECT_EQ(vm::log(kInf), kInf);
  EXPECT_TRUE(std::isnan(vm::log(-1.0)));
  EXPECT_TRUE(std::isnan(vm::log(nan)));
  // log(2^-1074) = -1074 ln 2 = -744.44007192138126.
  EXPECT_NEAR(vm::log(denorm), -1074.0 * std::numbers::ln2, 1e-13);
  EXPECT_EQ(vm::log1p(0.0), 0.0);
  EXPECT_EQ(vm::log1p(1e-300), 1e-300);  // log1p(x) = x - x^2/2 + ...: x to the last bit
  EXPECT_EQ(vm::log1p(-denorm), -denorm);
  EXPECT_EQ(vm::log1p(-1.0), -kInf);
  EXPECT_TRUE(std::isnan(vm::log1p(-2.0)));
  EXPECT_EQ(vm::log1p(kInf), kInf);
  // log1p(-(1 - 2^-53)) = log(2^-53) = -53 ln 2: 1 + x is exact there.
  EXPECT_NEAR(vm::log1p(-(1.0 - 0x1p-53)), -53.0 * std::numbers::ln2, 1e-14);
  EXPECT_EQ(vm::exp(0.0), 1.0);
  EXPECT_EQ(vm::exp(710.0), kInf);    // beyond ln(DBL_MAX) = 709.78
  EXPECT_EQ(vm::exp(1e300), kInf);
  EXPECT_EQ(vm::exp(-746.0), 0.0);    // below ln(2^-1075)
  EXPECT_EQ(vm::exp(-1e300), 0.0);
  EXPECT_EQ(vm::exp(-745.0), denorm);  // e^-745 = 4.94e-324 rounds to 2^-1074
  EXPECT_TRUE(std::isnan(vm::exp(nan)));
  EXPECT_EQ(vm::pow(0.0, 2.0), 0.0);
  EXPECT_EQ(vm::pow(2.0, 0.0), 1.0);
  EXPECT_EQ(vm::pow(4.0, 0.5), 2.0);
  EXPECT_EQ(vm::pow(36.7, 1000.0), kInf);  // the Weibull overflow prepare() reports
  EXPECT_EQ(vm::pow(denorm, 2.0), 0.0);
  EXPECT_EQ(vm::pow(denorm, 1.0), denorm);
}

// ---------------------------------------------------------------------------------------------
// Inverse normal
// ---------------------------------------------------------------------------------------------

// Reference: Boost.Math's quantile(normal) with its default policy (long double internally).
double boost_z(double p) {
  return boost::math::quantile(boost::math::normal_distribution<double>(), p);
}

// p over (0, 1): log-spaced in both tails (p = 2^-t, 1 - 2^-t for t in [1, 53], 100 per octave;
// p = 10^-t for t up to 300), and a dense uniform grid of 10^6 points.
std::vector<double> normal_p_grid() {
  std::vector<double> ps;
  for (int i = 100; i <= 5300; ++i) {
    ps.push_back(std::exp2(-i / 100.0));
    ps.push_back(1.0 - std::exp2(-i / 100.0));
  }
  for (int i = 10; i <= 3000; ++i) ps.push_back(std::pow(10.0, -i / 10.0));
  for (int i = 1; i < 1000000; ++i) ps.push_back(i / 1e6);
  return ps;
}

// Bound: AS 241's PPND16 rationals are accurate to about 1e-16 relative (Wichura 1988); their
// evaluation adds the rounding of the Horner steps and the division (dominated by the last few
// steps, a few eps/2), and in the tails the error of log (< 1 ulp, vmath.hpp), halved by the
// square root and carried into z with a factor d ln z / d ln r ~ 1; Boost's own error is a few
// eps. 10 eps = 2.2e-15 bounds the sum. Measured: 8.9e-16 (at p = 0.308, z = -0.50).
TEST(InverseNormal, MatchesBoost) {
  double worst = 0.0, worst_p = 0.0;
  for (double p : normal_p_grid()) {
    if (!(p > 0.0 && p < 1.0)) continue;
    const double ref = boost_z(p);
    const double z = vm::inverse_normal(p);
    const double err = ref == 0.0 ? std::fabs(z) : std::fabs(z - ref) / std::fabs(ref);
    if (err > worst) {
      worst = err;
      worst_p = p;
    }
  }
  EXPECT_LT(worst, 10.0 * kEps) << "at p = " << worst_p;
  RecordProperty("max_relative_error", text(worst));
  // The extreme ends: p = 2^-53 and 1 - 2^-53 (z = -+8.2095), p = 1e-300 (z = -37.047) and the
  // smallest subnormal 2^-1074 (z = -38.4674: AS 241 is evaluated slightly beyond its r <= 27
  // design range there; finite and within 1e-9 relative of Boost).
  for (double p : {0x1p-53, 1.0 - 0x1p-53, 1e-300}) {
    EXPECT_NEAR(vm::inverse_normal(p), boost_z(p), 10.0 * kEps * std::fabs(boost_z(p))) << p;
  }
  const double tiny = std::numeric_limits<double>::denorm_min();
  EXPECT_NEAR(vm::inverse_normal(tiny), boost_z(tiny), 1e-9 * 38.5);
  // The upper tail is the mirror of the lower one, exactly: 1 - (1 - 2^-k) = 2^-k.
  for (int k = 4; k <= 53; ++k) {
    EXPECT_EQ(vm::inverse_normal(1.0 - std::exp2(-k)), -vm::inverse_normal(std::exp2(-k))) << k;
  }
  EXPECT_EQ(vm::inverse_normal(0.5), 0.0);
  EXPECT_EQ(vm::inverse_normal(0.0), -kInf);
  EXPECT_EQ(vm::inverse_normal(1.0), kInf);
  EXPECT_TRUE(std::isnan(vm::inverse_normal(std::numeric_limits<double>::quiet_NaN())));
}

TEST(InverseNormal, Monotone) {
  // Non-decreasing over the grid (its steps move z by far more than the evaluation's rounding).
  int violations = 0;
  double previous = -kInf;
  std::vector<double> ps = normal_p_grid();
  std::sort(ps.begin(), ps.end());
  for (double p : ps) {
    const double z = vm::inverse_normal(p);
    if (z < previous) ++violations;
    previous = z;
  }
  EXPECT_EQ(violations, 0);
  // At the seams |q| = 0.425 (p = 0.075, 0.925) and r = 5 (p = e^-25 = 1.39e-11 and its mirror)
  // the two rationals differ by an ulp or two; the tail value is held to the seam value
  // (inverse_normal.hpp), so z does not step back from the last double of one region to the
  // first of the next. Between neighbouring doubles elsewhere z moves by less than an ulp
  // (dz = dp / phi(z)), so there only the rounding of the evaluation can reorder: at most 2 ulps.
  auto region = [](double p) {
    const double q = p - 0.5;
    if (q <= 0.425 && q >= -0.425) return 0;
    return std::sqrt(-vm::log(q < 0.0 ? p : 1.0 - p)) > 5.0 ? 2 : 1;
  };
  for (double seam : {0.075, 0.925, std::exp(-25.0), 1.0 - std::exp(-25.0)}) {
    double p = seam;
    for (int i = 0; i < 64; ++i) p = std::nextafter(p, 0.0);
    int crossings = 0;
    for (int i = 0; i < 128; ++i, p = std::nextafter(p, 1.0)) {
      const double next = std::nextafter(p, 1.0);
      const double z0 = vm::inverse_normal(p), z1 = vm::inverse_normal(next);
      if (region(p) != region(next)) {
        ++crossings;
        EXPECT_LE(z0, z1) << "seam at p = " << next;
        // The jump: Boost's step between the two p (large near p = 1, where neighbouring doubles
        // are 2^-53 apart and 1 - p = 1.4e-11 is resolved to 1e-5) plus two ulps.
        EXPECT_LE(z1 - z0, boost_z(next) - boost_z(p) + 4.0 * kEps * std::fabs(z1))
            << "jump at the seam p = " << next;
      } else {
        EXPECT_GE(z1 - z0, -2.0 * kEps * std::fabs(z1)) << "p = " << next;
      }
    }
    EXPECT_EQ(crossings, 1) << "seam " << seam;
  }
}

// p over (0, 1) and beyond for the three forms of Phi^-1: random p in (0, 1) (four in five), the
// tails 2^-k and 1 - 2^-k, subnormals, the seams with their neighbours, 0, 1, outside and NaN,
// mixed into every block.
std::vector<double> mixed_p(std::size_t n, std::mt19937_64& g) {
  std::vector<double> specials = {0.0, -0.0, 1.0, -1.0, 2.0, kInf, -kInf,
                                  std::numeric_limits<double>::quiet_NaN(),
                                  std::numeric_limits<double>::denorm_min(), 1e-310, 1e-300,
                                  0x1p-53, std::exp(-25.0), 1.0 - std::exp(-25.0), 0.075, 0.925};
  for (std::size_t i = 0, m = specials.size(); i < m; ++i) {
    specials.push_back(std::nextafter(specials[i], 0.0));
    specials.push_back(std::nextafter(specials[i], 1.0));
  }
  std::vector<double> p(n);
  for (double& v : p) {
    const std::uint64_t r = g();
    switch (r % 10) {
      case 0:
        v = std::ldexp(1.0, -static_cast<int>(1 + (r >> 8) % 1074));
        break;
      case 1:
        v = 1.0 - std::ldexp(1.0, -static_cast<int>(1 + (r >> 8) % 53));
        break;
      case 2:
        v = specials[(r >> 8) % specials.size()];
        break;
      default:
        v = (static_cast<double>(r >> 11) + 0.5) * 0x1.0p-53;
    }
  }
  return p;
}

TEST(InverseNormal, BlockLaneBits) {
  // The byte lists and the flag gathering of inverse_normal_block, for all 256 patterns.
  for (unsigned bits = 0; bits < 256; ++bits) {
    std::uint8_t flags[8];
    for (unsigned k = 0; k < 8; ++k) flags[k] = static_cast<std::uint8_t>((bits >> k) & 1U);
    EXPECT_EQ(vm::detail::outside_bits(flags), bits);
    const std::uint64_t lanes = vm::detail::kLaneLists[bits];
    unsigned count = 0;
    for (unsigned lane = 0; lane < 8; ++lane) {
      if ((bits >> lane) & 1U) {
        EXPECT_EQ((lanes >> (8 * count)) & 0xffU, lane) << bits;
        ++count;
      }
    }
    for (unsigned k = count; k < 8; ++k) EXPECT_EQ((lanes >> (8 * k)) & 0xffU, 0U) << bits;
  }
}

// inverse_normal_one (branches) and inverse_normal_block (two passes) give the bits of the
// branch-free inverse_normal, at every block size around the vector width and the chunk, for
// blocks that mix central p with tails and values outside (0, 1).
TEST(InverseNormal, ThreeFormsSameBits) {
  std::mt19937_64 g(42);
  const std::size_t chunk = vm::detail::kInverseNormalChunk;
  for (std::size_t n : {std::size_t{1}, std::size_t{7}, std::size_t{8}, std::size_t{9},
                        chunk - 1, chunk, chunk + 1, std::size_t{1000}, std::size_t{4096}}) {
    for (int round = 0; round < 20; ++round) {
      const std::vector<double> p = mixed_p(n, g);
      std::vector<double> z(n, -1.0);
      vm::inverse_normal_block(p.data(), z.data(), n);
      for (std::size_t j = 0; j < n; ++j) {
        const auto expected = std::bit_cast<std::uint64_t>(vm::inverse_normal(p[j]));
        ASSERT_EQ(std::bit_cast<std::uint64_t>(vm::inverse_normal_one(p[j])), expected)
            << "one, p = " << p[j];
        ASSERT_EQ(std::bit_cast<std::uint64_t>(z[j]), expected)
            << "block n = " << n << " j = " << j << " p = " << p[j];
      }
    }
  }
}

// ---------------------------------------------------------------------------------------------
// quantile() against Boost.Math, every continuous kind
// ---------------------------------------------------------------------------------------------

Distribution prepared(Distribution d) {
  prepare(d, "test.field");
  return d;
}

// u over the whole open interval: 1e-300, 1e-200, 1e-100, 1e-50, 2^-53, log-spaced from 1e-16
// to 1e-2 (20 per decade), a dense grid of 20000 points, 1 - 10^-t for t in (2, 15.9], and
// 1 - 2^-53.
std::vector<double> u_grid(bool with_tiny) {
  std::vector<double> us;
  if (with_tiny) {
    for (double tiny : {1e-300, 1e-200, 1e-100, 1e-50}) us.push_back(tiny);
  }
  us.push_back(0x1p-53);
  for (int i = 40; i <= 320; ++i) us.push_back(std::pow(10.0, -i / 20.0));
  for (int i = 1; i < 20000; ++i) us.push_back(i / 20000.0);
  for (int i = 40; i <= 318; ++i) us.push_back(1.0 - std::pow(10.0, -i / 20.0));
  us.push_back(1.0 - 0x1p-53);
  std::sort(us.begin(), us.end());
  return us;
}

struct Worst {
  double ratio = 0.0, u = 0.0;  // max |x - x_ref| / tolerance
  void add(double u_, double err, double tol) {
    const double r = err == 0.0 ? 0.0 : err / tol;
    if (r > ratio || std::isnan(r)) {
      ratio = std::isnan(r) ? 1e300 : r;
      u = u_;
    }
  }
};

TEST(InverseCdf, NormalMatchesBoost) {
  // x = mean + std z. With the z bound of InverseNormal.MatchesBoost (10 eps relative) and the
  // rounding of std z and of the sum (eps/2 each, in both implementations):
  //   |x - x_ref| <= 10 eps std |z| + 2 eps (|mean| + std |z|).
  for (auto [mean, sd] : {std::pair{0.0, 1.0}, {10.0, 2.0}, {-3.0, 1e-3}, {1e6, 5e5}}) {
    Distribution d;
    d.kind = DistributionKind::normal;
    d.mean = mean;
    d.std = sd;
    d = prepared(d);
    const boost::math::normal_distribution<double> ref(mean, sd);
    Worst w;
    for (double u : u_grid(true)) {
      const double x_ref = boost::math::quantile(ref, u);
      const double sz = std::fabs(x_ref - mean);
      w.add(u, std::fabs(quantile(d, u) - x_ref),
            10.0 * kEps * sz + 2.0 * kEps * (std::fabs(mean) + sz));
    }
    EXPECT_LT(w.ratio, 1.0) << "normal(" << mean << ", " << sd << ") at u = " << w.u;
  }
}

TEST(InverseCdf, TruncatedNormalMatchesBoost) {
  // The same p as quantile() (from the prepared ends cdf_min_, cdf_max_), then Boost's Phi^-1;
  // bound as for the normal, on the unclamped value (clamping only moves x towards x_ref's
  // bound, as x_ref is clamped the same way).
  struct Case {
    double mean, sd, lo, hi;
  };
  for (const Case& c : {Case{1.0, 2.0, 0.0, 4.0}, Case{0.0, 1.0, 6.0, 7.0},
                        Case{0.0, 1.0, -9.0, -6.0}, Case{0.0, 1.0, 0.0, 40.0},
                        Case{5.0, 2.0, -100.0, 100.0}}) {
    Distribution d;
    d.kind = DistributionKind::truncated_normal;
    d.mean = c.mean;
    d.std = c.sd;
    d.min = c.lo;
    d.max = c.hi;
    d = prepared(d);
    const bool mirrored = c.lo > c.mean;
    Worst w;
    for (double u : u_grid(true)) {
      const double p = mirrored ? d.cdf_min_ - u * (d.cdf_min_ - d.cdf_max_)
                                : d.cdf_min_ + u * (d.cdf_max_ - d.cdf_min_);
      double x_ref = c.lo;
      if (p > 0.0 && p < 1.0) {
        const double z = mirrored ? -boost_z(p) : boost_z(p);
        x_ref = std::clamp(c.mean + c.sd * z, c.lo, c.hi);
      } else {
        x_ref = (p >= 1.0) != mirrored ? c.hi : c.lo;
      }
      const double sz = std::fabs(x_ref - c.mean);
      const double x = quantile(d, u);
      EXPECT_GE(x, c.lo);
      EXPECT_LE(x, c.hi);
      w.add(u, std::fabs(x - x_ref), 10.0 * kEps * sz + 2.0 * kEps * (std::fabs(c.mean) + sz));
    }
    EXPECT_LT(w.ratio, 1.0) << "truncated_normal(" << c.mean << ", " << c.sd << ")[" << c.lo
                            << ", " << c.hi << "] at u = " << w.u;
  }
}

TEST(InverseCdf, LognormalMatchesBoost) {
  // x = exp(y), y = mu + sigma z. y's error: 10 eps sigma |z| (z) + eps (|mu| + sigma |z|)
  // (rounding of sigma z and of the sum); exp maps an absolute error dy to a relative one, and
  // adds < 1 ulp (vm::exp) and Boost's own rounding (< 1 ulp):
  //   |x / x_ref - 1| <= 10 eps sigma |z| + eps (|mu| + sigma |z|) + 2 eps.
  for (auto [mu, sigma] : {std::pair{0.0, 1.0}, {0.7, 0.3}, {-2.0, 3.0}, {5.0, 0.05}}) {
    Distribution d;
    d.kind = DistributionKind::lognormal;
    d.mu = mu;
    d.sigma = sigma;
    d = prepared(d);
    const boost::math::lognormal_distribution<double> ref(mu, sigma);
    Worst w;
    for (double u : u_grid(true)) {
      const double x_ref = boost::math::quantile(ref, u);
      const double sz = sigma * std::fabs(boost_z(u));
      const double tol = 10.0 * kEps * sz + kEps * (std::fabs(mu) + sz) + 2.0 * kEps;
      w.add(u, std::fabs(quantile(d, u) / x_ref - 1.0), tol);
    }
    EXPECT_LT(w.ratio, 1.0) << "lognormal(" << mu << ", " << sigma << ") at u = " << w.u;
  }
}

TEST(InverseCdf, WeibullMatchesBoost) {
  // x = min + lambda t^(1/k), t = -log1p(-u). t has < 1 ulp of error (vm::log1p), which the power
  // scales by 1/k; pow adds < 1 ulp, the product lambda t^(1/k) eps/2, and Boost (the same formula)
  // the same again, so relative to y = x - min:
  //   |y - y_ref| <= (2 eps / k + 3 eps) y_ref;   then the sum with min adds eps |x| (both).
  struct Case {
    double k, lambda, location;
  };
  for (const Case& c : {Case{2.0, 8.0, 0.0}, Case{0.8, 3.0, 0.0}, Case{2.0, 8.0, 1.0},
                        Case{1.0, 3.0, 0.0}, Case{3.5, 12.0, -2.0}, Case{0.3, 1.0, 0.0},
                        Case{20.0, 5.0, 0.0}}) {
    Distribution d;
    d.kind = DistributionKind::weibull;
    d.shape = c.k;
    d.scale = c.lambda;
    d.min = c.location;
    d = prepared(d);
    const boost::math::weibull_distribution<double> ref(c.k, c.lambda);
    Worst w;
    for (double u : u_grid(true)) {
      const double y_ref = boost::math::quantile(ref, u);
      const double x_ref = c.location + y_ref;
      const double tol = (2.0 * kEps / c.k + 3.0 * kEps) * y_ref + kEps * std::fabs(x_ref);
      w.add(u, std::fabs(quantile(d, u) - x_ref), tol > 0.0 ? tol : 1e-320);
    }
    EXPECT_LT(w.ratio, 1.0) << "weibull(" << c.k << ", " << c.lambda << ", " << c.location
                            << ") at u = " << w.u;
  }
}

TEST(InverseCdf, TriangularMatchesBoost) {
  // x = base +- S with S = sqrt(product of u (or 1 - u, exact for u >= 1/2) and two widths) and
  // base = min below the mode, max above it. S: two rounded products (eps/2 each, halved by the
  // root) and the root (eps/2): eps; the sum: eps/2 |x|. Both implementations, so
  //   |x - x_ref| <= 2 eps S + eps |x| <= 4 eps (|x_ref| + |base|)  (S <= |x| + |base|).
  struct Case {
    double lo, mode, hi;
  };
  for (const Case& c : {Case{1.0, 2.0, 5.0}, Case{0.0, 0.0, 1.0}, Case{0.0, 1.0, 1.0},
                        Case{-3.0, 0.5, 10.0}, Case{100.0, 100.1, 100.3}}) {
    Distribution d;
    d.kind = DistributionKind::triangular;
    d.min = c.lo;
    d.mode = c.mode;
    d.max = c.hi;
    d = prepared(d);
    const boost::math::triangular_distribution<double> ref(c.lo, c.mode, c.hi);
    const double f_mode = (c.mode - c.lo) / (c.hi - c.lo);
    Worst w;
    for (double u : u_grid(true)) {
      const double x_ref = boost::math::quantile(ref, u);
      const double base = u < f_mode ? c.lo : c.hi;
      const double tol = 4.0 * kEps * (std::fabs(x_ref) + std::fabs(base));
      w.add(u, std::fabs(quantile(d, u) - x_ref), tol > 0.0 ? tol : 1e-320);
    }
    EXPECT_LT(w.ratio, 1.0) << "triangular(" << c.lo << ", " << c.mode << ", " << c.hi
                            << ") at u = " << w.u;
  }
}

TEST(InverseCdf, UniformMatchesBoost) {
  // x = min + u (max - min): three roundings of eps/2 relative to the terms, so
  //   |x - x_ref| <= 2 eps (|min| + |max|).
  for (auto [lo, hi] : {std::pair{2.0, 4.0}, {-1.0, 1.0}, {0.0, 1e-6}, {-1e300, 1e300}}) {
    Distribution d;
    d.kind = DistributionKind::uniform;
    d.min = lo;
    d.max = hi;
    d = prepared(d);
    const boost::math::uniform_distribution<double> ref(lo, hi);
    Worst w;
    for (double u : u_grid(true)) {
      w.add(u, std::fabs(quantile(d, u) - boost::math::quantile(ref, u)),
            2.0 * kEps * (std::fabs(lo) + std::fabs(hi)));
    }
    EXPECT_LT(w.ratio, 1.0) << "uniform(" << lo << ", " << hi << ") at u = " << w.u;
  }
}

TEST(InverseCdf, BetaTableMatchesBoostAndStaysInSupport) {
  // The table's documented accuracy (distributions.cpp): |x - x_ref| < 1e-9 (max - min) for
  // u in [1e-12, 1 - 1e-12] and shapes in [0.05, 1e4]; beyond, x stays in [min, max] (monotone:
  // InverseCdf.MonotoneInU). The tail exponent now comes from vm::pow (< 1 ulp from std::pow).
  for (auto [a, b] : {std::pair{2.0, 5.0}, {0.5, 0.5}, {30.0, 8.0}, {0.3, 3.0}, {200.0, 200.0}}) {
    Distribution d;
    d.kind = DistributionKind::beta;
    d.alpha = a;
    d.beta = b;
    d.min = 10.0;
    d.max = 20.0;
    d = prepared(d);
    const boost::math::beta_distribution<double> ref(a, b);
    Worst w;
    for (double u : u_grid(true)) {
      const double x = quantile(d, u);
      EXPECT_GE(x, 10.0);
      EXPECT_LE(x, 20.0);
      if (u < 1e-12 || u > 1.0 - 1e-12) continue;
      double x_ref;
      try {
        x_ref = 10.0 + 10.0 * boost::math::quantile(ref, u);
      } catch (const std::exception&) {
        continue;  // Boost 1.74 fails to converge at a few points (test_distributions.cpp)
      }
      w.add(u, std::fabs(x - x_ref), 1e-9 * 10.0);
    }
    EXPECT_LT(w.ratio, 1.0) << "beta(" << a << ", " << b << ") at u = " << w.u;
  }
}

// ---------------------------------------------------------------------------------------------
// quantile_block == quantile, monotonicity
// ---------------------------------------------------------------------------------------------

std::vector<std::pair<std::string, Distribution>> every_kind() {
  std::vector<std::pair<std::string, Distribution>> out;
  auto add = [&](const std::string& name, Distribution d) { out.emplace_back(name, prepared(d)); };
  Distribution d;
  d.kind = DistributionKind::fixed;
  d.value = 7.5;
  add("fixed", d);
  d = Distribution{};
  d.kind = DistributionKind::uniform;
  d.min = -1.0;
  d.max = 3.0;
  add("uniform", d);
  d = Distribution{};
  d.kind = DistributionKind::normal;
  d.mean = 10.0;
  d.std = 2.0;
  add("normal", d);
  for (auto [lo, hi] : {std::pair{0.0, 4.0}, {6.0, 7.0}, {-9.0, -6.0}, {-40.0, 40.0}}) {
    d = Distribution{};
    d.kind = DistributionKind::truncated_normal;
    d.mean = 0.0;
    d.std = 1.0;
    d.min = lo;
    d.max = hi;
    add("truncated_normal[" + std::to_string(lo) + "," + std::to_string(hi) + "]", d);
  }
  d = Distribution{};
  d.kind = DistributionKind::lognormal;
  d.mu = 0.5;
  d.sigma = 0.4;
  add("lognormal", d);
  d = Distribution{};
  d.kind = DistributionKind::triangular;
  d.min = 1.0;
  d.mode = 2.0;
  d.max = 5.0;
  add("triangular", d);
  for (auto [a, b] : {std::pair{2.0, 5.0}, {0.5, 0.5}, {0.01, 0.02}}) {
    d = Distribution{};
    d.kind = DistributionKind::beta;
    d.alpha = a;
    d.beta = b;
    add("beta(" + std::to_string(a) + "," + std::to_string(b) + ")", d);
  }
  for (double k : {2.0, 0.8, 0.05}) {
    d = Distribution{};
    d.kind = DistributionKind::weibull;
    d.shape = k;
    d.scale = 8.0;
    d.min = 1.0;
    add("weibull(" + std::to_string(k) + ")", d);
  }
  d = Distribution{};
  d.kind = DistributionKind::choice;
  d.values = {10.0, 20.0, 30.0};
  d.weights = {1.0, 2.0, 1.0};
  add("choice3", d);
  d = Distribution{};
  d.kind = DistributionKind::choice;
  for (int i = 0; i < 40; ++i) d.values.push_back(i * 0.5);  // > 16: the binary search
  add("choice40", d);
  return out;
}

// u in (0, 1) from 53 random bits: (k + 1/2) 2^-53.
double open_unit(std::mt19937_64& g) { return (static_cast<double>(g() >> 11) + 0.5) * 0x1.0p-53; }

TEST(QuantileBlock, BitIdenticalToQuantile) {
  const double denorm = std::numeric_limits<double>::denorm_min();
  // Edge u: the ends, the tiny values, the normal's seams (p = 0.075, 0.925, e^-25), the halves
  // of the beta table and the triangular's mode (u = F(mode) = 1/4), each with its neighbours.
  std::vector<double> edges = {denorm, 1e-300, 0x1p-53, 1e-10, std::exp(-25.0), 0.075, 0.25,
                               0.5,    0.925,  1.0 - 1e-10, 1.0 - 0x1p-53};
  for (std::size_t i = 0, n = edges.size(); i < n; ++i) {
    edges.push_back(std::nextafter(edges[i], 0.0));
    edges.push_back(std::nextafter(edges[i], 1.0));
  }
  std::mt19937_64 g(20250613);
  for (const auto& [name, d] : every_kind()) {
    // Around the vector width (8) and the inverse normal's chunk (256); every fourth u from the
    // tails, so that blocks mix central and tail lanes.
    for (std::size_t n : {std::size_t{1}, std::size_t{3}, std::size_t{7}, std::size_t{8},
                          std::size_t{9}, std::size_t{255}, std::size_t{257}, std::size_t{1000},
                          std::size_t{4096}}) {
      std::vector<double> u(n + 1);
      for (double& v : u) v = open_unit(g);
      for (std::size_t j = 3; j < u.size(); j += 4) {
        const double tail = std::ldexp(1.0, -static_cast<int>(1 + g() % 1074));
        u[j] = g() % 2 == 0 ? tail : 1.0 - std::max(tail, 0x1p-53);
      }
      for (std::size_t i = 0; i < edges.size() && i < n; ++i) u[(i * 37) % n] = edges[i];
      // Unaligned too: the block starts one element into the array.
      for (std::size_t offset : {std::size_t{0}, std::size_t{1}}) {
        std::vector<double> x(n + 1, -1.0);
        quantile_block(d, u.data() + offset, x.data() + offset, n);
        int mismatches = 0;
        for (std::size_t j = 0; j < n; ++j) {
          const double s = quantile(d, u[offset + j]);
          if (std::bit_cast<std::uint64_t>(s) != std::bit_cast<std::uint64_t>(x[offset + j])) {
            if (mismatches++ < 3) {
              ADD_FAILURE() << name << " n = " << n << " u = " << u[offset + j] << ": block "
                            << x[offset + j] << " scalar " << s;
            }
          }
        }
        EXPECT_EQ(mismatches, 0) << name << " n = " << n;
      }
      // In place: x = u.
      std::vector<double> inplace(u.begin(), u.begin() + static_cast<std::ptrdiff_t>(n));
      quantile_block(d, inplace.data(), inplace.data(), n);
      for (std::size_t j = 0; j < n; ++j) {
        ASSERT_EQ(std::bit_cast<std::uint64_t>(inplace[j]),
                  std::bit_cast<std::uint64_t>(quantile(d, u[j])))
            << name << " in place, u = " << u[j];
      }
    }
  }
}

TEST(InverseCdf, MonotoneInU) {
  // Strictly non-decreasing over the dense grid and 20000 sorted random u (steps of ~5e-5 in u,
  // far above the rounding of any kernel); over the tails of u_grid (and u = 2^-1074), where a
  // step can move x by less than the quantile's own error (near a truncated normal's bound,
  // u = 1.6e-14 moves x = 6 by 3 ulps, and z = Phi^-1 is good to 10 eps relative), it may step
  // back by at most that error, 10 eps (|x| + std) for the normal kinds and 4 eps (|x| + 1)
  // elsewhere (every case here has parameters of order 1); finite everywhere (prepare() relies
  // on it).
  std::mt19937_64 g(7);
  std::vector<double> dense;
  for (int i = 1; i < 20000; ++i) dense.push_back(i / 20000.0);
  for (int i = 0; i < 20000; ++i) dense.push_back(open_unit(g));
  std::sort(dense.begin(), dense.end());
  std::vector<double> all = u_grid(true);
  all.push_back(std::numeric_limits<double>::denorm_min());
  all.insert(all.end(), dense.begin(), dense.end());
  std::sort(all.begin(), all.end());
  for (const auto& [name, d] : every_kind()) {
    const bool normal_kind = d.kind == DistributionKind::normal ||
                             d.kind == DistributionKind::truncated_normal ||
                             d.kind == DistributionKind::lognormal;
    std::vector<double> x(dense.size());
    quantile_block(d, dense.data(), x.data(), dense.size());
    int violations = 0;
    for (std::size_t j = 1; j < x.size(); ++j) violations += x[j] < x[j - 1] ? 1 : 0;
    EXPECT_EQ(violations, 0) << name << " (dense)";
    x.resize(all.size());
    quantile_block(d, all.data(), x.data(), all.size());
    violations = 0;
    for (std::size_t j = 0; j < x.size(); ++j) {
      ASSERT_TRUE(std::isfinite(x[j])) << name << " u = " << all[j];
      const double tol = normal_kind ? 10.0 * kEps * (std::fabs(x[j]) + 2.0)
                                     : 4.0 * kEps * (std::fabs(x[j]) + 1.0);
      if (j > 0 && x[j] < x[j - 1] - tol) ++violations;
    }
    EXPECT_EQ(violations, 0) << name << " (tails)";
  }
}

}  // namespace
}  // namespace h2vtol
