#include "rare_event_command.hpp"

#include <cstdio>
#include <iostream>

#include "h2vtol/engine/exec/rare_event_run.hpp"
#include "h2vtol/engine/io/output_path.hpp"
#include "h2vtol/engine/io/rare_event_file.hpp"
#include "h2vtol/engine/report/rare_event_report.hpp"
#include "h2vtol/models/error.hpp"

namespace h2vtol::cli {

int run_rare_event_command(const std::string& path, const Study& study, const RunOptions& options,
                           const RareEventCommandFlags& flags) {
  if (!flags.refused.empty()) {
    throw InputError("run " + flags.refused + ": not with study.estimator = \"" +
                     estimator_name(study.run.estimator) +
                     "\" (a rare-event estimator chooses its own points and stores no rows; its "
                     "settings are in [rare_event]); --seed, --threads, --out, --force, "
                     "--no-write and --json apply");
  }
  std::string out_path;
  if (!flags.no_write) {
    out_path = flags.out.empty() ? "results/" + study.name + ".h5" : flags.out;
    check_output_path(out_path, flags.force);
  }
  const RareEventRunResult result = run_rare_event(study, options);
  if (!out_path.empty()) write_rare_event_file(study, result, out_path);
  if (flags.json) {
    std::cout << rare_event_report_json(study, result);
  } else {
    std::cout << rare_event_report_text(study, result);
  }
  if (!out_path.empty()) (flags.json ? std::cerr : std::cout) << "wrote " << out_path << "\n";

  if (result.status == RareEventStatus::not_finite) {  // no estimate: as a sizing that failed
    std::cerr << path << ": " << result.message << "\n";
    return 3;
  }
  // [expect] P(success) = 1 - P(failure), judged by the estimate's interval.
  const Expectations& e = study.expect;
  const double lo = 1.0 - result.ci95.hi, hi = 1.0 - result.ci95.lo;
  char buf[256];
  if (e.has_p_success_min && lo < e.p_success_min) {
    std::snprintf(buf, sizeof buf, "expect.p_success_min = %g not demonstrated: P(success) 95 %% "
                  "interval [%.6g, %.6g] (%s)\n", e.p_success_min, lo, hi,
                  estimator_name(study.run.estimator));
    std::cerr << path << ": " << buf;
    return 5;
  }
  if (e.has_p_success_max && hi > e.p_success_max) {
    std::snprintf(buf, sizeof buf, "expect.p_success_max = %g not demonstrated: P(success) 95 %% "
                  "interval [%.6g, %.6g] (%s)\n", e.p_success_max, lo, hi,
                  estimator_name(study.run.estimator));
    std::cerr << path << ": " << buf;
    return 5;
  }
  return 0;
}

}  // namespace h2vtol::cli
