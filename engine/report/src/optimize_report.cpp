#include "h2vtol/engine/report/optimize_report.hpp"

#include "h2vtol/engine/io/json.hpp"

#include <limits>

#include <algorithm>

#include "h2vtol/engine/report/format.hpp"
#include "h2vtol/engine/study/fields.hpp"

namespace h2vtol {
namespace {

std::string unit_suffix(std::string_view unit) {
  return unit == "-" ? std::string() : " " + std::string(unit);
}

// Limits with all their digits (a target of 0.99999 is never "1").
std::string bound_text(const OptimizeConstraint& c) {
  return std::string(c.is_max ? "<= " : ">= ") + exact_number_text(c.limit);
}

// What the chance constraint is imposed on, in words.
std::string chance_text(const OptimizeSpec& spec, const ChanceLevel& c, const Evaluation& b) {
  std::string s;
  if (spec.chance_form == ChanceForm::quantile) {
    s = c.failures_allowed >= 0
            ? format_printf("g_(%lld), the %lld-th smallest limit state of N = %llu, = %+.5g >= 0",
                            static_cast<long long>(c.failures_allowed + 1),
                            static_cast<long long>(c.failures_allowed + 1),
                            static_cast<unsigned long long>(c.samples), b.limit_state_quantile)
            : "Q_" + exact_number_text(c.limit_state_probability) +
                  format_printf("(limit state) = %+.5g >= 0", b.limit_state_quantile);
  } else {
    s = format_printf("successes / N = %.5f >= ", b.p_success) + exact_number_text(c.required_p);
  }
  switch (c.bound) {
    case ChanceBound::none:
      s += "; bound none: the in-sample estimate itself reaches the target (no guarantee)";
      break;
    case ChanceBound::wilson_lower:
      s += "; bound wilson_lower: successes / N >= p* = " + exact_number_text(c.required_p) +
           " puts the Wilson 95 % lower bound at or above " + exact_number_text(c.target);
      break;
    case ChanceBound::order_statistic:
      s += format_printf("; bound order_statistic: at most k = %lld of N = %llu fail, so "
                         "P(fail) < 1 - ", static_cast<long long>(c.failures_allowed),
                         static_cast<unsigned long long>(c.samples)) +
           exact_number_text(c.target) + " at 95 % confidence (P(Binomial(N, 1 - target) <= k) <= 0.05)";
      break;
  }
  return s;
}

std::string p_line(const char* label, const DetailedEvaluation& d, uint64_t seed, bool with_cp) {
  const Evaluation& e = d.evaluation;
  std::string s = format_printf("  %-14s N = %-9llu seed %-20llu P(success) = %.5f  95%% CI [%.5f, %.5f] (Wilson)",
                      label, static_cast<unsigned long long>(e.trials),
                      static_cast<unsigned long long>(seed), e.p_success, d.wilson.lo, d.wilson.hi);
  if (with_cp) s += format_printf(", [%.5f, %.5f] (Clopper-Pearson)", d.clopper_pearson.lo, d.clopper_pearson.hi);
  return s + format_printf(", %llu of %llu\n", static_cast<unsigned long long>(e.successes),
                 static_cast<unsigned long long>(e.trials));
}

}  // namespace

std::string optimize_evaluation_line(const Study& study, const Evaluation& e) {
  const OptimizeSpec& spec = study.optimize;
  std::string s = format_printf("eval %4d %-10s x = [", e.index, std::string(optimize_phase_name(static_cast<int>(e.phase))).c_str());
  for (size_t k = 0; k < e.x.size(); ++k) s += format_printf("%s%.6g", k ? ", " : "", e.x[k]);
  s += "]";
  if (e.status != CandidateStatus::evaluated) {
    return s + "  " + std::string(candidate_status_name(static_cast<int>(e.status))) + ": " + e.message + "\n";
  }
  s += format_printf("  %s = %.6g%s  p = %.5f", objective_description(spec.objective).c_str(), e.objective,
           unit_suffix(output_unit(spec.objective.output)).c_str(), e.p_success);
  s += format_printf("  Q_g = %+.4g", e.limit_state_quantile);
  s += e.feasible ? "  feasible" : format_printf("  violation %.3g", e.total_violation);
  return s + format_printf("  (%.0f ms)\n", e.seconds * 1e3);
}

std::string optimize_summary_text(const Study& study, const OptimizeResult& r) {
  const OptimizeSpec& spec = study.optimize;
  std::string out;
  out += "h2vtol optimize: " + study.name +
         (study.source_path.empty() ? "" : " (" + study.source_path + ")") + "\n";
  out += format_printf("objective: %s %s; %zu variable%s, %zu constraint%s\n",
             spec.objective.sense == OptimizeSense::minimize ? "minimize" : "maximize",
             objective_description(spec.objective).c_str(), spec.variables.size(),
             spec.variables.size() == 1 ? "" : "s", spec.constraints.size(),
             spec.constraints.size() == 1 ? "" : "s");
  out += format_printf("algorithm: %s", std::string(optimize_algorithm_name(spec.algorithm)).c_str());
  if (spec.local_algorithm != OptimizeAlgorithm::none && spec.polish_runs > 0) {
    out += format_printf(", polish %s (%d restarts at most)",
               std::string(optimize_algorithm_name(spec.local_algorithm)).c_str(), spec.polish_runs);
  }
  if (spec.multistart > 0) out += format_printf(", multistart %d", spec.multistart);
  out += format_printf("; constraints: %s; chance form: %s\n", r.constraint_handling.c_str(),
             std::string(chance_form_name(spec.chance_form)).c_str());
  out += format_printf("estimator: sample average over N = %llu inner samples, seed %llu, the same (common "
             "random numbers) for every candidate; %d thread%s\n",
             static_cast<unsigned long long>(r.inner_samples), static_cast<unsigned long long>(r.seed),
             r.threads, r.threads == 1 ? "" : "s");
  for (const OptimizeRunRecord& run : r.runs) {
    out += format_printf("run %-10s %-22s %-16s %d evaluations\n",
               std::string(optimize_phase_name(static_cast<int>(run.phase))).c_str(),
               run.algorithm.c_str(), run.termination.c_str(), run.evaluations);
  }
  out += format_printf("%zu evaluations in %.2f s (%.1f ms each)\n", r.history.size(), r.seconds,
             r.history.empty() ? 0.0 : 1e3 * r.seconds / static_cast<double>(r.history.size()));
  out += r.message + "\n";

  const Evaluation& b = r.best_evaluation();
  const Evaluation& s0 = r.history.front();
  out += format_printf("\n%s design (evaluation %d, %s)\n", r.feasible ? "Best" : "Least infeasible", b.index,
             std::string(optimize_phase_name(static_cast<int>(b.phase))).c_str());
  out += format_printf("  %-34s %12s %12s %12s %12s  %s\n", "variable", "start", "best", "min", "max", "unit");
  for (size_t k = 0; k < spec.variables.size(); ++k) {
    const DesignVariable& v = spec.variables[k];
    out += format_printf("  %-34s %12.6g %12.6g %12.6g %12.6g  %s\n", v.path.c_str(), s0.x[k], b.x[k], v.min,
               v.max, std::string(v.field->unit).c_str());
  }
  const std::string unit = unit_suffix(output_unit(spec.objective.output));
  if (s0.status == CandidateStatus::evaluated) {
    out += format_printf("  %s: start %.6g%s -> best %.6g%s\n", objective_description(spec.objective).c_str(),
               s0.objective, unit.c_str(), b.objective, unit.c_str());
  } else {
    out += format_printf("  %s: best %.6g%s (the start could not be evaluated: %s)\n",
               objective_description(spec.objective).c_str(), b.objective, unit.c_str(),
               s0.message.c_str());
  }
  if (b.status == CandidateStatus::evaluated) {
    out += format_printf("  nominal design: %.5f kg takeoff, %.6f kg hydrogen loaded\n",
               b.nominal_takeoff_mass_kg, b.hydrogen_loaded_kg);
  }
  if (!spec.constraints.empty()) {
    out += format_printf("  %-34s %12s %14s %12s\n", "constraint (in-sample)", "value", "bound", "violation");
    for (size_t j = 0; j < spec.constraints.size(); ++j) {
      const OptimizeConstraint& c = spec.constraints[j];
      out += format_printf("  %-34s %12.6g %14s %12.3g  %s\n", c.name.c_str(), b.constraint_values[j],
                 bound_text(c).c_str(), b.violations[j],
                 b.violations[j] <= kFeasibilityTolerance ? "ok" : "VIOLATED");
      if (c.kind == ConstraintKind::p_success) {
        out += format_printf("    the optimiser's form (%s): %s\n", std::string(chance_form_name(spec.chance_form)).c_str(),
                   chance_text(spec, r.chance, b).c_str());
      }
    }
  }

  out += "\nProbability of success of the best design\n";
  out += p_line("in-sample", r.best_detail, r.seed, false);
  if (r.has_check) {
    out += p_line("check 1", r.check, r.check_seed, true);
    for (size_t j = 1; j < r.checks.size(); ++j) {
      const OptimizeResult::CheckRun& k = r.checks[j];
      out += format_printf("  %-14s N = %-9llu seed %-20llu P(success) = %.5f  95%% CI [%.5f, %.5f] (Wilson), %llu of %llu\n",
                           format_printf("check %zu", j + 1).c_str(), static_cast<unsigned long long>(k.trials),
                           static_cast<unsigned long long>(k.seed),
                           static_cast<double>(k.successes) / static_cast<double>(k.trials), k.wilson.lo,
                           k.wilson.hi, static_cast<unsigned long long>(k.successes),
                           static_cast<unsigned long long>(k.trials));
    }
    out += format_printf("  %-14s N = %-9llu %2zu seed%s %-13s P(success) = %.5f  95%% CI [%.5f, %.5f] (Wilson), %llu of %llu\n",
                         "pooled check", static_cast<unsigned long long>(r.check_trials), r.checks.size(),
                         r.checks.size() == 1 ? " " : "s", "",
                         static_cast<double>(r.check_successes) / static_cast<double>(std::max<uint64_t>(1, r.check_trials)),
                         r.check_wilson.lo, r.check_wilson.hi, static_cast<unsigned long long>(r.check_successes),
                         static_cast<unsigned long long>(r.check_trials));
    out += format_printf("  (in-sample: the optimiser's own sample, which the search can flatter; out-of-sample: "
               "%zu fresh independent samples, %.2f s)\n", r.checks.size(), r.check_seconds);
    if (r.check_verdict != CheckVerdict::no_target) {
      const std::string t = exact_number_text(p_success_target(spec));
      switch (r.check_verdict) {
        case CheckVerdict::demonstrated:
          out += "  target " + t + ": DEMONSTRATED, the pooled 95 % interval lies at or above it\n";
          break;
        case CheckVerdict::not_demonstrated:
          out += "  target " + t + ": NOT DEMONSTRATED, the pooled 95 % interval contains it (neither "
                 "met nor missed at this check size; more check_samples or check_seeds can tell)\n";
          break;
        case CheckVerdict::missed:
          out += "  target " + t + ": MISSED, the pooled 95 % interval lies below it (exit 7)\n";
          break;
        case CheckVerdict::no_target: break;
      }
    }
    const DetailedEvaluation& c = r.check;
    out += "  failure modes (out-of-sample):";
    bool any = false;
    for (int f = 0; f < listed_failure_bits(false); ++f) {  // mission kinds
      if (c.failure_counts[f]) {
        out += format_printf(" %s %.3f %%;", std::string(failure_bit_name(f)).c_str(),
                   100.0 * static_cast<double>(c.failure_counts[f]) / static_cast<double>(c.evaluation.trials));
        any = true;
      }
    }
    out += any ? "\n" : " none\n";
  }
  const DetailedEvaluation& stats = r.has_check ? r.check : r.best_detail;
  out += format_printf("\nOutputs of the best design (%s, flown samples)\n", r.has_check ? "out-of-sample" : "in-sample");
  out += format_printf("  %-24s %6s %12s %12s %12s %12s %12s %12s\n", "output", "unit", "mean", "std", "q05",
             "q50", "q95", "q99");
  for (const OutputSummary& o : stats.outputs) {
    out += format_printf("  %-24s %6s %12.6g %12.6g %12.6g %12.6g %12.6g %12.6g\n", o.name.c_str(),
               o.unit.c_str(), o.mean, o.std, o.quantiles[0], o.quantiles[1], o.quantiles[2],
               o.quantiles[3]);
  }
  return out;
}

namespace {

void json_interval(JsonWriter& j, std::string_view name, const Interval& ci) {
  j.key(name).begin_array().value(ci.lo).value(ci.hi).end_array();
}

void json_probability(JsonWriter& j, const DetailedEvaluation& d, uint64_t seed) {
  j.begin_object();
  j.field("seed", seed).field("trials", d.evaluation.trials).field("successes", d.evaluation.successes);
  j.field("p_success", d.evaluation.p_success);
  json_interval(j, "wilson", d.wilson);
  json_interval(j, "clopper_pearson", d.clopper_pearson);
  j.key("failure_modes").begin_object();
  for (int f = 0; f < listed_failure_bits(false); ++f) {  // mission kinds
    if (d.failure_counts[static_cast<size_t>(f)]) {
      j.field(failure_bit_name(f), d.failure_counts[static_cast<size_t>(f)]);
    }
  }
  j.end_object();
  j.end_object();
}

}  // namespace

std::string optimize_summary_json(const Study& study, const OptimizeResult& r, const std::string& out_path) {
  const OptimizeSpec& spec = study.optimize;
  JsonWriter j;
  j.begin_object();
  j.field("format", "h2vtol-optimize-summary").field("format_version", "1.0");
  j.field("study", study.name);
  j.field("objective", (spec.objective.sense == OptimizeSense::minimize ? "minimize " : "maximize ") +
                           objective_description(spec.objective));
  j.field("objective_unit", output_unit(spec.objective.output));
  j.field("algorithm", optimize_algorithm_name(spec.algorithm));
  j.field("constraint_handling", r.constraint_handling);
  j.field("chance_form", chance_form_name(spec.chance_form));
  j.field("inner_samples", r.inner_samples).field("seed", r.seed).field("threads", r.threads);
  j.field("evaluations", static_cast<uint64_t>(r.history.size())).field("seconds", r.seconds);
  j.key("runs").begin_array();
  for (const OptimizeRunRecord& run : r.runs) {
    j.begin_object();
    j.field("phase", optimize_phase_name(static_cast<int>(run.phase))).field("algorithm", run.algorithm);
    j.field("termination", run.termination).field("evaluations", run.evaluations);
    j.end_object();
  }
  j.end_array();
  j.field("feasible", r.feasible).field("message", r.message);
  const Evaluation& b = r.best_evaluation();
  const Evaluation& s0 = r.history.front();
  j.key("best").begin_object();
  j.field("evaluation", b.index).field("phase", optimize_phase_name(static_cast<int>(b.phase)));
  j.key("variables").begin_array();
  for (size_t k = 0; k < spec.variables.size(); ++k) {
    const DesignVariable& v = spec.variables[k];
    j.begin_object();
    j.field("path", v.path).field("unit", v.field->unit);
    j.field("start", s0.x[k]).field("best", b.x[k]).field("min", v.min).field("max", v.max);
    j.end_object();
  }
  j.end_array();
  j.field("objective", b.objective);
  if (s0.status == CandidateStatus::evaluated) {
    j.field("objective_at_start", s0.objective);
  } else {
    j.key("objective_at_start").value(std::numeric_limits<double>::quiet_NaN());  // null
  }
  j.field("status", candidate_status_name(static_cast<int>(b.status)));
  j.field("nominal_takeoff_mass_kg", b.nominal_takeoff_mass_kg).field("hydrogen_loaded_kg", b.hydrogen_loaded_kg);
  j.key("constraints").begin_array();
  for (size_t c = 0; c < spec.constraints.size(); ++c) {
    j.begin_object();
    j.field("name", spec.constraints[c].name).field("bound", bound_text(spec.constraints[c]));
    j.field("value", b.constraint_values[c]).field("violation", b.violations[c]);
    j.field("holds", b.violations[c] <= kFeasibilityTolerance);
    j.end_object();
  }
  j.end_array();
  j.end_object();
  j.key("in_sample");
  json_probability(j, r.best_detail, r.seed);
  if (r.has_check) {
    j.key("check").begin_object();
    j.key("seeds").begin_array();
    for (const OptimizeResult::CheckRun& k : r.checks) {
      j.begin_object();
      j.field("seed", k.seed).field("trials", k.trials).field("successes", k.successes);
      j.field("p_success", k.trials ? static_cast<double>(k.successes) / static_cast<double>(k.trials) : 0.0);
      json_interval(j, "wilson", k.wilson);
      j.end_object();
    }
    j.end_array();
    j.field("pooled_trials", r.check_trials).field("pooled_successes", r.check_successes);
    j.field("pooled_p_success", r.check_trials ? static_cast<double>(r.check_successes) /
                                                     static_cast<double>(r.check_trials)
                                               : 0.0);
    json_interval(j, "pooled_wilson", r.check_wilson);
    j.field("verdict", check_verdict_name(r.check_verdict));
    j.field("seconds", r.check_seconds);
    j.key("first_seed");
    json_probability(j, r.check, r.check_seed);
    j.end_object();
  }
  const DetailedEvaluation& stats = r.has_check ? r.check : r.best_detail;
  j.field("outputs_from", r.has_check ? "check" : "in_sample");
  j.key("outputs").begin_array();
  for (const OutputSummary& o : stats.outputs) {
    j.begin_object();
    j.field("name", o.name).field("unit", o.unit).field("count", o.count);
    j.field("mean", o.mean).field("std", o.std).field("min", o.min).field("max", o.max);
    j.key("quantiles").begin_array();
    for (size_t q = 0; q < kSummaryQuantiles.size(); ++q) {
      j.begin_object().field("probability", kSummaryQuantiles[q]).field("value", o.quantiles[q]).end_object();
    }
    j.end_array();
    j.end_object();
  }
  j.end_array();
  j.field("file", out_path);
  j.end_object();
  return j.str() + "\n";
}

}  // namespace h2vtol
