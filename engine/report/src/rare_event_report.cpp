#include "h2vtol/engine/report/rare_event_report.hpp"

#include <cmath>
#include <cstdio>
#include <limits>

#include "h2vtol/engine/io/json.hpp"

namespace h2vtol {
namespace {

std::string seconds_text(double s) {
  char buf[64];
  if (s < 120) {
    std::snprintf(buf, sizeof buf, "%.3g s", s);
  } else if (s < 2 * 3600) {
    std::snprintf(buf, sizeof buf, "%.3g min", s / 60);
  } else if (s < 2 * 86400) {
    std::snprintf(buf, sizeof buf, "%.3g h", s / 3600);
  } else if (s < 2 * 365.25 * 86400) {
    std::snprintf(buf, sizeof buf, "%.3g days", s / 86400);
  } else {
    std::snprintf(buf, sizeof buf, "%.3g years", s / (365.25 * 86400));
  }
  return buf;
}

std::string cov_text(const RareEventRunResult& r) {
  if (r.cov_infinite) return "infinite";
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.3g", r.cov);
  return buf;
}

}  // namespace

std::string rare_event_report_text(const Study& study, const RareEventRunResult& r) {
  std::string out;
  char buf[768];
  std::snprintf(buf, sizeof buf,
                "h2vtol run: %s (%s, estimator %s, seed %llu): %llu limit-state evaluations in "
                "%.2f s on %d thread%s (%.3g per s)\n",
                study.name.c_str(), study_kind_name(r.kind), estimator_name(r.estimator),
                static_cast<unsigned long long>(r.seed),
                static_cast<unsigned long long>(r.evaluations), r.seconds, r.threads,
                r.threads == 1 ? "" : "s", r.evaluations_per_second);
  out += buf;
  out += "standard normal space: " + std::to_string(r.input_names.size()) +
         " sampled fields (Nataf transform with the study's Gaussian copula)\n";
  if (r.kind == StudyKind::transition) {
    out += r.estimator == Estimator::form
               ? "transition: every FORM/SORM point flies one turbulence realisation (sample "
                 "index 0): the design point is conditional on it\n"
               : "transition: each point flies its own turbulence realisation (an index hashed "
                 "from the point): the estimate includes the turbulence\n";
  }
  if (r.estimator == Estimator::form) {
    std::snprintf(buf, sizeof buf, "P(failure) = %.4g (SORM, Tvedt; FORM and SORM are approximations: "
                  "no sampling interval)\n", r.probability);
  } else {
    std::snprintf(buf, sizeof buf, "P(failure) = %.4g  95%% CI [%.4g, %.4g], CoV %s\n",
                  r.probability, r.ci95.lo, r.ci95.hi, cov_text(r).c_str());
  }
  out += buf;
  out += std::string("status: ") + rare_event_status_name(r.status) +
         (r.message.empty() ? "" : " (" + r.message + ")") + "\n";

  if (r.has_form) {
    const FormResult& f = r.sorm.form;
    if (r.beta_infinite) {
      std::snprintf(buf, sizeof buf, "FORM: beta %s (%s), %llu evaluations\n",
                    f.beta > 0 ? "+infinite" : "-infinite", rare_event_status_name(f.status),
                    static_cast<unsigned long long>(f.evaluations));
    } else {
      std::snprintf(buf, sizeof buf,
                    "FORM: beta = %.4f, P = Phi(-beta) = %.4g (%s, %d iterations, %llu "
                    "evaluations); limit state at the design point %.3g\n",
                    f.beta, f.estimate, rare_event_status_name(f.status), f.iterations,
                    static_cast<unsigned long long>(f.evaluations), f.g_at_design_point);
    }
    out += buf;
    if (!r.form_modes.empty()) {
      out += "FORM per failure mode (the design point: " + r.form_criterion + "):";
      for (size_t i = 0; i < r.form_modes.size(); ++i) {
        const RareEventRunResult::FormMode& m = r.form_modes[i];
        if (std::abs(m.beta) == std::numeric_limits<double>::max()) {
          std::snprintf(buf, sizeof buf, "%s %s beta %sinfinite (%s)", i ? "," : "", m.criterion.c_str(),
                        m.beta > 0 ? "+" : "-", rare_event_status_name(m.status));
        } else {
          std::snprintf(buf, sizeof buf, "%s %s beta %.4g (%s)", i ? "," : "", m.criterion.c_str(),
                        m.beta, rare_event_status_name(m.status));
        }
        out += buf;
      }
      out += "\n";
    }
    if (!f.design_point.empty()) {
      std::snprintf(buf, sizeof buf,
                    "SORM (%s): Breitung %.4g, Hohenbichler-Rackwitz %.4g, Tvedt %.4g (%llu "
                    "evaluations with FORM's)\n",
                    rare_event_status_name(r.sorm.status), r.sorm.breitung,
                    r.sorm.hohenbichler_rackwitz, r.sorm.tvedt,
                    static_cast<unsigned long long>(r.sorm.evaluations));
      out += buf;
      out += "importance factors alpha^2 (ranked):\n";
      for (const int k : r.importance_ranking) {
        const size_t i = static_cast<size_t>(k);
        std::snprintf(buf, sizeof buf, "  %-36s %6.3f  (alpha %+.3f, u* %+.3f, x* %.6g %s)\n",
                      r.input_names[i].c_str(), f.importance_factors[i], f.alpha[i],
                      f.design_point[i], r.design_point_x[i], r.input_units[i].c_str());
        out += buf;
      }
      out += "the likeliest failure:";
      for (size_t n = 0; n < r.importance_ranking.size(); ++n) {
        const size_t i = static_cast<size_t>(r.importance_ranking[n]);
        std::snprintf(buf, sizeof buf, "%s %s %.4g%s%s", n ? "," : "", r.input_names[i].c_str(),
                      r.design_point_x[i], r.input_units[i] == "-" ? "" : " ",
                      r.input_units[i] == "-" ? "" : r.input_units[i].c_str());
        out += buf;
      }
      out += "\n";
    }
  }
  if (r.has_importance_sampling) {
    std::snprintf(buf, sizeof buf,
                  "importance sampling around u* (a share %.3g of the samples from N(0, I), the "
                  "defensive mixture): %llu evaluations (%llu failed), %s; FORM/SORM's %llu "
                  "evaluations before\n",
                  study.run.rare_event.defensive_fraction,
                  static_cast<unsigned long long>(r.importance.evaluations),
                  static_cast<unsigned long long>(r.importance.failures),
                  rare_event_status_name(r.importance.status),
                  static_cast<unsigned long long>(r.sorm.evaluations));
    out += buf;
  }
  if (r.has_subset) {
    const SubsetRepeatedResult& s = r.subset;
    std::snprintf(buf, sizeof buf,
                  "subset simulation: %d runs of N = %d per level, p0 = %.3g; one run's CoV: "
                  "spread %.3g, Au-Beck %.3g (upper bound %.3g)\n",
                  static_cast<int>(s.runs.size()), study.run.rare_event.samples_per_level,
                  study.run.rare_event.p0, s.spread_cov, s.mean_reported_cov,
                  s.mean_reported_cov_upper);
    out += buf;
    if (!s.runs.empty()) {
      out += "levels (run 0): threshold, conditional probability, CoV\n";
      for (size_t i = 0; i < s.runs.front().levels.size(); ++i) {
        const SubsetLevel& l = s.runs.front().levels[i];
        std::snprintf(buf, sizeof buf, "  %2zu  %+.4g  %.4g  %.3g\n", i, l.threshold,
                      l.probability, l.cov);
        out += buf;
      }
    }
  }
  if (r.has_monte_carlo_equivalent) {
    std::snprintf(buf, sizeof buf,
                  "plain Monte Carlo for a CoV of %.3g: %.3g samples (%.3g times these "
                  "evaluations), %s at this run's rate\n",
                  r.monte_carlo_cov, r.monte_carlo_samples_for_same_cov,
                  r.evaluations ? r.monte_carlo_samples_for_same_cov / static_cast<double>(r.evaluations) : 0.0,
                  seconds_text(r.monte_carlo_seconds_for_same_cov).c_str());
    out += buf;
  }
  return out;
}

std::string rare_event_report_json(const Study& study, const RareEventRunResult& r) {
  JsonWriter j;
  j.begin_object();
  j.field("command", "run");
  j.field("study", study.name);
  j.field("kind", study_kind_name(r.kind));
  j.field("estimator", estimator_name(r.estimator));
  j.field("seed", static_cast<double>(r.seed));
  j.field("threads", r.threads);
  j.field("status", rare_event_status_name(r.status));
  j.field("message", r.message);
  j.field("probability", r.probability);
  j.key("ci95").begin_array().value(r.ci95.lo).value(r.ci95.hi).end_array();
  j.field("cov", r.cov);
  j.field("cov_infinite", r.cov_infinite);
  j.field("evaluations", static_cast<double>(r.evaluations));
  j.field("seconds", r.seconds);
  j.field("evaluations_per_second", r.evaluations_per_second);
  j.key("monte_carlo_for_same_cov").begin_object();
  j.field("available", r.has_monte_carlo_equivalent);
  j.field("cov", r.monte_carlo_cov);
  j.field("samples", r.monte_carlo_samples_for_same_cov);
  j.field("seconds", r.monte_carlo_seconds_for_same_cov);
  j.end_object();
  j.key("inputs").begin_array();
  for (const std::string& n : r.input_names) j.value(n);
  j.end_array();
  j.key("units").begin_array();
  for (const std::string& u : r.input_units) j.value(u);
  j.end_array();
  if (r.has_form) {
    const FormResult& f = r.sorm.form;
    j.key("form").begin_object();
    j.field("status", rare_event_status_name(f.status));
    j.field("beta", f.beta);
    j.field("beta_infinite", r.beta_infinite);
    j.field("probability_form", f.estimate);
    j.field("evaluations", static_cast<double>(f.evaluations));
    j.field("limit_state_at_design_point", f.g_at_design_point);
    j.field("criterion", r.form_criterion);
    j.key("modes").begin_array();
    for (const RareEventRunResult::FormMode& m : r.form_modes) {
      j.begin_object();
      j.field("criterion", m.criterion);
      j.field("status", rare_event_status_name(m.status));
      j.field("beta", m.beta);
      j.field("evaluations", static_cast<double>(m.evaluations));
      j.end_object();
    }
    j.end_array();
    auto array = [&](const char* name, const std::vector<double>& v) {
      j.key(name).begin_array();
      for (const double x : v) j.value(x);
      j.end_array();
    };
    array("design_point_u", f.design_point);
    array("design_point_x", r.design_point_x);
    array("alpha", f.alpha);
    array("importance_factors", f.importance_factors);
    j.key("ranking").begin_array();
    for (const int k : r.importance_ranking) j.value(r.input_names[static_cast<size_t>(k)]);
    j.end_array();
    j.key("sorm").begin_object();
    j.field("status", rare_event_status_name(r.sorm.status));
    j.field("evaluations", static_cast<double>(r.sorm.evaluations));
    j.field("breitung", r.sorm.breitung);
    j.field("hohenbichler_rackwitz", r.sorm.hohenbichler_rackwitz);
    j.field("tvedt", r.sorm.tvedt);
    array("curvatures", r.sorm.curvatures);
    j.end_object();
    j.end_object();
  }
  if (r.has_importance_sampling) {
    j.key("importance_sampling").begin_object();
    j.field("status", rare_event_status_name(r.importance.status));
    j.field("evaluations", static_cast<double>(r.importance.evaluations));
    j.field("failures", static_cast<double>(r.importance.failures));
    j.end_object();
  }
  if (r.has_subset) {
    const SubsetRepeatedResult& s = r.subset;
    j.key("subset").begin_object();
    j.field("repetitions", static_cast<int>(s.runs.size()));
    j.field("spread_cov", s.spread_cov);
    j.field("mean_reported_cov", s.mean_reported_cov);
    j.field("mean_reported_cov_upper", s.mean_reported_cov_upper);
    j.key("repetition_estimates").begin_array();
    for (const SubsetResult& run : s.runs) j.value(run.estimate);
    j.end_array();
    j.key("levels").begin_array();
    if (!s.runs.empty()) {
      for (const SubsetLevel& l : s.runs.front().levels) {
        j.begin_object();
        j.field("threshold", l.threshold);
        j.field("probability", l.probability);
        j.field("cov", l.cov);
        j.end_object();
      }
    }
    j.end_array();
    j.end_object();
  }
  j.end_object();
  return j.str() + "\n";
}

}  // namespace h2vtol
