#include "h2vtol/engine/uq/sampler.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <string>

#include "h2vtol/engine/uq/iman_conover.hpp"
#include "h2vtol/models/error.hpp"
#include "h2vtol/numerics/philox.hpp"

namespace h2vtol {
namespace {

// Streams: the last Philox counter word (kStreamSample, kStreamSobolJitter) or the stream of a
// stream_key (the others).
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

// The Philox key of a study seed: its two 32-bit halves. Philox is a keyed family whose every
// key gives its own bijection of the counters, tested as such (Salmon et al. 2011, sec. 4: keys
// and counters varied), so the small integer seeds of studies are used as they are.
struct PhiloxKey {
  uint32_t k0, k1;
};
inline PhiloxKey philox_key(uint64_t seed) {
  return {static_cast<uint32_t>(seed), static_cast<uint32_t>(seed >> 32)};
}

// The four random words of (seed, stream, sample index, dimension pair): Philox4x32-10 of the
// counter (index low 32 bits, index high 32 bits, pair, stream). Dimension 2 pair takes the
// words (w0, w1), dimension 2 pair + 1 the words (w2, w3). Distinct (index, pair, stream) are
// distinct counters, so every word of every sample is a different output of the bijection.
inline Philox4x32Block sample_words(PhiloxKey key, uint64_t index, uint32_t pair, uint64_t stream) {
  return philox4x32<10>({static_cast<uint32_t>(index), static_cast<uint32_t>(index >> 32), pair,
                         static_cast<uint32_t>(stream)},
                        key.k0, key.k1);
}

// Monte Carlo dimensions 2 pair and 2 pair + 1 (u1 == nullptr: the last dimension of an odd
// count, only 2 pair) of the samples whose counters' low words are low + j, j < n, all with the
// high word `high` (the caller splits a block where the index's low 32 bits wrap).
//
// Vectorised: GCC 12 at -O3 -march=native -ffp-contract=off on an AVX-512 host reports "loop
// vectorized using 64 byte vectors" (and a 32-byte epilogue) for both loops below
// (-fopt-info-vec-optimized on this file, without -flto): eight counters per vector of 64-bit
// lanes (philox4x32_10_wide: vpmullq, vpsrlq, vpternlogq per round) and each uniform by two
// int32 -> double conversions (vcvtdq2pd), no scalar Philox call left. With philox4x32<10>
// instead (32-bit words) it also vectorises, but shuffles the words between 32- and 64-bit lanes
// every round and runs at about half the speed. A loop over j with no 64-bit index arithmetic and
// no branch is what makes either possible.
void monte_carlo_pair_block(PhiloxKey key, uint32_t low, uint32_t high, uint32_t pair, uint32_t n,
                            double* __restrict u0, double* __restrict u1) {
  const uint32_t stream = static_cast<uint32_t>(kStreamSample);
  if (u1 != nullptr) {
    for (uint32_t j = 0; j < n; ++j) {
      const Philox4x32Block w = philox4x32_10_wide({low + j, high, pair, stream}, key.k0, key.k1);
      u0[j] = open_unit(philox_unit53(w.w0, w.w1));
      u1[j] = open_unit(philox_unit53(w.w2, w.w3));
    }
  } else {
    for (uint32_t j = 0; j < n; ++j) {
      const Philox4x32Block w = philox4x32_10_wide({low + j, high, pair, stream}, key.k0, key.k1);
      u0[j] = open_unit(philox_unit53(w.w0, w.w1));
    }
  }
}

// n 32-bit words, on the stack when there are few (a Sobol point).
using ScratchWords = Scratch<uint32_t>;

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

  if (kind_ == SamplerKind::latin_hypercube) {
    const uint64_t keys = replicates_ * static_cast<uint64_t>(dimensions_);
    if (keys <= (uint64_t{1} << 20)) {
      permutation_keys_.resize(keys);
      for (uint64_t k = 0; k < keys; ++k) {
        permutation_keys_[k] = stream_key(seed_, kStreamPermutation, k);
      }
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

namespace {

// One pass of Sampler::permute's Feistel network on `bits` bits (right_bits = bits - bits / 2)
// with key `key`: inline and branch-free, so the Latin hypercube's block loop vectorises it.
struct FeistelShape {
  int right_bits;
  uint64_t left_mask, right_mask;
};
inline FeistelShape feistel_shape(int bits) {
  const int left_bits = bits / 2;
  const int right_bits = bits - left_bits;
  return {right_bits, (uint64_t{1} << left_bits) - 1, (uint64_t{1} << right_bits) - 1};
}
inline uint64_t feistel(uint64_t x, uint64_t key, const FeistelShape& f) {
  auto hash = [key](uint64_t half, uint64_t round) {
    uint64_t h = (half ^ (key + round * 0x9e3779b97f4a7c15ULL)) * 0xbf58476d1ce4e5b9ULL;
    h ^= h >> 31;
    return h * 0x94d049bb133111ebULL >> 20;
  };
  uint64_t left = x >> f.right_bits;
  uint64_t right = x & f.right_mask;
  left ^= hash(right, 0) & f.left_mask;
  right ^= hash(left, 1) & f.right_mask;
  left ^= hash(right, 2) & f.left_mask;
  right ^= hash(left, 3) & f.right_mask;
  return (left << f.right_bits) | right;
}

}  // namespace

uint64_t Sampler::permute(uint64_t index, uint64_t key) const {
  // An alternating (unbalanced) Feistel network on exactly `bits_` bits, x = (L, R) with
  // L of bits_ / 2 bits and R of the rest: each step XORs one part with a keyed hash of the
  // other, so each is invertible and their composition is a bijection of [0, 2^bits_). Cycle
  // walking (re-applying until the result is < n) restricts it to [0, n); 2^bits_ < 2n, so it
  // takes fewer than two passes on average.
  const FeistelShape f = feistel_shape(bits_);
  uint64_t x = index;
  do {
    x = feistel(x, key, f);
  } while (x >= points_);
  return x;
}

void Sampler::latin_hypercube_block(uint64_t first, uint64_t n, double* u, size_t stride) const {
  // latin_hypercube_point for samples first .. first + n - 1, a dimension at a time over the
  // block, in loops the compiler vectorises: the jitter's Philox words (as Monte Carlo's block),
  // the Feistel permutation's first passes (the few samples whose cycle walk is longer finish
  // one by one), the stratum's value. The same bits as latin_hypercube_point.
  constexpr uint64_t kChunk = 512;
  uint64_t point[kChunk], key[kChunk], replicate[kChunk];
  const PhiloxKey pkey = philox_key(seed_);
  const FeistelShape f = feistel_shape(bits_);
  const uint64_t dims = static_cast<uint64_t>(dimensions_);
  const uint64_t points = points_;
  const double count = static_cast<double>(points_);
  const uint32_t stream = static_cast<uint32_t>(kStreamSample);
  for (uint64_t base = 0; base < n; base += kChunk) {
    const uint64_t m = std::min(kChunk, n - base);
    // r = index % R, j = index / R, counted on from the chunk's first index.
    uint64_t r = (first + base) % replicates_;
    uint64_t j = (first + base) / replicates_;
    for (uint64_t t = 0; t < m; ++t) {
      replicate[t] = r;
      point[t] = j;
      if (++r == replicates_) {
        r = 0;
        ++j;
      }
    }
    // The jitter: dimension 2 pair from the words (w0, w1), 2 pair + 1 from (w2, w3), written
    // into the columns first (runs of indices that share their high 32 bits, as Monte Carlo).
    for (uint64_t t = 0; t < m;) {
      const uint64_t index = first + base + t;
      const uint64_t to_wrap = (uint64_t{1} << 32) - (index & 0xffffffffu);
      const uint32_t run = static_cast<uint32_t>(std::min({m - t, to_wrap, uint64_t{0xffffffffu}}));
      const uint32_t low = static_cast<uint32_t>(index), high = static_cast<uint32_t>(index >> 32);
      for (int d = 0; d < dimensions_; d += 2) {
        double* __restrict u0 = u + static_cast<size_t>(d) * stride + base + t;
        const uint32_t pair = static_cast<uint32_t>(d / 2);
        if (d + 1 < dimensions_) {
          double* __restrict u1 = u + static_cast<size_t>(d + 1) * stride + base + t;
          for (uint32_t q = 0; q < run; ++q) {
            const Philox4x32Block w = philox4x32_10_wide({low + q, high, pair, stream}, pkey.k0, pkey.k1);
            u0[q] = philox_unit53(w.w0, w.w1);
            u1[q] = philox_unit53(w.w2, w.w3);
          }
        } else {
          for (uint32_t q = 0; q < run; ++q) {
            const Philox4x32Block w = philox4x32_10_wide({low + q, high, pair, stream}, pkey.k0, pkey.k1);
            u0[q] = philox_unit53(w.w0, w.w1);
          }
        }
      }
      t += run;
    }
    for (int d = 0; d < dimensions_; ++d) {
      double* __restrict column = u + static_cast<size_t>(d) * stride + base;
      const int slot = correlated_ > 0 ? correlated_slot_[static_cast<size_t>(d)] : -1;
      uint64_t stratum[kChunk];
      if (slot >= 0) {
        for (uint64_t t = 0; t < m; ++t) {
          stratum[t] = strata_[(replicate[t] * points_ + point[t]) * static_cast<uint64_t>(correlated_) +
                               static_cast<uint64_t>(slot)];
        }
      } else {
        for (uint64_t t = 0; t < m; ++t) {
          key[t] = permutation_key(replicate[t] * dims + static_cast<uint64_t>(d));
        }
        // permute(): the first pass, then passes over the chunk (each vectorised, a sample whose
        // walk has ended kept) while one is not below n. (A per-sample walk here, a branch and a
        // load after the vector stores, cost a quarter of the block.)
        uint64_t walking = 0;
        for (uint64_t t = 0; t < m; ++t) {
          uint64_t x = feistel(point[t], key[t], f);
          x = x >= points ? feistel(x, key[t], f) : x;
          stratum[t] = x;
          walking += x >= points ? 1u : 0u;
        }
        while (walking > 0) {
          walking = 0;
          for (uint64_t t = 0; t < m; ++t) {
            const uint64_t x = stratum[t] >= points ? feistel(stratum[t], key[t], f) : stratum[t];
            stratum[t] = x;
            walking += x >= points ? 1u : 0u;
          }
        }
      }
      for (uint64_t t = 0; t < m; ++t) {
        const double s = static_cast<double>(stratum[t]);
        const double x = (s + column[t]) / count;
        // s + jitter may round up to s + 1: stay inside the stratum (std::nextafter(top, 0) of
        // a positive top is the double one below it).
        const double top = (s + 1.0) / count;
        const double below = std::bit_cast<double>(std::bit_cast<uint64_t>(top) - 1);
        const double inside = x >= top ? below : x;
        // open_unit (std::clamp(x, lo, hi): lo if x < lo, else hi if hi < x, else x).
        constexpr double kLo = 0x1p-53, kHi = 1.0 - 0x1p-53;
        column[t] = inside < kLo ? kLo : (kHi < inside ? kHi : inside);
      }
    }
  }
}

uint64_t Sampler::permutation_key(uint64_t k) const {
  return permutation_keys_.empty() ? stream_key(seed_, kStreamPermutation, k) : permutation_keys_[k];
}

void Sampler::latin_hypercube_point(uint64_t index, double* u) const {
  // Stratum pi_{r,d}(j) of n, jittered uniformly inside it (53-bit jitter: the Philox uniform
  // of stream kStreamSample, the one Monte Carlo would use for this index and dimension); the
  // correlated dimensions take their stratum from the Iman-Conover table.
  const uint64_t r = index % replicates_;  // replicate
  const uint64_t j = index / replicates_;  // point of the replicate
  const uint64_t dims = static_cast<uint64_t>(dimensions_);
  const PhiloxKey key = philox_key(seed_);
  const double n = static_cast<double>(points_);
  Philox4x32Block w{};
  for (int d = 0; d < dimensions_; ++d) {
    const int slot = correlated_ > 0 ? correlated_slot_[static_cast<size_t>(d)] : -1;
    const uint64_t stratum =
        slot >= 0 ? strata_[(r * points_ + j) * static_cast<uint64_t>(correlated_) +
                            static_cast<uint64_t>(slot)]
                  : permute(j, permutation_key(r * dims + static_cast<uint64_t>(d)));
    if (d % 2 == 0) w = sample_words(key, index, static_cast<uint32_t>(d / 2), kStreamSample);
    const double jitter = d % 2 == 0 ? philox_unit53(w.w0, w.w1) : philox_unit53(w.w2, w.w3);
    const double s = static_cast<double>(stratum);
    double x = (s + jitter) / n;
    // s + jitter may round up to s + 1: stay inside the stratum.
    const double top = (s + 1.0) / n;
    if (x >= top) x = std::nextafter(top, 0.0);
    u[d] = open_unit(x);
  }
}

void Sampler::sobol_point(uint64_t index, const uint32_t* point, double* u) const {
  // Each coordinate of the sequence point is Owen scrambled with replicate r's key of its
  // dimension, and the 21 bits below its 32 are the top 21 bits of a Philox word of (seed,
  // index, dimension) in stream kStreamSobolJitter (dimension 2k: w0, 2k + 1: w2): a 53-bit
  // uniform, each point uniform on the unit cube, the set still a net.
  const uint64_t r = index % replicates_;
  const PhiloxKey key = philox_key(seed_);
  const uint32_t* keys = owen_keys_.data() + r * static_cast<uint64_t>(dimensions_);
  Philox4x32Block w{};
  for (int d = 0; d < dimensions_; ++d) {
    if (d % 2 == 0) w = sample_words(key, index, static_cast<uint32_t>(d / 2), kStreamSobolJitter);
    const uint64_t high = owen_scramble(point[d], keys[d]);
    const uint64_t low = (d % 2 == 0 ? w.w0 : w.w2) >> 11;
    u[d] = open_unit(static_cast<double>((high << 21) | low) * 0x1p-53);
  }
}

void Sampler::uniforms(uint64_t index, double* u) const {
  if (dimensions_ == 0) return;
  switch (kind_) {
    case SamplerKind::monte_carlo: {
      const PhiloxKey key = philox_key(seed_);
      for (int d = 0; d < dimensions_; d += 2) {
        const Philox4x32Block w = sample_words(key, index, static_cast<uint32_t>(d / 2), kStreamSample);
        u[d] = open_unit(philox_unit53(w.w0, w.w1));
        if (d + 1 < dimensions_) u[d + 1] = open_unit(philox_unit53(w.w2, w.w3));
      }
      copula_.apply(u);
      break;
    }
    case SamplerKind::latin_hypercube:
      latin_hypercube_point(index, u);
      break;
    case SamplerKind::sobol: {
      // Point j = index / R of Boost.Random's (gray-code ordered) Sobol sequence, point 0 being
      // the origin: Boost's seed(k) positions the engine so that the next read is point k + 1
      // (checked: seed(0) reads 0.5, 0.5, ...), so point j >= 1 is read after seed(j - 1). The
      // first 2^m points of a gray-code Sobol sequence are those of the natural order, a
      // (t, m, s)-net whose every 1-D projection hits each of the 2^m strata once.
      const uint64_t j = index / replicates_;
      ScratchWords scratch(dimensions_);
      uint32_t* point = scratch.data();
      if (j == 0) {
        std::fill(point, point + dimensions_, 0u);
      } else {
        SobolEngine& sobol = sobol_->local();
        sobol.seed(static_cast<uint32_t>(j - 1));
        for (int d = 0; d < dimensions_; ++d) point[d] = static_cast<uint32_t>(sobol());
      }
      sobol_point(index, point, u);
      copula_.apply(u);
      break;
    }
  }
}

void Sampler::uniforms_block(uint64_t first, uint64_t n, double* u, size_t stride) const {
  if (dimensions_ == 0 || n == 0) return;
  ScratchValues scratch(dimensions_);
  double* x = scratch.data();
  // One sample's point from, and back into, the block.
  auto gather = [&](uint64_t j) {
    for (int d = 0; d < dimensions_; ++d) x[d] = u[static_cast<size_t>(d) * stride + j];
  };
  auto scatter = [&](uint64_t j) {
    for (int d = 0; d < dimensions_; ++d) u[static_cast<size_t>(d) * stride + j] = x[d];
  };
  switch (kind_) {
    case SamplerKind::monte_carlo: {
      const PhiloxKey key = philox_key(seed_);
      // Runs of samples whose indices share the high 32 bits: the counters' low words are then
      // consecutive 32-bit integers.
      for (uint64_t j = 0; j < n;) {
        const uint64_t index = first + j;
        const uint64_t to_wrap = (uint64_t{1} << 32) - (index & 0xffffffffu);
        const uint64_t m = std::min({n - j, to_wrap, uint64_t{0xffffffffu}});
        for (int d = 0; d < dimensions_; d += 2) {
          double* u0 = u + static_cast<size_t>(d) * stride + j;
          double* u1 = d + 1 < dimensions_ ? u + static_cast<size_t>(d + 1) * stride + j : nullptr;
          monte_carlo_pair_block(key, static_cast<uint32_t>(index), static_cast<uint32_t>(index >> 32),
                                 static_cast<uint32_t>(d / 2), static_cast<uint32_t>(m), u0, u1);
        }
        j += m;
      }
      if (!copula_.empty()) {
        for (uint64_t j = 0; j < n; ++j) {
          gather(j);
          copula_.apply(x);
          scatter(j);
        }
      }
      break;
    }
    case SamplerKind::latin_hypercube:
      latin_hypercube_block(first, n, u, stride);
      break;
    case SamplerKind::sobol: {
      // The R consecutive samples of one sequence point share it, and consecutive points are
      // consecutive reads of the engine: seed() once (at the block's first point >= 1), then
      // read on. Reading point p after point p - 1 >= 1 gives what seed(p - 1) would (Boost's
      // seed(k) is discard(k) from the start, checked bit for bit by test_counter_rng.cpp).
      SobolEngine& sobol = sobol_->local();
      ScratchWords scratch_point(dimensions_);
      uint32_t* point = scratch_point.data();
      bool loaded = false;
      uint64_t loaded_point = 0;
      for (uint64_t j = 0; j < n; ++j) {
        const uint64_t index = first + j;
        const uint64_t p = index / replicates_;
        if (!loaded || p != loaded_point) {
          if (p == 0) {
            std::fill(point, point + dimensions_, 0u);
          } else {
            // The engine is at point p only when it has just read point p - 1 >= 1.
            if (!loaded || loaded_point == 0 || p != loaded_point + 1) {
              sobol.seed(static_cast<uint32_t>(p - 1));
            }
            for (int d = 0; d < dimensions_; ++d) point[d] = static_cast<uint32_t>(sobol());
          }
          loaded = true;
          loaded_point = p;
        }
        sobol_point(index, point, x);
        copula_.apply(x);
        scatter(j);
      }
      break;
    }
  }
}

}  // namespace h2vtol
