#pragma once
// Robust design optimisation (h2vtol optimize): NLopt searches the design variables of a
// study's [optimize] section for the best robust statistic of an output subject to a chance
// constraint on the probability of success and to quantile, mean and deterministic constraints.
//
// One evaluation of a candidate x: the design variables are set on the study's parameters, the
// nominal design is sized (size_nominal, as a reliability study does, with the loop's tolerance
// tightened to optimize.sizing_tolerance_kg so that the objective is a smooth function of x
// rather than one with steps of the study's 0.01 kg) and flown by the same N inner samples of
// the study's sampled fields for every candidate (common random numbers: the sample points are
// drawn once from (seed, index)), in parallel on TBB, each sample's result stored at its index
// and reduced in index order: an evaluation does not depend on the thread count.
//
// Estimators (sample-average approximation over the N samples):
//  - objective: mean, interpolated quantile (Hyndman-Fan type 7) or mean + k std of an output
//    over the samples that flew (status success or criteria_failed, as `h2vtol run` summarises);
//  - probability of success: the plain indicator estimate successes / N (reported with its
//    Wilson interval) and, for the optimiser (chance_form = "quantile"), the (1 - target)
//    quantile of the per-sample limit state g >= 0; g is the smallest of the relative margins of
//    the success criteria (hydrogen margin / usable hydrogen, power, battery energy,
//    thrust-to-weight, cruise and loiter stall, ground speed), negative exactly when the sample
//    fails (a failure without a continuous margin, the fuel cell curve, counts as g = -1e-6).
//    Under common random numbers g is continuous in x, so the constraint is too;
//  - deterministic constraints on the nominal sized design's metrics.
//
// The chance constraint's bound (optimize.chance_bound, ChanceLevel below): "none" imposes the
// target on the in-sample estimate; "wilson_lower" on the lower end of its 95 % Wilson interval,
// "order_statistic" on a distribution-free count of failures; both turn into a stricter
// required success fraction and a lower quantile level of g, so the constraint stays continuous.
#include <array>
#include <cstdint>
#include <functional>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "h2vtol/engine/evaluation/sample.hpp"
#include "h2vtol/engine/study/outputs.hpp"
#include "h2vtol/engine/study/optimize_spec.hpp"
#include "h2vtol/engine/uq/statistics.hpp"
#include "h2vtol/engine/study/study.hpp"

namespace h2vtol {

// Which part of a run an evaluation belongs to.
enum class OptimizePhase : uint8_t { main = 0, multistart = 1, polish = 2, check = 3 };
inline constexpr int kOptimizePhaseCount = 4;
std::string_view optimize_phase_name(int phase);

// Whether a candidate could be evaluated.
enum class CandidateStatus : uint8_t {
  evaluated = 0,
  sizing_max_iterations = 1,  // the nominal sizing did not converge ...
  sizing_diverged = 2,
  sizing_infeasible = 3,      // ... or the mission cannot be flown at the nominal values
  invalid = 4,                // the models' validators reject the combination of values
  nothing_flew = 5,           // no inner sample flew: the objective has no value
  sizing_no_closure = 6,      // the nominal sizing has no mass closure below the maximum
};
inline constexpr int kCandidateStatusCount = 7;
std::string_view candidate_status_name(int status);

struct Evaluation {
  int index = 0;                 // 1, 2, ... in the order evaluated
  OptimizePhase phase = OptimizePhase::main;
  std::vector<double> x;         // design variable values, field units
  CandidateStatus status = CandidateStatus::evaluated;
  std::string message;           // why not evaluated
  double objective = 0.0;        // the statistic, in the output's unit (0 when not evaluated)
  // Per constraint of the spec: its value in its unit (p_success: the in-sample indicator
  // estimate; 0 when not evaluated) and its normalised violation c (> 0 violated; <= 0 holds):
  //   p_success, chance_form quantile: c = -Q_{1-target}(g);  indicator: c = target - p;
  //   output bounds: c = (value - limit) / |limit| for a max, (limit - value) / |limit| for a
  //   min (divided by 1 when the limit is 0); deterministic: the same divided by the limit.
  std::vector<double> constraint_values;
  std::vector<double> violations;
  double total_violation = 0.0;  // sum of max(0, c); a design not evaluated: 1e6
  bool feasible = false;         // evaluated and every c <= kFeasibilityTolerance
  uint64_t successes = 0;
  uint64_t trials = 0;
  double p_success = 0.0;              // successes / trials
  double limit_state_quantile = 0.0;   // Q_{1-target}(g) (target 0.99 when no p_success constraint)
  double nominal_takeoff_mass_kg = 0.0;
  double hydrogen_loaded_kg = 0.0;
  double seconds = 0.0;                // wall time of the evaluation
};

inline constexpr double kFeasibilityTolerance = 1e-6;

// ---- the chance constraint's bound (formulas in optimize.cpp) ---------------------------------

// The confidence of the bounds and of the check's verdict: 95 %.
inline constexpr double kChanceConfidence = 0.95;

// The lower end of the 95 % Wilson interval at the success fraction p (continuous in p; equal to
// wilson_interval(k, n).lo at p = k / n).
double wilson_lower_bound(double p, double n);
// p* solving wilson_lower_bound(p*, n) = target: p* = target + z sqrt(target (1 - target) / n)
// (may exceed 1: the target is then out of reach at this n).
double wilson_required_level(double target, double n);
// The largest k with P(Binomial(n, 1 - target) <= k) <= 0.05; -1 when even k = 0 is too many
// (target^n > 0.05).
int64_t order_statistic_failures(double target, uint64_t n);
// The smallest N at which the target can be shown with this bound: none, the rule of three
// N >= 3 / (1 - target); wilson_lower, N / (N + z^2) >= target (zero failures); order_statistic,
// target^N <= 0.05.
uint64_t chance_min_samples(double target, ChanceBound bound);

// What the optimiser constrains at N samples.
struct ChanceLevel {
  ChanceBound bound = ChanceBound::none;
  double target = 0.99;
  uint64_t samples = 0;
  bool resolvable = true;               // samples >= chance_min_samples(target, bound)
  uint64_t min_samples = 0;
  double required_p = 0.99;             // successes / N must reach it: target, p*, (N - k) / N
  // g's quantile level: 1 - target (none); m / (N - 1) (wilson_lower, m = N - ceil(p* N) the
  // failures p* allows) or k / (N - 1) (order_statistic): the type 7 quantile that is exactly
  // the (m+1)-th / (k+1)-th smallest g.
  double limit_state_probability = 0.01;
  int64_t failures_allowed = -1;        // wilson_lower m, order_statistic k; -1 for none
};
ChanceLevel chance_level(double target, ChanceBound bound, uint64_t samples);

// Why N samples cannot resolve the study's p_success target, and how many it needs ("" when
// they can, or there is no p_success constraint): names the file, the constraint's line and
// optimize.inner_samples / --samples.
std::string unresolvable_target_message(const Study& study, uint64_t samples);

// The out-of-sample check's verdict on the pooled Wilson interval of the check seeds.
enum class CheckVerdict : uint8_t {
  no_target = 0,         // no p_success constraint
  demonstrated = 1,      // pooled Wilson lower bound >= target
  not_demonstrated = 2,  // the pooled interval contains the target: more check samples needed
  missed = 3,            // pooled Wilson upper bound < target: the design misses it (exit 7)
};
std::string_view check_verdict_name(CheckVerdict verdict);

// Summary statistics of one output over the flown samples of an evaluation.
struct OutputSummary {
  std::string name;
  std::string unit;
  uint64_t count = 0;
  double mean = 0.0, std = 0.0, min = 0.0, max = 0.0;
  std::array<double, 4> quantiles{};  // at kSummaryQuantiles (outputs.hpp): 0.05, 0.5, 0.95, 0.99
};

// An evaluation with the detail a report needs (the best design, the out-of-sample check).
struct DetailedEvaluation {
  Evaluation evaluation;
  Interval wilson{0, 1};
  Interval clopper_pearson{0, 1};
  std::array<uint64_t, kStatusCount> status_counts{};
  std::array<uint64_t, kFailureBitCount> failure_counts{};
  std::vector<OutputSummary> outputs;  // every output, flown samples
};

// Which sample an evaluator flies: the optimiser's inner sample (the chance constraint at
// optimize.chance_bound; an unresolvable target is an InputError) or a check sample (the plain
// estimate against the target: its feasible and violations say whether p_hat >= target).
enum class SampleRole { inner, check };

// The objective and constraints of a study's [optimize] section over a fixed sample set.
class RobustEvaluator {
 public:
  // `samples` inner samples drawn from `seed` (the common random numbers); `threads` 0: all.
  RobustEvaluator(const Study& study, uint64_t samples, uint64_t seed, int threads = 0,
                  SampleRole role = SampleRole::inner);
  ~RobustEvaluator();
  RobustEvaluator(const RobustEvaluator&) = delete;
  RobustEvaluator& operator=(const RobustEvaluator&) = delete;

  // The candidate x (field units, one per variable). Never throws for physics: a design that
  // cannot be sized comes back with its status and a violation of 1e6.
  Evaluation evaluate(std::span<const double> x) const;
  DetailedEvaluation evaluate_detailed(std::span<const double> x) const;

  uint64_t samples() const;
  uint64_t seed() const;
  int threads() const;
  const ChanceLevel& chance() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

struct OptimizeOptions {
  uint64_t inner_samples = 0;   // 0: optimize.inner_samples
  bool has_seed = false;        // override optimize.seed
  uint64_t seed = 0;
  int threads = 0;              // 0: all cores
  int max_evaluations = 0;      // 0: optimize.max_evaluations
  uint64_t check_samples = 0;   // 0: optimize.check_samples
  int check_seeds = 0;          // 0: optimize.check_seeds
  bool check = true;            // run the out-of-sample check
  // Called after each new evaluation (progress).
  std::function<void(const Evaluation&)> on_evaluation;
};

// One NLopt run (the main search, a multistart run, the polish).
struct OptimizeRunRecord {
  OptimizePhase phase = OptimizePhase::main;
  std::string algorithm;        // e.g. "cobyla", "auglag(bobyqa)", "direct_l+penalty"
  int nlopt_result = 0;         // nlopt_result code
  std::string termination;      // its name, e.g. "XTOL_REACHED", "MAXEVAL_REACHED"
  int evaluations = 0;
  std::vector<double> start;    // field units
};

struct OptimizeResult {
  std::vector<Evaluation> history;       // every evaluation in order
  std::vector<OptimizeRunRecord> runs;
  int best = -1;                         // index into history
  bool feasible = false;                 // the best design satisfies every constraint
  std::string message;                   // a sentence for the report
  std::string constraint_handling;       // "native", "auglag", "penalty" or "none"
  uint64_t inner_samples = 0;
  uint64_t seed = 0;
  int threads = 1;
  double seconds = 0.0;                  // the search (without the check)
  DetailedEvaluation best_detail;        // the best design, in-sample
  ChanceLevel chance;                    // the chance constraint at the inner N
  bool has_check = false;
  // The out-of-sample check: the best design flown on check_seeds fresh samples of
  // check_samples each, seed j = stream_key(check base, kStreamCheckSeed, j), the base
  // optimize.check_seed or else the inner seed (independent of the inner sample either way).
  uint64_t check_seed = 0;               // the first check seed ...
  DetailedEvaluation check;              // ... and the best design on it, in detail
  struct CheckRun {
    uint64_t seed = 0;
    uint64_t successes = 0;
    uint64_t trials = 0;
    Interval wilson{0, 1};
    double seconds = 0.0;
  };
  std::vector<CheckRun> checks;          // every check seed
  uint64_t check_successes = 0;          // pooled over the check seeds
  uint64_t check_trials = 0;
  Interval check_wilson{0, 1};           // Wilson 95 % of the pooled estimate
  CheckVerdict check_verdict = CheckVerdict::no_target;
  double check_seconds = 0.0;            // all check seeds
  Study best_study;                      // the study with the best design's values
  const Evaluation& best_evaluation() const { return history.at(static_cast<size_t>(best)); }
};

// Runs the search of the study's [optimize] section. Throws InputError when the study has no
// [optimize] section or the options are bad; never for an infeasible problem (the result then
// has feasible = false, the least infeasible design as best and a message saying so).
OptimizeResult optimize_study(const Study& study, const OptimizeOptions& options);

}  // namespace h2vtol
