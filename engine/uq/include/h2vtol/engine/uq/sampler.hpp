#pragma once
// Samplers: the d-dimensional uniform point of sample i depends only on (seed, i) -- and, for
// Latin hypercube, on the sample count N, which is part of the study -- so a sample's values do
// not depend on the thread count, the chunking or the process that draws it.
#include <cstdint>
#include <memory>
#include <vector>

#include <boost/random/sobol.hpp>
#include <tbb/enumerable_thread_specific.h>

#include "h2vtol/numerics/random.hpp"

namespace h2vtol {

enum class SamplerKind { monte_carlo, latin_hypercube, sobol };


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

}  // namespace h2vtol
