#pragma once
// A study's sampled fields drawn for a sample index: the uniform point of the study's sampler
// (with its rank correlations: a Gaussian copula for monte_carlo and sobol, an Iman-Conover
// rearrangement of the strata for latin_hypercube), the inverse CDFs, and the values applied to
// a parameter copy.
#include <cstddef>
#include <cstdint>
#include <vector>

#include "h2vtol/engine/study/study.hpp"
#include "h2vtol/engine/uq/copula.hpp"
#include "h2vtol/engine/uq/sampler.hpp"

namespace h2vtol {

// The sampled fields of a study, their sampler, their rank correlations, and the mapping from a
// sample index to field values.
class StudySampler {
 public:
  static constexpr uint64_t kStudyReplicates = 0;

  // `fields`: indices into study.sampled that this sampler draws (e.g. only the design stage).
  // `seed`: the stream (a nested study's inner samples take a key of the outer index).
  // `replicates`: R of the sampler (kStudyReplicates: study.run.replicates; a nested study's
  // inner sampler, whose p_success takes a Wilson interval, passes 1). Throws InputError naming
  // study.source_path when the sampler cannot be built (a Latin hypercube whose `samples` is not
  // a multiple of R, or whose stratum table would be too large).
  StudySampler(const Study& study, std::vector<int> fields, uint64_t samples, uint64_t seed,
               uint64_t replicates = kStudyReplicates);

  int dimensions() const { return static_cast<int>(fields_.size()); }
  // Sample i belongs to replicate i % replicates() (1 for monte_carlo: iid samples).
  uint64_t replicates() const { return sampler_.replicates(); }
  // values[k] = the k-th field's value for sample `index` (a choice field: the choice index).
  void draw(uint64_t index, double* values) const;
  // The values of samples first .. first + n - 1 in structure-of-arrays layout: field k of
  // sample first + j in values[k * stride + j] (stride >= n), bit-identical to draw(first + j).
  // The sampler's uniforms_block, then each field's inverse CDF over its column.
  void draw_block(uint64_t first, uint64_t n, double* values, size_t stride) const;
  // The field values of uniform points given by the caller instead of drawn (u[k * stride + j]
  // in (0, 1), already correlated: the copula is not applied here), into values[k * stride + j]:
  // each field's inverse CDF (quantile_block). The sensitivity designs and the rare-event
  // estimators' iso-probabilistic transform.
  void values_of_uniforms(const double* u, uint64_t n, size_t stride, double* values) const;
  // The Gaussian copula of the fields' rank correlations (positions among fields()); empty when
  // none are correlated.
  const GaussianCopula& copula() const { return copula_; }
  // Applies drawn values to a parameter copy. Returns false when a value lies outside its
  // field's allowed range (the sample is then recorded as input_out_of_range).
  bool apply(const double* values, ModelParams& params) const;
  const std::vector<int>& fields() const { return fields_; }

 private:
  const Study& study_;
  std::vector<int> fields_;
  GaussianCopula copula_;
  Sampler sampler_;  // with the correlations of the fields drawn here
  int preset_field_ = -1;  // index into fields_ of storage.preset, when sampled
};

}  // namespace h2vtol
