// Probability distributions of sampled study fields: validation, inverse CDFs, moments and CDFs.
//
// quantile() is in the sampling hot loop (about ten calls per sample, millions of samples per
// second), so it allocates nothing and throws nothing. Its continuous kinds are written with the
// branch-free functions of h2vtol/numerics/vmath.hpp and inverse_normal.hpp (AS 241 for Phi^-1,
// about 1e-16 relative; log, log1p, exp, pow within 1 ulp), one inline kernel per kind that
// quantile() calls once and quantile_block() calls in loops, which GCC vectorises (for the normal
// kinds and weibull in stages over chunks; Phi^-1 as vm::inverse_normal_one in quantile() and
// vm::inverse_normal_block in quantile_block()): the two give the same bits. Boost.Math (with a policy that neither throws nor promotes double to long
// double) remains for what prepare(), cdf() and the beta table need. Everything that can be
// precomputed is done once in prepare().
#include "h2vtol/engine/uq/distributions.hpp"

#include <algorithm>
#include <array>
#include <bit>
#include <boost/math/distributions/beta.hpp>
#include <boost/math/distributions/normal.hpp>
#include <boost/math/policies/policy.hpp>

#include "math_policy.hpp"
#include <boost/math/special_functions/beta.hpp>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <exception>
#include <limits>
#include <sstream>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "h2vtol/models/error.hpp"
#include "h2vtol/numerics/inverse_normal.hpp"
#include "h2vtol/numerics/vmath.hpp"

namespace h2vtol {
namespace {

using detail::FastPolicy;  // math_policy.hpp: no throwing, no long double
using detail::StdNormal;

// Standard normal Phi in double (Phi^-1 is vm::inverse_normal).
inline double Phi(double z) { return boost::math::cdf(StdNormal(), z); }
// Standard normal density phi(z) = exp(-z^2/2) / sqrt(2 pi).
inline double phi(double z) {
  constexpr double kInvSqrt2Pi = 0.398942280401432677939946059934;
  return kInvSqrt2Pi * std::exp(-0.5 * z * z);
}

constexpr std::array<std::pair<std::string_view, DistributionKind>, 9> kNames{{
    {"fixed", DistributionKind::fixed},
    {"uniform", DistributionKind::uniform},
    {"normal", DistributionKind::normal},
    {"truncated_normal", DistributionKind::truncated_normal},
    {"lognormal", DistributionKind::lognormal},
    {"triangular", DistributionKind::triangular},
    {"beta", DistributionKind::beta},
    {"weibull", DistributionKind::weibull},
    {"choice", DistributionKind::choice},
}};

// ---------------------------------------------------------------------------------------------
// Validation messages: "<field>: <kind> <parameter> = <value>: must be ...".

std::string format_value(double value) {
  std::ostringstream out;
  out.precision(10);
  out << value;
  return out.str();
}

struct Checker {
  const std::string& field;
  const char* kind;

  [[noreturn]] void fail(const std::string& what) const {
    throw InputError(field + ": " + kind + " " + what);
  }
  void finite(const char* name, double value) const {
    if (!std::isfinite(value)) {
      fail(std::string(name) + " = " + format_value(value) + ": must be finite");
    }
  }
  void positive(const char* name, double value) const {
    finite(name, value);
    if (!(value > 0.0)) fail(std::string(name) + " = " + format_value(value) + ": must be > 0");
  }
  void within(const char* name, double value, double lo, double hi) const {
    finite(name, value);
    if (!(value >= lo && value <= hi)) {
      fail(std::string(name) + " = " + format_value(value) + ": must be in [" + format_value(lo) +
           ", " + format_value(hi) + "]");
    }
  }
  // min < max, both finite.
  void interval(const Distribution& d) const {
    finite("min", d.min);
    finite("max", d.max);
    if (!(d.min < d.max)) {
      fail("min = " + format_value(d.min) + ", max = " + format_value(d.max) +
           ": must be min < max");
    }
  }
};

// ---------------------------------------------------------------------------------------------
// Truncated normal. With alpha = (min - mean)/std and beta = (max - mean)/std, the quantile is
//   z = Phi^-1(Phi(alpha) + u (Phi(beta) - Phi(alpha))),   x = mean + std z.
// When both bounds lie above the mean (alpha > 0), Phi(alpha) and Phi(beta) are both close to 1
// and the difference loses digits (all of them beyond alpha ~ 8); there the mirrored form with
// the upper tail Q(z) = 1 - Phi(z) = Phi(-z) is used:
//   z = -Phi^-1(Q(alpha) - u (Q(alpha) - Q(beta))).
// prepare() stores cdf_min_, cdf_max_ = Phi(alpha), Phi(beta), or Q(alpha), Q(beta) when mirrored.

bool truncated_is_mirrored(const Distribution& d) { return d.min > d.mean; }

struct TruncatedBounds {
  double alpha, beta;  // standardised bounds
  double mass;         // Phi(beta) - Phi(alpha), computed without cancellation in the upper tail
};

TruncatedBounds truncated_bounds(const Distribution& d) {
  const double alpha = (d.min - d.mean) / d.std;
  const double beta = (d.max - d.mean) / d.std;
  const double mass = truncated_is_mirrored(d) ? Phi(-alpha) - Phi(-beta) : Phi(beta) - Phi(alpha);
  return {alpha, beta, mass};
}

// ---------------------------------------------------------------------------------------------
// Beta quantile table.
//
// Boost's beta quantile (ibeta_inv) costs microseconds, so prepare() tabulates the quantile x(u) of
// Beta(a, b) on [0, 1] and quantile() interpolates. Near u = 0 the quantile behaves like
// x ~ (a B(a,b) u)^(1/a), whose derivative is infinite at 0 for a > 1; in the variable
// s = u^(1/a) it is analytic: I_x(a, b) = x^a F(x) / (a B) with F = 2F1(a, 1-b; a+1; x) analytic
// and positive for x < 1, so s = x (F(x) / (a B))^(1/a). Likewise near u = 1 in t = (1-u)^(1/b).
// The table therefore has two halves, split at u_split = 1/2, the median; for U-shaped densities
// (a <= 1 and b <= 1) at u_split = I_{1/2}(a, b), the probability below x = 1/2, so that each half
// holds one pole of the density only (Beta(0.01, 0.02) jumps from x ~ 0 to x ~ 1 near u = 2/3,
// which the median split would leave in the middle of the upper half), bounded to
// [kBetaSplitMin, 1 - kBetaSplitMin] so that neither half is squeezed into a far tail:
//   lower, u in (0, u_split]: s = u^(1/c_a), grid s_j = j h_s, j = 0..n, h_s = u_split^(1/c_a) / n;
//   upper, u in (u_split, 1): t = (1-u)^(1/c_b), grid t_j = j h_t, h_t = (1-u_split)^(1/c_b) / n,
// where c_a = min(a, kBetaMaxExponent), c_b = min(b, kBetaMaxExponent) (see kBetaMaxExponent).
// The upper half is the lower half of y = 1 - x ~ Beta(b, a). Node values come from Boost
// (ibeta_inv, which also returns 1 - x accurately), node slopes from the density: with u = s^c
// and dx/du = 1/f(x), f(x) = x^(a-1) (1-x)^(b-1) / B(a, b),
//   dx/ds = c s^(c-1) / f(x) = c B s^(c-1) x^(1-a) (1-x)^(1-b),   -> (a B)^(1/a) as s -> 0 (c = a).
// Each interval is a cubic Hermite polynomial in its local coordinate w in [0, 1] with the exact
// end slopes, limited per interval by Fritsch-Carlson (alpha^2 + beta^2 <= 9) so that it is
// monotone, and the result is bounded by the interval's node values, so quantile() is monotone
// non-decreasing across intervals and halves. The interpolation error is O(h^4 max|x^(4)(s)|).
//
// ACCURACY, max |x_table - x_boost| on the [0, 1] support (multiply by max - min) over
// u in [1e-12, 1 - 1e-12], n = 512 intervals per half (4104 doubles, 32 KiB):
//   alpha, beta in [0.05, 1e4]: < 1e-9 (worst seen 6e-10, at shapes ~ 10-30; 1e-11 to 1e-13 for
//   shapes of order 1); shapes down to 0.01: < 1e-7 (worst 5e-8 at Beta(0.01, 1.1), where
//   x ~ u^100). Swept on a grid of shapes {0.01 .. 1e4}^2 and verified for a set of them by the
//   test DistributionBetaTable.MatchesBoostQuantile. Below u = 1e-12 (or above 1 - 1e-12) the
//   value stays monotone and inside [0, 1] but is not held to these bounds.
//
// Layout of table_ (all doubles):
//   [0] 1/c_a  [1] 1/c_b  [2] 1/h_s  [3] 1/h_t  [4] u_split  [5..7] unused
//   lower half from kBetaHeader: n intervals of {x0, d0, c2, c3}, then x_n   (x increasing in s)
//   upper half after it:         n intervals of {x0, d0, c2, c3}, then x_n   (x decreasing in t)
// where on an interval x(w) = x0 + w (d0 + w (c2 + w c3)), d0 and d1 are the end slopes times the
// grid step, c2 = 3 (x1 - x0) - 2 d0 - d1 and c3 = 2 (x0 - x1) + d0 + d1.

constexpr std::size_t kBetaIntervals = 512;  // per half; see ACCURACY above
constexpr std::size_t kBetaHeader = 8;
constexpr std::size_t kBetaHalf = 4 * kBetaIntervals + 1;
constexpr double kBetaSplitMin = 0.02;

// Grid exponent cap: the tail variable is s = u^(1/c) with c = min(shape, kBetaMaxExponent).
// c = shape makes x(s) analytic at s = 0; for large shapes the cap keeps the grid on the body of
// the distribution (with c = shape = 200, u = 1e-12 would sit at s = 0.87 and the nodes below it
// would all be spent on u < 1e-12); x(s) ~ s^(c/shape) then has a cusp at s = 0, but u = 1e-12
// lies at s = 10^(-12/c) = 0.1, some fifty intervals away from it. 12 gave the smallest worst
// error over shapes 0.01 to 1e4 among 8, 12 and 16.
constexpr double kBetaMaxExponent = 12.0;

// Fills one half at `out` from node values x[j] and slopes d[j] = (dx/ds)(s_j) h (the slope per
// grid step, i.e. per unit of the local coordinate w).
void fill_hermite_half(double* out, const std::vector<double>& x, const std::vector<double>& d) {
  for (std::size_t j = 0; j < kBetaIntervals; ++j) {
    const double x0 = x[j], x1 = x[j + 1];
    const double delta = x1 - x0;
    double d0 = d[j], d1 = d[j + 1];
    if (delta == 0.0 || !std::isfinite(d0) || !std::isfinite(d1)) {
      d0 = d1 = delta;  // linear: flat, or a slope that could not be evaluated
    } else {
      // Fritsch-Carlson: slopes must have the sign of delta and alpha^2 + beta^2 <= 9.
      double r0 = std::max(d0 / delta, 0.0), r1 = std::max(d1 / delta, 0.0);
      const double norm2 = r0 * r0 + r1 * r1;
      if (norm2 > 9.0) {
        const double tau = 3.0 / std::sqrt(norm2);
        r0 *= tau;
        r1 *= tau;
      }
      d0 = r0 * delta;
      d1 = r1 * delta;
    }
    out[4 * j + 0] = x0;
    out[4 * j + 1] = d0;
    out[4 * j + 2] = 3.0 * delta - 2.0 * d0 - d1;
    out[4 * j + 3] = -2.0 * delta + d0 + d1;
  }
  out[4 * kBetaIntervals] = x[kBetaIntervals];
}

// ln B(p, q); B itself underflows for large shapes (B(1000, 1000) ~ 1e-603).
double log_beta_function(double p, double q) {
  const double b = boost::math::beta(p, q);
  if (b > 1e-300 && std::isfinite(b)) return std::log(b);
  return std::lgamma(p) + std::lgamma(q) - std::lgamma(p + q);
}

// x = I^-1(p, q, w) and 1 - x. Boost 1.74's ibeta_inv throws on a few arguments (e.g. p = q = 5,
// w = 1/2: "no root to be found", whatever the policy); those fall back to bisection on the bit
// pattern of x in [0, 1], which orders like x for non-negative doubles: 64 steps reach the
// neighbouring double, with full relative precision near 0.
double beta_inverse(double p, double q, double w, double* complement) {
  try {
    return boost::math::ibeta_inv(p, q, w, complement);
  } catch (const std::exception&) {
  }
  std::uint64_t lo = std::bit_cast<std::uint64_t>(0.0), hi = std::bit_cast<std::uint64_t>(1.0);
  while (hi - lo > 1) {
    const std::uint64_t mid = lo + (hi - lo) / 2;
    if (boost::math::ibeta(p, q, std::bit_cast<double>(mid)) < w) {
      lo = mid;
    } else {
      hi = mid;
    }
  }
  const double x = std::bit_cast<double>(hi);
  *complement = 1.0 - x;
  return x;
}

struct HalfNodes {
  std::vector<double> value, complement, slope;  // v_j, 1 - v_j, h dv/ds at s_j
  double h = 0.0;
};

// Nodes of the lower part of Beta(p, q) up to probability w_end, where the value is v_end:
// s_j = j h, h = w_end^(1/c) / n, probability w_j = s_j^c (w_n = w_end), value
// v_j = I^-1(p, q, w_j), its complement, and the slope per grid step
// h dv/ds = h c B s^(c-1) v^(1-p) (1-v)^(1-q); at s = 0 it is h (p B)^(1/p) when c = p and
// infinite when c < p (NaN here: fill_hermite_half makes that first interval linear).
HalfNodes beta_half_nodes(double p, double q, double c, double w_end, double v_end) {
  HalfNodes nodes;
  const std::size_t n = kBetaIntervals;
  nodes.value.resize(n + 1);
  nodes.complement.resize(n + 1);
  nodes.slope.resize(n + 1);
  nodes.h = std::pow(w_end, 1.0 / c) / static_cast<double>(n);
  const double log_B = log_beta_function(p, q);
  const double log_cB = std::log(c) + log_B;
  nodes.value[0] = 0.0;
  nodes.complement[0] = 1.0;
  nodes.slope[0] = c == p ? std::exp((std::log(p) + log_B) / p) * nodes.h
                          : std::numeric_limits<double>::quiet_NaN();
  for (std::size_t j = 1; j <= n; ++j) {
    const double s = nodes.h * static_cast<double>(j);
    double v, comp;
    if (j == n) {
      v = v_end;
      comp = 1.0 - v_end;
    } else {
      v = beta_inverse(p, q, std::pow(s, c), &comp);
    }
    nodes.value[j] = v;
    nodes.complement[j] = comp;
    nodes.slope[j] = std::exp(log_cB + (c - 1.0) * std::log(s) + (1.0 - p) * std::log(v) +
                              (1.0 - q) * std::log(comp)) *
                     nodes.h;
  }
  return nodes;
}

void build_beta_table(Distribution& d, const Checker& check) {
  const double a = d.alpha, b = d.beta;
  const double c_lower = std::min(a, kBetaMaxExponent), c_upper = std::min(b, kBetaMaxExponent);
  HalfNodes lower, upper;
  double u_split = 0.5;
  try {
    // Split at the median, u = 1/2 (x = 1/2 exactly when a = b); for U-shaped densities
    // (a <= 1 and b <= 1) at x = 1/2, u = I_{1/2}(a, b), kept kBetaSplitMin away from 0 and 1.
    double x_split = 0.5;
    if (a <= 1.0 && b <= 1.0) {
      u_split = a == b ? 0.5 : boost::math::ibeta(a, b, 0.5);
      if (!(u_split >= kBetaSplitMin && u_split <= 1.0 - kBetaSplitMin)) {
        u_split = std::clamp(u_split, kBetaSplitMin, 1.0 - kBetaSplitMin);
        double complement = 0.0;
        x_split = beta_inverse(a, b, u_split, &complement);
      }
    } else if (a != b) {
      double complement = 0.0;
      x_split = beta_inverse(a, b, 0.5, &complement);
    }
    // Lower half: x(s) of Beta(a, b) with u = s^c_a. Upper half: y = 1 - x ~ Beta(b, a) with
    // 1 - u = t^c_b, so its nodes are the lower part of Beta(b, a), and x is their complement,
    // decreasing in t. Both halves end at the same x_split, so they join monotonically.
    lower = beta_half_nodes(a, b, c_lower, u_split, x_split);
    upper = beta_half_nodes(b, a, c_upper, 1.0 - u_split, 1.0 - x_split);
    upper.complement[kBetaIntervals] = x_split;
  } catch (const std::exception& e) {
    check.fail("alpha = " + format_value(a) + ", beta = " + format_value(b) +
               ": cannot tabulate the quantile (" + e.what() + ")");
  }
  bool finite = lower.h > 0.0 && upper.h > 0.0 && std::isfinite(1.0 / lower.h) &&
                std::isfinite(1.0 / upper.h);
  for (std::size_t j = 0; j <= kBetaIntervals; ++j) {
    finite = finite && std::isfinite(lower.value[j]) && std::isfinite(upper.complement[j]);
  }
  if (!finite) {
    check.fail("alpha = " + format_value(a) + ", beta = " + format_value(b) +
               ": too extreme to tabulate the quantile");
  }
  for (double& m : upper.slope) m = -m;  // dx/dt = -dy/dt

  d.table_.assign(kBetaHeader + 2 * kBetaHalf, 0.0);
  d.table_[0] = 1.0 / c_lower;
  d.table_[1] = 1.0 / c_upper;
  d.table_[2] = 1.0 / lower.h;
  d.table_[3] = 1.0 / upper.h;
  d.table_[4] = u_split;
  fill_hermite_half(d.table_.data() + kBetaHeader, lower.value, lower.slope);
  fill_hermite_half(d.table_.data() + kBetaHeader + kBetaHalf, upper.complement, upper.slope);
}

// The table at u: the lower half at r = u^(1/c_a) / h_s, or the upper half at r = (1-u)^(1/c_b) / h_t,
// r in [0, n]; on interval j = floor(r) the cubic at w = r - j, bounded by the interval's node
// values. Branch-light: the half is selected (its exponent, step and offset), not branched to.
struct BetaHeader {
  double inv_c_a, inv_c_b, inv_h_s, inv_h_t, u_split;  // table_[0..4]
};
H2VTOL_VM_INLINE double beta_quantile01(const BetaHeader& h, const double* t, double u) {
  const double n = static_cast<double>(kBetaIntervals);
  const bool lower = u <= h.u_split;
  const double one_minus_u = 1.0 - u;
  const double base = lower ? u : one_minus_u;
  const double exponent = lower ? h.inv_c_a : h.inv_c_b;
  const double inv_step = lower ? h.inv_h_s : h.inv_h_t;
  const double s = vm::pow(base, exponent);
  double r = s * inv_step;
  r = r > 0.0 ? r : 0.0;  // also a NaN (u outside (0, 1)), which must not reach the cast below
  r = r > n ? n : r;
  std::size_t j = static_cast<std::size_t>(r);
  j = j < kBetaIntervals ? j : kBetaIntervals - 1;
  const double w = r - static_cast<double>(j);
  const double* c = t + kBetaHeader + (lower ? 0 : kBetaHalf) + 4 * j;
  const double x = c[0] + w * (c[1] + w * (c[2] + w * c[3]));
  const double x1 = c[4];  // next node (or the closing x_n)
  // x increases with s on the lower half and decreases with t on the upper one.
  const double bound_lo = lower ? c[0] : x1, bound_hi = lower ? x1 : c[0];
  return std::min(std::max(x, bound_lo), bound_hi);
}

// Choice weights as given, or equal ones when none are (mean, variance and cdf also work on a
// distribution that prepare() has not seen, whose weights need not sum to 1).
double choice_weight(const Distribution& d, std::size_t i) {
  return d.weights.empty() ? 1.0 : d.weights[i];
}
double choice_weight_sum(const Distribution& d) {
  if (d.weights.empty()) return static_cast<double>(d.values.size());
  double sum = 0.0;
  for (double w : d.weights) sum += w;
  return sum;
}

}  // namespace

// -----------------------------------------------------------------------------------------------

bool distribution_kind_from_name(const std::string& name, DistributionKind* kind) {
  for (const auto& [text, k] : kNames) {
    if (text == name) {
      *kind = k;
      return true;
    }
  }
  return false;
}

const char* distribution_kind_name(DistributionKind kind) {
  for (const auto& [text, k] : kNames) {
    if (k == kind) return text.data();  // the literals are NUL-terminated
  }
  return "unknown";
}

namespace {

// The checks and precomputation of one kind (prepare() adds the finiteness of the extreme draws).
void check_and_precompute(Distribution& d, const Checker& check) {
  switch (d.kind) {
    case DistributionKind::fixed:
      check.finite("value", d.value);
      return;
    case DistributionKind::uniform:
      check.interval(d);
      return;
    case DistributionKind::normal:
      check.finite("mean", d.mean);
      check.positive("std", d.std);
      return;
    case DistributionKind::truncated_normal: {
      check.finite("mean", d.mean);
      check.positive("std", d.std);
      check.interval(d);
      const TruncatedBounds tb = truncated_bounds(d);
      if (!(tb.mass > 1e-12)) {
        check.fail("[min, max] = [" + format_value(d.min) + ", " + format_value(d.max) +
                   "] carries probability " + format_value(tb.mass) + " of normal(mean = " +
                   format_value(d.mean) + ", std = " + format_value(d.std) + "): must be > 1e-12");
      }
      if (truncated_is_mirrored(d)) {
        d.cdf_min_ = Phi(-tb.alpha);
        d.cdf_max_ = Phi(-tb.beta);
      } else {
        d.cdf_min_ = Phi(tb.alpha);
        d.cdf_max_ = Phi(tb.beta);
      }
      return;
    }
    case DistributionKind::lognormal:
      check.finite("mu", d.mu);
      check.positive("sigma", d.sigma);
      return;
    case DistributionKind::triangular:
      check.finite("mode", d.mode);
      check.interval(d);
      if (!(d.min <= d.mode && d.mode <= d.max)) {
        check.fail("mode = " + format_value(d.mode) + ": must be in [min, max] = [" +
                   format_value(d.min) + ", " + format_value(d.max) + "]");
      }
      return;
    case DistributionKind::beta:
      // Shapes within the range the quantile table is verified for (and its build is fast).
      check.within("alpha", d.alpha, kBetaShapeMin, kBetaShapeMax);
      check.within("beta", d.beta, kBetaShapeMin, kBetaShapeMax);
      check.interval(d);
      build_beta_table(d, check);
      return;
    case DistributionKind::weibull:
      check.positive("shape", d.shape);
      check.positive("scale", d.scale);
      check.finite("min", d.min);
      return;
    case DistributionKind::choice: {
      if (d.values.empty()) check.fail("values: must not be empty");
      for (std::size_t i = 0; i < d.values.size(); ++i) {
        check.finite(("values[" + std::to_string(i) + "]").c_str(), d.values[i]);
      }
      if (!d.weights.empty() && d.weights.size() != d.values.size()) {
        check.fail("weights has " + std::to_string(d.weights.size()) + " entries and values " +
                   std::to_string(d.values.size()) +
                   ": must be the same length (or weights empty for equal weights)");
      }
      if (d.weights.empty()) d.weights.assign(d.values.size(), 1.0);
      double sum = 0.0;
      for (std::size_t i = 0; i < d.weights.size(); ++i) {
        const std::string name = "weights[" + std::to_string(i) + "]";
        check.finite(name.c_str(), d.weights[i]);
        if (!(d.weights[i] >= 0.0)) {
          check.fail(name + " = " + format_value(d.weights[i]) + ": must be >= 0");
        }
        sum += d.weights[i];
      }
      if (!(sum > 0.0 && std::isfinite(sum))) {
        check.fail("weights sum = " + format_value(sum) + ": must be > 0 and finite");
      }
      for (double& w : d.weights) w /= sum;
      d.cumulative_.resize(d.weights.size());
      double running = 0.0;
      for (std::size_t i = 0; i < d.weights.size(); ++i) {
        running += d.weights[i];
        d.cumulative_[i] = running;
      }
      // The last step closes at exactly 1 so that every u < 1 finds a value; trailing zero
      // weights keep their (unreachable) step.
      for (std::size_t i = d.weights.size(); i-- > 0;) {
        if (d.weights[i] > 0.0) {
          for (std::size_t k = i; k < d.cumulative_.size(); ++k) d.cumulative_[k] = 1.0;
          break;
        }
      }
      return;
    }
  }
  throw InputError(check.field + ": unknown distribution kind");
}

}  // namespace

void prepare(Distribution& d, const std::string& field) {
  const Checker check{field, distribution_kind_name(d.kind)};
  check_and_precompute(d, check);
  // quantile() is monotone, so finite draws at both ends of (0, 1) mean finite draws everywhere.
  // Finite parameters can still overflow there: lognormal exp(mu + 8.2 sigma) at u = 1 - 2^-53,
  // Weibull lambda 36.7^(1/k), or a support width max - min beyond 1.8e308.
  for (const double u : {std::numeric_limits<double>::denorm_min(), std::nextafter(1.0, 0.0)}) {
    const double x = quantile(d, u);
    if (!std::isfinite(x)) {
      std::ostringstream where;
      where.precision(17);
      where << u;
      check.fail("draws " + format_value(x) + " at u = " + where.str() +
                 ": parameters too extreme, draws must be finite");
    }
  }
}

namespace {

// ---------------------------------------------------------------------------------------------
// Quantile kernels, one per kind: the parameters are copied out of the Distribution (so that the
// block loops read no memory that x[] might alias), and each kernel is straight-line code that
// quantile() calls once and quantile_block() calls in its loop (the same inline code in both,
// hence the same bits). The kernels of the continuous kinds but beta vectorise.

struct UniformKernel {
  double min, width;
  explicit UniformKernel(const Distribution& d) : min(d.min), width(d.max - d.min) {}
  H2VTOL_VM_INLINE double operator()(double u) const { return min + u * width; }
};

// The three normal kinds are x = finish(Phi^-1(p(u))). quantile() calls Phi^-1 as
// vm::inverse_normal_one (branches to the region of p), quantile_block() as
// vm::inverse_normal_block over chunks of p (see apply_normal_kernel); both give the bits of the
// branch-free vm::inverse_normal.
struct NormalKernel {
  double mean, std;
  explicit NormalKernel(const Distribution& d) : mean(d.mean), std(d.std) {}
  H2VTOL_VM_INLINE double p(double u) const { return u; }
  H2VTOL_VM_INLINE double finish(double z) const { return mean + std * z; }
  H2VTOL_VM_INLINE double operator()(double u) const { return finish(vm::inverse_normal_one(u)); }
};

// z = Phi^-1(Phi(alpha) + u (Phi(beta) - Phi(alpha))), or mirrored, z = -Phi^-1(Q(alpha) -
// u (Q(alpha) - Q(beta))) (see truncated_bounds above); prepare() stored the two ends.
struct TruncatedNormalKernel {
  double mean, std, min, max, cdf_min, delta;
  bool mirrored;
  explicit TruncatedNormalKernel(const Distribution& d)
      : mean(d.mean), std(d.std), min(d.min), max(d.max), cdf_min(d.cdf_min_),
        delta(truncated_is_mirrored(d) ? d.cdf_min_ - d.cdf_max_ : d.cdf_max_ - d.cdf_min_),
        mirrored(truncated_is_mirrored(d)) {}
  H2VTOL_VM_INLINE double p(double u) const {
    const double p_down = cdf_min - u * delta, p_up = cdf_min + u * delta;
    return mirrored ? p_down : p_up;
  }
  // z_p = Phi^-1(p(u)).
  H2VTOL_VM_INLINE double finish(double z_p) const {
    const double minus_z_p = -z_p;
    const double z = mirrored ? minus_z_p : z_p;
    // Rounding can put Phi^-1's argument at 0 or 1 (z = -inf or inf): bound to the support, as
    // fmin(fmax(x, min), max) would (the selects also map a NaN to min).
    const double x = mean + std * z;
    const double above_min = x > min ? x : min;
    return above_min < max ? above_min : max;
  }
  H2VTOL_VM_INLINE double operator()(double u) const {
    return finish(vm::inverse_normal_one(p(u)));
  }
};

struct LognormalKernel {
  double mu, sigma;
  explicit LognormalKernel(const Distribution& d) : mu(d.mu), sigma(d.sigma) {}
  H2VTOL_VM_INLINE double p(double u) const { return u; }
  H2VTOL_VM_INLINE double finish(double z) const { return vm::exp(mu + sigma * z); }
  H2VTOL_VM_INLINE double operator()(double u) const { return finish(vm::inverse_normal_one(u)); }
};

// With w = max - min: F(mode) = (mode - min)/w; below the mode F(x) = (x - min)^2 / (w (mode -
// min)), above it 1 - F(x) = (max - x)^2 / (w (max - mode)).
struct TriangularKernel {
  double min, max, width, below, above, f_mode;
  explicit TriangularKernel(const Distribution& d)
      : min(d.min), max(d.max), width(d.max - d.min), below(d.mode - d.min),
        above(d.max - d.mode), f_mode((d.mode - d.min) / (d.max - d.min)) {}
  // The root's argument is selected first, then one sqrt taken: the bits of taking both roots
  // and selecting one (select_bits, vmath.hpp: a plain select would get a sqrt per arm).
  H2VTOL_VM_INLINE double operator()(double u) const {
    const bool is_lower = u < f_mode;
    const double lower_arg = u * width * below;
    const double upper_arg = (1.0 - u) * width * above;
    const double root = std::sqrt(vm::detail::select_bits(is_lower, lower_arg, upper_arg));
    const double lower = min + root;
    const double upper = max - root;
    return is_lower ? lower : upper;
  }
};

// F(x) = 1 - exp(-((x - min)/lambda)^k): x = min + lambda (-ln(1 - u))^(1/k), with
// -ln(1 - u) = -log1p(-u), which keeps its digits at small u.
// quantile_block evaluates it in three loops (apply_weibull_kernel): y = -log1p(-u), log y in
// double-double, then y^(1/k) from it; the operations of vm::pow, so the same bits.
struct WeibullKernel {
  double min, scale, inv_shape;
  explicit WeibullKernel(const Distribution& d)
      : min(d.min), scale(d.scale), inv_shape(1.0 / d.shape) {}
  H2VTOL_VM_INLINE double y(double u) const { return -vm::log1p(-u); }
  H2VTOL_VM_INLINE double finish(double y_value, double log_hi, double log_lo) const {
    return min + scale * vm::detail::pow_from_log(y_value, inv_shape, log_hi, log_lo);
  }
  H2VTOL_VM_INLINE double operator()(double u) const {
    return min + scale * vm::pow(y(u), inv_shape);
  }
};

struct BetaKernel {
  double min, width;
  BetaHeader header;
  const double* table;
  explicit BetaKernel(const Distribution& d)
      : min(d.min), width(d.max - d.min),
        header{d.table_[0], d.table_[1], d.table_[2], d.table_[3], d.table_[4]},
        table(d.table_.data()) {}
  H2VTOL_VM_INLINE double operator()(double u) const {
    return min + width * beta_quantile01(header, table, u);
  }
};

// values[i] for the first i with u < cumulative_[i]. As the cumulative weights do not decrease,
// i is the count of c_k <= u; cumulative_.back() = 1 > u, so only the first n - 1 need counting.
// Branch-free: the u are random, so a branch would mispredict half the time.
double choice_quantile(const Distribution& d, double u) {
  const std::size_t n = d.cumulative_.size();
  const double* c = d.cumulative_.data();
  std::size_t i;
  if (n <= 16) {
    i = 0;
    for (std::size_t k = 0; k + 1 < n; ++k) i += c[k] <= u ? 1 : 0;
  } else {
    // Branch-free binary search for the same count: the answer stays in
    // [base - c, base - c + len].
    const double* base = c;
    std::size_t len = n;
    while (len > 1) {
      const std::size_t half = len / 2;
      base += half * static_cast<std::size_t>(base[half - 1] <= u);
      len -= half;
    }
    i = std::min(static_cast<std::size_t>(base - c) + (*base <= u ? 1 : 0), n - 1);
  }
  return d.values[i];
}

template <class Kernel>
void apply_kernel(const Kernel kernel, const double* u, double* x, std::size_t n) {
  for (std::size_t j = 0; j < n; ++j) x[j] = kernel(u[j]);
}

// A normal kind over a block, in chunks that stay in L1: p = kernel.p(u) for the chunk, then
// z = Phi^-1(p) (vm::inverse_normal_block), then x = kernel.finish(z); each a vectorised
// loop. x may be u: a chunk's u are read before its x are written.
template <class Kernel>
void apply_normal_kernel(const Kernel kernel, const double* u, double* x, std::size_t n) {
  constexpr std::size_t kChunk = vm::detail::kInverseNormalChunk;
  alignas(64) double p[kChunk];
  alignas(64) double z[kChunk];
  for (std::size_t start = 0; start < n; start += kChunk) {
    const std::size_t m = n - start < kChunk ? n - start : kChunk;
    for (std::size_t j = 0; j < m; ++j) p[j] = kernel.p(u[start + j]);
    vm::inverse_normal_block(p, z, m);
    for (std::size_t j = 0; j < m; ++j) x[start + j] = kernel.finish(z[j]);
  }
}

// Weibull over a block, in chunks, one loop per stage of WeibullKernel: one long dependency chain
// per lane (log1p, log, exp) is more than the out-of-order core overlaps across lanes, three
// shorter ones are not (bench_distributions: 8.5 -> 4.3 ns per value).
void apply_weibull_kernel(const WeibullKernel kernel, const double* u, double* x, std::size_t n) {
  constexpr std::size_t kChunk = 256;
  alignas(64) double y[kChunk];
  alignas(64) double log_hi[kChunk];
  alignas(64) double log_lo[kChunk];
  for (std::size_t start = 0; start < n; start += kChunk) {
    const std::size_t m = n - start < kChunk ? n - start : kChunk;
    for (std::size_t j = 0; j < m; ++j) y[j] = kernel.y(u[start + j]);
    for (std::size_t j = 0; j < m; ++j) vm::detail::log_dd(y[j], log_hi[j], log_lo[j]);
    for (std::size_t j = 0; j < m; ++j) x[start + j] = kernel.finish(y[j], log_hi[j], log_lo[j]);
  }
}

}  // namespace

double quantile(const Distribution& d, double u) {
  switch (d.kind) {
    case DistributionKind::fixed:
      return d.value;
    case DistributionKind::uniform:
      return UniformKernel(d)(u);
    case DistributionKind::normal:
      return NormalKernel(d)(u);
    case DistributionKind::truncated_normal:
      return TruncatedNormalKernel(d)(u);
    case DistributionKind::lognormal:
      return LognormalKernel(d)(u);
    case DistributionKind::triangular:
      return TriangularKernel(d)(u);
    case DistributionKind::beta:
      return BetaKernel(d)(u);
    case DistributionKind::weibull:
      return WeibullKernel(d)(u);
    case DistributionKind::choice:
      return choice_quantile(d, u);
  }
  return std::numeric_limits<double>::quiet_NaN();
}

void quantile_block(const Distribution& d, const double* u, double* x, std::size_t n) {
  switch (d.kind) {
    case DistributionKind::fixed:
      for (std::size_t j = 0; j < n; ++j) x[j] = d.value;
      return;
    case DistributionKind::uniform:
      return apply_kernel(UniformKernel(d), u, x, n);
    case DistributionKind::normal:
      return apply_normal_kernel(NormalKernel(d), u, x, n);
    case DistributionKind::truncated_normal:
      return apply_normal_kernel(TruncatedNormalKernel(d), u, x, n);
    case DistributionKind::lognormal:
      return apply_normal_kernel(LognormalKernel(d), u, x, n);
    case DistributionKind::triangular:
      return apply_kernel(TriangularKernel(d), u, x, n);
    case DistributionKind::beta:
      return apply_kernel(BetaKernel(d), u, x, n);
    case DistributionKind::weibull:
      return apply_weibull_kernel(WeibullKernel(d), u, x, n);
    case DistributionKind::choice:
      for (std::size_t j = 0; j < n; ++j) x[j] = choice_quantile(d, u[j]);
      return;
  }
  for (std::size_t j = 0; j < n; ++j) x[j] = std::numeric_limits<double>::quiet_NaN();
}

double mean(const Distribution& d) {
  switch (d.kind) {
    case DistributionKind::fixed:
      return d.value;
    case DistributionKind::uniform:
      return 0.5 * (d.min + d.max);
    case DistributionKind::normal:
      return d.mean;
    case DistributionKind::truncated_normal: {
      // E[X] = mean + std (phi(alpha) - phi(beta)) / Z,  Z = Phi(beta) - Phi(alpha).
      const TruncatedBounds tb = truncated_bounds(d);
      return d.mean + d.std * (phi(tb.alpha) - phi(tb.beta)) / tb.mass;
    }
    case DistributionKind::lognormal:
      return std::exp(d.mu + 0.5 * d.sigma * d.sigma);
    case DistributionKind::triangular:
      return (d.min + d.mode + d.max) / 3.0;
    case DistributionKind::beta:
      return d.min + (d.max - d.min) * d.alpha / (d.alpha + d.beta);
    case DistributionKind::weibull:
      // E[X] = min + lambda Gamma(1 + 1/k).
      return d.min + d.scale * std::tgamma(1.0 + 1.0 / d.shape);
    case DistributionKind::choice: {
      double sum = 0.0;
      for (std::size_t i = 0; i < d.values.size(); ++i) sum += choice_weight(d, i) * d.values[i];
      return sum / choice_weight_sum(d);
    }
  }
  return std::numeric_limits<double>::quiet_NaN();
}

double variance(const Distribution& d) {
  switch (d.kind) {
    case DistributionKind::fixed:
      return 0.0;
    case DistributionKind::uniform:
      return (d.max - d.min) * (d.max - d.min) / 12.0;
    case DistributionKind::normal:
      return d.std * d.std;
    case DistributionKind::truncated_normal: {
      // Var = std^2 [1 + (alpha phi(alpha) - beta phi(beta))/Z - ((phi(alpha) - phi(beta))/Z)^2].
      const TruncatedBounds tb = truncated_bounds(d);
      const double pa = phi(tb.alpha), pb = phi(tb.beta);
      const double shift = (pa - pb) / tb.mass;
      return d.std * d.std * (1.0 + (tb.alpha * pa - tb.beta * pb) / tb.mass - shift * shift);
    }
    case DistributionKind::lognormal:
      // Var = (exp(sigma^2) - 1) exp(2 mu + sigma^2).
      return std::expm1(d.sigma * d.sigma) * std::exp(2.0 * d.mu + d.sigma * d.sigma);
    case DistributionKind::triangular: {
      // Var = (a^2 + b^2 + c^2 - ab - ac - bc) / 18.
      const double a = d.min, b = d.max, c = d.mode;
      return (a * a + b * b + c * c - a * b - a * c - b * c) / 18.0;
    }
    case DistributionKind::beta: {
      // Var = (max - min)^2 a b / ((a + b)^2 (a + b + 1)).
      const double a = d.alpha, b = d.beta, w = d.max - d.min;
      return w * w * a * b / ((a + b) * (a + b) * (a + b + 1.0));
    }
    case DistributionKind::weibull: {
      // Var = lambda^2 [Gamma(1 + 2/k) - Gamma(1 + 1/k)^2].
      const double g1 = std::tgamma(1.0 + 1.0 / d.shape);
      const double g2 = std::tgamma(1.0 + 2.0 / d.shape);
      return d.scale * d.scale * (g2 - g1 * g1);
    }
    case DistributionKind::choice: {
      const double m = mean(d);
      double sum = 0.0;
      for (std::size_t i = 0; i < d.values.size(); ++i) {
        const double dev = d.values[i] - m;
        sum += choice_weight(d, i) * dev * dev;
      }
      return sum / choice_weight_sum(d);
    }
  }
  return std::numeric_limits<double>::quiet_NaN();
}

double cdf(const Distribution& d, double x) {
  switch (d.kind) {
    case DistributionKind::fixed:
      return x < d.value ? 0.0 : 1.0;
    case DistributionKind::uniform:
      return std::clamp((x - d.min) / (d.max - d.min), 0.0, 1.0);
    case DistributionKind::normal:
      return Phi((x - d.mean) / d.std);
    case DistributionKind::truncated_normal: {
      if (x <= d.min) return 0.0;
      if (x >= d.max) return 1.0;
      const TruncatedBounds tb = truncated_bounds(d);
      const double z = (x - d.mean) / d.std;
      // Mirrored (upper-tail) form as in quantile(): F = (Q(alpha) - Q(z)) / (Q(alpha) - Q(beta)).
      const double f = truncated_is_mirrored(d) ? (Phi(-tb.alpha) - Phi(-z)) / tb.mass
                                                : (Phi(z) - Phi(tb.alpha)) / tb.mass;
      return std::clamp(f, 0.0, 1.0);
    }
    case DistributionKind::lognormal:
      return x <= 0.0 ? 0.0 : Phi((std::log(x) - d.mu) / d.sigma);
    case DistributionKind::triangular: {
      if (x <= d.min) return 0.0;
      if (x >= d.max) return 1.0;
      const double width = d.max - d.min;
      if (x <= d.mode) return (x - d.min) * (x - d.min) / (width * (d.mode - d.min));
      return 1.0 - (d.max - x) * (d.max - x) / (width * (d.max - d.mode));
    }
    case DistributionKind::beta: {
      if (x <= d.min) return 0.0;
      if (x >= d.max) return 1.0;
      return boost::math::ibeta(d.alpha, d.beta, (x - d.min) / (d.max - d.min));
    }
    case DistributionKind::weibull:
      // F = 1 - exp(-((x - min)/lambda)^k).
      return x <= d.min ? 0.0 : -std::expm1(-std::pow((x - d.min) / d.scale, d.shape));
    case DistributionKind::choice: {
      double below = 0.0;
      for (std::size_t i = 0; i < d.values.size(); ++i) {
        if (d.values[i] <= x) below += choice_weight(d, i);
      }
      return std::min(below / choice_weight_sum(d), 1.0);
    }
  }
  return std::numeric_limits<double>::quiet_NaN();
}

FieldRange support(const Distribution& d) {
  constexpr double inf = std::numeric_limits<double>::infinity();
  switch (d.kind) {
    case DistributionKind::fixed: return {d.value, false, d.value, false};
    case DistributionKind::normal: return {-inf, true, inf, true};
    case DistributionKind::lognormal: return {0.0, true, inf, true};
    case DistributionKind::weibull: return {d.min, false, inf, true};
    case DistributionKind::uniform:
    case DistributionKind::truncated_normal:
    case DistributionKind::triangular:
    case DistributionKind::beta: return {d.min, false, d.max, false};
    case DistributionKind::choice: {
      if (d.values.empty()) return {-inf, true, inf, true};
      const auto [lo, hi] = std::minmax_element(d.values.begin(), d.values.end());
      return {*lo, false, *hi, false};
    }
  }
  return {-inf, true, inf, true};
}

}  // namespace h2vtol
