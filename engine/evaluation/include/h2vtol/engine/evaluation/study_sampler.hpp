#pragma once
// A study's sampled fields drawn for a sample index: the uniform point of the study's sampler,
// the Gaussian copula of its rank correlations, the inverse CDFs, and the values applied to a
// parameter copy.
#include <cstdint>
#include <vector>

#include "h2vtol/engine/study/study.hpp"
#include "h2vtol/engine/uq/copula.hpp"
#include "h2vtol/engine/uq/sampler.hpp"

namespace h2vtol {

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
  // The Gaussian copula of the correlated fields among those drawn here.
  GaussianCopula copula_;
  int preset_field_ = -1;  // index into fields_ of storage.preset, when sampled
};

}  // namespace h2vtol
