#pragma once
// The [optimize] section of a study: design variables with bounds, the robust objective, the
// constraints, the NLopt algorithm and its stop criteria, and the estimators' sample sizes.
// Plain data; the loader (study.cpp) fills it through parse_optimize_table (optimize_parse.hpp)
// and checks it against the rest of the study with finish_optimize_spec.
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "h2vtol/models/field_range.hpp"

namespace h2vtol {

struct FieldSpec;
struct Study;

// NLopt algorithms a study may name (optimize.algorithm, optimize.local_algorithm).
enum class OptimizeAlgorithm {
  cobyla,    // NLOPT_LN_COBYLA: local, derivative-free, inequality constraints natively
  bobyqa,    // NLOPT_LN_BOBYQA: local, quadratic models; constraints through NLOPT_AUGLAG
  sbplx,     // NLOPT_LN_SBPLX: local, Subplex; constraints through NLOPT_AUGLAG
  direct_l,  // NLOPT_GN_DIRECT_L: global, deterministic; constraints by an exact penalty
  isres,     // NLOPT_GN_ISRES: global, evolutionary; inequality constraints natively
  esch,      // NLOPT_GN_ESCH: global, evolutionary; constraints by an exact penalty
  crs2,      // NLOPT_GN_CRS2_LM: global, controlled random search; exact penalty
  none,      // local_algorithm only: no polish
};
inline constexpr int kOptimizeAlgorithmCount = 8;
std::string_view optimize_algorithm_name(OptimizeAlgorithm algorithm);
bool is_global_algorithm(OptimizeAlgorithm algorithm);

// How the probability-of-success constraint reaches the optimiser (optimize.chance_form).
enum class ChanceForm {
  // The (1 - target) empirical quantile (interpolated order statistic, Hyndman-Fan type 7) of
  // the per-sample limit state g >= 0, where g is the smallest relative margin of the success
  // criteria (< 0 exactly when a sample fails): continuous in the design under common random
  // numbers, so local derivative-free optimisers see a slope.
  quantile,
  // The plain estimate successes / N >= target: a step function of the design.
  indicator,
};

// What the chance constraint P(success) >= target is imposed on (optimize.chance_bound). The
// bounds' arithmetic (the stricter level, the failures allowed, the samples needed) lives in
// engine/exec (optimize.hpp: chance_level, chance_min_samples).
enum class ChanceBound {
  // The in-sample estimate itself: successes / N >= target (quantile form: Q_{1-target}(g) >= 0).
  // The optimum sits on its in-sample boundary, so its true P(success) falls below the target
  // about as often as not: no guarantee.
  none,
  // The lower end of the 95 % Wilson interval of successes / N >= target (a one-sided 97.5 %
  // bound); the quantile form constrains Q_{1-p*}(g) >= 0 at the level p* solving
  // wilson_lower(p* N, N) = target.
  wilson_lower,
  // Distribution-free: at most k of the N samples fail, k the largest with
  // P(Binomial(N, 1 - target) <= k) <= 0.05; the quantile form constrains the (k+1)-th smallest
  // g >= 0. At 95 % confidence the true failure probability is below 1 - target.
  order_statistic,
};
inline constexpr int kChanceBoundCount = 3;

// optimize.check_seeds: the out-of-sample check repeated on this many fresh seeds.
inline constexpr int kCheckSeedsDefault = 4;
inline constexpr int kCheckSeedsMin = 1;
inline constexpr int kCheckSeedsMax = 64;

enum class ObjectiveStatistic { mean, quantile, mean_plus_k_std };
enum class OptimizeSense { minimize, maximize };

struct DesignVariable {
  std::string path;                 // dotted field path
  const FieldSpec* field = nullptr;  // a real field of the table
  double min = 0.0;
  double max = 0.0;
  double start = 0.0;
  bool has_start = false;           // false: the study's value of the field
  int line = 0;
};

struct OptimizeObjective {
  int output = 0;  // index of the output (evaluate.hpp's Output)
  ObjectiveStatistic statistic = ObjectiveStatistic::mean;
  double probability = 0.5;  // statistic = quantile
  double k = 0.0;            // statistic = mean_plus_k_std
  OptimizeSense sense = OptimizeSense::minimize;
  int line = 0;
};

enum class ConstraintKind {
  p_success,         // probability of success >= min (target)
  quantile,          // the `probability` quantile of an output, >= min and/or <= max
  mean,              // the mean of an output, >= min and/or <= max
  thrust_to_weight,  // of the nominal sized design (eq. 82), >= min
  wing_loading,      // eq. 81, N/m2, <= max
  stall_speed,       // sqrt(2 m g / (rho S C_L,max)), m/s, <= max
  disk_loading,      // eq. 79, N/m2, <= max
};
std::string_view constraint_kind_name(ConstraintKind kind);

// One bound on one quantity. A table giving both min and max becomes two constraints.
struct OptimizeConstraint {
  ConstraintKind kind = ConstraintKind::p_success;
  int output = -1;            // quantile, mean
  double probability = 0.5;   // quantile
  bool is_max = false;        // true: value <= limit; false: value >= limit
  double limit = 0.0;
  int line = 0;
  std::string name;           // unique, used in reports and HDF5 ("p_success_min", ...)
  std::string unit;
};

struct OptimizeSpec {
  bool present = false;  // the study has an [optimize] section
  OptimizeAlgorithm algorithm = OptimizeAlgorithm::cobyla;
  // The polish (restarts from the best design, after any main algorithm) and, after a global
  // algorithm, the multistart runs. "none": no polish.
  OptimizeAlgorithm local_algorithm = OptimizeAlgorithm::cobyla;
  int polish_runs = 3;             // restarts at most; they stop when one no longer improves
  int multistart = 0;              // extra local runs from Halton points of the box
  int inner_samples = 2000;        // N of the sample-average approximation
  bool has_seed = false;           // false: study.seed
  int seed = 0;                    // the common random numbers of every candidate
  int check_samples = 100000;      // out-of-sample check of the best design, per check seed
  int check_seeds = kCheckSeedsDefault;  // independent check samples (each check_samples)
  bool has_check_seed = false;     // false: the inner seed; the check seeds derive from it
  int check_seed = 0;
  int max_evaluations = 400;       // all phases together
  double max_time_s = 0.0;         // 0: no limit
  // Stop a run when a step moves every variable by less than this share of its range (NLopt
  // xtol_abs on the variables scaled to [0, 1]) ...
  double relative_tolerance = 1e-4;
  // ... or changes the objective by less than this, relative (NLopt ftol_rel). Small by
  // default: a design's mass is mostly fixed mass, so 1e-4 of it is grams of tank.
  double objective_tolerance = 1e-9;
  double initial_step = 0.1;       // first step of local runs, share of each variable's range
  ChanceForm chance_form = ChanceForm::quantile;
  ChanceBound chance_bound = ChanceBound::wilson_lower;
  double penalty_weight = 100.0;   // exact penalty (direct_l, esch, crs2) per unit violation
  double sizing_tolerance_kg = 1e-9;  // the nominal sizing of every candidate (see optimize.hpp)
  std::vector<DesignVariable> variables;
  OptimizeObjective objective;
  std::vector<OptimizeConstraint> constraints;
  int line = 0;
};

// The numeric keys of [optimize], each once: the parser reads them through this table (range
// checked, message "must be in RANGE UNIT NOTE") and `h2vtol fields` lists their ranges and
// defaults (OptimizeSpec's in-class values) from it.
struct OptimizeNumberKey {
  std::string_view key;                       // "polish_runs"
  FieldRange range;
  int OptimizeSpec::*int_member = nullptr;    // an integer key, or
  double OptimizeSpec::*double_member = nullptr;  // a real one
  bool OptimizeSpec::*given_member = nullptr; // set when the key is given (seed, check_seed)
  std::string_view unit = "-";
  std::string_view note = "";                 // after the range in the message
};
std::span<const OptimizeNumberKey> optimize_number_keys();

// Names as written in study files and results: "quantile" / "indicator"; "mean", "quantile",
// "mean_plus_k_std".
std::string_view chance_form_name(ChanceForm form);
// "none" / "wilson_lower" / "order_statistic".
std::string_view chance_bound_name(ChanceBound bound);

// A number as the shortest text that reads back to the same double (targets, limits: a
// target of 0.99999 is never printed as 1).
std::string exact_number_text(double v);
std::string_view objective_statistic_name(ObjectiveStatistic statistic);

// The target of the p_success constraint, 0.99 when there is none (the limit-state quantile
// Q_{1-target}(g) is reported at it).
double p_success_target(const OptimizeSpec& spec);
// The p_success constraint, nullptr when there is none.
const OptimizeConstraint* p_success_constraint(const OptimizeSpec& spec);

// The names of the objective (e.g. "mean takeoff_mass_kg", "q0.95 hydrogen_used_kg").
std::string objective_description(const OptimizeObjective& objective);

// Checks study.optimize against the loaded study (kind reliability, variables not sampled,
// starts inside the bounds) and sets each variable's start that the file left out to the
// study's value. Throws InputError naming `source`, the line and the key. Does nothing when
// !study.optimize.present.
void finish_optimize_spec(Study& study, const std::string& source);

// The [optimize] section as TOML (for study_to_toml); "" when !spec.present.
std::string optimize_spec_toml(const OptimizeSpec& spec);

}  // namespace h2vtol
