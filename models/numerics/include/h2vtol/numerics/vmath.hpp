#pragma once
// Vectorisable elementary functions: log, log1p, exp and pow in double, written so that GCC
// auto-vectorises a loop that calls them over arrays (the batch inverse CDFs of
// engine/uq/src/distributions.cpp call them over columns of 1024-4096 uniforms).
//
// How they vectorise: every function is straight-line code -- no branches (selects `c ? a : b`
// between values computed beforehand, which GCC if-converts to blends), no tables (no gathers), no calls (always inlined), and the
// bit manipulation goes through std::bit_cast between double and std::uint64_t with only adds,
// ands and logical shifts of 64-bit integers (SSE2 has them; no int64 <-> double conversion,
// which x86 has only from AVX-512DQ on: exponents are turned into doubles with the 0x1.8p52
// "magic number" trick instead). The results are the same bits whether a call is vectorised or
// not: IEEE-754 add, multiply, divide and sqrt are correctly rounded in every lane, the build has
// -ffp-contract=off (no fused multiply-adds) and no -ffast-math (no reassociation).
//
// VECTORISATION CHECK (GCC 12.2, -O3 -march=native on the AVX-512 build machine,
// -ffp-contract=off -fno-math-errno): with -fopt-info-vec-optimized, each of the loops
//   for (i = 0; i < n; ++i) y[i] = vm::log(x[i]);        (and log1p, exp, pow(x[i], k), and
//   for (i = 0; i < n; ++i) y[i] = vm::inverse_normal(p[i]);  of inverse_normal.hpp)
// is reported as "loop vectorized using 64 byte vectors" (8 doubles per iteration) with an epilogue
// "loop vectorized using 32 byte vectors" and "loop versioned for vectorization because of
// possible aliasing" (x and y may overlap). Command, on a file holding those loops:
//   g++ -std=c++20 -O3 -march=native -ffp-contract=off -fno-math-errno
//       -Imodels/numerics/include -c loops.cpp -fopt-info-vec-optimized
// The same report for engine/uq/src/distributions.cpp (compiled without -flto, under which the
// vectorisation happens at link time) lists quantile_block's loop as vectorised for six kinds
// (uniform, normal, truncated_normal, lognormal, triangular, weibull); beta's loop, with its
// table reads, is reported "not vectorized: control flow in loop" (it was vectorised, with
// gathers, before vm::pow replaced std::pow in it: left for a follow-up).
// LIMITATION: without AVX-512 (-march=x86-64-v3, or H2VTOL_NATIVE=OFF) GCC 12 reports "not
// vectorized: control flow in loop": its code sinking moves a value used in one arm of a select
// into that arm, and under -ftrapping-math (the default) it if-converts a conditional FP
// operation only with AVX-512's masked instructions. The results are the same bits either way.
// A remedy, measured on a small loop: a select written with integer masks,
// bit_cast((bits(a) & m) | (bits(b) & ~m)) with m = 0 - uint64(c), vectorises for AVX2 too.
//
// ALGORITHMS AND ACCURACY (max error in ulps of the double result, measured by the test
// VMath.AccuracyAgainstLongDouble over dense and random sweeps against the x87 long double
// functions, which carry 11 more bits, and against std::):
//   log    fdlibm/musl e_log.c (Sun Microsystems 1993): x = 2^k m, m in [sqrt(2)/2, sqrt(2)),
//          f = m - 1, s = f/(2 + f), log(1 + f) = f - f^2/2 + s (f^2/2 + R(s^2)) with fdlibm's
//          degree-7 minimax R (Lg1..Lg7). Measured < 0.9 ulp (fdlibm states < 1 ulp).
//   log1p  musl log1p.c (from fdlibm s_log1p.c): the same kernel on u = 1 + x with the rounding
//          error of 1 + x carried as c = (x - (u - 1))/u; for |1 + x - 1| small (k = 0) f = x, so
//          log1p(x) = x to the last bit for tiny x. Measured < 0.9 ulp.
//   exp    fdlibm e_exp.c: x = k ln2 + r, |r| <= ln2/2 (Cody-Waite, ln2 in two parts),
//          exp(r) = 1 + 2r/(2 - c), c = r - r^2 (P1 + ... + P5 r^8) (Remez, |error| < 2^-59),
//          times 2^k as two factors 2^(k/2) 2^(k - k/2), so that gradual underflow rounds once.
//          Measured < 0.9 ulp.
//   pow    exp(y log x) with log x in double-double (s = f/(2 + f) to 106 bits, 2 atanh(s) =
//          2s + 2s^3/3 + s^5 T(s^2), T the Taylor series to s^20) and y log x as a double-double
//          product (Dekker 1971), whose low part enters exp's reduction. The error of
//          exp(y log x) is then |y log x| 2^-66 + exp's own: measured < 1 ulp for |y log x| < 709.
//
// DOMAIN. log: x > 0 including subnormals; log(0) = -inf, log(+inf) = +inf, NaN and x < 0 give
// NaN. log1p: x > -1 (log1p(-1) = -inf, x < -1 NaN, +inf -> +inf). exp: all doubles; exp(x) = +inf
// for x > 709.78, gradual underflow down to 0 below -745.13, NaN -> NaN. pow(x, y): x > 0 finite
// (subnormals included) and y finite, the result over/underflowing to inf / 0 like std::pow;
// pow(0, y) = 0 for y > 0 and +inf for y < 0; other x (negative, inf, NaN) are outside the domain
// and give NaN or an unspecified value.
#include <bit>
#include <cstdint>
#include <limits>

#if defined(__GNUC__)
#define H2VTOL_VM_INLINE [[gnu::always_inline]] inline
#else
#define H2VTOL_VM_INLINE inline
#endif

namespace h2vtol::vm {

namespace detail {

inline constexpr double kInf = std::numeric_limits<double>::infinity();
inline constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// ln 2 in two parts (fdlibm): kLn2Hi has 32 significant bits, so k kLn2Hi is exact for |k| < 2^20.
inline constexpr double kLn2Hi = 6.93147180369123816490e-01;  // 0x3fe62e42fee00000
inline constexpr double kLn2Lo = 1.90821492927058770002e-10;  // 0x3dea39ef35793c76
inline constexpr double kInvLn2 = 1.44269504088896338700e+00;

// 0x1.8p52: adding it to |t| < 2^51 rounds t to an integer held in the low mantissa bits.
inline constexpr double kShifter = 0x1.8p52;
inline constexpr std::uint64_t kShifterBits = 0x4338000000000000ULL;

// Bits of sqrt(1/2) = 0x1.6a09e667f3bcdp-1: the reduction of log puts m in [sqrt(2)/2, sqrt(2)).
inline constexpr std::uint64_t kSqrtHalfBits = 0x3fe6a09e667f3bcdULL;
inline constexpr std::uint64_t kOneBits = 0x3ff0000000000000ULL;
inline constexpr std::uint64_t kMantissaMask = 0x000fffffffffffffULL;

H2VTOL_VM_INLINE double as_double(std::uint64_t b) { return std::bit_cast<double>(b); }
H2VTOL_VM_INLINE std::uint64_t as_bits(double x) { return std::bit_cast<std::uint64_t>(x); }

// c ? a : b through integer masks, the same value. GCC 12 duplicates an operation applied to a
// plain select's result into the select's arms (f(c ? a : b) becomes c ? f(a) : f(b)), which a
// vectorised loop then evaluates both of under masks: sqrt(c ? a : b) costs two square roots, and
// log(c ? a : b) two logarithms. Selecting the bits as integers keeps one.
H2VTOL_VM_INLINE double select_bits(bool c, double a, double b) {
  const std::uint64_t mask = std::uint64_t{0} - static_cast<std::uint64_t>(c);
  return as_double((as_bits(a) & mask) | (as_bits(b) & ~mask));
}

// x = 2^k m, m in [sqrt(2)/2, sqrt(2)), for a positive normal finite x: returns m, sets k (as a
// double). Adding 1 - sqrt(1/2) (in bits) carries into the exponent exactly when m >= sqrt(2).
struct Reduced {
  double m, k;
};
H2VTOL_VM_INLINE Reduced reduce_sqrt2(double x) {
  const std::uint64_t t = as_bits(x) + (kOneBits - kSqrtHalfBits);
  const std::uint64_t biased = t >> 52;  // biased exponent of the reduced form, 1..2047
  const double m = as_double((t & kMantissaMask) + kSqrtHalfBits);
  // k = biased - 1023 as a double: the integer added to 0x1.8p52's bits, minus 0x1.8p52 + 1023.
  const double k = as_double(kShifterBits + biased) - (kShifter + 1023.0);
  return {m, k};
}

// fdlibm's log kernel: log(1 + f) - f + f^2/2 as s (f^2/2 + R), s = f/(2 + f); |f| <= 0.415.
// Lg1..Lg7: fdlibm e_log.c, |Lg1 s^2 + ... + Lg7 s^14 - R(z)| <= 2^-58.45.
H2VTOL_VM_INLINE double log1p_kernel(double f, double hfsq) {
  constexpr double Lg1 = 6.666666666666735130e-01, Lg2 = 3.999999999940941908e-01,
                   Lg3 = 2.857142874366239149e-01, Lg4 = 2.222219843214978396e-01,
                   Lg5 = 1.818357216161805012e-01, Lg6 = 1.531383769920937332e-01,
                   Lg7 = 1.479819860511658591e-01;
  const double s = f / (2.0 + f);
  const double z = s * s;
  const double w = z * z;
  const double t1 = w * (Lg2 + w * (Lg4 + w * Lg6));
  const double t2 = z * (Lg1 + w * (Lg3 + w * (Lg5 + w * Lg7)));
  return s * (hfsq + (t1 + t2));
}

// Error-free transformations (Dekker 1971, Knuth TAOCP 4.2.2), exact without FMA under
// -ffp-contract=off; split() needs |a| < 2^996.
H2VTOL_VM_INLINE void two_sum(double a, double b, double& s, double& e) {
  s = a + b;
  const double bb = s - a;
  e = (a - (s - bb)) + (b - bb);
}
H2VTOL_VM_INLINE void split(double a, double& hi, double& lo) {
  const double t = 134217729.0 * a;  // 2^27 + 1
  hi = t - (t - a);
  lo = a - hi;
}
H2VTOL_VM_INLINE void two_prod(double a, double b, double& p, double& e) {
  p = a * b;
  double ah, al, bh, bl;
  split(a, ah, al);
  split(b, bh, bl);
  e = ((ah * bh - p) + ah * bl + al * bh) + al * bl;
}

// exp(hi + lo) for |lo| <= ulp(hi) (fdlibm e_exp.c with the tail lo folded into the reduction).
H2VTOL_VM_INLINE double exp_dd(double hi, double lo) {
  // P1..P5: fdlibm e_exp.c, the Remez polynomial of r (e^r + 1)/(e^r - 1) - 2 on |r| <= ln2/2.
  constexpr double P1 = 1.66666666666666019037e-01, P2 = -2.77777777770155933842e-03,
                   P3 = 6.61375632143793436117e-05, P4 = -1.65339022054652515390e-06,
                   P5 = 4.13813679705723846039e-08;
  // Bound the argument so that k stays in [-1077, 1025] (a NaN passes through the comparisons).
  const bool above = hi > 710.0, below = hi < -746.0;
  double xc = above ? 710.0 : hi;
  xc = below ? -746.0 : xc;
  const double kd_shifted = xc * kInvLn2 + kShifter;  // round(x / ln2) in the low bits
  const double kd = kd_shifted - kShifter;
  const double r_hi = xc - kd * kLn2Hi;  // exact (Sterbenz; k ln2_hi is exact)
  const double r_lo = kd * kLn2Lo - lo;
  const double r = r_hi - r_lo;
  const double t = r * r;
  const double c = r - t * (P1 + t * (P2 + t * (P3 + t * (P4 + t * P5))));
  const double y = 1.0 - ((r_lo - (r * c) / (2.0 - c)) - r_hi);
  // 2^k as 2^k1 2^k2, k1 = floor(k/2), k2 = k - k1, each a normal double: with the offset
  // a = k + 2048 > 0, k1 + 1023 = (a >> 1) - 1 and k2 + 1023 = a - (a >> 1) - 1.
  const std::uint64_t a = as_bits(kd_shifted) - kShifterBits + 2048;
  const std::uint64_t half = a >> 1;
  const double s1 = as_double((half - 1) << 52);
  const double s2 = as_double((a - half - 1) << 52);
  double result = (y * s1) * s2;
  const bool overflow = hi > 709.782712893384;      // ln(DBL_MAX) = 709.78271289338397
  const bool underflow = hi < -745.1332191019412;   // below ln(denorm_min / 2)
  result = overflow ? kInf : result;
  result = underflow ? 0.0 : result;
  return result;
}

}  // namespace detail

// Natural logarithm (fdlibm e_log.c). Domain and accuracy: see the top of this file.
H2VTOL_VM_INLINE double log(double x) {
  using namespace detail;
  const bool subnormal = x < 0x1p-1022;
  const double scaled = x * 0x1p54;
  const double xs = subnormal ? scaled : x;  // subnormals scaled into the normal range
  const Reduced red = reduce_sqrt2(xs);
  const double k = red.k - (subnormal ? 54.0 : 0.0);
  const double f = red.m - 1.0;  // exact (Sterbenz)
  const double hfsq = 0.5 * f * f;
  double result = log1p_kernel(f, hfsq) + k * kLn2Lo - hfsq + f + k * kLn2Hi;
  const bool infinite = x == kInf, positive = x > 0.0, zero = x == 0.0;
  const double not_positive = zero ? -kInf : kNaN;
  result = infinite ? kInf : result;
  result = positive ? result : not_positive;
  return result;
}

// log(1 + x), accurate for tiny x (musl log1p.c). Domain and accuracy: see the top of this file.
H2VTOL_VM_INLINE double log1p(double x) {
  using namespace detail;
  const double u = 1.0 + x;
  const Reduced red = reduce_sqrt2(u);
  const double k = red.k;
  // The rounding error of u = 1 + x, relative to u: log(1 + x) = log(u) + c to first order.
  // musl: c = 1 - (u - x) for k >= 2 (u - x exact), x - (u - 1) otherwise (u - 1 exact); none
  // from k >= 54 on (x beyond 2^53: 1 is lost entirely and c/u is below an ulp of the result).
  const double c_large = 1.0 - (u - x), c_small = x - (u - 1.0);
  double c = k >= 2.0 ? c_large : c_small;
  const double c_over_u = c / u;
  c = k < 54.0 ? c_over_u : 0.0;
  // k = 0 (1 + x in [sqrt(2)/2, sqrt(2))): f = x itself, no correction.
  const bool central = k == 0.0;
  const double f_reduced = red.m - 1.0;
  const double f = central ? x : f_reduced;
  c = central ? 0.0 : c;
  const double hfsq = 0.5 * f * f;
  double result = log1p_kernel(f, hfsq) + (k * kLn2Lo + c) - hfsq + f + k * kLn2Hi;
  const bool infinite = x == kInf, inside = x > -1.0, minus_one = x == -1.0;
  const double outside = minus_one ? -kInf : kNaN;
  result = infinite ? kInf : result;
  result = inside ? result : outside;
  return result;
}

// e^x (fdlibm e_exp.c). Domain and accuracy: see the top of this file.
H2VTOL_VM_INLINE double exp(double x) { return detail::exp_dd(x, 0.0); }

namespace detail {

// log x = hi + lo to about 2^-66 absolute (plus 2^-66 |log x| relative), x > 0 finite.
H2VTOL_VM_INLINE void log_dd(double x, double& hi, double& lo) {
  const bool subnormal = x < 0x1p-1022;
  const double scaled = x * 0x1p54;
  const double xs = subnormal ? scaled : x;
  const Reduced red = reduce_sqrt2(xs);
  const double k = red.k - (subnormal ? 54.0 : 0.0);
  const double f = red.m - 1.0;  // exact, |f| <= 0.415
  // s = f / (2 + f) in double-double: a = 2 + f = a_hi + a_lo exactly (Fast2Sum, |f| < 2), then
  // s_lo = (f - s_hi a_hi - s_hi a_lo) / a_hi with s_hi a_hi exact by two_prod; |s| <= 0.1716.
  const double a_hi = 2.0 + f;
  const double a_lo = f - (a_hi - 2.0);
  const double s_hi = f / a_hi;
  double p, p_err;
  two_prod(s_hi, a_hi, p, p_err);
  const double s_lo = (((f - p) - p_err) - s_hi * a_lo) / a_hi;  // f - p is exact (Sterbenz)
  // log(1 + f) = 2 atanh(s) = 2s + (2/3) s^3 + s^5 T(s^2), T = sum_{n>=2} 2 s^(2n-4)/(2n+1).
  // s^3 in double-double: s_hi^3 + 3 s_hi^2 s_lo (the s_lo^2 terms are below 2^-110).
  double sq, sq_err, cube, cube_err;
  two_prod(s_hi, s_hi, sq, sq_err);
  two_prod(sq, s_hi, cube, cube_err);
  cube_err += sq_err * s_hi + 3.0 * sq * s_lo;
  // 2/3 = c3_hi + c3_lo.
  constexpr double c3_hi = 0x1.5555555555555p-1, c3_lo = 0x1.5555555555555p-55;
  double t3, t3_err;
  two_prod(c3_hi, cube, t3, t3_err);
  t3_err += c3_hi * cube_err + c3_lo * cube;
  // T(z), z = s^2 <= 0.02944: Taylor terms 2/(2n+1) for n = 2..12; the first omitted term of
  // 2 atanh(s), (2/27) s^27 <= 3e-22, is below 2^-70 of |2s|. |s^5 T| <= 6e-5, so its rounding
  // errors are below 2^-66 absolute.
  const double z = sq;
  const double T = 2.0 / 5 + z * (2.0 / 7 + z * (2.0 / 9 + z * (2.0 / 11 + z * (2.0 / 13 +
                   z * (2.0 / 15 + z * (2.0 / 17 + z * (2.0 / 19 + z * (2.0 / 21 +
                   z * (2.0 / 23 + z * (2.0 / 25))))))))));
  const double tail = s_hi * z * z * T;
  // Sum: k ln2_hi (exact) + 2 s_hi (exact) + t3, then every low part.
  double h1, e1, h2, e2;
  two_sum(k * kLn2Hi, 2.0 * s_hi, h1, e1);
  two_sum(h1, t3, h2, e2);
  const double low = e1 + e2 + (k * kLn2Lo + 2.0 * s_lo + t3_err + tail);
  hi = h2 + low;  // Fast2Sum: |h2| >= |low|
  lo = low - (hi - h2);
}

}  // namespace detail

namespace detail {

// pow(x, y) given log x = l_hi + l_lo from log_dd(x): its second half, so that a block can
// evaluate the two halves as two loops (see pow_block).
H2VTOL_VM_INLINE double pow_from_log(double x, double y, double l_hi, double l_lo) {
  double p_hi, p_lo;
  two_prod(y, l_hi, p_hi, p_lo);
  p_lo += y * l_lo;
  // Past |y log x| = 1e4 the result is 0 or inf whatever the tail (which may be a NaN from an
  // overflowing split of a huge y): drop it.
  const bool moderate = (p_hi < 1e4) & (p_hi > -1e4);
  p_lo = moderate ? p_lo : 0.0;
  double result = exp_dd(p_hi, p_lo);
  const bool zero = x == 0.0, y_positive = y > 0.0;
  const double at_zero = y_positive ? 0.0 : kInf;
  result = zero ? at_zero : result;
  return result;
}

}  // namespace detail

// x^y for x > 0 (exp of y log x in double-double). Domain and accuracy: see the top of this file.
H2VTOL_VM_INLINE double pow(double x, double y) {
  using namespace detail;
  double l_hi, l_lo;
  log_dd(x, l_hi, l_lo);
  return pow_from_log(x, y, l_hi, l_lo);
}

}  // namespace h2vtol::vm
