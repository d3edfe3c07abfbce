#include "h2vtol/engine/report/run_report.hpp"

#include <cstdio>

namespace h2vtol {

std::string run_summary_text(const Study& study, const RunResult& r) {
  std::string out;
  char buf[512];
  std::snprintf(buf, sizeof buf, "h2vtol run: %s (%s, %s, seed %llu): %llu %s in %.2f s on %d thread%s (%.3g per s)\n",
                study.name.c_str(), study_kind_name(r.kind), sampler_kind_name(study.run.sampler),
                static_cast<unsigned long long>(r.seed), static_cast<unsigned long long>(r.samples),
                r.kind == StudyKind::nested ? "designs" : "samples", r.seconds, r.threads,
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
  std::snprintf(buf, sizeof buf, "P(success) = %.5f  95%% CI [%.5f, %.5f] (Wilson), [%.5f, %.5f] (Clopper-Pearson), %llu of %llu%s\n",
                r.p_success(), r.wilson.lo, r.wilson.hi, r.clopper_pearson.lo, r.clopper_pearson.hi,
                static_cast<unsigned long long>(r.successes), static_cast<unsigned long long>(r.trials),
                r.kind == StudyKind::nested ? " inner flights" : "");
  out += buf;
  out += "status:";
  for (int s = 0; s < kStatusCount; ++s) {
    if (r.status_counts[s]) {
      std::snprintf(buf, sizeof buf, " %s %llu;", std::string(status_name(s)).c_str(),
                    static_cast<unsigned long long>(r.status_counts[s]));
      out += buf;
    }
  }
  out += "\nfailure modes:";
  bool any = false;
  for (int f = 0; f < kFailureBitCount; ++f) {
    if (r.failure_counts[f]) {
      std::snprintf(buf, sizeof buf, " %s %llu (%.3f %%);", std::string(failure_bit_name(f)).c_str(),
                    static_cast<unsigned long long>(r.failure_counts[f]),
                    100.0 * static_cast<double>(r.failure_counts[f]) / static_cast<double>(r.samples));
      out += buf;
      any = true;
    }
  }
  out += any ? "\n" : " none\n";
  std::snprintf(buf, sizeof buf, "%-24s %8s %12s %12s %12s %12s %12s %12s\n", "output", "unit", "mean", "std", "q05", "q50", "q95", "q99");
  out += buf;
  for (const OutputStatistics& o : r.outputs) {
    std::snprintf(buf, sizeof buf, "%-24s %8s %12.6g %12.6g %12.6g %12.6g %12.6g %12.6g\n", o.name.c_str(), o.unit.c_str(),
                  o.moments.mean, o.moments.std(), o.sketch.quantile(0.05), o.sketch.quantile(0.5),
                  o.sketch.quantile(0.95), o.sketch.quantile(0.99));
    out += buf;
  }
  return out;
}

}  // namespace h2vtol
