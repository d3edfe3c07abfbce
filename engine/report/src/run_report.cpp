#include "h2vtol/engine/report/run_report.hpp"

#include <cstdio>

#include "h2vtol/engine/evaluation/motor_failure_cases.hpp"
#include "h2vtol/engine/io/json.hpp"

namespace h2vtol {

namespace {

// A motor-failure case's name: "rotor 3, hover", "any failure", "all flights", "no failure".
std::string failure_case_name(const FailureCase& c) {
  if (c.rotor == kAnyFailureCase) return "any failure";
  if (c.rotor == kAllFlightsCase) return "all flights";
  if (c.rotor == 0) return "no failure";
  return "rotor " + std::to_string(c.rotor) + ", " + failure_phase_name(c.phase);
}

// The motor-failure table of a transition study with [failure] (motor_failure_cases.hpp).
std::string failure_cases_text(const RunResult& r) {
  std::string out = "motor failure cases (P: Wilson 95% intervals):\n";
  char buf[512];
  std::snprintf(buf, sizeof buf, "  %-22s %8s %9s %7s %7s  %-28s %-28s\n", "case", "flights",
                "continued", "landed", "lost", "P(loss) [95% CI]", "P(continued) [95% CI]");
  out += buf;
  for (const FailureCase& c : failure_cases(r.failure_case_counts)) {
    std::snprintf(buf, sizeof buf, "  %-22s %8llu %9llu %7llu %7llu  %.4g [%.4g, %.4g]%*s %.4g [%.4g, %.4g]\n",
                  failure_case_name(c).c_str(), static_cast<unsigned long long>(c.flights),
                  static_cast<unsigned long long>(c.continued),
                  static_cast<unsigned long long>(c.landed), static_cast<unsigned long long>(c.lost),
                  c.p_loss, c.p_loss_ci95.lo, c.p_loss_ci95.hi, 2, "", c.p_continued,
                  c.p_continued_ci95.lo, c.p_continued_ci95.hi);
    out += buf;
  }
  return out;
}

}  // namespace

std::string run_summary_text(const Study& study, const RunResult& r) {
  std::string out;
  char buf[512];
  // Several MPI ranks (engine/mpi): "2 MPI ranks x 1 thread".
  const std::string ranks = r.processes > 1 ? std::to_string(r.processes) + " MPI ranks x " : "";
  std::snprintf(buf, sizeof buf, "h2vtol run: %s (%s, %s, seed %llu): %llu %s in %.2f s on %s%d thread%s (%.3g per s)\n",
                study.name.c_str(), study_kind_name(r.kind), sampler_kind_name(study.run.sampler),
                static_cast<unsigned long long>(r.seed), static_cast<unsigned long long>(r.samples),
                r.kind == StudyKind::nested ? "designs" : "samples", r.seconds, ranks.c_str(), r.threads,
                r.threads == 1 ? "" : "s",
                r.seconds > 0 ? static_cast<double>(r.samples - r.resumed_from) / r.seconds : 0.0);
  out += buf;
  if (r.resumed_from > 0) {
    std::snprintf(buf, sizeof buf,
                  "resumed: samples [0, %llu) read back from the interrupted run's file, the "
                  "rest evaluated in the time above\n",
                  static_cast<unsigned long long>(r.resumed_from));
    out += buf;
  }
  if (r.has_nominal) {
    if (study.run.nominal_design == NominalDesignChoice::as_built) {
      std::snprintf(buf, sizeof buf, "nominal design: %.4f kg takeoff, %.5f kg hydrogen loaded (as built)\n",
                    r.nominal.masses.total_kg, r.nominal.masses.hydrogen_kg);
    } else {
      std::snprintf(buf, sizeof buf, "nominal design: %.4f kg takeoff, %.5f kg hydrogen loaded (sized in %d iterations)\n",
                    r.nominal.masses.total_kg, r.nominal.masses.hydrogen_kg, r.nominal.iterations);
    }
    out += buf;
  }
  const char* method = interval_method_name(r.p_success_ci95_method);
  std::snprintf(buf, sizeof buf,
                "P(success) = %.5f  95%% CI [%.5f, %.5f] (%s), %llu of %llu%s; pooled Wilson "
                "[%.5f, %.5f], Clopper-Pearson [%.5f, %.5f]\n",
                r.p_success(), r.p_success_ci95.lo, r.p_success_ci95.hi, method,
                static_cast<unsigned long long>(r.successes), static_cast<unsigned long long>(r.trials),
                r.kind == StudyKind::nested ? " inner flights" : "", r.wilson.lo, r.wilson.hi,
                r.clopper_pearson.lo, r.clopper_pearson.hi);
  out += buf;
  if (r.trials > 0 && 1.0 - r.p_success() < 1e-3) {
    // A rare failure reads in scientific notation (0.99999 hides 9e-6 against 4e-6).
    std::snprintf(buf, sizeof buf, "P(failure) = %.3e  95%% CI [%.3e, %.3e] (%s), %llu failed\n",
                  1.0 - r.p_success(), 1.0 - r.p_success_ci95.hi, 1.0 - r.p_success_ci95.lo,
                  method, static_cast<unsigned long long>(r.trials - r.successes));
    out += buf;
  }
  if (r.replicates > 1) {
    std::snprintf(buf, sizeof buf,
                  "intervals of P(success) and of the means: Student t over %llu independent "
                  "replicates (sample i in replicate i mod %llu)\n",
                  static_cast<unsigned long long>(r.replicates),
                  static_cast<unsigned long long>(r.replicates));
    out += buf;
  } else if (r.kind == StudyKind::nested) {
    out += "interval of P(success): Student t over the designs' p (between-design spread and each "
           "design's binomial error), widened to the pooled Wilson interval\n";
  }
  if (r.adaptive) {
    if (r.stop_met) {
      std::snprintf(buf, sizeof buf, "study.stop: targets met at %llu %s (at most %llu)\n",
                    static_cast<unsigned long long>(r.completed),
                    r.kind == StudyKind::nested ? "designs" : "samples",
                    static_cast<unsigned long long>(r.max_samples));
    } else if (r.stop_needed > 0) {
      std::snprintf(buf, sizeof buf,
                    "study.stop: targets NOT met at %llu %s (study.samples, the maximum): about "
                    "%llu would meet them (half widths shrink as 1 / sqrt(n))\n",
                    static_cast<unsigned long long>(r.completed),
                    r.kind == StudyKind::nested ? "designs" : "samples",
                    static_cast<unsigned long long>(r.stop_needed));
    } else {
      std::snprintf(buf, sizeof buf,
                    "study.stop: targets NOT met at %llu %s (study.samples, the maximum); the "
                    "watched statistic has no finite interval yet\n",
                    static_cast<unsigned long long>(r.completed),
                    r.kind == StudyKind::nested ? "designs" : "samples");
    }
    out += buf;
  }
  out += "status:";
  for (int s = 0; s < kStatusCount; ++s) {
    if (r.status_counts[s]) {
      std::snprintf(buf, sizeof buf, " %s %llu;", std::string(status_name(s)).c_str(),
                    static_cast<unsigned long long>(r.status_counts[s]));
      out += buf;
    }
  }
  out += r.kind == StudyKind::nested ? " (designs)\nfailure modes of the inner flights:"
                                     : "\nfailure modes:";
  bool any = false;
  for (int f = 0; f < kFailureBitCount; ++f) {
    if (r.failure_counts[f]) {
      const Interval ci = failure_share_interval(r, f);
      std::snprintf(buf, sizeof buf, "\n  %-26s %10llu  %.4g %%  95%% CI [%.4g, %.4g] %%",
                    std::string(failure_bit_name(f)).c_str(),
                    static_cast<unsigned long long>(r.failure_counts[f]),
                    100.0 * failure_share(r, f), 100.0 * ci.lo, 100.0 * ci.hi);
      out += buf;
      any = true;
    }
  }
  out += any ? "\n" : " none\n";
  if (!r.failure_case_counts.empty()) out += failure_cases_text(r);
  std::snprintf(buf, sizeof buf, "%-24s %8s %12s %12s %12s %12s %12s %12s\n", "output", "unit", "mean", "std", "q05", "q50", "q95", "q99");
  out += buf;
  for (const OutputStatistics& o : r.outputs) {
    std::snprintf(buf, sizeof buf, "%-24s %8s %12.6g %12.6g %12.6g %12.6g %12.6g %12.6g\n", o.name.c_str(), o.unit.c_str(),
                  o.moments.mean, o.moments.std(), o.sketch.quantile(0.05), o.sketch.quantile(0.5),
                  o.sketch.quantile(0.95), o.sketch.quantile(0.99));
    out += buf;
  }
  out += "95% intervals (mean: Student t; quantiles: order statistics, an end that too few "
         "samples cannot bound is the sample min / max)\n";
  for (size_t k = 0; k < r.outputs.size(); ++k) {
    const OutputStatistics& o = r.outputs[k];
    const Interval m = output_mean_interval(r, static_cast<int>(k));
    std::snprintf(buf, sizeof buf, "%-24s mean [%.6g, %.6g]", o.name.c_str(), m.lo, m.hi);
    out += buf;
    for (double q : kSummaryQuantiles) {
      const Interval ci = output_quantile_interval(r, static_cast<int>(k), q);
      std::snprintf(buf, sizeof buf, "  q%02.0f [%.6g, %.6g]", 100.0 * q, ci.lo, ci.hi);
      out += buf;
    }
    out += "\n";
  }
  return out;
}

namespace {

void interval(JsonWriter& j, std::string_view name, const Interval& ci) {
  j.key(name).begin_array().value(ci.lo).value(ci.hi).end_array();
}

}  // namespace

std::string run_summary_json(const Study& study, const RunResult& r, const std::string& out_path) {
  JsonWriter j;
  j.begin_object();
  j.field("format", "h2vtol-run-summary").field("format_version", "1.0");
  j.field("study", study.name).field("kind", study_kind_name(r.kind));
  j.field("sampler", sampler_kind_name(study.run.sampler)).field("seed", r.seed);
  j.field("samples", r.samples).field("completed", r.completed).field("max_samples", r.max_samples);
  j.field("unit", r.kind == StudyKind::nested ? "designs" : "samples");
  j.field("threads", r.threads).field("processes", r.processes).field("seconds", r.seconds);
  j.field("samples_per_second",
          r.seconds > 0 ? static_cast<double>(r.samples - r.resumed_from) / r.seconds : 0.0);
  j.field("resumed_from", r.resumed_from);
  if (r.has_nominal) {
    j.key("nominal_design").begin_object();
    j.field("source", study.run.nominal_design == NominalDesignChoice::as_built ? "as_built" : "sized");
    j.field("takeoff_mass_kg", r.nominal.masses.total_kg).field("hydrogen_kg", r.nominal.masses.hydrogen_kg);
    j.field("sizing_iterations", r.nominal.iterations);
    j.end_object();
  }
  j.field("p_success", r.p_success());
  interval(j, "p_success_ci95", r.p_success_ci95);
  j.field("interval_method", interval_method_name(r.p_success_ci95_method));
  j.field("p_failure", r.trials > 0 ? 1.0 - r.p_success() : 0.0);
  interval(j, "p_failure_ci95", {1.0 - r.p_success_ci95.hi, 1.0 - r.p_success_ci95.lo});
  j.field("successes", r.successes).field("trials", r.trials);
  interval(j, "wilson", r.wilson);
  interval(j, "clopper_pearson", r.clopper_pearson);
  j.field("replicates", r.replicates);
  if (r.adaptive) {
    j.key("stop").begin_object();
    j.field("met", r.stop_met).field("samples_needed", r.stop_needed);
    j.end_object();
  }
  j.key("status_counts").begin_object();
  for (int s = 0; s < kStatusCount; ++s) j.field(status_name(s), r.status_counts[static_cast<size_t>(s)]);
  j.end_object();
  j.key("failure_modes").begin_array();
  for (int f = 0; f < kFailureBitCount; ++f) {
    if (!r.failure_counts[static_cast<size_t>(f)]) continue;
    j.begin_object();
    j.field("name", failure_bit_name(f)).field("count", r.failure_counts[static_cast<size_t>(f)]);
    j.field("share", failure_share(r, f));
    interval(j, "share_ci95", failure_share_interval(r, f));
    j.end_object();
  }
  j.end_array();
  if (!r.failure_case_counts.empty()) {
    // A transition study with [failure]: the motor-failure cases (motor_failure_cases.hpp).
    j.key("motor_failure").begin_array();
    for (const FailureCase& c : failure_cases(r.failure_case_counts)) {
      j.begin_object();
      j.field("case", failure_case_name(c)).field("rotor", c.rotor);
      j.field("phase", failure_phase_name(c.phase));
      j.field("flights", c.flights).field("continued", c.continued).field("landed", c.landed);
      j.field("lost", c.lost);
      j.field("p_loss", c.p_loss);
      interval(j, "p_loss_ci95", c.p_loss_ci95);
      j.field("p_continued", c.p_continued);
      interval(j, "p_continued_ci95", c.p_continued_ci95);
      j.field("p_landed", c.p_landed);
      interval(j, "p_landed_ci95", c.p_landed_ci95);
      j.end_object();
    }
    j.end_array();
  }
  j.key("outputs").begin_array();
  for (size_t k = 0; k < r.outputs.size(); ++k) {
    const OutputStatistics& o = r.outputs[k];
    j.begin_object();
    j.field("name", o.name).field("unit", o.unit);
    j.field("count", o.moments.count);
    j.field("mean", o.moments.mean);
    interval(j, "mean_ci95", output_mean_interval(r, static_cast<int>(k)));
    j.field("std", o.moments.std()).field("min", o.moments.min).field("max", o.moments.max);
    j.key("quantiles").begin_array();
    for (const double q : kSummaryQuantiles) {
      j.begin_object();
      j.field("probability", q).field("value", o.sketch.quantile(q));
      interval(j, "ci95", output_quantile_interval(r, static_cast<int>(k), q));
      j.end_object();
    }
    j.end_array();
    j.end_object();
  }
  j.end_array();
  if (out_path.empty()) {
    j.key("file").value("");
  } else {
    j.field("file", out_path);
  }
  j.end_object();
  return j.str() + "\n";
}

}  // namespace h2vtol
