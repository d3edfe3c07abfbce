#pragma once
// Samplers: the d-dimensional uniform point of sample i depends only on (seed, i) -- and, for
// Latin hypercube, on the sample count N and the replicate count R, which are part of the study
// -- so a sample's values do not depend on the thread count, the chunking or the process that
// draws it.
//
// Randomised quasi-Monte Carlo (sobol, latin_hypercube) in R independent replicates: sample i
// belongs to replicate r = i mod R and is point j = i / R of that replicate's own independently
// randomised design (Owen, "Monte Carlo theory, methods and examples", ch. 17: the R replicate
// estimates are iid and unbiased, so a Student t interval on R - 1 degrees of freedom covers the
// mean; the spread of the samples themselves says nothing about the error of a QMC mean).
#include <cstddef>
#include <cstdint>
#include <memory>
#include <vector>

#include <boost/random/sobol.hpp>
#include <tbb/enumerable_thread_specific.h>

#include "h2vtol/engine/uq/copula.hpp"
#include "h2vtol/numerics/random.hpp"

namespace h2vtol {

enum class SamplerKind { monte_carlo, latin_hypercube, sobol };


// n values of type T, on the stack when there are few (the per-sample buffers of the samplers).
template <class T>
class Scratch {
 public:
  explicit Scratch(int n) {
    if (n > kInline) heap_.resize(static_cast<size_t>(n));
  }
  T* data() { return heap_.empty() ? inline_ : heap_.data(); }

 private:
  static constexpr int kInline = 64;
  T inline_[kInline];
  std::vector<T> heap_;
};
using ScratchValues = Scratch<double>;

class Sampler {
 public:
  // The most Iman-Conover stratum table entries (samples x correlated dimensions, 4 bytes each:
  // 512 MiB) a Latin hypercube with correlated dimensions may store.
  static constexpr uint64_t kMaxStratumTable = uint64_t{1} << 27;

  // `samples`: N of the study (Latin hypercube strata); `dimensions`: sampled fields;
  // `replicates`: R independent randomisations (sobol, latin_hypercube; ignored by monte_carlo);
  // `correlation`: the Gaussian copula of the correlated coordinates (empty: none). Monte Carlo
  // and Sobol apply it to each point; Latin hypercube instead rearranges its strata by
  // Iman-Conover, so that each correlated marginal keeps one point per stratum.
  // Throws InputError (field "study.samples") for a Latin hypercube whose N is not a multiple of
  // R, whose N / R is below 2 (R > 1), or whose stratum table would exceed kMaxStratumTable; and
  // (field "study.replicates") for replicates == 0.
  Sampler(SamplerKind kind, uint64_t seed, uint64_t samples, int dimensions, uint64_t replicates,
          const GaussianCopula& correlation = {});

  // Fills u[0..dimensions) with the point of sample `index`, each in [2^-53, 1 - 2^-53], with
  // 53 random bits (the Sobol integers carry 32, jittered below), correlated if asked. The
  // random bits (Monte Carlo uniforms, Latin hypercube jitter, Sobol's 21 low bits) are
  // Philox4x32-10 (numerics/philox.hpp) of the counter (index low 32 bits, index high 32 bits,
  // d / 2, stream) under the key (seed low 32 bits, seed high 32 bits): one call gives
  // dimensions 2k and 2k + 1.
  void uniforms(uint64_t index, double* u) const;

  // The points of samples first .. first + n - 1 in structure-of-arrays layout: dimension d of
  // sample first + j in u[d * stride + j] (stride >= n), bit-identical to uniforms(first + j)
  // for every j, whatever first and n. Monte Carlo computes each dimension pair's Philox calls
  // for the whole block in one loop over j that the compiler vectorises (sampler.cpp); the
  // copula, Latin hypercube and Sobol then go sample by sample.
  void uniforms_block(uint64_t first, uint64_t n, double* u, size_t stride) const;

  int dimensions() const { return dimensions_; }
  SamplerKind kind() const { return kind_; }
  // R: sample i belongs to replicate i % replicates() (1 for Monte Carlo, whose samples are iid;
  // for sobol min(R, N), so that no replicate is empty).
  uint64_t replicates() const { return replicates_; }

 private:
  // Keyed pseudo-random permutation of [0, n) (Feistel network with cycle walking): Latin
  // hypercube strata without storing n indices per dimension. `key` picks the permutation.
  uint64_t permute(uint64_t index, uint64_t key) const;
  uint64_t permutation_key(uint64_t replicate_dimension) const;
  // One sample of a Latin hypercube; one Sobol sample whose raw (unscrambled) 32-bit sequence
  // point is `point` (dimensions_ words). Neither applies the copula.
  void latin_hypercube_point(uint64_t index, double* u) const;
  // latin_hypercube_point of samples first .. first + n - 1 into columns (u[d * stride + j]).
  void latin_hypercube_block(uint64_t first, uint64_t n, double* u, size_t stride) const;
  void sobol_point(uint64_t index, const uint32_t* point, double* u) const;

  SamplerKind kind_;
  uint64_t seed_;
  uint64_t samples_;
  uint64_t replicates_ = 1;
  uint64_t points_ = 1;               // n = N / R: points per Latin hypercube replicate
  int dimensions_;
  int bits_ = 1;                      // Feistel width: 2^bits_ >= n > 2^(bits_ - 1)
  GaussianCopula copula_;             // applied by monte_carlo and sobol
  // Latin hypercube with correlated dimensions: correlated_slot_[d] = the dimension's column in
  // the Iman-Conover stratum table (-1: independent, by the Feistel permutation), and
  // strata_[(r * n + j) * m + a] = the stratum of replicate r's point j in column a.
  std::vector<int> correlated_slot_;
  int correlated_ = 0;                // m
  std::vector<uint32_t> strata_;
  // One Sobol engine per thread (building its direction tables per sample would dominate).
  using SobolEngine = boost::random::sobol_engine<uint32_t, 32, boost::random::default_sobol_table>;
  std::unique_ptr<tbb::enumerable_thread_specific<SobolEngine>> sobol_;
  std::vector<uint32_t> owen_keys_;   // Sobol: per (replicate, dimension)
  // Latin hypercube: the Feistel key of (replicate r, dimension d) at r * dimensions + d,
  // stream_key(seed, kStreamPermutation, r * dimensions + d) computed once (empty when the
  // table would be large: then per point).
  std::vector<uint64_t> permutation_keys_;
};

}  // namespace h2vtol
