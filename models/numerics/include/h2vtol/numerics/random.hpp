#pragma once
// Random numbers, written out (std::normal_distribution's output is implementation-defined) so
// that a seed gives the same sequence on every platform; and the keys that make a sample's random
// numbers a function of (study seed, stream, sample index) only.
#include <array>
#include <cmath>
#include <cstdint>

namespace h2vtol {

// SplitMix64 (Steele, Lea, Flood 2014; Vigna's splitmix64.c): advances `state`, returns a word.
inline std::uint64_t splitmix64_next(std::uint64_t& state) {
  std::uint64_t z = (state += 0x9e3779b97f4a7c15ULL);
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}

// xoshiro256** 1.0 (Blackman and Vigna 2018), state seeded by four SplitMix64 words of the seed.
class Xoshiro256StarStar {
 public:
  explicit Xoshiro256StarStar(std::uint64_t seed) {
    for (auto& word : s_) word = splitmix64_next(seed);
  }
  static Xoshiro256StarStar from_state(const std::array<std::uint64_t, 4>& state) {
    Xoshiro256StarStar g(0);
    g.s_ = state;
    return g;
  }
  std::uint64_t next() {
    const std::uint64_t result = rotl(s_[1] * 5, 7) * 9;
    const std::uint64_t t = s_[1] << 17;
    s_[2] ^= s_[0];
    s_[3] ^= s_[1];
    s_[1] ^= s_[2];
    s_[0] ^= s_[3];
    s_[2] ^= t;
    s_[3] = rotl(s_[3], 45);
    return result;
  }
  // Uniform on [0, 1) from the top 53 bits (every value a multiple of 2^-53, exact). The 53-bit
  // integer goes through int64 for a single signed conversion instruction.
  double uniform01() {
    return static_cast<double>(static_cast<std::int64_t>(next() >> 11)) * 0x1.0p-53;
  }

 private:
  static std::uint64_t rotl(std::uint64_t x, int k) { return (x << k) | (x >> (64 - k)); }
  std::array<std::uint64_t, 4> s_{};
};

namespace detail {
// Tables of the 256-layer ziggurat for the standard normal (Marsaglia and Tsang 2000, with
// Doornik's 2005 independent layer bits): layer edges x[0] = v / f(r) > x[1] = r
// = 3.6541528853610088 > ... > x[255] > x[256] = 0, each layer of area v = 0.00492867323399,
// f(x) = exp(-x^2 / 2), ratio[i] = x[i+1] / x[i]. Built once (a thread-safe function-local
// static, read-only afterwards) from std::exp, std::log, std::sqrt.
struct NormalZigguratTables {
  std::array<double, 257> x;
  std::array<double, 257> f;  // f(x[i])
  std::array<double, 256> ratio;
};
const NormalZigguratTables& normal_ziggurat_tables();
// The 1.2 % of draws outside the layer's inner rectangle: the wedge test under f (layers 1-255)
// or Marsaglia's tail beyond r (layer 0). Sets `out` and returns true if the draw is accepted.
bool normal_ziggurat_edge(Xoshiro256StarStar& rng, const NormalZigguratTables& t, int layer,
                          double u, double& out);
}  // namespace detail

// Standard normal deviates by the ziggurat method: one 64-bit word per deviate in 98.8 % of the
// draws (bits 0-7 pick the layer, bits 11-63 the signed abscissa), a few ns each. The integer
// stream is identical everywhere; the doubles are bit-identical wherever IEEE-754 binary64 is used
// without FMA contraction and std::exp/std::log return the same doubles (same libm: they build the
// tables and serve the 1.2 % edge draws).
class StandardNormal {
 public:
  explicit StandardNormal(std::uint64_t seed)
      : rng_(seed), tables_(&detail::normal_ziggurat_tables()) {}
  double next() {
    for (;;) {
      const std::uint64_t bits = rng_.next();
      const int layer = static_cast<int>(bits & 0xff);
      const double u =  // [-1, 1), exact
          static_cast<double>(static_cast<std::int64_t>(bits >> 11)) * 0x1.0p-52 - 1.0;
      if (std::abs(u) < tables_->ratio[layer]) return u * tables_->x[layer];
      double out;
      if (detail::normal_ziggurat_edge(rng_, *tables_, layer, u, out)) return out;
    }
  }

 private:
  Xoshiro256StarStar rng_;
  const detail::NormalZigguratTables* tables_;
};

// SplitMix64 finaliser as a bijective 64-bit mix (the same function as splitmix64_next's output).
inline std::uint64_t mix64(std::uint64_t x) { return splitmix64_next(x); }

// A key for (seed, stream, index): distinct streams for sampling, LHS permutations, nesting.
inline std::uint64_t stream_key(std::uint64_t seed, std::uint64_t stream, std::uint64_t index) {
  return mix64(mix64(mix64(seed) ^ stream) ^ index);
}

}  // namespace h2vtol
