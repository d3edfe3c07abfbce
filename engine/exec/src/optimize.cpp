// Robust design optimisation: the evaluator of a candidate design over common random numbers,
// and the NLopt driver (main search, multistart, polish) around it. See optimize.hpp.
#include "h2vtol/engine/exec/optimize.hpp"

#include <nlopt.h>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <boost/math/distributions/binomial.hpp>
#include <boost/math/distributions/normal.hpp>

#include <algorithm>
#include <cstring>
#include <unordered_map>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <exception>
#include <limits>
#include <memory>
#include <type_traits>
#include <utility>

#include "h2vtol/engine/evaluation/kernels.hpp"
#include "h2vtol/engine/exec/sample_loop.hpp"
#include "h2vtol/engine/exec/tsan.hpp"
#include "h2vtol/engine/study/fields.hpp"
#include "h2vtol/models/error.hpp"
#include "h2vtol/numerics/random.hpp"

namespace h2vtol {

std::string_view optimize_phase_name(int phase) {
  static constexpr std::string_view kNames[kOptimizePhaseCount] = {"main", "multistart", "polish",
                                                                   "check"};
  return kNames[phase];
}

std::string_view candidate_status_name(int status) {
  static constexpr std::string_view kNames[kCandidateStatusCount] = {
      "evaluated", "sizing_max_iterations", "sizing_diverged", "sizing_infeasible", "invalid",
      "nothing_flew", "sizing_no_closure"};
  return kNames[status];
}

namespace {

// A design that cannot be evaluated: its total violation (ranks it below every evaluated one)
// and, for the optimiser, its scaled objective and each constraint's violation.
constexpr double kUnevaluatedViolation = 1e6;
constexpr double kUnevaluatedObjective = 10.0;  // 10 x the start's |objective|
constexpr double kUnevaluatedConstraint = 1.0;
constexpr uint64_t kBlock = 1024;                   // samples per block of the sample loop
constexpr uint64_t kMaxPredrawnValues = 1u << 22;   // 32 MB of sample points

// Hyndman-Fan type 7 quantile of v (reordered): h = (n - 1) q, linear between the order
// statistics around h. A continuous function of the values, so of the design under CRN.
double interpolated_quantile(std::vector<double>& v, double q) {
  if (v.empty()) return 0.0;
  const double h = (static_cast<double>(v.size()) - 1.0) * q;
  const size_t lo = static_cast<size_t>(std::floor(h));
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(lo), v.end());
  const double a = v[lo];
  if (lo + 1 >= v.size()) return a;
  const double b = *std::min_element(v.begin() + static_cast<std::ptrdiff_t>(lo + 1), v.end());
  return a + (h - static_cast<double>(lo)) * (b - a);
}

struct MeanStd {
  double mean = 0.0;
  double std = 0.0;
};
MeanStd mean_std(const std::vector<double>& v) {
  MeanStd m;
  if (v.empty()) return m;
  double sum = 0.0;
  for (double x : v) sum += x;
  m.mean = sum / static_cast<double>(v.size());
  if (v.size() < 2) return m;
  double ss = 0.0;
  for (double x : v) ss += (x - m.mean) * (x - m.mean);
  m.std = std::sqrt(ss / static_cast<double>(v.size() - 1));
  return m;
}

// The two-sided (1 - alpha) normal quantile z of the Wilson interval (1.959963984540054 at 95 %).
double wilson_z() {
  static const double z =
      boost::math::quantile(boost::math::normal_distribution<double>(), 1.0 - (1.0 - kChanceConfidence) / 2.0);
  return z;
}

// The check seeds' stream in stream_key (numerics/random.hpp): apart from the sampler's and the
// kernels' small stream numbers ("check" in ASCII).
constexpr uint64_t kStreamCheckSeed = 0x636865636bull;

// A target written in decimal is its binary double, off by at most half an ulp of 1 (0.9 is
// 0.9 - 2e-17: 3 / (1 - 0.9) computes as 30.000000000000007, 3 / (1 - 0.99999) as 300000.0000014,
// whose ceilings would ask for one sample too many): the tests of N allow this much.
constexpr double kTargetSlack = 4e-16;

}  // namespace

// ---------------------------------------------------------------------------------------------
// The chance constraint's bound

// Wilson (1927): the 95 % interval is {p : (p_hat - p)^2 <= z^2 p (1 - p) / n}, whose lower root
//   L = (p_hat + z^2 / (2n) - z sqrt(p_hat (1 - p_hat) / n + z^2 / (4 n^2))) / (1 + z^2 / n)
// (statistics.cpp's wilson_interval, here for a real p_hat).
double wilson_lower_bound(double p, double n) {
  const double z = wilson_z();
  const double z2 = z * z;
  const double lo = (p + z2 / (2.0 * n) - z * std::sqrt(p * (1.0 - p) / n + z2 / (4.0 * n * n))) /
                    (1.0 + z2 / n);
  return std::clamp(lo, 0.0, 1.0);
}

// The inverse of the lower root: L = target solves (p_hat - target)^2 = z^2 target (1 - target) / n
// with p_hat >= target, so p* = target + z sqrt(target (1 - target) / n). wilson_lower_bound is
// increasing in p_hat, so wilson_lower(k, n) >= target exactly when k / n >= p*.
double wilson_required_level(double target, double n) {
  return target + wilson_z() * std::sqrt(target * (1.0 - target) / n);
}

// Order-statistic (distribution-free) bound: under H0 "P(fail) >= 1 - target" the failure count
// F ~ Binomial(n, q >= 1 - target) has P(F <= k) <= P(Binomial(n, 1 - target) <= k) (the cdf
// falls as q grows); so "F <= k" with that cdf <= 0.05 rejects H0 at 95 %: the true failure
// probability is below 1 - target. k is the largest such count, found by bisection (the cdf
// rises with k); -1 when P(F <= 0) = target^n > 0.05.
int64_t order_statistic_failures(double target, uint64_t n) {
  const double alpha = 1.0 - kChanceConfidence;
  const boost::math::binomial_distribution<double> failures(static_cast<double>(n), 1.0 - target);
  auto cdf = [&](int64_t k) { return boost::math::cdf(failures, static_cast<double>(k)); };
  if (cdf(0) > alpha) return -1;
  int64_t lo = 0, hi = static_cast<int64_t>(n);  // cdf(lo) <= alpha; cdf(n) = 1 > alpha
  while (hi - lo > 1) {
    const int64_t mid = lo + (hi - lo) / 2;
    (cdf(mid) <= alpha ? lo : hi) = mid;
  }
  return lo;
}

uint64_t chance_min_samples(double target, ChanceBound bound) {
  const double q = 1.0 - target;
  const double z2 = wilson_z() * wilson_z();
  // Whether n resolves the target (zero failures suffice), and the closed-form first guess.
  std::function<bool(double)> ok;
  double guess = 1.0;
  switch (bound) {
    case ChanceBound::none:  // rule of three: zero failures in n show P(fail) <= 3 / n at 95 %
      guess = 3.0 / q;
      ok = [q](double n) { return 3.0 / n <= q + kTargetSlack; };
      break;
    case ChanceBound::wilson_lower:  // wilson_lower(n, n) = n / (n + z^2) >= target
      guess = z2 * target / q;
      ok = [=](double n) { return n / (n + z2) >= target - kTargetSlack; };
      break;
    case ChanceBound::order_statistic:  // target^n <= 0.05: n >= ln 0.05 / ln target
      guess = std::log(1.0 - kChanceConfidence) / std::log(target);
      ok = [=](double n) { return std::pow(target, n) <= 1.0 - kChanceConfidence; };
      break;
  }
  if (!(guess < 1e15)) return std::numeric_limits<uint64_t>::max();
  double n = std::max(1.0, std::ceil(guess));
  for (int step = 0; step < 8 && !ok(n); ++step) n += 1.0;  // the smallest n that does
  for (int step = 0; step < 8 && n > 1.0 && ok(n - 1.0); ++step) n -= 1.0;
  return static_cast<uint64_t>(n);
}

ChanceLevel chance_level(double target, ChanceBound bound, uint64_t samples) {
  ChanceLevel c;
  c.bound = bound;
  c.target = target;
  c.samples = samples;
  c.min_samples = chance_min_samples(target, bound);
  c.resolvable = samples >= c.min_samples;
  const double n = static_cast<double>(samples);
  switch (bound) {
    case ChanceBound::none:
      c.required_p = target;
      c.limit_state_probability = 1.0 - target;
      break;
    case ChanceBound::wilson_lower: {
      // successes / N >= p*: at most m = N - ceil(p* N) failures. The quantile form constrains
      // Q_{1-p*}(g) rounded down to the order statistic the count allows, g_(m+1) (the type 7
      // quantile at (N - 1) q = m): its interpolation between g_(m+1) and g_(m+2) would accept
      // m + 1 failures, which p_hat >= p* then rejects, and the optimum would stop short of the
      // boundary. Still continuous in x under common random numbers.
      c.required_p = std::min(1.0, wilson_required_level(target, n));
      const double needed = std::min(n, std::ceil(c.required_p * n));
      c.failures_allowed = static_cast<int64_t>(n - needed);
      c.limit_state_probability = samples > 1 ? static_cast<double>(c.failures_allowed) / (n - 1.0) : 0.0;
      break;
    }
    case ChanceBound::order_statistic:
      c.failures_allowed = order_statistic_failures(target, samples);
      c.required_p = static_cast<double>(static_cast<int64_t>(samples) - std::max<int64_t>(0, c.failures_allowed)) / n;
      // Type 7 at h = (N - 1) q = k: exactly the (k+1)-th smallest g.
      c.limit_state_probability =
          samples > 1 ? static_cast<double>(std::max<int64_t>(0, c.failures_allowed)) / (n - 1.0) : 0.0;
      break;
  }
  return c;
}

std::string unresolvable_target_message(const Study& study, uint64_t samples) {
  const OptimizeSpec& spec = study.optimize;
  const OptimizeConstraint* p = p_success_constraint(spec);
  if (!p) return "";
  const ChanceLevel c = chance_level(p->limit, spec.chance_bound, samples);
  if (c.resolvable) return "";
  const std::string t = exact_number_text(p->limit);
  const double n = static_cast<double>(samples);
  std::string why;
  switch (spec.chance_bound) {
    case ChanceBound::none:
      why = "by the rule of three, zero failures in N samples show P(fail) <= 3 / N at 95 % "
            "confidence, here 3 / " + std::to_string(samples) + " = " + exact_number_text(3.0 / n) +
            " > 1 - target; it needs N >= 3 / (1 - target), N >= " + std::to_string(c.min_samples);
      break;
    case ChanceBound::wilson_lower:
      why = "with chance_bound = \"wilson_lower\" even zero failures give a Wilson lower 95 % bound "
            "N / (N + z^2) = " + exact_number_text(wilson_lower_bound(1.0, n)) +
            " < target; it needs N >= " + std::to_string(c.min_samples) +
            " (the N at which zero failures give a Wilson lower bound >= target)";
      break;
    case ChanceBound::order_statistic:
      why = "with chance_bound = \"order_statistic\" even zero failures do not show P(fail) < 1 - "
            "target at 95 % confidence (P(no failure) = target^N = " +
            exact_number_text(std::pow(p->limit, n)) + " > 0.05); it needs N >= " +
            std::to_string(c.min_samples) + " (target^N <= 0.05)";
      break;
  }
  const std::string file = study.source_path.empty() ? std::string("study") : study.source_path;
  return file + ":" + std::to_string(p->line) + ": optimize.constraints p_success min = " + t +
         ": the target cannot be resolved by N = " + std::to_string(samples) +
         " inner samples (optimize.inner_samples / --samples): " + why +
         (c.min_samples > 10000000u ? " (above the largest allowed, 10000000: lower the target)" : "");
}

std::string_view check_verdict_name(CheckVerdict v) {
  static constexpr std::string_view kNames[] = {"no target", "demonstrated", "not demonstrated",
                                                "missed"};
  return kNames[static_cast<int>(v)];
}

// ---------------------------------------------------------------------------------------------
// Evaluator

struct RobustEvaluator::Impl {
  Study study;  // owned: the sampler refers to it
  OptimizeSpec spec;
  ModelParams base;
  uint64_t samples = 0;
  uint64_t seed = 0;
  int threads = 1;
  std::shared_ptr<const StudySampler> sampler;
  std::vector<double> points;   // predrawn sample values [sample][dimension], when small
  double target = 0.99;         // the p_success constraint's target (0.99 without one)
  ChanceLevel chance;           // what the chance constraint is imposed on at this N
  std::vector<int> needed;      // outputs the objective and the constraints read
  std::unique_ptr<SampleLoop> loop;

  Impl(const Study& s, uint64_t n, uint64_t sd, int t, SampleRole role)
      : study(s), spec(s.optimize), samples(n), seed(sd) {
    if (!spec.present) {
      throw InputError((study.source_path.empty() ? std::string("study") : study.source_path) +
                       ": has no [optimize] section; `h2vtol optimize` needs one (see "
                       "studies/robust_design.toml)");
    }
    if (samples < 1) throw InputError("--samples (inner samples) must be >= 1");
    target = p_success_target(spec);
    // The check (and a study without a p_success constraint) reads the plain estimate.
    const bool bounded = role == SampleRole::inner && p_success_constraint(spec) != nullptr;
    chance = chance_level(target, bounded ? spec.chance_bound : ChanceBound::none, samples);
    if (bounded && !chance.resolvable) {
      throw InputError(unresolvable_target_message(study, samples));
    }
    loop = std::make_unique<SampleLoop>(t);
    threads = loop->threads();
    base = study;
    // Every candidate is sized to a tight tolerance: the loop's default (0.01 kg) would make the
    // objective a staircase of the design variables.
    base.sizing.tolerance_kg = std::min(study.sizing.tolerance_kg, spec.sizing_tolerance_kg);
    base.sizing.max_iterations = kMaxSizingIterations;
    // One randomisation (the optimiser's estimates are over the whole inner sample).
    sampler = std::make_shared<const StudySampler>(study, all_sampled_fields(study), samples, seed, 1);
    for (const OptimizeConstraint& c : spec.constraints) {
      if (c.output >= 0) needed.push_back(c.output);
    }
    needed.push_back(spec.objective.output);
    std::sort(needed.begin(), needed.end());
    needed.erase(std::unique(needed.begin(), needed.end()), needed.end());
    const uint64_t d = static_cast<uint64_t>(sampler->dimensions());
    if (d > 0 && samples * d <= kMaxPredrawnValues) {
      points.resize(samples * d);
      loop->execute([&] {
        tbb::parallel_for(tbb::blocked_range<uint64_t>(0, samples, 1024),
                          [&](const tbb::blocked_range<uint64_t>& range) {
                            tsan::acquire();
                            for (uint64_t i = range.begin(); i != range.end(); ++i) {
                              sampler->draw(i, points.data() + i * d);
                            }
                            tsan::release();
                          });
      });
    }
  }

  int needed_slot(int output) const {
    return static_cast<int>(std::find(needed.begin(), needed.end(), output) - needed.begin());
  }

  ModelParams params_of(std::span<const double> x) const {
    ModelParams p = base;
    for (size_t k = 0; k < spec.variables.size(); ++k) spec.variables[k].field->set_real(p, x[k]);
    return p;
  }

  DetailedEvaluation run(std::span<const double> x, bool detailed) const {
    const auto start = std::chrono::steady_clock::now();
    DetailedEvaluation out;
    Evaluation& e = out.evaluation;
    if (x.size() != spec.variables.size()) {
      throw InputError("optimize: " + std::to_string(x.size()) + " values for " +
                       std::to_string(spec.variables.size()) + " design variables");
    }
    e.x.assign(x.begin(), x.end());
    const size_t n_con = spec.constraints.size();
    e.constraint_values.assign(n_con, 0.0);
    e.violations.assign(n_con, kUnevaluatedConstraint);
    e.total_violation = kUnevaluatedViolation;
    auto finish = [&]() -> DetailedEvaluation {
      e.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      return out;
    };

    const ModelParams p = params_of(x);
    try {
      validate(p.aircraft);
      validate(p.mission);
      validate(p.sizing);
      validate(p.atmosphere);
    } catch (const InputError& error) {
      e.status = CandidateStatus::invalid;
      e.message = error.what();
      return finish();
    }
    // A candidate whose values break a relation between fields (e.g. a cruise speed above the
    // transition's airspeed limit, found only when the simulated transition is built) is an
    // invalid candidate, never an aborted search.
    NominalDesign design;
    try {
      design = size_nominal(p);
    } catch (const InputError& error) {
      e.status = CandidateStatus::invalid;
      e.message = error.what();
      return finish();
    }
    e.nominal_takeoff_mass_kg = design.sizing.masses.total_kg;
    e.hydrogen_loaded_kg = design.hydrogen_loaded_kg;
    switch (design.sizing.status) {
      case SizingStatus::converged: break;
      case SizingStatus::max_iterations: e.status = CandidateStatus::sizing_max_iterations; break;
      case SizingStatus::diverged: e.status = CandidateStatus::sizing_diverged; break;
      case SizingStatus::infeasible: e.status = CandidateStatus::sizing_infeasible; break;
      case SizingStatus::no_closure: e.status = CandidateStatus::sizing_no_closure; break;
    }
    if (e.status != CandidateStatus::evaluated) {
      e.message = "the nominal sizing ended " +
                  std::string(sizing_status_name(design.sizing.status));
      e.nominal_takeoff_mass_kg = 0.0;
      e.hydrogen_loaded_kg = 0.0;
      return finish();
    }

    // The inner sample through the sample loop: per-sample status, limit state and the outputs
    // that are needed, at their index, and the detailed statistics added in index order
    // (deterministic whatever the thread count).
    const uint64_t n = samples;
    const ReliabilityKernel kernel(study, design, sampler, &points);
    const int d = sampler->dimensions();
    std::vector<uint8_t> status(n);
    std::vector<double> g(n);
    std::vector<std::vector<double>> values(needed.size(), std::vector<double>(n));
    std::vector<Moments> moments(detailed ? kOutputCount : 0);
    std::vector<QuantileSketch> sketches(detailed ? kOutputCount : 0);
    struct Slot {
      std::vector<double> outputs;    // [output][row], detailed only
      std::vector<uint32_t> failures;
      std::vector<double> inputs;     // [input][row]
      std::vector<double> columns;    // [output][row]
    };
    std::vector<Slot> slots(static_cast<size_t>(loop->slots()));
    loop->run(
        n, kBlock,
        [&](int slot, uint64_t first, uint64_t rows) {
          Slot& b = slots[static_cast<size_t>(slot)];
          // The block in columns (the kernel's batch form where it has one).
          b.inputs.resize(static_cast<size_t>(d) * rows);
          b.columns.resize(kernel.outputs().size() * rows);
          b.failures.resize(rows);
          kernel.evaluate_block(first, rows, b.inputs.data(), b.columns.data(), rows,
                                status.data() + first, b.failures.data(), g.data() + first);
          for (size_t k = 0; k < needed.size(); ++k) {
            const double* column = b.columns.data() + static_cast<size_t>(needed[k]) * rows;
            std::copy(column, column + rows, values[k].data() + first);
          }
          if (detailed) {
            b.outputs.assign(b.columns.begin(),
                             b.columns.begin() + static_cast<std::ptrdiff_t>(kOutputCount * rows));
          }
        },
        [&](int slot, uint64_t first, uint64_t rows) {
          if (!detailed) return;
          const Slot& b = slots[static_cast<size_t>(slot)];
          for (uint64_t j = 0; j < rows; ++j) {  // statistics in index order
            const int st = status[first + j];
            ++out.status_counts[st];
            for (int bit = 0; bit < kFailureBitCount; ++bit) {
              if (b.failures[j] & (1u << bit)) ++out.failure_counts[bit];
            }
            if (!flown(static_cast<SampleStatus>(st))) continue;
            for (int k = 0; k < kOutputCount; ++k) {
              const double y = b.outputs[static_cast<size_t>(k) * rows + j];
              moments[k].add(y);
              sketches[k].add(y);
            }
          }
        });

    for (uint64_t i = 0; i < n; ++i) {
      if (status[i] == static_cast<uint8_t>(SampleStatus::success)) ++e.successes;
    }
    e.trials = n;
    e.p_success = static_cast<double>(e.successes) / static_cast<double>(n);
    {
      // The limit state's statistic the chance constraint reads: the (k+1)-th smallest g
      // (order_statistic), else the type 7 quantile at 1 - target or 1 - p* (wilson_lower).
      std::vector<double> gs = g;
      if (chance.failures_allowed >= 0) {
        const auto kth = gs.begin() + static_cast<std::ptrdiff_t>(chance.failures_allowed);
        std::nth_element(gs.begin(), kth, gs.end());
        e.limit_state_quantile = *kth;
      } else {
        e.limit_state_quantile = interpolated_quantile(gs, chance.limit_state_probability);
      }
    }
    // Flown values of an output (the objective and output constraints read these).
    auto flown_values = [&](int output) {
      const std::vector<double>& all = values[static_cast<size_t>(needed_slot(output))];
      std::vector<double> f;
      f.reserve(n);
      for (uint64_t i = 0; i < n; ++i) {
        if (flown(static_cast<SampleStatus>(status[i]))) f.push_back(all[i]);
      }
      return f;
    };

    if (detailed) {
      out.wilson = wilson_interval(e.successes, e.trials);
      out.clopper_pearson = clopper_pearson_interval(e.successes, e.trials);
      for (int k = 0; k < kOutputCount; ++k) {
        OutputSummary s;
        s.name = output_name(k);
        s.unit = output_unit(k);
        s.count = moments[k].count;
        s.mean = moments[k].mean;
        s.std = moments[k].std();
        s.min = moments[k].min;
        s.max = moments[k].max;
        for (size_t j = 0; j < kSummaryQuantiles.size(); ++j) {
          s.quantiles[j] = sketches[k].quantile(kSummaryQuantiles[j]);
        }
        out.outputs.push_back(std::move(s));
      }
    }

    std::vector<double> objective_values = flown_values(spec.objective.output);
    if (objective_values.empty()) {
      e.status = CandidateStatus::nothing_flew;
      e.message = "no inner sample flew (every one failed before the mission)";
      return finish();
    }
    const OptimizeObjective& o = spec.objective;
    switch (o.statistic) {
      case ObjectiveStatistic::mean: e.objective = mean_std(objective_values).mean; break;
      case ObjectiveStatistic::quantile:
        e.objective = interpolated_quantile(objective_values, o.probability);
        break;
      case ObjectiveStatistic::mean_plus_k_std: {
        const MeanStd m = mean_std(objective_values);
        e.objective = m.mean + o.k * m.std;
        break;
      }
    }

    const Metrics& metrics = design.sizing.metrics;
    e.total_violation = 0.0;
    for (size_t j = 0; j < n_con; ++j) {
      const OptimizeConstraint& c = spec.constraints[j];
      double value = 0.0;
      double violation = 0.0;
      // (value - limit) / scale for an upper bound, (limit - value) / scale for a lower one.
      auto bound = [&](double scale) {
        return (c.is_max ? value - c.limit : c.limit - value) / scale;
      };
      switch (c.kind) {
        case ConstraintKind::p_success:
          value = e.p_success;
          // quantile form: -Q(g) at the bound's level; indicator: the required fraction - p.
          violation = spec.chance_form == ChanceForm::quantile ? -e.limit_state_quantile
                                                               : chance.required_p - e.p_success;
          break;
        case ConstraintKind::quantile:
        case ConstraintKind::mean: {
          std::vector<double> f = flown_values(c.output);
          value = c.kind == ConstraintKind::mean ? mean_std(f).mean
                                                 : interpolated_quantile(f, c.probability);
          violation = bound(std::abs(c.limit) > 0.0 ? std::abs(c.limit) : 1.0);
          break;
        }
        case ConstraintKind::thrust_to_weight:
          value = metrics.thrust_to_weight;
          violation = bound(c.limit);
          break;
        case ConstraintKind::wing_loading:
          value = metrics.wing_loading_N_m2;
          violation = bound(c.limit);
          break;
        case ConstraintKind::stall_speed:
          value = metrics.stall_speed_m_s;
          violation = bound(c.limit);
          break;
        case ConstraintKind::disk_loading:
          value = metrics.disk_loading_N_m2;
          violation = bound(c.limit);
          break;
      }
      e.constraint_values[j] = value;
      e.violations[j] = violation;
      e.total_violation += std::max(0.0, violation);
    }
    e.feasible = std::all_of(e.violations.begin(), e.violations.end(),
                             [](double c) { return c <= kFeasibilityTolerance; });
    // The chance constraint holds in-sample only when the indicator estimate reaches the
    // required fraction (the target, p*, or (N - k) / N): failures without a continuous margin
    // (-kMarginlessFailure) lie within the tolerance of the quantile form and must not pass.
    for (size_t j = 0; j < n_con; ++j) {
      const OptimizeConstraint& c = spec.constraints[j];
      if (c.kind == ConstraintKind::p_success && e.p_success < chance.required_p) e.feasible = false;
    }
    return finish();
  }
};

RobustEvaluator::RobustEvaluator(const Study& study, uint64_t samples, uint64_t seed, int threads,
                                 SampleRole role)
    : impl_(std::make_unique<Impl>(study, samples, seed, threads, role)) {}
RobustEvaluator::~RobustEvaluator() = default;

Evaluation RobustEvaluator::evaluate(std::span<const double> x) const {
  return impl_->run(x, false).evaluation;
}
DetailedEvaluation RobustEvaluator::evaluate_detailed(std::span<const double> x) const {
  return impl_->run(x, true);
}
uint64_t RobustEvaluator::samples() const { return impl_->samples; }
uint64_t RobustEvaluator::seed() const { return impl_->seed; }
int RobustEvaluator::threads() const { return impl_->threads; }
const ChanceLevel& RobustEvaluator::chance() const { return impl_->chance; }

// ---------------------------------------------------------------------------------------------
// The NLopt driver

namespace {

nlopt_algorithm nlopt_code(OptimizeAlgorithm a) {
  switch (a) {
    case OptimizeAlgorithm::cobyla: return NLOPT_LN_COBYLA;
    case OptimizeAlgorithm::bobyqa: return NLOPT_LN_BOBYQA;
    case OptimizeAlgorithm::sbplx: return NLOPT_LN_SBPLX;
    case OptimizeAlgorithm::direct_l: return NLOPT_GN_DIRECT_L;
    case OptimizeAlgorithm::isres: return NLOPT_GN_ISRES;
    case OptimizeAlgorithm::esch: return NLOPT_GN_ESCH;
    case OptimizeAlgorithm::crs2: return NLOPT_GN_CRS2_LM;
    case OptimizeAlgorithm::none: break;
  }
  return NLOPT_LN_COBYLA;
}

bool native_constraints(OptimizeAlgorithm a) {
  return a == OptimizeAlgorithm::cobyla || a == OptimizeAlgorithm::isres;
}

// How a run treats the constraints.
enum class Handling { none, native, auglag, penalty };

Handling handling_of(OptimizeAlgorithm a, bool has_constraints) {
  if (!has_constraints) return Handling::none;
  if (native_constraints(a)) return Handling::native;
  return is_global_algorithm(a) ? Handling::penalty : Handling::auglag;
}

std::string nlopt_result_text(nlopt_result r) {
  switch (r) {
    case NLOPT_SUCCESS: return "SUCCESS";
    case NLOPT_STOPVAL_REACHED: return "STOPVAL_REACHED";
    case NLOPT_FTOL_REACHED: return "FTOL_REACHED";
    case NLOPT_XTOL_REACHED: return "XTOL_REACHED";
    case NLOPT_MAXEVAL_REACHED: return "MAXEVAL_REACHED";
    case NLOPT_MAXTIME_REACHED: return "MAXTIME_REACHED";
    case NLOPT_FAILURE: return "FAILURE";
    case NLOPT_INVALID_ARGS: return "INVALID_ARGS";
    case NLOPT_OUT_OF_MEMORY: return "OUT_OF_MEMORY";
    case NLOPT_ROUNDOFF_LIMITED: return "ROUNDOFF_LIMITED";
    case NLOPT_FORCED_STOP: return "FORCED_STOP";
    default: return "UNKNOWN";
  }
}

// Radical inverse of `index` in base `base` (Halton points for the multistart).
double radical_inverse(uint64_t index, uint64_t base) {
  double result = 0.0;
  double f = 1.0 / static_cast<double>(base);
  while (index > 0) {
    result += f * static_cast<double>(index % base);
    index /= base;
    f /= static_cast<double>(base);
  }
  return result;
}

uint64_t nth_prime(size_t k) {
  uint64_t p = 1;
  for (size_t found = 0; found <= k;) {
    ++p;
    bool prime = true;
    for (uint64_t q = 2; q * q <= p; ++q) {
      if (p % q == 0) {
        prime = false;
        break;
      }
    }
    if (prime) ++found;
  }
  return p;
}

// An NLopt optimiser, destroyed whatever happens.
struct NloptDeleter {
  void operator()(nlopt_opt o) const { nlopt_destroy(o); }
};
using NloptHandle = std::unique_ptr<std::remove_pointer_t<nlopt_opt>, NloptDeleter>;

NloptHandle make_nlopt(nlopt_algorithm algorithm, unsigned n) {
  NloptHandle o(nlopt_create(algorithm, n));
  if (!o) throw std::runtime_error("NLopt: cannot create the optimiser");
  return o;
}

class Driver {
 public:
  Driver(const Study& study, const OptimizeOptions& options, OptimizeResult& result)
      : spec_(study.optimize), options_(options), result_(result),
        evaluator_(study,
                   options.inner_samples ? options.inner_samples
                                         : static_cast<uint64_t>(study.optimize.inner_samples),
                   options.has_seed ? options.seed
                                    : static_cast<uint64_t>(study.optimize.has_seed ? study.optimize.seed
                                                                                    : study.run.seed),
                   options.threads) {
    budget_ = options.max_evaluations > 0 ? options.max_evaluations : spec_.max_evaluations;
    sense_ = spec_.objective.sense == OptimizeSense::minimize ? 1.0 : -1.0;
    result_.inner_samples = evaluator_.samples();
    result_.seed = evaluator_.seed();
    result_.threads = evaluator_.threads();
    result_.chance = evaluator_.chance();
    start_time_ = std::chrono::steady_clock::now();
  }

  void run() {
    const size_t n = spec_.variables.size();
    std::vector<double> start_scaled(n);
    for (size_t k = 0; k < n; ++k) start_scaled[k] = scale(k, spec_.variables[k].start);
    // The start design first: it sets the objective's scale and is the report's reference.
    phase_ = OptimizePhase::main;
    phase_budget_ = 1;
    evaluate_scaled(start_scaled);
    const Evaluation& first = result_.history.front();
    objective_scale_ = first.status == CandidateStatus::evaluated && std::abs(first.objective) > 1e-12
                           ? std::abs(first.objective)
                           : 1.0;

    const bool global = is_global_algorithm(spec_.algorithm);
    // Multistart runs use the main algorithm when it is local, else the local algorithm.
    const OptimizeAlgorithm local = global ? spec_.local_algorithm : spec_.algorithm;
    const int starts = local == OptimizeAlgorithm::none ? 0 : spec_.multistart;
    const bool polish = spec_.local_algorithm != OptimizeAlgorithm::none && spec_.polish_runs > 0;
    int phases_left = 1 + starts + (polish ? 1 : 0);

    // Main search (a global one gets half of the budget when more phases follow).
    {
      const int remaining = budget_ - evaluations();
      const int share = global && phases_left > 1 ? remaining / 2 : remaining / phases_left;
      run_nlopt(OptimizePhase::main, spec_.algorithm, start_scaled, spec_.initial_step, share);
      --phases_left;
    }
    // Multistart: local runs from Halton points of the box.
    for (int m = 0; m < starts && !out_of_time() && evaluations() < budget_; ++m) {
      std::vector<double> x0(n);
      for (size_t k = 0; k < n; ++k) x0[k] = radical_inverse(static_cast<uint64_t>(m) + 1, nth_prime(k));
      const int share = (budget_ - evaluations()) / phases_left;
      run_nlopt(OptimizePhase::multistart, local, x0, spec_.initial_step, share);
      --phases_left;
    }
    // Polish: the local algorithm restarted from the best design (a fresh trust region or
    // simplex), until a run no longer improves it, polish_runs times at most.
    for (int round = 0; polish && round < spec_.polish_runs && !out_of_time() &&
                        evaluations() < budget_;
         ++round) {
      const int best = best_index();
      std::vector<double> x0(n);
      for (size_t k = 0; k < n; ++k) x0[k] = scale(k, result_.history[static_cast<size_t>(best)].x[k]);
      run_nlopt(OptimizePhase::polish, spec_.local_algorithm, x0, spec_.initial_step / 2.0,
                budget_ - evaluations());
      if (best_index() == best) break;
    }
    result_.best = best_index();
    result_.seconds = elapsed();
  }

  int best_index() const {
    // Feasible: the best objective; else the least total violation (then the best objective).
    int best = -1;
    for (size_t i = 0; i < result_.history.size(); ++i) {
      const Evaluation& e = result_.history[i];
      if (best < 0) {
        best = static_cast<int>(i);
        continue;
      }
      const Evaluation& b = result_.history[static_cast<size_t>(best)];
      bool better = false;
      if (e.feasible != b.feasible) {
        better = e.feasible;
      } else if (e.feasible) {
        better = sense_ * e.objective < sense_ * b.objective;
      } else if (e.total_violation != b.total_violation) {
        better = e.total_violation < b.total_violation;
      } else {
        better = e.status == CandidateStatus::evaluated && sense_ * e.objective < sense_ * b.objective;
      }
      if (better) best = static_cast<int>(i);
    }
    return best;
  }

  std::string handling_name() const {
    if (spec_.constraints.empty()) return "none";
    std::string names;
    auto add = [&](OptimizeAlgorithm a) {
      static constexpr const char* kNames[] = {"none", "native", "auglag", "penalty"};
      const std::string h = kNames[static_cast<int>(handling_of(a, true))];
      if (names.find(h) == std::string::npos) names += (names.empty() ? "" : "+") + h;
    };
    add(spec_.algorithm);
    if (spec_.local_algorithm != OptimizeAlgorithm::none) add(spec_.local_algorithm);
    return names;
  }

  std::vector<double> unscaled(const std::vector<double>& scaled) const {
    std::vector<double> x(scaled.size());
    for (size_t k = 0; k < scaled.size(); ++k) x[k] = unscale(k, scaled[k]);
    return x;
  }

 private:
  // The history's index of each design evaluated (NLopt asks again for points it has seen): a
  // hash of the values' bits, so the lookup does not grow with the history.
  struct BitsHash {
    size_t operator()(const std::vector<double>& x) const noexcept {
      uint64_t h = 1469598103934665603ull;  // FNV-1a over the doubles' bit patterns
      for (double v : x) {
        uint64_t bits;
        std::memcpy(&bits, &v, sizeof bits);
        h = (h ^ bits) * 1099511628211ull;
      }
      return static_cast<size_t>(h);
    }
  };
  std::unordered_map<std::vector<double>, size_t, BitsHash> evaluated_;

  struct Cached {
    std::vector<double> x;         // scaled
    double f = 0.0;                // scaled, minimised
    std::vector<double> c;         // normalised violations
  };

  double scale(size_t k, double x) const {
    const DesignVariable& v = spec_.variables[k];
    return (x - v.min) / (v.max - v.min);
  }
  double unscale(size_t k, double u) const {
    const DesignVariable& v = spec_.variables[k];
    const double x = v.min + std::clamp(u, 0.0, 1.0) * (v.max - v.min);
    return std::clamp(x, v.min, v.max);
  }

  double elapsed() const {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_time_).count();
  }
  bool out_of_time() const { return spec_.max_time_s > 0.0 && elapsed() >= spec_.max_time_s; }
  int evaluations() const { return static_cast<int>(result_.history.size()); }

  // The optimiser's view of an evaluation: scaled objective (minimised) and violations.
  Cached view(const std::vector<double>& u, const Evaluation& e) const {
    Cached c;
    c.x = u;
    if (e.status == CandidateStatus::evaluated) {
      c.f = sense_ * e.objective / objective_scale_;
      c.c = e.violations;
    } else {
      c.f = kUnevaluatedObjective;
      c.c.assign(spec_.constraints.size(), kUnevaluatedConstraint);
    }
    return c;
  }

  // The optimiser's values at u: from the history when this design was evaluated before
  // (NLopt asks for the objective and the constraints at the same point, restarts at the best
  // point, ...), else a new evaluation.
  Cached evaluate_scaled(const double* u_raw, size_t n) {
    std::vector<double> u(u_raw, u_raw + n);
    for (double& v : u) v = std::clamp(v, 0.0, 1.0);
    const std::vector<double> x = unscaled(u);
    if (const auto seen = evaluated_.find(x); seen != evaluated_.end()) {
      return view(u, result_.history[seen->second]);
    }
    // The start design is always evaluated (the report and the objective's scale need it), even
    // when max_time_s is already spent.
    if (!result_.history.empty() &&
        (evaluations() >= budget_ || phase_evaluations_ >= phase_budget_ || out_of_time())) {
      // Over the budget or the time: NLopt is being stopped; answer without evaluating.
      stop_requested_ = true;
      if (current_ != nullptr) nlopt_force_stop(current_);
      Evaluation none;
      none.status = CandidateStatus::invalid;
      return view(u, none);
    }
    Evaluation e = evaluator_.evaluate(x);
    e.index = evaluations() + 1;
    e.phase = phase_;
    evaluated_.emplace(x, result_.history.size());
    result_.history.push_back(std::move(e));
    ++phase_evaluations_;
    if (options_.on_evaluation) options_.on_evaluation(result_.history.back());
    if (phase_evaluations_ >= phase_budget_ && current_ != nullptr) {
      stop_requested_ = true;
      nlopt_force_stop(current_);
    }
    return view(u, result_.history.back());
  }
  Cached evaluate_scaled(const std::vector<double>& u) { return evaluate_scaled(u.data(), u.size()); }

  // NLopt calls these from C: nothing may unwind through it. An exception is stored, the run is
  // stopped (nlopt_force_stop), and run_nlopt rethrows it once nlopt_optimize has returned.
  static double objective_cb(unsigned n, const double* x, double* grad, void* data) noexcept {
    (void)grad;  // derivative-free algorithms only
    Driver* d = static_cast<Driver*>(data);
    try {
      const Cached c = d->evaluate_scaled(x, n);
      if (d->handling_ == Handling::penalty) {
        double p = 0.0;
        for (double v : c.c) p += std::max(0.0, v);
        return c.f + d->spec_.penalty_weight * p;
      }
      return c.f;
    } catch (...) {
      d->fail(std::current_exception());
      return kUnevaluatedObjective;
    }
  }

  static void constraints_cb(unsigned m, double* result, unsigned n, const double* x, double* grad,
                             void* data) noexcept {
    (void)grad;
    Driver* d = static_cast<Driver*>(data);
    try {
      const Cached c = d->evaluate_scaled(x, n);
      for (unsigned j = 0; j < m; ++j) result[j] = c.c[j];
    } catch (...) {
      d->fail(std::current_exception());
      for (unsigned j = 0; j < m; ++j) result[j] = kUnevaluatedConstraint;
    }
  }

  void fail(std::exception_ptr error) {
    if (!error_) error_ = error;
    stop_requested_ = true;
    if (current_ != nullptr) nlopt_force_stop(current_);
  }

  void run_nlopt(OptimizePhase phase, OptimizeAlgorithm algorithm, std::vector<double> x0,
                 double step, int budget) {
    const unsigned n = static_cast<unsigned>(spec_.variables.size());
    const unsigned m = static_cast<unsigned>(spec_.constraints.size());
    OptimizeRunRecord record;
    record.phase = phase;
    record.start = unscaled(x0);
    handling_ = handling_of(algorithm, m > 0);
    record.algorithm = std::string(optimize_algorithm_name(algorithm));
    if (handling_ == Handling::auglag) record.algorithm = "auglag(" + record.algorithm + ")";
    if (handling_ == Handling::penalty) record.algorithm += "+penalty";
    if (budget < 1) {
      record.termination = "NO_BUDGET";
      result_.runs.push_back(record);
      return;
    }
    phase_ = phase;
    phase_budget_ = budget;
    phase_evaluations_ = 0;
    stop_requested_ = false;
    nlopt_srand(static_cast<unsigned long>(evaluator_.seed()) + 7919u * static_cast<unsigned long>(result_.runs.size()));

    const std::vector<double> lo(n, 0.0), hi(n, 1.0);
    auto configure = [&](nlopt_opt o, bool local) {
      nlopt_set_lower_bounds(o, lo.data());
      nlopt_set_upper_bounds(o, hi.data());
      // On the scaled variables, xtol_abs is a share of each variable's range.
      nlopt_set_xtol_abs1(o, spec_.relative_tolerance);
      nlopt_set_ftol_rel(o, spec_.objective_tolerance);
      nlopt_set_maxeval(o, budget);
      if (spec_.max_time_s > 0.0) nlopt_set_maxtime(o, std::max(1e-3, spec_.max_time_s - elapsed()));
      if (local) nlopt_set_initial_step1(o, step);
    };
    NloptHandle opt;
    if (handling_ == Handling::auglag) {
      opt = make_nlopt(NLOPT_AUGLAG, n);
      const NloptHandle sub = make_nlopt(nlopt_code(algorithm), n);
      configure(sub.get(), true);
      nlopt_set_local_optimizer(opt.get(), sub.get());  // NLopt keeps its own copy
      configure(opt.get(), false);
    } else {
      opt = make_nlopt(nlopt_code(algorithm), n);
      configure(opt.get(), !is_global_algorithm(algorithm));
    }
    current_ = opt.get();
    nlopt_set_min_objective(opt.get(), &Driver::objective_cb, this);
    if (handling_ == Handling::native || handling_ == Handling::auglag) {
      const std::vector<double> tol(m, 0.0);
      nlopt_add_inequality_mconstraint(opt.get(), m, &Driver::constraints_cb, this, tol.data());
    }
    double f = 0.0;
    const nlopt_result r = nlopt_optimize(opt.get(), x0.data(), &f);
    current_ = nullptr;
    opt.reset();
    if (error_) std::rethrow_exception(std::exchange(error_, nullptr));
    record.nlopt_result = static_cast<int>(r);
    record.termination = nlopt_result_text(r);
    if (r == NLOPT_FORCED_STOP && stop_requested_) {
      record.termination = out_of_time() ? "MAXTIME_REACHED" : "MAXEVAL_REACHED";
    }
    record.evaluations = phase_evaluations_;
    result_.runs.push_back(record);
  }

  const OptimizeSpec& spec_;
  const OptimizeOptions& options_;
  OptimizeResult& result_;
  RobustEvaluator evaluator_;
  int budget_ = 0;
  double sense_ = 1.0;
  double objective_scale_ = 1.0;
  OptimizePhase phase_ = OptimizePhase::main;
  int phase_budget_ = 0;
  int phase_evaluations_ = 0;
  bool stop_requested_ = false;
  Handling handling_ = Handling::none;
  nlopt_opt current_ = nullptr;         // the run in progress (for nlopt_force_stop)
  std::exception_ptr error_;             // thrown inside a callback, rethrown after the run
  std::chrono::steady_clock::time_point start_time_;
};

std::string number_text(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}

// The verdict on the pooled check: missed when the Wilson interval lies below the target,
// demonstrated when it lies at or above it, not demonstrated when it contains it.
CheckVerdict verdict_of(const Interval& pooled, double target) {
  if (pooled.hi < target) return CheckVerdict::missed;
  if (pooled.lo >= target) return CheckVerdict::demonstrated;
  return CheckVerdict::not_demonstrated;
}

}  // namespace

OptimizeResult optimize_study(const Study& study, const OptimizeOptions& options) {
  if (!study.optimize.present) {
    throw InputError((study.source_path.empty() ? std::string("study") : study.source_path) +
                     ": has no [optimize] section; `h2vtol optimize` needs one (see "
                     "studies/robust_design.toml)");
  }
  if (options.max_evaluations < 0) throw InputError("--max-evaluations must be >= 1");
  if (study.run.nominal_design == NominalDesignChoice::as_built) {
    throw InputError("study.nominal_design",
                     study.source_path + ": study.nominal_design = \"as_built\": `h2vtol "
                     "optimize` designs the aircraft; use study.nominal_design = \"sized\"");
  }
  const OptimizeSpec& spec = study.optimize;
  OptimizeResult result;
  Driver driver(study, options, result);
  result.constraint_handling = driver.handling_name();
  driver.run();
  const Evaluation& best = result.best_evaluation();
  result.feasible = best.feasible;

  // The best design's study (its values set; the next optimize starts there).
  result.best_study = study;
  for (size_t k = 0; k < spec.variables.size(); ++k) {
    spec.variables[k].field->set_real(result.best_study, best.x[k]);
    result.best_study.optimize.variables[k].start = best.x[k];
  }
  if (result.feasible) {
    result.message = "best design feasible (evaluation " + std::to_string(best.index) + " of " +
                     std::to_string(result.history.size()) + ")";
  } else {
    std::string violated;
    if (best.status != CandidateStatus::evaluated) {
      violated = "no candidate could be evaluated (" + best.message + ")";
    } else {
      for (size_t j = 0; j < spec.constraints.size(); ++j) {
        if (best.violations[j] > kFeasibilityTolerance) {
          violated += (violated.empty() ? "" : ", ") + spec.constraints[j].name + " (limit " +
                      exact_number_text(spec.constraints[j].limit) + ", value " +
                      number_text(best.constraint_values[j]) + ")";
        }
      }
    }
    result.message = "no feasible design within the bounds after " +
                     std::to_string(result.history.size()) +
                     " evaluations: the least infeasible design is reported; violated: " + violated;
  }

  // In-sample detail of the best design, and the honest answer on a fresh sample.
  {
    const RobustEvaluator in_sample(study, result.inner_samples, result.seed, options.threads);
    result.best_detail = in_sample.evaluate_detailed(best.x);
    result.best_detail.evaluation.index = best.index;
    result.best_detail.evaluation.phase = best.phase;
  }
  if (options.check) {
    // check_seeds fresh samples, each seed derived by stream_key from the check base (the
    // study's optimize.check_seed, else the inner seed): independent of the inner sample and of
    // one another. The first is kept in detail (outputs, failure modes).
    const auto t0 = std::chrono::steady_clock::now();
    const uint64_t base = spec.has_check_seed ? static_cast<uint64_t>(spec.check_seed) : result.seed;
    const uint64_t n = options.check_samples ? options.check_samples
                                             : static_cast<uint64_t>(spec.check_samples);
    const int seeds = options.check_seeds > 0 ? options.check_seeds : spec.check_seeds;
    if (seeds < kCheckSeedsMin || seeds > kCheckSeedsMax) {
      throw InputError("--check-seeds = " + std::to_string(seeds) + ": must be in [" +
                       std::to_string(kCheckSeedsMin) + ", " + std::to_string(kCheckSeedsMax) + "]");
    }
    for (int j = 0; j < seeds; ++j) {
      const auto tj = std::chrono::steady_clock::now();
      OptimizeResult::CheckRun run;
      run.seed = stream_key(base, kStreamCheckSeed, static_cast<uint64_t>(j));
      const RobustEvaluator fresh(study, n, run.seed, options.threads, SampleRole::check);
      DetailedEvaluation d = fresh.evaluate_detailed(best.x);
      run.successes = d.evaluation.successes;
      run.trials = d.evaluation.trials;
      run.wilson = d.wilson;
      run.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - tj).count();
      result.check_successes += run.successes;
      result.check_trials += run.trials;
      if (j == 0) {
        result.check = std::move(d);
        result.check.evaluation.phase = OptimizePhase::check;
        result.check_seed = run.seed;
      }
      result.checks.push_back(run);
    }
    result.check_wilson = wilson_interval(result.check_successes, result.check_trials);
    result.check_verdict = p_success_constraint(spec)
                               ? verdict_of(result.check_wilson, p_success_target(spec))
                               : CheckVerdict::no_target;
    result.has_check = true;
    result.check_seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  }
  return result;
}

}  // namespace h2vtol
