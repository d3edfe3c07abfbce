// The HDF5 file of h2vtol optimize (layout in results/README.md).
#include "h2vtol/engine/io/optimize_file.hpp"

#include "h2vtol/engine/io/h5file.hpp"
#include "h2vtol/engine/study/fields.hpp"

namespace h2vtol {
namespace {

std::vector<std::string> status_names() {
  std::vector<std::string> v;
  for (int s = 0; s < kStatusCount; ++s) v.emplace_back(status_name(s));
  return v;
}
std::vector<std::string> bit_names() {
  std::vector<std::string> v;
  // The optimizer flies the mission kinds: their bits (outputs.hpp listed_failure_bits).
  for (int b = 0; b < listed_failure_bits(false); ++b) v.emplace_back(failure_bit_name(b));
  return v;
}

// /optimization/best and /optimization/check: one evaluated design with its statistics.
// `level`: the probability of the limit-state quantile (the bound's level in-sample, 1 - target
// on a check sample).
void write_design(H5FileWriter& h5, const std::string& g, const OptimizeSpec& spec,
                  const DetailedEvaluation& d, double level) {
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
  h5.attr(g + "/limit_state_quantile", "probability", level);
  h5.f64(g + "/nominal_takeoff_mass_kg", e.nominal_takeoff_mass_kg, {"units", "kg"});
  h5.f64(g + "/hydrogen_loaded_kg", e.hydrogen_loaded_kg, {"units", "kg"});
  std::vector<uint64_t> sc(d.status_counts.begin(), d.status_counts.end());
  std::vector<uint64_t> fc(d.failure_counts.begin(), d.failure_counts.begin() + listed_failure_bits(false));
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

void write_optimize_h5(const std::string& path, const Study& study, const OptimizeResult& r) {
  const OptimizeSpec& spec = study.optimize;
  H5FileWriter h5(path);  // FILE.partial, renamed by commit(), removed on an error
  h5.attr("/", "h2vtol_version", std::string(H2VTOL_VERSION));
  h5.attr("/", "format_version", std::string(kOptimizeFormatVersion));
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
  h5.attr(o, "chance_form", std::string(chance_form_name(spec.chance_form)));
  // The chance constraint's bound at the inner N (optimize.hpp, ChanceLevel).
  h5.attr(o, "chance_bound", std::string(chance_bound_name(r.chance.bound)));
  h5.attr(o, "p_success_target", r.chance.target);
  h5.attr(o, "chance_required_p_success", r.chance.required_p);
  h5.attr(o, "chance_limit_state_probability", r.chance.limit_state_probability);
  h5.attr_u64(o, "chance_min_samples", r.chance.min_samples);
  if (r.chance.failures_allowed >= 0) {
    h5.attr_u64(o, "chance_failures_allowed", static_cast<uint64_t>(r.chance.failures_allowed));
  }
  h5.attr(o, "objective", objective_description(spec.objective));
  h5.attr(o, "objective_output", std::string(output_name(spec.objective.output)));
  h5.attr(o, "objective_statistic", std::string(objective_statistic_name(spec.objective.statistic)));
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
  h5.attr(h + "/limit_state_quantile", "probability", r.chance.limit_state_probability);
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

  write_design(h5, o + "/best", spec, r.best_detail, r.chance.limit_state_probability);
  h5.attr_u64(o + "/best", "evaluation", static_cast<uint64_t>(r.best_evaluation().index));
  h5.attr_u64(o + "/best", "samples", r.inner_samples);
  h5.attr_u64(o + "/best", "seed", r.seed);
  if (r.has_check) {
    // The first check seed in detail ...
    write_design(h5, o + "/check", spec, r.check, 1.0 - p_success_target(spec));
    h5.attr_u64(o + "/check", "samples", r.check.evaluation.trials);
    h5.attr_u64(o + "/check", "seed", r.check_seed);
    h5.attr(o + "/check", "seconds", r.checks.empty() ? r.check_seconds : r.checks.front().seconds);
    // ... and every check seed with the pooled estimate and the verdict.
    const std::string cs = o + "/check_seeds";
    h5.group(cs);
    const size_t s = r.checks.size();
    std::vector<uint64_t> seed(s), succ(s), n_trials(s);
    std::vector<double> p(s), lo(s), hi(s), secs(s);
    for (size_t j = 0; j < s; ++j) {
      const OptimizeResult::CheckRun& k = r.checks[j];
      seed[j] = k.seed;
      succ[j] = k.successes;
      n_trials[j] = k.trials;
      p[j] = k.trials ? static_cast<double>(k.successes) / static_cast<double>(k.trials) : 0.0;
      lo[j] = k.wilson.lo;
      hi[j] = k.wilson.hi;
      secs[j] = k.seconds;
    }
    h5.u64(cs + "/seed", seed, {"units", "-"});
    h5.u64(cs + "/successes", succ, {"units", "-"});
    h5.u64(cs + "/trials", n_trials, {"units", "-"});
    h5.f64(cs + "/p_success", p, {"units", "-"});
    h5.f64(cs + "/p_success_ci95_lo", lo, {"units", "-", "method", "wilson"});
    h5.f64(cs + "/p_success_ci95_hi", hi, {"units", "-", "method", "wilson"});
    h5.f64(cs + "/seconds", secs, {"units", "s"});
    h5.u64(cs + "/pooled_successes", r.check_successes);
    h5.u64(cs + "/pooled_trials", r.check_trials);
    h5.f64(cs + "/pooled_p_success",
           r.check_trials ? static_cast<double>(r.check_successes) / static_cast<double>(r.check_trials) : 0.0,
           {"units", "-"});
    h5.f64(cs + "/pooled_p_success_ci95", std::vector<double>{r.check_wilson.lo, r.check_wilson.hi},
           {"units", "-", "method", "wilson"});
    h5.attr(cs, "verdict", std::string(check_verdict_name(r.check_verdict)));
    h5.attr(cs, "target", p_success_target(spec));
    h5.attr(cs, "seconds", r.check_seconds);
  }
  h5.commit();
}

}  // namespace h2vtol
