#include "h2vtol/engine/uq/sampler.hpp"

#include <algorithm>
#include <boost/random/taus88.hpp>
#include <cmath>
#include <string>

#include "h2vtol/engine/uq/iman_conover.hpp"
#include "h2vtol/models/error.hpp"

namespace h2vtol {
namespace {

constexpr uint64_t kStreamSample = 1;       // Monte Carlo uniforms, Latin hypercube jitter
constexpr uint64_t kStreamPermutation = 2;  // Latin hypercube strata (Feistel keys)
constexpr uint64_t kStreamOwen = 3;         // Sobol: Owen scrambling keys
constexpr uint64_t kStreamSobolJitter = 4;  // Sobol: the 21 bits below the 32 of the sequence
constexpr uint64_t kStreamImanConover = 5;  // Latin hypercube: the correlated columns' scores

// Keep u strictly inside (0, 1): inverse CDFs are finite there.
inline double open_unit(double u) {
  constexpr double kEps = 0x1p-53;
  return std::clamp(u, kEps, 1.0 - kEps);
}

// A 53-bit uniform in [0, 1) from two 32-bit taus88 outputs: 27 bits of the first, 26 of the
// second (the construction of Matsumoto and Nishimura's genrand_res53 for MT19937):
// ((a >> 5) 2^26 + (b >> 6)) 2^-53, every multiple of 2^-53 in [0, 1) equally likely.
inline double unit53(boost::random::taus88& engine) {
  const uint64_t a = static_cast<uint32_t>(engine()) >> 5;
  const uint64_t b = static_cast<uint32_t>(engine()) >> 6;
  return static_cast<double>((a << 26) | b) * 0x1p-53;
}

// The taus88 engine (L'Ecuyer 1996, "Maximally equidistributed combined Tausworthe
// generators", 88 bits of state) of sample `index`: its three components seeded from a hash of
// (seed, index) alone.
inline boost::random::taus88 sample_engine(uint64_t seed, uint64_t index) {
  const uint64_t key = stream_key(seed, kStreamSample, index);
  const uint64_t key2 = mix64(key);
  uint32_t words[3] = {static_cast<uint32_t>(key), static_cast<uint32_t>(key >> 32),
                       static_cast<uint32_t>(key2)};
  uint32_t* first = words;
  boost::random::taus88 engine;
  engine.seed(first, words + 3);
  return engine;
}

inline uint32_t reverse_bits(uint32_t x) {
  x = ((x >> 1) & 0x55555555u) | ((x & 0x55555555u) << 1);
  x = ((x >> 2) & 0x33333333u) | ((x & 0x33333333u) << 2);
  x = ((x >> 4) & 0x0f0f0f0fu) | ((x & 0x0f0f0f0fu) << 4);
  x = ((x >> 8) & 0x00ff00ffu) | ((x & 0x00ff00ffu) << 8);
  return (x >> 16) | (x << 16);
}

// Hash-based Owen (nested uniform) scrambling of a 32-bit Sobol coordinate: B. Burley,
// "Practical Hash-based Owen Scrambling", JCGT 9(4), 2020, listings 2-3 (the Laine-Karras
// permutation with Burley's constants, applied to the bit-reversed value). In the reversed word
// each step (adding the key, x ^= x * even constant) changes bit k by a function of bits < k
// only, so in the original word each digit is flipped by a keyed function of the digits above
// it: the structure of Owen's nested scrambling. Each 2^-m stratum of [0, 1) maps onto a
// stratum bijectively, so a (t, m, s)-net stays a (t, m, s)-net.
inline uint32_t owen_scramble(uint32_t x, uint32_t key) {
  x = reverse_bits(x);
  x += key;
  x ^= x * 0x6c50b47cu;
  x ^= x * 0xb82f1e52u;
  x ^= x * 0xc7afe638u;
  x ^= x * 0x8d22f6e6u;
  return reverse_bits(x);
}

}  // namespace

Sampler::Sampler(SamplerKind kind, uint64_t seed, uint64_t samples, int dimensions,
                 uint64_t replicates, const GaussianCopula& correlation)
    : kind_(kind), seed_(seed), samples_(std::max<uint64_t>(samples, 1)), dimensions_(dimensions) {
  if (replicates == 0) {
    throw InputError("study.replicates", "study.replicates = 0: at least 1 is needed");
  }
  const std::string sampler_name =
      kind_ == SamplerKind::sobol ? "sobol" : kind_ == SamplerKind::latin_hypercube ? "latin_hypercube"
                                                                                  : "monte_carlo";
  switch (kind_) {
    case SamplerKind::monte_carlo:
      replicates_ = 1;
      copula_ = correlation;
      break;
    case SamplerKind::sobol:
      // No replicate is left empty: with N < R each of the N samples is its own replicate.
      replicates_ = std::min(replicates, samples_);
      copula_ = correlation;
      break;
    case SamplerKind::latin_hypercube: {
      replicates_ = replicates;
      const std::string r = std::to_string(replicates_);
      if (samples_ % replicates_ != 0) {
        throw InputError("study.samples",
                         "study.sampler = \"latin_hypercube\" with study.replicates = " + r +
                             " needs study.samples (or --samples) to be a multiple of " + r +
                             " (got " + std::to_string(samples_) +
                             "): each replicate is a Latin hypercube of samples / replicates points");
      }
      if (replicates_ > 1 && samples_ / replicates_ < 2) {
        throw InputError("study.samples",
                         "study.sampler = \"latin_hypercube\" with study.replicates = " + r +
                             " needs study.samples (or --samples) of at least 2 x " + r + " = " +
                             std::to_string(2 * replicates_) + " (got " + std::to_string(samples_) +
                             "): each replicate is a Latin hypercube of at least 2 points");
      }
      break;
    }
  }
  points_ = samples_ / replicates_;
  bits_ = 1;
  while ((uint64_t{1} << bits_) < points_) ++bits_;

  if (kind_ == SamplerKind::sobol && dimensions_ > 0) {
    sobol_ = std::make_unique<tbb::enumerable_thread_specific<SobolEngine>>(
        SobolEngine(static_cast<std::size_t>(dimensions_)));
    const uint64_t dims = static_cast<uint64_t>(dimensions_);
    owen_keys_.resize(replicates_ * dims);
    for (uint64_t k = 0; k < replicates_ * dims; ++k) {
      // key of (replicate r, dimension d) at k = r * dims + d
      owen_keys_[k] = static_cast<uint32_t>(stream_key(seed_, kStreamOwen, k) >> 32);
    }
  }

  if (kind_ == SamplerKind::latin_hypercube && !correlation.empty()) {
    const std::vector<int>& dims = correlation.dimensions();
    correlated_ = static_cast<int>(dims.size());
    const uint64_t m = static_cast<uint64_t>(correlated_);
    if (samples_ > kMaxStratumTable / m) {
      throw InputError("study.samples",
                       "study.sampler = \"latin_hypercube\" with " + std::to_string(m) +
                           " correlated fields stores a stratum table of study.samples x " +
                           std::to_string(m) + " entries, at most 2^27 = " +
                           std::to_string(kMaxStratumTable) + " (study.samples = " +
                           std::to_string(samples_) + ")");
    }
    correlated_slot_.assign(static_cast<size_t>(dimensions_), -1);
    for (int a = 0; a < correlated_; ++a) correlated_slot_[static_cast<size_t>(dims[static_cast<size_t>(a)])] = a;
    strata_.resize(samples_ * m);
    for (uint64_t r = 0; r < replicates_; ++r) {
      iman_conover_strata(points_, correlation.cholesky(), stream_key(seed_, kStreamImanConover, r),
                          strata_.data() + r * points_ * m);
    }
  }
}

uint64_t Sampler::permute(uint64_t index, uint64_t key) const {
  // An alternating (unbalanced) Feistel network on exactly `bits_` bits, x = (L, R) with
  // L of bits_ / 2 bits and R of the rest: each step XORs one part with a keyed hash of the
  // other, so each is invertible and their composition is a bijection of [0, 2^bits_). Cycle
  // walking (re-applying until the result is < n) restricts it to [0, n); 2^bits_ < 2n, so it
  // takes fewer than two passes on average.
  const int left_bits = bits_ / 2;
  const int right_bits = bits_ - left_bits;
  const uint64_t left_mask = (uint64_t{1} << left_bits) - 1;
  const uint64_t right_mask = (uint64_t{1} << right_bits) - 1;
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
  } while (x >= points_);
  return x;
}

void Sampler::uniforms(uint64_t index, double* u) const {
  if (dimensions_ == 0) return;
  const uint64_t r = index % replicates_;  // replicate
  const uint64_t j = index / replicates_;  // point of the replicate
  const uint64_t dims = static_cast<uint64_t>(dimensions_);
  switch (kind_) {
    case SamplerKind::monte_carlo: {
      boost::random::taus88 engine = sample_engine(seed_, index);
      for (int d = 0; d < dimensions_; ++d) u[d] = open_unit(unit53(engine));
      copula_.apply(u);
      break;
    }
    case SamplerKind::latin_hypercube: {
      // Stratum pi_{r,d}(j) of n, jittered uniformly inside it (53-bit jitter); the correlated
      // dimensions take their stratum from the Iman-Conover table.
      boost::random::taus88 engine = sample_engine(seed_, index);
      const double n = static_cast<double>(points_);
      for (int d = 0; d < dimensions_; ++d) {
        const int slot = correlated_ > 0 ? correlated_slot_[static_cast<size_t>(d)] : -1;
        const uint64_t stratum =
            slot >= 0 ? strata_[(r * points_ + j) * static_cast<uint64_t>(correlated_) +
                                static_cast<uint64_t>(slot)]
                      : permute(j, stream_key(seed_, kStreamPermutation, r * dims + static_cast<uint64_t>(d)));
        const double s = static_cast<double>(stratum);
        double x = (s + unit53(engine)) / n;
        // s + jitter may round up to s + 1: stay inside the stratum.
        const double top = (s + 1.0) / n;
        if (x >= top) x = std::nextafter(top, 0.0);
        u[d] = open_unit(x);
      }
      break;
    }
    case SamplerKind::sobol: {
      // Point j of Boost.Random's (gray-code ordered) Sobol sequence, point 0 being the origin:
      // Boost's seed(k) positions the engine so that the next read is point k + 1 (checked:
      // seed(0) reads 0.5, 0.5, ...), so point j >= 1 is read after seed(j - 1). The first 2^m
      // points of a gray-code Sobol sequence are those of the natural order, a (t, m, s)-net
      // whose every 1-D projection hits each of the 2^m strata once. Each coordinate is Owen
      // scrambled with replicate r's key of its dimension, and the 21 bits below its 32 are
      // filled from a hash of (seed, index, dimension): a 53-bit uniform, each point uniform on
      // the unit cube, the set still a net.
      const uint64_t jitter_key = stream_key(seed_, kStreamSobolJitter, index);
      SobolEngine* sobol = nullptr;
      if (j > 0) {
        sobol = &sobol_->local();
        sobol->seed(static_cast<uint32_t>(j - 1));
      }
      const uint32_t* keys = owen_keys_.data() + r * dims;
      for (int d = 0; d < dimensions_; ++d) {
        const uint32_t x = sobol ? static_cast<uint32_t>((*sobol)()) : 0u;
        const uint64_t high = owen_scramble(x, keys[d]);
        const uint64_t low = mix64(jitter_key + static_cast<uint64_t>(d + 1) * 0x9e3779b97f4a7c15ULL) >> 43;
        u[d] = open_unit(static_cast<double>((high << 21) | low) * 0x1p-53);
      }
      copula_.apply(u);
      break;
    }
  }
}

}  // namespace h2vtol
