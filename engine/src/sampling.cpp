#include "h2vtol/engine/sampling.hpp"

#include <Eigen/Cholesky>
#include <algorithm>
#include <boost/math/distributions/normal.hpp>
#include <boost/random/sobol.hpp>
#include <boost/random/taus88.hpp>
#include <boost/random/uniform_01.hpp>
#include <cmath>

#include "h2vtol/engine/fields.hpp"
#include "h2vtol/models/constants.hpp"
#include "h2vtol/models/error.hpp"
#include "h2vtol/models/storage.hpp"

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
  int bits = 1;
  while ((uint64_t{1} << bits) < samples_) ++bits;
  half_bits_ = (bits + 1) / 2;
  if (kind_ == SamplerKind::sobol && dimensions_ > 0) {
    sobol_ = std::make_unique<tbb::enumerable_thread_specific<boost::random::sobol>>(
        boost::random::sobol(static_cast<std::size_t>(dimensions_)));
    for (int d = 0; d < dimensions_; ++d) {
      sobol_shift_.push_back(unit_from_bits(stream_key(seed_, kStreamShift, d)));
    }
  }
}

uint64_t Sampler::permute(uint64_t index, int dimension) const {
  // A balanced Feistel network on 2 * half_bits_ bits is a bijection of [0, 4^half_bits_);
  // cycle-walking (re-applying until the result is < N) restricts it to [0, N).
  const uint64_t mask = (uint64_t{1} << half_bits_) - 1;
  const uint64_t key = stream_key(seed_, kStreamPermutation, static_cast<uint64_t>(dimension));
  uint64_t x = index;
  do {
    uint64_t left = x >> half_bits_;
    uint64_t right = x & mask;
    for (uint64_t round = 0; round < 4; ++round) {
      const uint64_t f = mix64(key ^ (right + (round << 56))) & mask;
      const uint64_t next = left ^ f;
      left = right;
      right = next;
    }
    x = (left << half_bits_) | right;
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

StudySampler::StudySampler(const Study& study, std::vector<int> fields, uint64_t samples,
                           uint64_t seed)
    : study_(study),
      fields_(std::move(fields)),
      sampler_(study.run.sampler, seed, samples, static_cast<int>(fields_.size())) {
  // Correlated fields among those drawn here.
  std::vector<std::string> names;
  for (const RankCorrelation& c : study.correlations) {
    for (const std::string& n : {c.a, c.b}) {
      if (std::find(names.begin(), names.end(), n) == names.end()) names.push_back(n);
    }
  }
  auto local_index = [&](const std::string& path) {
    for (size_t k = 0; k < fields_.size(); ++k) {
      if (study.sampled[fields_[k]].path == path) return static_cast<int>(k);
    }
    return -1;
  };
  for (const std::string& n : names) {
    const int k = local_index(n);
    if (k >= 0) correlated_.push_back(k);
  }
  const int m = static_cast<int>(correlated_.size());
  if (m > 64) throw InputError("at most 64 correlated fields are supported");
  if (m > 1) {
    Eigen::MatrixXd r = Eigen::MatrixXd::Identity(m, m);
    for (const RankCorrelation& c : study.correlations) {
      const int ka = local_index(c.a);
      const int kb = local_index(c.b);
      if (ka < 0 || kb < 0) continue;  // pair split across stages: drawn independently
      const int ia = static_cast<int>(std::find(correlated_.begin(), correlated_.end(), ka) -
                                      correlated_.begin());
      const int ib = static_cast<int>(std::find(correlated_.begin(), correlated_.end(), kb) -
                                      correlated_.begin());
      r(ia, ib) = r(ib, ia) = 2.0 * std::sin(kPi * c.rank / 6.0);
    }
    cholesky_ = r.llt().matrixL();  // positive definiteness is checked by the loader
  } else {
    correlated_.clear();
  }
  for (size_t k = 0; k < fields_.size(); ++k) {
    if (study.sampled[fields_[k]].path == "storage.preset") preset_field_ = static_cast<int>(k);
  }
}

void StudySampler::draw(uint64_t index, double* values) const {
  const int d = dimensions();
  double u[64];
  std::vector<double> heap;
  double* point = u;
  if (d > 64) {
    heap.resize(static_cast<size_t>(d));
    point = heap.data();
  }
  sampler_.uniforms(index, point);
  if (!correlated_.empty()) {
    // Gaussian copula: z = Phi^-1(u), z' = L z, u' = Phi(z').
    static const boost::math::normal_distribution<double> standard;
    const int m = static_cast<int>(correlated_.size());
    double z[64];
    for (int a = 0; a < m; ++a) z[a] = boost::math::quantile(standard, point[correlated_[a]]);
    for (int a = 0; a < m; ++a) {
      double zc = 0.0;
      for (int b = 0; b <= a; ++b) zc += cholesky_(a, b) * z[b];
      point[correlated_[a]] = std::clamp(boost::math::cdf(standard, zc), 0x1p-53, 1.0 - 0x1p-53);
    }
  }
  for (int k = 0; k < d; ++k) values[k] = quantile(study_.sampled[fields_[k]].distribution, point[k]);
}

bool StudySampler::apply(const double* values, ModelParams& params) const {
  bool in_range = true;
  for (size_t k = 0; k < fields_.size(); ++k) {
    const FieldSpec& f = *study_.sampled[fields_[k]].field;
    if (f.type == FieldType::choice) {
      f.set_choice(params, static_cast<int>(values[k]));
    } else {
      in_range = in_range && f.in_range(values[k]);
      f.set_real(params, values[k]);
    }
  }
  if (preset_field_ >= 0 && study_.gravimetric_density_from_preset) {
    params.aircraft.storage.gravimetric_density =
        storage_preset_info(params.aircraft.storage.preset).nominal_gravimetric_density;
  }
  return in_range;
}

}  // namespace h2vtol
