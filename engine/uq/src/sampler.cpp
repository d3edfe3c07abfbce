#include "h2vtol/engine/uq/sampler.hpp"

#include <algorithm>
#include <boost/random/sobol.hpp>
#include <boost/random/taus88.hpp>
#include <boost/random/uniform_01.hpp>
#include <cmath>


namespace h2vtol {
namespace {

constexpr uint64_t kStreamSample = 1;
constexpr uint64_t kStreamPermutation = 2;
constexpr uint64_t kStreamShift = 3;

// Keep u strictly inside (0, 1): inverse CDFs are finite there.
inline double open_unit(double u) {
  constexpr double kEps = 0x1p-53;
  return std::clamp(u, kEps, 1.0 - kEps);
}

inline double unit_from_bits(uint64_t bits) { return static_cast<double>(bits >> 11) * 0x1p-53; }

}  // namespace

Sampler::Sampler(SamplerKind kind, uint64_t seed, uint64_t samples, int dimensions)
    : kind_(kind), seed_(seed), samples_(std::max<uint64_t>(samples, 1)), dimensions_(dimensions) {
  bits_ = 1;
  while ((uint64_t{1} << bits_) < samples_) ++bits_;
  if (kind_ == SamplerKind::sobol && dimensions_ > 0) {
    sobol_ = std::make_unique<tbb::enumerable_thread_specific<boost::random::sobol>>(
        boost::random::sobol(static_cast<std::size_t>(dimensions_)));
    for (int d = 0; d < dimensions_; ++d) {
      sobol_shift_.push_back(unit_from_bits(stream_key(seed_, kStreamShift, d)));
    }
  }
}

uint64_t Sampler::permute(uint64_t index, int dimension) const {
  // An alternating (unbalanced) Feistel network on exactly `bits_` bits, x = (L, R) with
  // L of bits_ / 2 bits and R of the rest: each step XORs one part with a keyed hash of the
  // other, so each is invertible and their composition is a bijection of [0, 2^bits_). Cycle
  // walking (re-applying until the result is < N) restricts it to [0, N); 2^bits_ < 2N, so it
  // takes fewer than two passes on average.
  const int left_bits = bits_ / 2;
  const int right_bits = bits_ - left_bits;
  const uint64_t left_mask = (uint64_t{1} << left_bits) - 1;
  const uint64_t right_mask = (uint64_t{1} << right_bits) - 1;
  const uint64_t key = stream_key(seed_, kStreamPermutation, static_cast<uint64_t>(dimension));
  auto hash = [key](uint64_t half, uint64_t round) {
    uint64_t h = (half ^ (key + round * 0x9e3779b97f4a7c15ULL)) * 0xbf58476d1ce4e5b9ULL;
    h ^= h >> 31;
    return h * 0x94d049bb133111ebULL >> 20;
  };
  uint64_t x = index;
  do {
    uint64_t left = x >> right_bits;
    uint64_t right = x & right_mask;
    left ^= hash(right, 0) & left_mask;
    right ^= hash(left, 1) & right_mask;
    left ^= hash(right, 2) & left_mask;
    right ^= hash(left, 3) & right_mask;
    x = (left << right_bits) | right;
  } while (x >= samples_);
  return x;
}

void Sampler::uniforms(uint64_t index, double* u) const {
  if (dimensions_ == 0) return;
  // Plain Monte Carlo: a Boost.Random taus88 engine (L'Ecuyer's combined Tausworthe, 88 bits
  // of state) whose three components are seeded from a hash of (seed, index) alone.
  const uint64_t key = stream_key(seed_, kStreamSample, index);
  const uint64_t key2 = mix64(key);
  uint32_t words[3] = {static_cast<uint32_t>(key), static_cast<uint32_t>(key >> 32),
                       static_cast<uint32_t>(key2)};
  uint32_t* first = words;
  boost::random::taus88 engine;
  engine.seed(first, words + 3);
  boost::random::uniform_01<double> unit;
  switch (kind_) {
    case SamplerKind::monte_carlo:
      for (int d = 0; d < dimensions_; ++d) u[d] = open_unit(unit(engine));
      break;
    case SamplerKind::latin_hypercube:
      // Stratum pi_d(i) of N, jittered uniformly inside it.
      for (int d = 0; d < dimensions_; ++d) {
        const double stratum = static_cast<double>(permute(index, d));
        u[d] = open_unit((stratum + unit(engine)) / static_cast<double>(samples_));
      }
      break;
    case SamplerKind::sobol: {
      // Point index + 1 of Boost.Random's Sobol sequence (the all-zero first point skipped),
      // rotated by a seeded uniform shift per dimension (Cranley-Patterson): each point stays
      // uniformly distributed, the set keeps its low discrepancy.
      boost::random::sobol& sobol = sobol_->local();
      sobol.seed(index + 1);
      const double scale = 1.0 / (static_cast<double>(sobol.max()) + 1.0);
      for (int d = 0; d < dimensions_; ++d) {
        double x = static_cast<double>(sobol()) * scale + sobol_shift_[d];
        if (x >= 1.0) x -= 1.0;
        u[d] = open_unit(x);
      }
      break;
    }
  }
}

}  // namespace h2vtol
