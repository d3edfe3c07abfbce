#pragma once
// Inverse of the standard normal CDF, Phi^-1(p), branch-free so that a loop over p vectorises.
//
// Algorithm: Wichura, "Algorithm AS 241: The percentage points of the normal distribution",
// Applied Statistics 37 (1988) 477-484, function PPND16 (about 1e-16 relative accuracy):
//   q = p - 1/2;
//   |q| <= 0.425:  r = 0.180625 - q^2,              z = q A(r) / B(r);
//   otherwise:     r = sqrt(-log(min(p, 1 - p))),
//                  r <= 5:  z = C(r - 1.6) / D(r - 1.6),
//                  r > 5:   z = E(r - 5) / F(r - 5),   z = -z for q < 0,
// A..F degree-7 polynomials with the coefficients printed in the paper. PPND16 branches between
// the three rationals; here all three are evaluated and the numerator and denominator selected
// before the one division, so there is no branch and each lane divides once. 1 - p is exact for
// p >= 1/2 (Sterbenz), so the upper tail keeps its digits down to 1 - p = 2^-53.
//
// Domain: p in (0, 1), subnormal p included (p = 4.9e-324 gives -38.47); p <= 0 gives -inf,
// p >= 1 +inf, NaN NaN. Accuracy against Boost.Math's quantile(normal) (the test
// InverseNormal.MatchesBoost, tests/engine/test_inverse_cdf.cpp): see the measured maximum
// relative error stated there.
#include <array>
#include <bit>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>

#include "h2vtol/numerics/vmath.hpp"

namespace h2vtol::vm {

namespace detail {

// AS 241 coefficients (PPND16), a0..a7, b1..b7 etc.: Wichura (1988), p. 481.
inline constexpr double a0 = 3.3871328727963666080e0, a1 = 1.3314166789178437745e+2,
                        a2 = 1.9715909503065514427e+3, a3 = 1.3731693765509461125e+4,
                        a4 = 4.5921953931549871457e+4, a5 = 6.7265770927008700853e+4,
                        a6 = 3.3430575583588128105e+4, a7 = 2.5090809287301226727e+3;
inline constexpr double b1 = 4.2313330701600911252e+1, b2 = 6.8718700749205790830e+2,
                        b3 = 5.3941960214247511077e+3, b4 = 2.1213794301586595867e+4,
                        b5 = 3.9307895800092710610e+4, b6 = 2.8729085735721942674e+4,
                        b7 = 5.2264952788528545610e+3;
inline constexpr double c0 = 1.42343711074968357734e0, c1 = 4.63033784615654529590e0,
                        c2 = 5.76949722146069140550e0, c3 = 3.64784832476320460504e0,
                        c4 = 1.27045825245236838258e0, c5 = 2.41780725177450611770e-1,
                        c6 = 2.27238449892691845833e-2, c7 = 7.74545014278341407640e-4;
inline constexpr double d1 = 2.05319162663775882187e0, d2 = 1.67638483018380384940e0,
                        d3 = 6.89767334985100004550e-1, d4 = 1.48103976427480074590e-1,
                        d5 = 1.51986665636164571966e-2, d6 = 5.47593808499534494600e-4,
                        d7 = 1.05075007164441684324e-9;
inline constexpr double e0 = 6.65790464350110377720e0, e1 = 5.46378491116411436990e0,
                        e2 = 1.78482653991729133580e0, e3 = 2.96560571828504891230e-1,
                        e4 = 2.65321895265761230930e-2, e5 = 1.24266094738807843860e-3,
                        e6 = 2.71155556874348757815e-5, e7 = 2.01033439929228813265e-7;
inline constexpr double f1 = 5.99832206555887937690e-1, f2 = 1.36929880922735805310e-1,
                        f3 = 1.48753612908506148525e-2, f4 = 7.86869131145613259100e-4,
                        f5 = 1.84631831751005468180e-5, f6 = 1.42151175831644588870e-7,
                        f7 = 2.04426310338993978564e-15;

// The three rationals' numerators and denominators, Horner in the order PPND16 writes them.
struct Ratio {
  double num, den;
};
H2VTOL_VM_INLINE constexpr Ratio as241_central(double q) {
  const double r = 0.180625 - q * q;
  return {q * (((((((a7 * r + a6) * r + a5) * r + a4) * r + a3) * r + a2) * r + a1) * r + a0),
          ((((((b7 * r + b6) * r + b5) * r + b4) * r + b3) * r + b2) * r + b1) * r + 1.0};
}
H2VTOL_VM_INLINE constexpr Ratio as241_intermediate(double r) {
  const double t = r - 1.6;
  return {((((((c7 * t + c6) * t + c5) * t + c4) * t + c3) * t + c2) * t + c1) * t + c0,
          ((((((d7 * t + d6) * t + d5) * t + d4) * t + d3) * t + d2) * t + d1) * t + 1.0};
}
H2VTOL_VM_INLINE constexpr Ratio as241_far(double r) {
  const double t = r - 5.0;
  return {((((((e7 * t + e6) * t + e5) * t + e4) * t + e3) * t + e2) * t + e1) * t + e0,
          ((((((f7 * t + f6) * t + f5) * t + f4) * t + f3) * t + f2) * t + f1) * t + 1.0};
}

// The seams' values: |z| of the central rational at |q| = 0.425 (1.43953...) and of the
// intermediate one at r = 5 (the same IEEE operations as at run time, folded by the compiler).
// The rationals disagree at their seams by an ulp or two, which would make z step back there
// (PPND16 at p = 0.075 - 2^-56 gives -1.4395314709384555, at p = 0.075 -1.4395314709384557), so
// a tail value is raised to at least the seam value of the region it adjoins: z stays monotone,
// and moves by at most those ulps.
inline constexpr double kCentralSeam = -(as241_central(-0.425).num / as241_central(-0.425).den);
inline constexpr double kFarSeam = as241_intermediate(5.0).num / as241_intermediate(5.0).den;

}  // namespace detail

H2VTOL_VM_INLINE double inverse_normal(double p) {
  using namespace detail;
  const double q = p - 0.5;
  const Ratio central = as241_central(q);
  // Tails: r = sqrt(-log(min(p, 1 - p))); in the central region min(p, 1 - p) >= 0.075, so the
  // unused tail value stays finite there (p <= 0 is replaced by 1/2 for the same reason).
  const double one_minus_p = 1.0 - p;
  const double tail_p = select_bits(q < 0.0, p, one_minus_p);
  const double r = std::sqrt(-vm::log(select_bits(tail_p > 0.0, tail_p, 0.5)));
  const Ratio intermediate = as241_intermediate(r);
  const Ratio far = as241_far(r);
  const bool is_central = (q <= 0.425) & (q >= -0.425);
  const bool is_far = r > 5.0;
  // One division: numerator and denominator selected first.
  const double num_tail = is_far ? far.num : intermediate.num;
  const double den_tail = is_far ? far.den : intermediate.den;
  const double num = is_central ? central.num : num_tail;
  const double den = is_central ? central.den : den_tail;
  const double ratio = num / den;
  // Tail magnitude, at least its seam value (see kCentralSeam), signed as q.
  const double seam = is_far ? kFarSeam : kCentralSeam;
  const double magnitude = ratio > seam ? ratio : seam;
  const double minus_magnitude = -magnitude;
  const double tail = q < 0.0 ? minus_magnitude : magnitude;
  double z = is_central ? ratio : tail;
  const bool positive = p > 0.0, below_one = p < 1.0, not_nan = p == p;
  z = positive ? z : -kInf;
  z = below_one ? z : kInf;
  z = not_nan ? z : kNaN;
  return z;
}


// THREE FORMS, THE SAME BITS. inverse_normal() above is the branch-free form for vector lanes.
// inverse_normal_one() is the form for one value: it branches to the one region p lies in and
// evaluates only that region's rational (and the log and sqrt only in the tails), with the same
// IEEE operations in the same order as inverse_normal() performs for that p, seam bound included,
// so it returns the same bits. inverse_normal_block() is the form for arrays: it evaluates the
// central rational alone for every p (vectorised, one division per lane), gathers the p outside
// the central region (15 % of uniform p; the tails, p <= 0, p >= 1 and NaN) into a small
// contiguous buffer, evaluates the tail form there (vectorised too, in two loops) and scatters the
// values back: per p the same operations as inverse_normal(), hence the same bits, at about a fifth
// of the cost of a loop of inverse_normal() for uniform p (bench_distributions, BM_QuantileBlock
// normal: 6.3 -> 1.3 ns per value on the AVX-512 build machine).

namespace detail {

// The central region of AS 241, |p - 1/2| <= 0.425 (false for a NaN).
H2VTOL_VM_INLINE bool inverse_normal_is_central(double p) { return std::fabs(p - 0.5) <= 0.425; }

// inverse_normal(p) for a central p: the central rational alone.
H2VTOL_VM_INLINE double inverse_normal_central(double p) {
  const Ratio central = as241_central(p - 0.5);
  return central.num / central.den;
}

// inverse_normal(p) for a p outside the central region (branch-free): inverse_normal() without
// its central rational, which it would not select there, in two stages that a block evaluates as
// two loops (each dependency chain then short enough for the out-of-order core to overlap
// lanes): r = sqrt(-log(min(p, 1 - p))), then z from p and r.
H2VTOL_VM_INLINE double inverse_normal_tail_r(double p) {
  const double q = p - 0.5;
  const double one_minus_p = 1.0 - p;
  // select_bits (vmath.hpp): one log, not one per arm.
  const double tail_p = select_bits(q < 0.0, p, one_minus_p);
  return std::sqrt(-vm::log(select_bits(tail_p > 0.0, tail_p, 0.5)));
}
H2VTOL_VM_INLINE double inverse_normal_tail_z(double p, double r) {
  const double q = p - 0.5;
  const Ratio intermediate = as241_intermediate(r);
  const Ratio far = as241_far(r);
  const bool is_far = r > 5.0;
  const double num = is_far ? far.num : intermediate.num;
  const double den = is_far ? far.den : intermediate.den;
  const double ratio = num / den;
  const double seam = is_far ? kFarSeam : kCentralSeam;
  const double magnitude = ratio > seam ? ratio : seam;
  const double minus_magnitude = -magnitude;
  double z = q < 0.0 ? minus_magnitude : magnitude;
  const bool positive = p > 0.0, below_one = p < 1.0, not_nan = p == p;
  z = positive ? z : -kInf;
  z = below_one ? z : kInf;
  z = not_nan ? z : kNaN;
  return z;
}
H2VTOL_VM_INLINE double inverse_normal_tail(double p) {
  return inverse_normal_tail_z(p, inverse_normal_tail_r(p));
}

// Block size of inverse_normal_block's passes: its buffers (2.5 KiB) stay in L1.
inline constexpr std::size_t kInverseNormalChunk = 256;

// kLaneLists[b]: the lanes (0..7) of the set bits of b in increasing order, one per byte from the
// lowest, the other bytes 0.
inline constexpr std::array<std::uint64_t, 256> kLaneLists = [] {
  std::array<std::uint64_t, 256> lists{};
  for (unsigned b = 0; b < 256; ++b) {
    unsigned count = 0;
    for (unsigned lane = 0; lane < 8; ++lane) {
      if ((b >> lane) & 1U) lists[b] |= std::uint64_t{lane} << (8 * count++);
    }
  }
  return lists;
}();

// Eight flag bytes (each 0 or 1) as the bits of one byte, flag k as bit k: on a little-endian
// machine the multiplication gathers byte k's low bit into bit 56 + k (checked for all 256
// patterns by the test InverseNormal.BlockLaneBits).
H2VTOL_VM_INLINE unsigned outside_bits(const std::uint8_t* flags) {
  if constexpr (std::endian::native == std::endian::little) {
    std::uint64_t word;
    std::memcpy(&word, flags, 8);
    return static_cast<unsigned>((word * 0x0102040810204080ULL) >> 56);
  } else {
    unsigned bits = 0;
    for (unsigned k = 0; k < 8; ++k) bits |= static_cast<unsigned>(flags[k]) << k;
    return bits;
  }
}

}  // namespace detail

// inverse_normal(p) for one p, with branches (see THREE FORMS above).
inline double inverse_normal_one(double p) {
  using namespace detail;
  const double q = p - 0.5;
  if ((q <= 0.425) & (q >= -0.425)) {
    const Ratio central = as241_central(q);
    return central.num / central.den;
  }
  if (!(p > 0.0)) return p == p ? -kInf : kNaN;
  if (!(p < 1.0)) return kInf;
  // 0 < p < 1 outside the central region: min(p, 1 - p) > 0, so the guard against log(0) of
  // inverse_normal() is a no-op here.
  const double tail_p = q < 0.0 ? p : 1.0 - p;
  const double r = std::sqrt(-vm::log(tail_p));
  double magnitude;
  if (r > 5.0) {
    const Ratio far = as241_far(r);
    const double ratio = far.num / far.den;
    magnitude = ratio > kFarSeam ? ratio : kFarSeam;
  } else {
    const Ratio intermediate = as241_intermediate(r);
    const double ratio = intermediate.num / intermediate.den;
    magnitude = ratio > kCentralSeam ? ratio : kCentralSeam;
  }
  return q < 0.0 ? -magnitude : magnitude;
}

// z[j] = inverse_normal(p[j]) for j < n, the same bits (see THREE FORMS above). p and z must not
// overlap.
inline void inverse_normal_block(const double* p, double* z, std::size_t n) {
  using namespace detail;
  constexpr std::size_t kChunk = kInverseNormalChunk;
  static_assert(kChunk % 8 == 0 && kChunk <= 256, "lane indices are bytes, taken 8 at a time");
  alignas(8) std::uint8_t outside[kChunk];
  std::uint8_t tail_index[kChunk + 8];  // + 8: room for the last group's 8-byte store
  alignas(64) double tail[kChunk];
  alignas(64) double tail_r[kChunk];
  for (std::size_t start = 0; start < n; start += kChunk) {
    const std::size_t m = n - start < kChunk ? n - start : kChunk;
    const std::size_t m8 = (m + 7) & ~std::size_t{7};
    const double* pc = p + start;
    double* zc = z + start;
    // Every lane as if central (the others are overwritten below), and which are not (1) or are (0).
    for (std::size_t j = 0; j < m; ++j) {
      zc[j] = inverse_normal_central(pc[j]);
      outside[j] = inverse_normal_is_central(pc[j]) ? 0 : 1;
    }
    for (std::size_t j = m; j < m8; ++j) outside[j] = 0;
    // The indices of the lanes outside, in order, eight lanes at a time: their flags as the bits
    // of a byte, and that byte's lane list from kLaneLists.
    std::size_t tails = 0;
    for (std::size_t g = 0; g < m8; g += 8) {
      const unsigned bits = outside_bits(outside + g);
      const std::uint64_t lanes = kLaneLists[bits] + g * 0x0101010101010101ULL;  // no carries
      std::memcpy(tail_index + tails, &lanes, 8);
      tails += static_cast<std::size_t>(std::popcount(bits));
    }
    // Gathered, padded with p = 1/4 to whole vectors of 8 (no scalar remainder), evaluated,
    // scattered back.
    const std::size_t padded = (tails + 7) & ~std::size_t{7};
    for (std::size_t i = 0; i < tails; ++i) tail[i] = pc[tail_index[i]];
    for (std::size_t i = tails; i < padded; ++i) tail[i] = 0.25;
    for (std::size_t i = 0; i < padded; ++i) tail_r[i] = inverse_normal_tail_r(tail[i]);
    for (std::size_t i = 0; i < padded; ++i) tail[i] = inverse_normal_tail_z(tail[i], tail_r[i]);
    for (std::size_t i = 0; i < tails; ++i) zc[tail_index[i]] = tail[i];
  }
}

}  // namespace h2vtol::vm
