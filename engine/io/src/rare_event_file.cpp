#include "h2vtol/engine/io/rare_event_file.hpp"

#include <cmath>
#include <limits>
#include <vector>

#include "h2vtol/engine/io/h5file.hpp"

namespace h2vtol {
namespace {

double finite(double v) {
  if (std::isfinite(v)) return v;
  return std::isnan(v) ? 0.0 : std::copysign(std::numeric_limits<double>::max(), v);
}

std::vector<double> finite(std::vector<double> v) {
  for (double& x : v) x = finite(x);
  return v;
}

}  // namespace

void write_rare_event_file(const Study& study, const RareEventRunResult& r, const std::string& out) {
  H5FileWriter w(out);
  w.attr("/", "format", std::string(kRareEventFormat));
  w.attr("/", "format_version", std::string(kRareEventFormatVersion));
  w.attr("/", "command", std::string("run"));
  w.attr("/", "h2vtol_version", std::string(H2VTOL_VERSION));
  w.attr("/", "study_name", study.name);
  w.attr("/", "kind", std::string(study_kind_name(r.kind)));
  w.attr("/", "estimator", std::string(estimator_name(r.estimator)));
  w.attr("/", "study_toml", study_to_toml(study));
  w.attr_u64("/", "seed", r.seed);
  w.attr_u64("/", "threads", static_cast<uint64_t>(r.threads));
  w.attr("/", "created_utc", utc_now());

  const std::string g = "/rare_event";
  w.group(g);
  w.attr(g, "status", std::string(rare_event_status_name(r.status)));
  w.attr(g, "message", r.message);
  w.f64(g + "/probability", finite(r.probability));
  w.f64(g + "/ci95", std::vector<double>{finite(r.ci95.lo), finite(r.ci95.hi)});
  w.f64(g + "/cov", finite(r.cov));
  w.attr_u64(g + "/cov", "cov_infinite", r.cov_infinite ? 1 : 0);
  w.u64(g + "/evaluations", r.evaluations);
  w.f64(g + "/seconds", finite(r.seconds), {"units", "s"});
  w.f64(g + "/monte_carlo_samples_for_same_cov", finite(r.monte_carlo_samples_for_same_cov));
  w.attr(g + "/monte_carlo_samples_for_same_cov", "cov", finite(r.monte_carlo_cov));
  w.attr_u64(g + "/monte_carlo_samples_for_same_cov", "available", r.has_monte_carlo_equivalent ? 1 : 0);
  w.f64(g + "/monte_carlo_seconds_for_same_cov", finite(r.monte_carlo_seconds_for_same_cov),
        {"units", "s"});
  w.group(g + "/inputs");
  w.attr(g + "/inputs", "names", r.input_names);
  w.attr(g + "/inputs", "units", r.input_units);

  if (r.has_form) {
    const std::string f = g + "/form";
    const FormResult& fr = r.sorm.form;
    w.group(f);
    w.attr(f, "status", std::string(rare_event_status_name(fr.status)));
    w.attr(f, "sorm_status", std::string(rare_event_status_name(r.sorm.status)));
    w.attr(f, "criterion", r.form_criterion);
    std::vector<std::string> mode_names;
    std::vector<double> mode_betas;
    for (const RareEventRunResult::FormMode& m : r.form_modes) {
      mode_names.push_back(m.criterion);
      mode_betas.push_back(m.beta);
    }
    w.f64(f + "/mode_beta", finite(mode_betas));
    w.attr(f + "/mode_beta", "criteria", mode_names);
    w.u64(f + "/evaluations", r.sorm.evaluations);
    w.f64(f + "/beta", finite(fr.beta));
    w.attr_u64(f + "/beta", "beta_infinite", r.beta_infinite ? 1 : 0);
    w.f64(f + "/design_point_u", finite(fr.design_point));
    w.f64(f + "/design_point_x", finite(r.design_point_x));
    w.f64(f + "/alpha", finite(fr.alpha));
    w.f64(f + "/importance_factors", finite(fr.importance_factors));
    w.f64(f + "/limit_state_at_design_point", finite(fr.g_at_design_point));
    w.f64(f + "/probability_form", finite(fr.estimate));
    w.f64(f + "/probability_breitung", finite(r.sorm.breitung));
    w.f64(f + "/probability_hohenbichler_rackwitz", finite(r.sorm.hohenbichler_rackwitz));
    w.f64(f + "/probability_tvedt", finite(r.sorm.tvedt));
    w.f64(f + "/curvatures", finite(r.sorm.curvatures));
  }
  if (r.has_importance_sampling) {
    const std::string s = g + "/importance_sampling";
    w.group(s);
    w.attr(s, "status", std::string(rare_event_status_name(r.importance.status)));
    w.u64(s + "/evaluations", r.importance.evaluations);
    w.u64(s + "/failures", r.importance.failures);
    w.u64(s + "/nan_evaluations", r.importance.nan_evaluations);
  }
  if (r.has_subset) {
    const std::string s = g + "/subset";
    const SubsetRepeatedResult& sr = r.subset;
    w.group(s);
    std::vector<double> thresholds, probabilities, cov, estimates, reported;
    if (!sr.runs.empty()) {
      for (const SubsetLevel& l : sr.runs.front().levels) {
        thresholds.push_back(l.threshold);
        probabilities.push_back(l.probability);
        cov.push_back(l.cov);
      }
    }
    for (const SubsetResult& run : sr.runs) {
      estimates.push_back(run.estimate);
      reported.push_back(run.cov);
    }
    w.attr(s, "levels_of", std::string("repetition 0"));
    w.f64(s + "/level_thresholds", finite(thresholds));
    w.f64(s + "/level_probabilities", finite(probabilities));
    w.f64(s + "/level_cov", finite(cov));
    w.f64(s + "/repetition_estimates", finite(estimates));
    w.f64(s + "/repetition_cov", finite(reported));
    w.f64(s + "/spread_cov", finite(sr.spread_cov));
    w.f64(s + "/mean_reported_cov", finite(sr.mean_reported_cov));
    w.f64(s + "/mean_reported_cov_upper", finite(sr.mean_reported_cov_upper));
  }
  w.attr_u64("/", "complete", 1);
  w.commit();
}

}  // namespace h2vtol
