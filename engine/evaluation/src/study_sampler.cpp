#include "h2vtol/engine/evaluation/study_sampler.hpp"

#include <algorithm>
#include <string>
#include <vector>

#include "h2vtol/engine/study/fields.hpp"
#include "h2vtol/engine/uq/distributions.hpp"
#include "h2vtol/models/error.hpp"
#include "h2vtol/models/storage.hpp"

namespace h2vtol {
namespace {

std::string source_of(const Study& study) {
  return study.source_path.empty() ? std::string("study") : study.source_path;
}

struct Correlated {
  GaussianCopula copula;           // over the positions, among `fields`, of the correlated ones
  std::vector<std::string> names;  // their paths
};

// The correlated fields among `fields` and the Pearson correlation of their normal scores,
// r = 2 sin(pi rho_s / 6) for each rank correlation rho_s of the study (copula.hpp).
Correlated correlated_fields(const Study& study, const std::vector<int>& fields) {
  std::vector<std::string> names;
  for (const RankCorrelation& c : study.correlations) {
    for (const std::string& n : {c.a, c.b}) {
      if (std::find(names.begin(), names.end(), n) == names.end()) names.push_back(n);
    }
  }
  auto local_index = [&](const std::string& path) {
    for (size_t k = 0; k < fields.size(); ++k) {
      if (study.sampled[static_cast<size_t>(fields[k])].path == path) return static_cast<int>(k);
    }
    return -1;
  };
  Correlated out;
  std::vector<int> correlated;
  for (const std::string& n : names) {
    const int k = local_index(n);
    if (k >= 0) {
      correlated.push_back(k);
      out.names.push_back(n);
    }
  }
  const int m = static_cast<int>(correlated.size());
  if (m > 1) {
    Eigen::MatrixXd r = Eigen::MatrixXd::Identity(m, m);
    for (const RankCorrelation& c : study.correlations) {
      const int ka = local_index(c.a);
      const int kb = local_index(c.b);
      if (ka < 0 || kb < 0) continue;  // pair split across stages: drawn independently
      const int ia = static_cast<int>(std::find(correlated.begin(), correlated.end(), ka) -
                                      correlated.begin());
      const int ib = static_cast<int>(std::find(correlated.begin(), correlated.end(), kb) -
                                      correlated.begin());
      r(ia, ib) = r(ib, ia) = spearman_to_pearson(c.rank);
    }
    out.copula = GaussianCopula(std::move(correlated), r);  // positive definite: the loader checks
  } else {
    out.names.clear();
  }
  return out;
}

Sampler make_sampler(const Study& study, const std::vector<int>& fields, uint64_t samples,
                     uint64_t seed, uint64_t replicates, const Correlated& c) {
  const uint64_t r = replicates == StudySampler::kStudyReplicates
                         ? static_cast<uint64_t>(std::max(study.run.replicates, 1))
                         : replicates;
  try {
    return Sampler(study.run.sampler, seed, samples, static_cast<int>(fields.size()), r, c.copula);
  } catch (const InputError& e) {
    // The sampler checks its sizes; the file, and for its Iman-Conover stratum table the
    // correlated fields, are named here.
    std::string named;
    if (std::string_view(e.what()).find("stratum table") != std::string_view::npos) {
      for (const std::string& n : c.names) named += (named.empty() ? " (correlated fields: " : ", ") + n;
      if (!named.empty()) named += ")";
    }
    throw InputError(e.field(), source_of(study) + ": " + e.what() + named);
  }
}

}  // namespace

StudySampler::StudySampler(const Study& study, std::vector<int> fields, uint64_t samples,
                           uint64_t seed, uint64_t replicates)
    : study_(study),
      fields_(std::move(fields)),
      copula_(correlated_fields(study, fields_).copula),
      sampler_(make_sampler(study, fields_, samples, seed, replicates,
                            correlated_fields(study, fields_))) {
  for (size_t k = 0; k < fields_.size(); ++k) {
    if (study.sampled[fields_[k]].path == "storage.preset") preset_field_ = static_cast<int>(k);
  }
}

void StudySampler::draw(uint64_t index, double* values) const {
  const int d = dimensions();
  ScratchValues scratch(d);
  double* point = scratch.data();
  sampler_.uniforms(index, point);  // correlated already
  for (int k = 0; k < d; ++k) values[k] = quantile(study_.sampled[fields_[k]].distribution, point[k]);
}

void StudySampler::draw_block(uint64_t first, uint64_t n, double* values, size_t stride) const {
  const size_t d = fields_.size();
  if (d == 0 || n == 0) return;
  // The uniforms into the columns (correlated already), then each column's inverse CDF in
  // place (quantile_block: vectorised, the same bits as quantile()).
  sampler_.uniforms_block(first, n, values, stride);
  for (size_t k = 0; k < d; ++k) {
    double* column = values + k * stride;
    quantile_block(study_.sampled[static_cast<size_t>(fields_[k])].distribution, column, column,
                   static_cast<size_t>(n));
  }
}

void StudySampler::values_of_uniforms(const double* u, uint64_t n, size_t stride,
                                      double* values) const {
  for (size_t k = 0; k < fields_.size(); ++k) {
    quantile_block(study_.sampled[static_cast<size_t>(fields_[k])].distribution, u + k * stride,
                   values + k * stride, static_cast<size_t>(n));
  }
}

bool StudySampler::apply(const double* values, ModelParams& params) const {
  bool in_range = true;
  for (size_t k = 0; k < fields_.size(); ++k) {
    const FieldSpec& f = *study_.sampled[fields_[k]].field;
    if (f.type == FieldType::real) {
      in_range = in_range && f.in_range(values[k]);
      f.set_real(params, values[k]);
    } else {  // choice index, or an integer from a choice of integers
      f.set_choice(params, static_cast<int>(values[k]));
    }
  }
  if (preset_field_ >= 0 && study_.gravimetric_density_from_preset) {
    params.aircraft.storage.gravimetric_density =
        storage_preset_info(params.aircraft.storage.preset).nominal_gravimetric_density;
  }
  return in_range;
}

}  // namespace h2vtol
