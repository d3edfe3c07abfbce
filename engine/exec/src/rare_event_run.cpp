#include "h2vtol/engine/exec/rare_event_run.hpp"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <bit>
#include <chrono>
#include <cmath>
#include <cstring>
#include <limits>
#include <memory>
#include <numeric>

#include "h2vtol/engine/evaluation/kernels.hpp"
#include "h2vtol/engine/evaluation/study_sampler.hpp"
#include "h2vtol/engine/exec/sample_loop.hpp"
#include "h2vtol/engine/study/fields.hpp"
#include "h2vtol/models/error.hpp"
#include "h2vtol/numerics/random.hpp"

namespace h2vtol {
namespace {

constexpr double kLargest = std::numeric_limits<double>::max();
// The uniform clamp of the transform: [2^-53, 1 - 2^-53] (Phi(z) rounds to 0 or 1 past |z| ~ 8.3
// and 38; every inverse CDF is finite inside).
constexpr double kUniformLo = 0x1p-53;
constexpr double kUniformHi = 1.0 - 0x1p-53;

// g(u) of the study through the transform (see the header), in parallel fixed blocks.
class TransformedLimitState {
 public:
  TransformedLimitState(const SampleKernel& kernel, const StudySampler& sampler,
                        const SampleLoop& loop, bool per_point_index)
      : kernel_(kernel), sampler_(sampler), loop_(loop), per_point_index_(per_point_index),
        dim_(sampler.dimensions()), n_out_(static_cast<int>(kernel.outputs().size())) {
    for (int k = 0; k < n_out_; ++k) {
      if (kernel.outputs()[static_cast<size_t>(k)].name == "limit_state") limit_state_ = k;
    }
    if (limit_state_ < 0) throw InputError("the study's kernel has no limit_state output");
    for (int k = 0; k < n_out_; ++k) {
      if (kernel.outputs()[static_cast<size_t>(k)].name.starts_with("margin_")) margins_.push_back(k);
    }
  }

  // Keeps, of the margin columns, those that vary over the probe points (the origin and +-2
  // along each axis): g's positive branch is their minimum (see run_rare_event). Returns the
  // evaluations spent.
  uint64_t probe_margins() {
    const uint64_t n = 2 * static_cast<uint64_t>(dim_) + 1;
    std::vector<double> u(n * static_cast<uint64_t>(dim_), 0.0);
    for (int k = 0; k < dim_; ++k) {
      u[(1 + 2 * static_cast<uint64_t>(k)) * static_cast<uint64_t>(dim_) + static_cast<uint64_t>(k)] = 2.0;
      u[(2 + 2 * static_cast<uint64_t>(k)) * static_cast<uint64_t>(dim_) + static_cast<uint64_t>(k)] = -2.0;
    }
    std::vector<double> x(static_cast<size_t>(dim_) * n), out(static_cast<size_t>(n_out_) * n);
    std::vector<uint8_t> status(n);
    std::vector<uint32_t> failures(n);
    values(u.data(), n, x.data());
    kernel_.evaluate_values(kFormTurbulenceIndex, n, x.data(), n, out.data(), status.data(),
                            failures.data());
    std::vector<int> varying;
    for (const int k : margins_) {
      const double* column = out.data() + static_cast<size_t>(k) * n;
      bool varies = false;
      for (uint64_t j = 1; j < n; ++j) varies = varies || column[j] != column[0];
      // Scaled by its value at the origin when that is > 0: each criterion's g then starts at 1
      // and the subset levels follow the one that falls fastest, not the one that starts lowest.
      if (varies) {
        varying.push_back(k);
        scales_.push_back(column[0] > 0.0 ? 1.0 / column[0] : 1.0);
      }
    }
    margins_ = std::move(varying);
    return n;
  }
  void set_margins(const TransformedLimitState& other) {
    margins_ = other.margins_;
    scales_ = other.scales_;
  }
  // g = the margin column k alone (one criterion's limit state, FORM per failure mode); -1: all.
  void set_only_margin(int k) { only_margin_ = k; }
  const std::string& column_name(int k) const { return kernel_.outputs()[static_cast<size_t>(k)].name; }
  const std::vector<int>& margins() const { return margins_; }

  // The physical values of the points u[j * dim + k] (row-major), values[k * n + j].
  void values(const double* u, uint64_t n, double* values) const {
    std::vector<double> uniforms(static_cast<size_t>(dim_) * n);
    std::vector<double> z(static_cast<size_t>(dim_));
    const GaussianCopula& copula = sampler_.copula();
    const std::vector<int>& positions = copula.dimensions();
    for (uint64_t j = 0; j < n; ++j) {
      const double* uj = u + j * static_cast<uint64_t>(dim_);
      std::copy(uj, uj + dim_, z.begin());
      if (!copula.empty()) {
        const Eigen::MatrixXd& L = copula.cholesky();
        for (size_t i = 0; i < positions.size(); ++i) {
          double s = 0.0;
          for (size_t m = 0; m <= i; ++m) {
            s += L(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(m)) *
                 uj[positions[m]];
          }
          z[static_cast<size_t>(positions[i])] = s;
        }
      }
      for (int k = 0; k < dim_; ++k) {
        uniforms[static_cast<size_t>(k) * n + j] =
            std::clamp(standard_normal_cdf(z[static_cast<size_t>(k)]), kUniformLo, kUniformHi);
      }
    }
    sampler_.values_of_uniforms(uniforms.data(), n, n, values);
  }

  void operator()(const double* u, size_t n, int dim, double* g) const {
    if (dim != dim_) throw std::logic_error("rare-event limit state: dimension mismatch");
    const uint64_t blocks = (n + kRareEventBlock - 1) / kRareEventBlock;
    loop_.execute([&] {
      tbb::parallel_for(tbb::blocked_range<uint64_t>(0, blocks, 1),
                        [&](const tbb::blocked_range<uint64_t>& r) {
                          for (uint64_t b = r.begin(); b != r.end(); ++b) {
                            const uint64_t first = b * kRareEventBlock;
                            const uint64_t nb = std::min<uint64_t>(kRareEventBlock, n - first);
                            block(u + first * static_cast<uint64_t>(dim_), nb, g + first);
                          }
                        });
    });
  }

 private:
  void block(const double* u, uint64_t n, double* g) const {
    std::vector<double> x(static_cast<size_t>(dim_) * n);
    std::vector<double> out(static_cast<size_t>(n_out_) * n);
    std::vector<uint8_t> status(n);
    std::vector<uint32_t> failures(n);
    values(u, n, x.data());
    if (per_point_index_) {
      for (uint64_t j = 0; j < n; ++j) {
        kernel_.evaluate_values(rare_event_point_index(u + j * static_cast<uint64_t>(dim_), dim_),
                                1, x.data() + j, n, out.data() + j, status.data() + j,
                                failures.data() + j);
      }
    } else {
      kernel_.evaluate_values(kFormTurbulenceIndex, n, x.data(), n, out.data(), status.data(),
                              failures.data());
    }
    const double* ls = out.data() + static_cast<size_t>(limit_state_) * n;
    if (only_margin_ >= 0) {
      std::copy_n(out.data() + static_cast<size_t>(only_margin_) * n, n, g);
      return;
    }
    for (uint64_t j = 0; j < n; ++j) {
      double m = ls[j];
      if (m >= 0.0 && !margins_.empty()) {
        m = std::numeric_limits<double>::infinity();
        for (size_t i = 0; i < margins_.size(); ++i) {
          m = std::min(m, scales_[i] * out[static_cast<size_t>(margins_[i]) * n + j]);
        }
      }
      g[j] = m;
    }
  }

  const SampleKernel& kernel_;
  const StudySampler& sampler_;
  const SampleLoop& loop_;
  bool per_point_index_;
  int dim_;
  int n_out_;
  int limit_state_ = -1;
  std::vector<int> margins_;  // the margin columns of g's positive branch
  std::vector<double> scales_;  // 1 / each one's value at the origin
  int only_margin_ = -1;
};

double finite_or_largest(double v, bool* flagged) {
  if (std::isfinite(v)) return v;
  if (flagged) *flagged = true;
  return std::isnan(v) ? 0.0 : std::copysign(kLargest, v);
}

}  // namespace

uint64_t rare_event_point_index(const double* u, int dim) {
  uint64_t h = 0x243f6a8885a308d3ull;
  for (int k = 0; k < dim; ++k) h = mix64(h ^ std::bit_cast<uint64_t>(u[k]));
  return h >> 1;  // a sample index below 2^63
}

void finish_rare_event_result(RareEventRunResult& r) {
  // Never NaN or inf in the result: an estimate or interval end that is not finite is a status
  // (not_finite, with the estimator's own status in the message), the probability's interval
  // then the whole [0, 1] and the probability 0 only as a placeholder the status disowns.
  if (!std::isfinite(r.probability) || !std::isfinite(r.ci95.lo) || !std::isfinite(r.ci95.hi)) {
    r.message = std::string("the ") + estimator_name(r.estimator) +
                " estimate or its interval is not finite (estimator status " +
                rare_event_status_name(r.status) + (r.message.empty() ? "" : ": " + r.message) +
                "); no probability is reported";
    r.status = RareEventStatus::not_finite;
    r.probability = 0.0;
    r.ci95 = {0.0, 1.0};
    r.cov = std::numeric_limits<double>::infinity();
  }
  r.probability = std::clamp(r.probability, 0.0, 1.0);
  r.ci95.lo = std::clamp(r.ci95.lo, 0.0, 1.0);
  r.ci95.hi = std::clamp(r.ci95.hi, 0.0, 1.0);
  if (!std::isfinite(r.cov) || (r.probability == 0.0 && r.estimator != Estimator::form)) {
    r.cov_infinite = true;
    r.cov = kLargest;
    if (r.status == RareEventStatus::converged) {
      r.status = RareEventStatus::no_failures_observed;
      r.message = "no sample failed: the estimate is 0 and its CoV infinite";
    }
  }
  if (r.message.empty() && r.status != RareEventStatus::converged) {
    r.message = rare_event_status_name(r.status);
  }
  r.monte_carlo_cov = r.estimator == Estimator::form ? 0.1 : r.cov;
  if (r.probability > 0.0 && r.probability < 1.0 && !r.cov_infinite && r.monte_carlo_cov > 0.0) {
    r.has_monte_carlo_equivalent = true;
    r.monte_carlo_samples_for_same_cov = monte_carlo_samples_for_cov(r.probability, r.monte_carlo_cov);
    r.monte_carlo_seconds_for_same_cov =
        r.evaluations_per_second > 0 ? r.monte_carlo_samples_for_same_cov / r.evaluations_per_second : 0.0;
  }
}

RareEventRunResult run_rare_event(const Study& study, const RunOptions& options,
                                  int form_max_iterations) {
  const RunParams& run = study.run;
  if (run.estimator == Estimator::monte_carlo) {
    throw InputError(study.source_path + ": study.estimator = \"monte_carlo\" is run by run_study");
  }
  RareEventRunResult r;
  r.kind = run.kind;
  r.estimator = run.estimator;
  r.seed = options.has_seed ? options.seed : static_cast<uint64_t>(run.seed);
  const RareEventStudyParams& p = run.rare_event;

  const std::unique_ptr<SampleKernel> kernel = make_kernel(study, 1, r.seed);
  const StudySampler sampler(study, kernel->input_fields(), 1, r.seed, 1);
  const int dim = sampler.dimensions();
  for (const int f : kernel->input_fields()) {
    const SampledField& sf = study.sampled[static_cast<size_t>(f)];
    r.input_names.push_back(sf.path);
    r.input_units.push_back(sf.field ? std::string(sf.field->unit) : std::string("-"));
  }

  const auto start = std::chrono::steady_clock::now();
  const SampleLoop loop(options.threads);
  r.threads = loop.threads();
  const bool model_streams = run.kind == StudyKind::transition;
  // g(u): the limit state where it is < 0 (a failure); where it is >= 0, the smallest margin of
  // the criteria that vary over the probe points, each scaled by its value at the origin. The limit state, the smallest margin of all,
  // is flat wherever a criterion that no input moves is the smallest (the rotor clearance of the
  // baseline aircraft: 0.2 at the nominal point), which leaves FORM no gradient at the origin
  // and subset simulation ties at its thresholds. The failure set is exactly limit_state < 0.
  TransformedLimitState form_g(*kernel, sampler, loop, false);
  const uint64_t probe_evaluations = form_g.probe_margins();
  TransformedLimitState sampling_g(*kernel, sampler, loop, model_streams);
  sampling_g.set_margins(form_g);
  const LimitStateBatch g_form = [&](const double* u, size_t n, int d, double* g) { form_g(u, n, d, g); };
  const LimitStateBatch g_sampling = [&](const double* u, size_t n, int d, double* g) {
    sampling_g(u, n, d, g);
  };

  SormParams sp;
  sp.form.method = p.form_method == FormMethodChoice::slsqp    ? FormMethod::slsqp
                   : p.form_method == FormMethodChoice::cobyla ? FormMethod::cobyla
                                                               : FormMethod::hlrf;
  sp.form.gradient_step = p.gradient_step;
  sp.form.max_iterations = form_max_iterations;
  validate(sp, dim);

  // FORM for form and importance_sampling (the IS centre).
  // FORM per failure mode: the minimum of the margins has kinks where the smallest criterion
  // changes, which HL-RF follows into the wrong mode; each varying criterion's margin is smooth
  // on its own. The design point is that of the smallest beta among the modes that converged
  // (the likeliest failure mode of the series system); SORM there, on that margin.
  auto run_form = [&] {
    r.has_form = true;
    std::vector<int> modes = form_g.margins();
    if (modes.empty()) modes.push_back(-1);
    int best = -1;
    FormResult best_result;
    uint64_t evaluations = 0;
    auto rank = [](RareEventStatus st) {
      return st == RareEventStatus::converged ? 0 : st == RareEventStatus::max_iterations ? 1 : 2;
    };
    for (const int k : modes) {
      TransformedLimitState gk = form_g;
      gk.set_only_margin(k);
      const LimitStateBatch lb = [&](const double* u, size_t n, int d, double* g) { gk(u, n, d, g); };
      FormResult f = form(lb, dim, sp.form);
      evaluations += f.evaluations;
      r.form_modes.push_back({k >= 0 ? form_g.column_name(k) : std::string("limit_state"), f.status,
                              finite_or_largest(f.beta, nullptr), f.evaluations});
      const bool better = best < 0 || rank(f.status) < rank(best_result.status) ||
                          (rank(f.status) == rank(best_result.status) && f.beta < best_result.beta);
      if (better) {
        best = static_cast<int>(r.form_modes.size()) - 1;
        best_result = std::move(f);
      }
    }
    const FormResult& f = best_result;
    r.form_criterion = r.form_modes[static_cast<size_t>(best)].criterion;
    TransformedLimitState gbest = form_g;
    gbest.set_only_margin(modes[static_cast<size_t>(best)]);
    const LimitStateBatch lbest = [&](const double* u, size_t n, int d, double* g) { gbest(u, n, d, g); };
    r.sorm = f.status == RareEventStatus::converged || f.status == RareEventStatus::max_iterations
                 ? sorm(lbest, dim, f, sp)
                 : SormResult{};
    if (r.sorm.form.design_point.empty()) {  // FORM stopped without a usable design point
      r.sorm.status = f.status;
      r.sorm.message = f.message;
      r.sorm.estimate = f.estimate;
      r.sorm.ci95 = f.ci95;
      r.sorm.evaluations = f.evaluations;
      r.sorm.form = f;
      r.sorm.breitung = r.sorm.hohenbichler_rackwitz = r.sorm.tvedt = f.estimate;
    }
    r.sorm.evaluations += evaluations - f.evaluations;  // the other modes' FORM runs
    r.form_evaluations = evaluations;
    const FormResult& fr = r.sorm.form;
    if (!fr.design_point.empty() && static_cast<int>(fr.design_point.size()) == dim) {
      r.design_point_x.assign(static_cast<size_t>(dim), 0.0);
      form_g.values(fr.design_point.data(), 1, r.design_point_x.data());
    }
    r.importance_ranking.resize(fr.importance_factors.size());
    std::iota(r.importance_ranking.begin(), r.importance_ranking.end(), 0);
    std::stable_sort(r.importance_ranking.begin(), r.importance_ranking.end(), [&](int a, int b) {
      return fr.importance_factors[static_cast<size_t>(a)] > fr.importance_factors[static_cast<size_t>(b)];
    });
    r.sorm.form.beta = finite_or_largest(fr.beta, &r.beta_infinite);
  };

  switch (run.estimator) {
    case Estimator::form: {
      run_form();
      r.status = r.sorm.form.status == RareEventStatus::converged ? r.sorm.status : r.sorm.form.status;
      r.message = r.sorm.form.status == RareEventStatus::converged ? r.sorm.message : r.sorm.form.message;
      r.probability = r.sorm.estimate;  // Tvedt's SORM value (FORM's when SORM cannot answer)
      r.ci95 = {r.probability, r.probability};
      r.cov = 0.0;
      r.evaluations = r.sorm.evaluations;
      break;
    }
    case Estimator::importance_sampling: {
      run_form();
      r.evaluations = r.sorm.evaluations;  // every mode's FORM and the SORM Hessian
      const FormResult& fr = r.sorm.form;
      const bool centred = !fr.design_point.empty() &&
                           std::all_of(fr.design_point.begin(), fr.design_point.end(),
                                       [](double v) { return std::isfinite(v); }) &&
                           (fr.status == RareEventStatus::converged ||
                            fr.status == RareEventStatus::max_iterations);
      if (!centred) {
        r.status = fr.status;
        r.message = std::string("importance sampling needs FORM's design point as its centre; FORM: ") +
                    rare_event_status_name(fr.status) + (fr.message.empty() ? "" : ": " + fr.message);
        r.probability = fr.status == RareEventStatus::failure_everywhere ? 1.0 : finite_or_largest(fr.estimate, nullptr);
        r.ci95 = {r.probability, r.probability};
        break;
      }
      ImportanceSamplingParams ip;
      ip.seed = r.seed;
      ip.target_cov = p.target_cov;
      ip.max_evaluations = static_cast<uint64_t>(p.max_evaluations);
      ip.batch_size = static_cast<uint64_t>(p.batch);
      ip.defensive_fraction = p.defensive_fraction;
      validate(ip);
      r.has_importance_sampling = true;
      r.importance = importance_sampling(g_sampling, dim, fr.design_point, ip);
      r.status = r.importance.status;
      r.message = r.importance.message;
      r.probability = r.importance.estimate;
      r.ci95 = r.importance.ci95;
      r.cov = r.importance.cov;
      r.evaluations += r.importance.evaluations;
      break;
    }
    case Estimator::subset: {
      SubsetParams ss;
      ss.seed = r.seed;
      ss.samples_per_level = static_cast<uint64_t>(p.samples_per_level);
      ss.p0 = p.p0;
      validate(ss);
      r.has_subset = true;
      r.subset = subset_simulation_repeated(g_sampling, dim, ss, p.repetitions);
      r.status = r.subset.status;
      r.message = r.subset.message;
      r.probability = r.subset.estimate;
      r.ci95 = r.subset.ci95;
      r.cov = r.subset.cov;
      r.evaluations = r.subset.evaluations;
      break;
    }
    case Estimator::monte_carlo: break;
  }
  r.evaluations += probe_evaluations;
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  r.evaluations_per_second = r.seconds > 0 ? static_cast<double>(r.evaluations) / r.seconds : 0.0;

  finish_rare_event_result(r);
  return r;
}

}  // namespace h2vtol
