#pragma once
// `h2vtol run` with study.estimator = form | importance_sampling | subset: P(failure) =
// P(limit_state < 0) of the study's kind (reliability, design_space, transition) estimated in
// standard normal space by the estimators of engine/uq/rare_event.hpp.
//
// The iso-probabilistic transform (Nataf, with the study's Gaussian copula): a standard normal
// point u (one coordinate per sampled field of the kernel, in input_fields() order) becomes
// z = u with the correlated coordinates replaced by L u_c (L = copula().cholesky(), at the
// positions copula().dimensions()), the uniform point Phi(z) clamped into [2^-53, 1 - 2^-53],
// the physical values by each field's inverse CDF (StudySampler::values_of_uniforms), and
// g(u) = the kernel's limit_state column at those values (< 0 exactly when the sample fails).
//
// Randomness inside the model (the transition kind's Dryden turbulence, seeded by the sample
// index evaluate_values is given): FORM/SORM evaluate every point with one fixed index
// (kFormTurbulenceIndex), so g is smooth and the design point is the one conditional on that
// turbulence realisation; importance sampling and subset simulation give each point its own
// index, a hash of the bits of u, so their estimates include the turbulence's randomness and a
// run is reproducible. The reliability and design_space kinds have no such streams.
//
// Each batch of points is evaluated in fixed blocks of kRareEventBlock points with
// tbb::parallel_for, each block into its own slots, inside an arena of RunOptions::threads: the
// result is bit-identical at any thread count.
#include <cstdint>
#include <string>
#include <vector>

#include "h2vtol/engine/exec/run.hpp"
#include "h2vtol/engine/study/study.hpp"
#include "h2vtol/engine/uq/rare_event.hpp"

namespace h2vtol {

inline constexpr uint64_t kRareEventBlock = 256;
// The sample index (turbulence realisation) of every FORM/SORM evaluation of a transition study.
inline constexpr uint64_t kFormTurbulenceIndex = 0;

// The sample index of a point for the sampling estimators: a hash (splitmix64 chain) of the
// bits of its dim coordinates.
uint64_t rare_event_point_index(const double* u, int dim);

struct RareEventRunResult {
  StudyKind kind = StudyKind::reliability;
  Estimator estimator = Estimator::form;
  uint64_t seed = 0;
  int threads = 1;
  // The sampled fields searched (the kernel's input fields), their paths and units.
  std::vector<std::string> input_names, input_units;

  // Every estimator: P(failure) = P(limit_state < 0).
  RareEventStatus status = RareEventStatus::converged;
  std::string message;
  double probability = 0.0;
  Interval ci95;
  double cov = 0.0;            // finite; see cov_infinite
  bool cov_infinite = false;   // no failure seen: the CoV is infinite (cov then 0)
  uint64_t evaluations = 0;    // of the limit state, all stages (FORM before IS included)
  double seconds = 0.0;
  double evaluations_per_second = 0.0;
  // Plain Monte Carlo for the same CoV: N = (1 - p) / (p cov^2), and N at the measured rate.
  // Only where p > 0 and cov > 0 (has_monte_carlo_equivalent); FORM/SORM, whose cov is 0 (an
  // approximation, not a sampling estimate), are compared at a 10 % CoV instead
  // (monte_carlo_cov).
  bool has_monte_carlo_equivalent = false;
  double monte_carlo_cov = 0.0;
  double monte_carlo_samples_for_same_cov = 0.0;
  double monte_carlo_seconds_for_same_cov = 0.0;

  // form (and importance_sampling's FORM stage).
  bool has_form = false;
  SormResult sorm;                   // sorm.form: the FORM result
  std::vector<double> design_point_x;  // the input values at u*
  std::vector<int> importance_ranking;  // inputs by decreasing alpha_i^2
  bool beta_infinite = false;        // beta stored as +-max double (no failure region, ...)
  // FORM is run on each criterion's margin that varies (the failure modes); the design point is
  // the converged mode's of the smallest beta (form_criterion, e.g. "margin_hydrogen").
  struct FormMode {
    std::string criterion;
    RareEventStatus status = RareEventStatus::converged;
    double beta = 0.0;  // finite (+-max double for an infinite one)
    uint64_t evaluations = 0;
  };
  std::vector<FormMode> form_modes;
  std::string form_criterion;
  uint64_t form_evaluations = 0;     // every mode's FORM run (sorm.evaluations adds the Hessian)

  bool has_importance_sampling = false;
  ImportanceSamplingResult importance;

  bool has_subset = false;
  SubsetRepeatedResult subset;
};

// Runs the study's rare-event estimator (study.run.estimator != monte_carlo). RunOptions: seed
// (has_seed/seed) and threads are honoured; samples and chunk are not used. Throws InputError
// for a study that cannot run (a kind without a limit state, bad [rare_event] settings).
// form_max_iterations: the HL-RF iteration limit of each FORM run (FormParams::max_iterations;
// a test of the slow transition kind lowers it).
RareEventRunResult run_rare_event(const Study& study, const RunOptions& options,
                                  int form_max_iterations = 100);

// run_rare_event's last step (exposed for its test): the result then holds no NaN or inf.
// A probability or interval end that is not finite makes the status not_finite (the estimator's
// own status and message kept in the message), the probability 0 and the interval [0, 1]; a
// sampling estimate of 0 makes the CoV infinite (cov_infinite, status no_failures_observed);
// the probability and interval are clamped into [0, 1]; the plain-Monte-Carlo equivalent is
// filled where it exists.
void finish_rare_event_result(RareEventRunResult& r);

}  // namespace h2vtol
