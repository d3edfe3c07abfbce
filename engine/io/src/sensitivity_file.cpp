#include "h2vtol/engine/io/sensitivity_file.hpp"

#include "h2vtol/engine/io/h5file.hpp"

namespace h2vtol {

void write_sensitivity_h5(const std::string& path, const Study& study,
                          const SensitivityRunResult& r) {
  H5FileWriter h5(path);  // FILE.partial, renamed by commit(), removed on an error
  h5.attr("/", "h2vtol_version", std::string(H2VTOL_VERSION));
  h5.attr("/", "format_version", std::string(kSensitivityFormatVersion));
  h5.attr("/", "command", std::string("run"));
  h5.attr("/", "study_kind", std::string("sensitivity"));
  h5.attr("/", "base_kind", std::string(study_kind_name(r.base)));
  h5.attr("/", "sampler", std::string(sampler_kind_name(study.run.sampler)));
  h5.attr("/", "study_toml", study_to_toml(study));
  h5.attr("/", "study_name", study.name);
  h5.attr("/", "created_utc", utc_now());
  h5.attr_u64("/", "seed", r.seed);
  h5.attr_u64("/", "base_samples", r.base_samples);
  h5.attr_u64("/", "evaluations", r.evaluations);
  h5.attr_u64("/", "bootstrap_resamples", static_cast<uint64_t>(r.resamples));
  h5.attr_u64("/", "complete", 1);

  const std::string g = "/sensitivity";
  h5.group(g);
  h5.attr(g, "inputs", r.inputs);
  h5.attr(g, "input_units", r.input_units);
  h5.attr(g, "first_order_estimator", std::string("Saltelli 2010: mean(f_B (f_ABi - f_A)) / V"));
  h5.attr(g, "total_estimator", std::string("Jansen 1999: mean((f_A - f_ABi)^2) / (2 V)"));
  h5.attr(g, "interval", std::string("95 % percentile bootstrap over the N base rows"));
  h5.f64(g + "/failures_a", static_cast<double>(r.failures_a), {"units", "-"});
  h5.f64(g + "/p_failure_a", r.p_failure_a, {"units", "-"});
  h5.f64(g + "/p_failure_a_ci95", std::vector<double>{r.p_failure_a_ci95.lo, r.p_failure_a_ci95.hi},
         {"units", "-", "method", "Wilson over the A rows"});
  for (const SensitivityOutput& o : r.outputs) {
    const std::string p = g + "/" + o.name;
    const SobolIndices& s = o.indices;
    h5.group(p);
    h5.attr(p, "units", o.unit);
    h5.attr(p, "mean", s.mean);
    h5.attr(p, "variance", s.variance);
    h5.attr_u64(p, "constant", s.constant ? 1 : 0);
    h5.f64(p + "/first_order", s.first_order, {"units", "-"});
    h5.f64(p + "/total", s.total, {"units", "-"});
    auto pairs = [](const std::vector<Interval>& ci) {
      std::vector<double> v;
      for (const Interval& i : ci) {
        v.push_back(i.lo);
        v.push_back(i.hi);
      }
      return v;
    };
    h5.f64_matrix(p + "/first_order_ci95", pairs(s.first_order_ci), 2, {"units", "-"});
    h5.f64_matrix(p + "/total_ci95", pairs(s.total_ci), 2, {"units", "-"});
  }
  h5.commit();
}

}  // namespace h2vtol
