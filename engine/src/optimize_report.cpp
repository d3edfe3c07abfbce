// Reports of h2vtol optimize: the progress line, the text summary and the HDF5 file (layout in
// results/README.md).
#include <cstdio>

#include "h2vtol/engine/fields.hpp"
#include "h2vtol/engine/h5file.hpp"
#include "h2vtol/engine/optimize.hpp"
#include "h2vtol/engine/report.hpp"
#include "h2vtol/engine/run.hpp"
#include "h2vtol/models/error.hpp"

namespace h2vtol {
namespace {


std::string unit_suffix(std::string_view unit) {
  return unit == "-" ? std::string() : " " + std::string(unit);
}

std::string bound_text(const OptimizeConstraint& c) {
  return format_printf("%s %.6g", c.is_max ? "<=" : ">=", c.limit);
}

std::string chance_form_name(ChanceForm f) {
  return f == ChanceForm::quantile ? "quantile" : "indicator";
}

std::string statistic_name(ObjectiveStatistic s) {
  switch (s) {
    case ObjectiveStatistic::mean: return "mean";
    case ObjectiveStatistic::quantile: return "quantile";
    case ObjectiveStatistic::mean_plus_k_std: return "mean_plus_k_std";
  }
  return "";
}

double target_of(const OptimizeSpec& spec) {
  for (const OptimizeConstraint& c : spec.constraints) {
    if (c.kind == ConstraintKind::p_success) return c.limit;
  }
  return 0.99;
}

std::string p_line(const char* label, const DetailedEvaluation& d, uint64_t seed, bool with_cp) {
  const Evaluation& e = d.evaluation;
  std::string s = format_printf("  %-14s N = %-9llu seed %-11llu P(success) = %.5f  95%% CI [%.5f, %.5f] (Wilson)",
                      label, static_cast<unsigned long long>(e.trials),
                      static_cast<unsigned long long>(seed), e.p_success, d.wilson.lo, d.wilson.hi);
  if (with_cp) s += format_printf(", [%.5f, %.5f] (Clopper-Pearson)", d.clopper_pearson.lo, d.clopper_pearson.hi);
  return s + format_printf(", %llu of %llu\n", static_cast<unsigned long long>(e.successes),
                 static_cast<unsigned long long>(e.trials));
}

std::vector<std::string> status_names() {
  std::vector<std::string> v;
  for (int s = 0; s < kStatusCount; ++s) v.emplace_back(status_name(s));
  return v;
}
std::vector<std::string> bit_names() {
  std::vector<std::string> v;
  for (int b = 0; b < kFailureBitCount; ++b) v.emplace_back(failure_bit_name(b));
  return v;
}

// /optimization/best and /optimization/check: one evaluated design with its statistics.
void write_design(H5FileWriter& h5, const std::string& g, const OptimizeSpec& spec,
                  const DetailedEvaluation& d) {
  const Evaluation& e = d.evaluation;
  h5.group(g);
  for (size_t k = 0; k < spec.variables.size(); ++k) {
    h5.f64(g + "/variables/" + spec.variables[k].path, e.x[k],
           {"units", std::string(spec.variables[k].field->unit)});
  }
  h5.f64(g + "/objective", e.objective,
         {"units", std::string(output_unit(spec.objective.output)), "statistic",
          objective_description(spec.objective)});
  for (size_t j = 0; j < spec.constraints.size(); ++j) {
    const OptimizeConstraint& c = spec.constraints[j];
    h5.f64(g + "/constraints/" + c.name, e.constraint_values[j],
           {"units", c.unit, "bound", c.is_max ? "max" : "min"});
    h5.attr(g + "/constraints/" + c.name, "limit", c.limit);
    h5.f64(g + "/violations/" + c.name, e.violations[j], {"units", "-"});
  }
  h5.u8(g + "/feasible", static_cast<uint8_t>(e.feasible ? 1 : 0));
  h5.u8(g + "/candidate_status", static_cast<uint8_t>(e.status));
  h5.f64(g + "/p_success", e.p_success, {"units", "-"});
  h5.f64(g + "/p_success_ci95", std::vector<double>{d.wilson.lo, d.wilson.hi}, {"units", "-", "method", "wilson"});
  h5.f64(g + "/p_success_ci95_clopper_pearson",
         std::vector<double>{d.clopper_pearson.lo, d.clopper_pearson.hi}, {"units", "-"});
  h5.u64(g + "/successes", e.successes);
  h5.u64(g + "/trials", e.trials);
  h5.f64(g + "/limit_state_quantile", e.limit_state_quantile, {"units", "-"});
  h5.attr(g + "/limit_state_quantile", "probability", 1.0 - target_of(spec));
  h5.f64(g + "/nominal_takeoff_mass_kg", e.nominal_takeoff_mass_kg, {"units", "kg"});
  h5.f64(g + "/hydrogen_loaded_kg", e.hydrogen_loaded_kg, {"units", "kg"});
  std::vector<uint64_t> sc(d.status_counts.begin(), d.status_counts.end());
  std::vector<uint64_t> fc(d.failure_counts.begin(), d.failure_counts.end());
  h5.u64(g + "/status_counts", sc);
  h5.attr(g + "/status_counts", "names", status_names());
  h5.u64(g + "/failure_mode_counts", fc);
  h5.attr(g + "/failure_mode_counts", "names", bit_names());
  for (const OutputSummary& o : d.outputs) {
    const std::string p = g + "/outputs/" + o.name;
    h5.f64(p + "/count", static_cast<double>(o.count), {"units", "-"});
    h5.f64(p + "/mean", o.mean, {"units", o.unit});
    h5.f64(p + "/std", o.std, {"units", o.unit});
    h5.f64(p + "/min", o.min, {"units", o.unit});
    h5.f64(p + "/max", o.max, {"units", o.unit});
    h5.f64(p + "/quantiles", std::vector<double>(o.quantiles.begin(), o.quantiles.end()), {"units", o.unit});
    h5.attr(p + "/quantiles", "probabilities", std::string("0.05, 0.5, 0.95, 0.99"));
  }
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
             chance_form_name(spec.chance_form).c_str());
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
        out += format_printf("    the optimiser's form (%s): %s\n", chance_form_name(spec.chance_form).c_str(),
                   spec.chance_form == ChanceForm::quantile
                       ? format_printf("Q_%.4g(limit state) = %+.5g >= 0", 1.0 - c.limit, b.limit_state_quantile).c_str()
                       : format_printf("successes / N = %.5f >= %.4g", b.p_success, c.limit).c_str());
      }
    }
  }

  out += "\nProbability of success of the best design\n";
  out += p_line("in-sample", r.best_detail, r.seed, false);
  if (r.has_check) {
    out += p_line("out-of-sample", r.check, r.check_seed, true);
    out += format_printf("  (in-sample: the optimiser's own sample, which the search can flatter; out-of-sample: "
               "a fresh independent sample, %.2f s)\n", r.check_seconds);
    const double target = target_of(spec);
    bool has_target = false;
    for (const OptimizeConstraint& c : spec.constraints) has_target |= c.kind == ConstraintKind::p_success;
    if (has_target) {
      out += format_printf("  target %.4g: out-of-sample estimate %s the target; its 95 %% interval %s it\n", target,
                 r.check.evaluation.p_success >= target ? "meets" : "falls short of",
                 r.check.wilson.lo >= target  ? "lies above"
                 : r.check.wilson.hi < target ? "lies below"
                                              : "contains");
    }
    const DetailedEvaluation& c = r.check;
    out += "  failure modes (out-of-sample):";
    bool any = false;
    for (int f = 0; f < kFailureBitCount; ++f) {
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

void write_optimize_h5(const std::string& path, const Study& study, const OptimizeResult& r) {
  const OptimizeSpec& spec = study.optimize;
  H5FileWriter h5(path);  // FILE.partial, renamed by commit(), removed on an error
  h5.attr("/", "h2vtol_version", std::string(H2VTOL_VERSION));
  h5.attr("/", "format_version", std::string("1.0"));
  h5.attr("/", "command", std::string("optimize"));
  h5.attr("/", "study_toml", study_to_toml(study));
  h5.attr("/", "best_study_toml", study_to_toml(r.best_study));
  h5.attr("/", "study_name", study.name);
  h5.attr("/", "study_kind", std::string(study_kind_name(study.run.kind)));
  h5.attr("/", "created_utc", utc_now());

  const std::string o = "/optimization";
  h5.group(o);
  h5.attr(o, "algorithm", std::string(optimize_algorithm_name(spec.algorithm)));
  h5.attr(o, "local_algorithm", std::string(optimize_algorithm_name(spec.local_algorithm)));
  h5.attr(o, "constraint_handling", r.constraint_handling);
  h5.attr(o, "chance_form", chance_form_name(spec.chance_form));
  h5.attr(o, "objective", objective_description(spec.objective));
  h5.attr(o, "objective_output", std::string(output_name(spec.objective.output)));
  h5.attr(o, "objective_statistic", statistic_name(spec.objective.statistic));
  h5.attr(o, "sense", std::string(spec.objective.sense == OptimizeSense::minimize ? "minimize" : "maximize"));
  h5.attr(o, "message", r.message);
  h5.attr(o, "feasible", std::string(r.feasible ? "true" : "false"));
  h5.attr_u64(o, "inner_samples", r.inner_samples);
  h5.attr_u64(o, "seed", r.seed);
  h5.attr_u64(o, "threads", static_cast<uint64_t>(r.threads));
  h5.attr_u64(o, "evaluations", r.history.size());
  h5.attr(o, "seconds", r.seconds);
  h5.attr(o, "relative_tolerance", spec.relative_tolerance);
  h5.attr_u64(o, "max_evaluations", static_cast<uint64_t>(spec.max_evaluations));
  h5.attr(o, "max_time_s", spec.max_time_s);

  // History: one row per evaluation.
  const std::string h = o + "/history";
  h5.group(h);
  const size_t n = r.history.size();
  auto column = [&](auto get) {
    std::vector<double> v(n);
    for (size_t i = 0; i < n; ++i) v[i] = get(r.history[i]);
    return v;
  };
  std::vector<uint64_t> index(n), successes(n), trials(n);
  std::vector<uint8_t> phase(n), status(n), feasible(n);
  for (size_t i = 0; i < n; ++i) {
    const Evaluation& e = r.history[i];
    index[i] = static_cast<uint64_t>(e.index);
    successes[i] = e.successes;
    trials[i] = e.trials;
    phase[i] = static_cast<uint8_t>(e.phase);
    status[i] = static_cast<uint8_t>(e.status);
    feasible[i] = e.feasible ? 1 : 0;
  }
  h5.u64(h + "/index", index, {"units", "-"});
  h5.u8(h + "/phase", phase, {"units", "-"});
  std::vector<std::string> phases, statuses;
  for (int p = 0; p < kOptimizePhaseCount; ++p) phases.emplace_back(optimize_phase_name(p));
  for (int s = 0; s < kCandidateStatusCount; ++s) statuses.emplace_back(candidate_status_name(s));
  h5.attr(h + "/phase", "code_names", phases);
  h5.u8(h + "/candidate_status", status, {"units", "-"});
  h5.attr(h + "/candidate_status", "code_names", statuses);
  for (size_t k = 0; k < spec.variables.size(); ++k) {
    const DesignVariable& v = spec.variables[k];
    const std::string p = h + "/variables/" + v.path;
    h5.f64(p, column([k](const Evaluation& e) { return e.x[k]; }), {"units", std::string(v.field->unit)});
    h5.attr(p, "min", v.min);
    h5.attr(p, "max", v.max);
    h5.attr(p, "start", v.start);
  }
  h5.f64(h + "/objective", column([](const Evaluation& e) { return e.objective; }),
         {"units", std::string(output_unit(spec.objective.output)), "statistic",
          objective_description(spec.objective)});
  for (size_t j = 0; j < spec.constraints.size(); ++j) {
    const OptimizeConstraint& c = spec.constraints[j];
    const std::string p = h + "/constraints/" + c.name;
    h5.f64(p, column([j](const Evaluation& e) { return e.constraint_values[j]; }),
           {"units", c.unit, "kind", std::string(constraint_kind_name(c.kind)), "bound",
            c.is_max ? "max" : "min"});
    h5.attr(p, "limit", c.limit);
    h5.f64(h + "/violations/" + c.name, column([j](const Evaluation& e) { return e.violations[j]; }),
           {"units", "-"});
  }
  h5.f64(h + "/total_violation", column([](const Evaluation& e) { return e.total_violation; }), {"units", "-"});
  h5.u8(h + "/feasible", feasible, {"units", "-"});
  h5.f64(h + "/p_success", column([](const Evaluation& e) { return e.p_success; }), {"units", "-"});
  h5.u64(h + "/successes", successes, {"units", "-"});
  h5.u64(h + "/trials", trials, {"units", "-"});
  h5.f64(h + "/limit_state_quantile", column([](const Evaluation& e) { return e.limit_state_quantile; }),
         {"units", "-"});
  h5.attr(h + "/limit_state_quantile", "probability", 1.0 - target_of(spec));
  h5.f64(h + "/nominal_takeoff_mass_kg", column([](const Evaluation& e) { return e.nominal_takeoff_mass_kg; }),
         {"units", "kg"});
  h5.f64(h + "/hydrogen_loaded_kg", column([](const Evaluation& e) { return e.hydrogen_loaded_kg; }),
         {"units", "kg"});
  h5.f64(h + "/seconds", column([](const Evaluation& e) { return e.seconds; }), {"units", "s"});

  // The NLopt runs.
  const std::string runs = o + "/runs";
  h5.group(runs);
  std::vector<uint8_t> run_phase;
  std::vector<uint64_t> run_evals;
  std::vector<int32_t> run_codes;
  std::vector<std::string> run_alg, run_term;
  for (const OptimizeRunRecord& run : r.runs) {
    run_phase.push_back(static_cast<uint8_t>(run.phase));
    run_evals.push_back(static_cast<uint64_t>(run.evaluations));
    run_codes.push_back(run.nlopt_result);
    run_alg.push_back(run.algorithm);
    run_term.push_back(run.termination);
  }
  if (!r.runs.empty()) {
    h5.u8(runs + "/phase", run_phase);
    h5.attr(runs + "/phase", "code_names", phases);
    h5.u64(runs + "/evaluations", run_evals);
    h5.i32(runs + "/nlopt_result", run_codes);
    h5.attr(runs, "algorithm", run_alg);
    h5.attr(runs, "termination", run_term);
  }

  write_design(h5, o + "/best", spec, r.best_detail);
  h5.attr_u64(o + "/best", "evaluation", static_cast<uint64_t>(r.best_evaluation().index));
  h5.attr_u64(o + "/best", "samples", r.inner_samples);
  h5.attr_u64(o + "/best", "seed", r.seed);
  if (r.has_check) {
    write_design(h5, o + "/check", spec, r.check);
    h5.attr_u64(o + "/check", "samples", r.check.evaluation.trials);
    h5.attr_u64(o + "/check", "seed", r.check_seed);
    h5.attr(o + "/check", "seconds", r.check_seconds);
  }
  h5.commit();
}

}  // namespace h2vtol
