#pragma once
// Philox4x32, a keyed counter-based random number generator: J. K. Salmon, M. A. Moraes,
// R. O. Dror, D. E. Shaw, "Parallel random numbers: as easy as 1, 2, 3", SC11 (2011), sec. 3.3
// and table 2; the reference code is Random123's include/Random123/philox.h (D. E. Shaw
// Research). The output is a bijection of the 128-bit counter for each 64-bit key, so the
// random words of (key, counter) need no state: any counter can be computed alone, and a run of
// counters in parallel SIMD lanes (every operation here is a 32-bit add, xor, or 32 x 32 -> 64
// multiply; no table, no branch). The paper finds Philox4x32 crush-resistant (TestU01's
// SmallCrush, Crush and BigCrush passed over many keys and counter patterns) from 7 rounds and
// recommends 10 for a safety margin (table 2).
#include <array>
#include <cstdint>

namespace h2vtol {

namespace philox_detail {
// Multipliers and Weyl key increments of Philox4x32 (philox.h: PHILOX_M4x32_0, PHILOX_M4x32_1,
// PHILOX_W32_0 = golden ratio 2^32 (sqrt(5) - 1) / 2, PHILOX_W32_1 = 2^32 (sqrt(3) - 1)).
inline constexpr std::uint32_t kM0 = 0xD2511F53u;
inline constexpr std::uint32_t kM1 = 0xCD9E8D57u;
inline constexpr std::uint32_t kW0 = 0x9E3779B9u;
inline constexpr std::uint32_t kW1 = 0xBB67AE85u;
}  // namespace philox_detail

// The four counter words, by value: small enough for registers (or, in a loop over counters,
// one SIMD vector per word).
struct Philox4x32Block {
  std::uint32_t w0, w1, w2, w3;
};

// One round (philox.h, _philox4x32round): (hi, lo) = the two halves of M0 c0 and M1 c2;
// c' = (hi(M1 c2) ^ c1 ^ k0, lo(M1 c2), hi(M0 c0) ^ c3 ^ k1, lo(M0 c0)).
inline Philox4x32Block philox4x32_round(Philox4x32Block c, std::uint32_t k0, std::uint32_t k1) {
  const std::uint64_t p0 = static_cast<std::uint64_t>(philox_detail::kM0) * c.w0;
  const std::uint64_t p1 = static_cast<std::uint64_t>(philox_detail::kM1) * c.w2;
  return {static_cast<std::uint32_t>(p1 >> 32) ^ c.w1 ^ k0, static_cast<std::uint32_t>(p1),
          static_cast<std::uint32_t>(p0 >> 32) ^ c.w3 ^ k1, static_cast<std::uint32_t>(p0)};
}

// Philox4x32 with `Rounds` rounds: round 1 with the key itself, the key bumped by (W0, W1)
// before each of rounds 2..Rounds (philox.h, philox4x32_R). Rounds = 10 is the recommended
// Philox4x32-10; 7 is the paper's smallest crush-resistant count (kept for its known answers).
template <int Rounds>
inline Philox4x32Block philox4x32(Philox4x32Block c, std::uint32_t k0, std::uint32_t k1) {
  static_assert(Rounds >= 1 && Rounds <= 16, "Random123 defines Philox4x32 for 1..16 rounds");
  c = philox4x32_round(c, k0, k1);
  for (int r = 1; r < Rounds; ++r) {
    k0 += philox_detail::kW0;
    k1 += philox_detail::kW1;
    c = philox4x32_round(c, k0, k1);
  }
  return c;
}

// Philox4x32-10 again, written for a loop over counters that the compiler vectorises: each
// 32-bit word rides in the low half of a 64-bit integer whose high half is left as garbage (the
// products are formed from the masked low halves, the xors only ever feed the next round's
// masked multiply or the final truncation), so a vector of 64-bit lanes needs no shuffles
// between rounds: per round two 64-bit multiplies, two shifts and two three-way xors. The same
// function as philox4x32<10>, word for word (test_counter_rng.cpp checks the two agree). On the
// AVX-512 build host, GCC 12 runs this form at 8.8 ns per 8 uniforms against 15.9 for
// philox4x32<10> in the same loop (CPU time, 4096-sample blocks).
inline Philox4x32Block philox4x32_10_wide(Philox4x32Block counter, std::uint32_t k0,
                                          std::uint32_t k1) {
  constexpr std::uint64_t kLow = 0xffffffffu;
  std::uint64_t c0 = counter.w0, c1 = counter.w1, c2 = counter.w2, c3 = counter.w3;
  std::uint64_t a = k0, b = k1;  // the key; its high halves are garbage after a bump too
  for (int r = 0; r < 10; ++r) {
    if (r > 0) {
      a += philox_detail::kW0;
      b += philox_detail::kW1;
    }
    const std::uint64_t p0 = (c0 & kLow) * philox_detail::kM0;
    const std::uint64_t p1 = (c2 & kLow) * philox_detail::kM1;
    c0 = (p1 >> 32) ^ c1 ^ a;
    c1 = p1;
    c2 = (p0 >> 32) ^ c3 ^ b;
    c3 = p0;
  }
  return {static_cast<std::uint32_t>(c0), static_cast<std::uint32_t>(c1),
          static_cast<std::uint32_t>(c2), static_cast<std::uint32_t>(c3)};
}

// Philox4x32-10 of `counter` under `key`, in Random123's word order (counter[0] is the word
// multiplied by M0): ctr 0, key 0 gives 6627e8d5 e169c58d bc57ac4c 9b00dbd8 (kat_vectors).
inline std::array<std::uint32_t, 4> philox4x32_10(std::array<std::uint32_t, 4> counter,
                                                  std::array<std::uint32_t, 2> key) {
  const Philox4x32Block r =
      philox4x32<10>({counter[0], counter[1], counter[2], counter[3]}, key[0], key[1]);
  return {r.w0, r.w1, r.w2, r.w3};
}

// A uniform on [0, 1) with 53 random bits from two 32-bit words: the top 27 bits of `a` and the
// top 26 of `b`, ((a >> 5) 2^26 + (b >> 6)) 2^-53 -- Matsumoto and Nishimura's genrand_res53 for
// MT19937 -- every multiple of 2^-53 in [0, 2^53 - 1] 2^-53 equally likely. Computed as
// (double(a >> 5) 2^26 + double(b >> 6)) 2^-53: each part is a signed 32-bit integer below 2^27
// (a conversion every SIMD unit has; a 64-bit integer conversion needs AVX-512DQ), each product
// by a power of two is exact and the sum, a multiple of 2^-53 below 1, is exact too, so the value
// is the integer formula's to the bit.
inline double philox_unit53(std::uint32_t a, std::uint32_t b) {
  const double high = static_cast<double>(static_cast<std::int32_t>(a >> 5));
  const double low = static_cast<double>(static_cast<std::int32_t>(b >> 6));
  return (high * 0x1p26 + low) * 0x1p-53;
}

}  // namespace h2vtol
