#pragma once
// Samplers: the d-dimensional uniform point of sample i depends only on (seed, i) -- and, for
// Latin hypercube, on the sample count N, which is part of the study -- so a sample's values do
// not depend on the thread count, the chunking or the process that draws it.
#include <cstdint>
#include <memory>
#include <vector>

#include <boost/random/sobol.hpp>
#include <tbb/enumerable_thread_specific.h>

#include <Eigen/Core>

#include "h2vtol/engine/study.hpp"

namespace h2vtol {

// SplitMix64 finaliser: a bijective 64-bit mix (Steele, Lea, Flood 2014).
inline uint64_t mix64(uint64_t x) {
  x += 0x9e3779b97f4a7c15ULL;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
  return x ^ (x >> 31);
}

// A key for (seed, stream, index): distinct streams for sampling, LHS permutations, nesting.
inline uint64_t stream_key(uint64_t seed, uint64_t stream, uint64_t index) {
  return mix64(mix64(mix64(seed) ^ stream) ^ index);
}

// n doubles, on the stack when there are few (the per-sample buffers of the samplers).
class ScratchValues {
 public:
  explicit ScratchValues(int n) {
    if (n > kInline) heap_.resize(static_cast<size_t>(n));
  }
  double* data() { return heap_.empty() ? inline_ : heap_.data(); }

 private:
  static constexpr int kInline = 64;
  double inline_[kInline];
  std::vector<double> heap_;
};

class Sampler {
 public:
  // `samples`: N of the study (Latin hypercube strata); `dimensions`: sampled fields.
  Sampler(SamplerKind kind, uint64_t seed, uint64_t samples, int dimensions);

  // Fills u[0..dimensions) with the point of sample `index`, each in (0, 1).
  void uniforms(uint64_t index, double* u) const;

  int dimensions() const { return dimensions_; }
  SamplerKind kind() const { return kind_; }

 private:
  // Keyed pseudo-random permutation of [0, samples) (Feistel network with cycle walking):
  // Latin hypercube strata without storing N indices per dimension.
  uint64_t permute(uint64_t index, int dimension) const;

  SamplerKind kind_;
  uint64_t seed_;
  uint64_t samples_;
  int dimensions_;
  int bits_ = 1;                      // Feistel width: 2^bits_ >= N > 2^(bits_ - 1)
  std::vector<double> sobol_shift_;   // Cranley-Patterson rotation per dimension
  // One Sobol engine per thread (building its direction tables per sample would dominate).
  std::unique_ptr<tbb::enumerable_thread_specific<boost::random::sobol>> sobol_;
};

// The sampled fields of a study, their sampler, their rank correlations (Gaussian copula), and
// the mapping from a sample index to field values.
class StudySampler {
 public:
  // `fields`: indices into study.sampled that this sampler draws (e.g. only the design stage).
  // `seed_stream` separates the streams of a nested study's outer and inner samples.
  StudySampler(const Study& study, std::vector<int> fields, uint64_t samples, uint64_t seed);

  int dimensions() const { return static_cast<int>(fields_.size()); }
  // values[k] = the k-th field's value for sample `index` (a choice field: the choice index).
  void draw(uint64_t index, double* values) const;
  // Applies drawn values to a parameter copy. Returns false when a value lies outside its
  // field's allowed range (the sample is then recorded as input_out_of_range).
  bool apply(const double* values, ModelParams& params) const;
  const std::vector<int>& fields() const { return fields_; }

 private:
  const Study& study_;
  std::vector<int> fields_;
  Sampler sampler_;
  // Copula: indices (into fields_) of the correlated fields and the Cholesky factor L of their
  // Pearson correlation matrix (from the Spearman ranks, r = 2 sin(pi rho_s / 6)).
  std::vector<int> correlated_;
  Eigen::MatrixXd cholesky_;
  int preset_field_ = -1;  // index into fields_ of storage.preset, when sampled
};

}  // namespace h2vtol
