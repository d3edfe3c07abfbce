#include "h2vtol/engine/report/sensitivity_report.hpp"

#include <algorithm>
#include <numeric>

#include "h2vtol/engine/io/json.hpp"
#include "h2vtol/engine/report/format.hpp"

namespace h2vtol {
namespace {

// The analysed outputs in report order: the limit state and the failure indicator first.
std::vector<size_t> report_order(const SensitivityRunResult& r) {
  std::vector<size_t> order;
  for (const char* first : {"limit_state", "failure"}) {
    for (size_t k = 0; k < r.outputs.size(); ++k) {
      if (r.outputs[k].name == first) order.push_back(k);
    }
  }
  for (size_t k = 0; k < r.outputs.size(); ++k) {
    if (r.outputs[k].name != "limit_state" && r.outputs[k].name != "failure") order.push_back(k);
  }
  return order;
}

}  // namespace

std::vector<int> rank_by_total(const SobolIndices& s) {
  std::vector<int> rank(s.total.size());
  std::iota(rank.begin(), rank.end(), 0);
  std::stable_sort(rank.begin(), rank.end(), [&](int a, int b) {
    return s.total[static_cast<size_t>(a)] > s.total[static_cast<size_t>(b)];
  });
  return rank;
}

std::string sensitivity_report_text(const Study& study, const SensitivityRunResult& r) {
  std::string out = format_printf(
      "h2vtol run: %s (sensitivity of %s, %s, seed %llu): %llu base rows x (%zu inputs + 2) = "
      "%llu evaluations in %.2f s on %d thread%s\n",
      study.name.c_str(), study_kind_name(r.base), sampler_kind_name(study.run.sampler),
      static_cast<unsigned long long>(r.seed), static_cast<unsigned long long>(r.base_samples),
      r.inputs.size(), static_cast<unsigned long long>(r.evaluations), r.seconds, r.threads,
      r.threads == 1 ? "" : "s");
  out += format_printf(
      "Sobol indices: first order S (Saltelli 2010), total ST (Jansen 1999), 95 %% intervals by "
      "%d bootstrap resamples of the base rows\n",
      r.resamples);
  out += format_printf("P(failure) over the A rows: %.5f [%.5f, %.5f] (Wilson), %llu of %llu\n",
                       r.p_failure_a, r.p_failure_a_ci95.lo, r.p_failure_a_ci95.hi,
                       static_cast<unsigned long long>(r.failures_a),
                       static_cast<unsigned long long>(r.base_samples));
  std::string constant;
  for (size_t k : report_order(r)) {
    const SensitivityOutput& o = r.outputs[k];
    const SobolIndices& s = o.indices;
    if (s.constant) {
      constant += (constant.empty() ? "" : ", ") + o.name;
      continue;
    }
    double sum_s = 0.0;
    for (double v : s.first_order) sum_s += v;
    out += format_printf("\n%s [%s]: mean %.6g, variance %.6g, sum of S = %.3f\n", o.name.c_str(),
                         o.unit.c_str(), s.mean, s.variance, sum_s);
    out += format_printf("  %-36s %-26s %-26s\n", "input (by total index)", "S [95 %]", "ST [95 %]");
    for (int i : rank_by_total(s)) {
      const size_t u = static_cast<size_t>(i);
      out += format_printf("  %-36s %7.4f [%7.4f, %7.4f]  %7.4f [%7.4f, %7.4f]\n",
                           r.inputs[u].c_str(), s.first_order[u], s.first_order_ci[u].lo,
                           s.first_order_ci[u].hi, s.total[u], s.total_ci[u].lo, s.total_ci[u].hi);
    }
  }
  if (!constant.empty()) out += "\nconstant over the design (indices 0): " + constant + "\n";
  return out;
}

std::string sensitivity_report_json(const Study& study, const SensitivityRunResult& r,
                                    const std::string& file) {
  JsonWriter j;
  j.begin_object();
  j.field("study", study.name);
  j.field("kind", "sensitivity");
  j.field("base_kind", study_kind_name(r.base));
  j.field("sampler", sampler_kind_name(study.run.sampler));
  j.field("seed", static_cast<double>(r.seed));
  j.field("base_samples", static_cast<double>(r.base_samples));
  j.field("evaluations", static_cast<double>(r.evaluations));
  j.field("bootstrap_resamples", r.resamples);
  j.field("seconds", r.seconds);
  j.field("threads", r.threads);
  j.field("file", file);
  j.key("inputs").begin_array();
  for (const std::string& name : r.inputs) j.value(name);
  j.end_array();
  j.field("p_failure_a", r.p_failure_a);
  j.key("p_failure_a_ci95").begin_array().value(r.p_failure_a_ci95.lo).value(r.p_failure_a_ci95.hi).end_array();
  j.key("outputs").begin_object();
  for (size_t k : report_order(r)) {
    const SensitivityOutput& o = r.outputs[k];
    const SobolIndices& s = o.indices;
    j.key(o.name).begin_object();
    j.field("unit", o.unit);
    j.field("constant", s.constant);
    j.field("mean", s.mean);
    j.field("variance", s.variance);
    auto list = [&](const char* name, const std::vector<double>& v) {
      j.key(name).begin_array();
      for (double x : v) j.value(x);
      j.end_array();
    };
    auto intervals = [&](const char* name, const std::vector<Interval>& v) {
      j.key(name).begin_array();
      for (const Interval& i : v) j.begin_array().value(i.lo).value(i.hi).end_array();
      j.end_array();
    };
    list("first_order", s.first_order);
    intervals("first_order_ci95", s.first_order_ci);
    list("total", s.total);
    intervals("total_ci95", s.total_ci);
    j.key("ranking").begin_array();
    for (int i : rank_by_total(s)) j.value(r.inputs[static_cast<size_t>(i)]);
    j.end_array();
    j.end_object();
  }
  j.end_object();
  j.end_object();
  return j.str() + "\n";
}

}  // namespace h2vtol
