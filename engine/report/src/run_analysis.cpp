#include "h2vtol/engine/report/run_analysis.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>

#include "h2vtol/engine/io/json.hpp"
#include "h2vtol/engine/report/format.hpp"
#include "h2vtol/models/error.hpp"

namespace h2vtol {
namespace {

// Status codes of /status (results/README.md): 0 success, 1 criteria_failed (the sample flew and
// its criteria were judged); every other code is a sample that did not fly.
constexpr uint8_t kStatusSuccess = 0;
constexpr uint8_t kStatusCriteriaFailed = 1;
constexpr const char* kLimitState = "limit_state";

std::string join(const std::vector<std::string>& names) {
  std::string s;
  for (const std::string& n : names) s += (s.empty() ? "" : ", ") + n;
  return s;
}

// The inputs by decreasing first-order index; ties by decreasing |Spearman|, then lower index.
std::vector<int> rank_by_first_order(const BinnedFirstOrder& fo, const RankCorrelations& rank) {
  std::vector<int> order(fo.first_order.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) {
    const auto ua = static_cast<size_t>(a), ub = static_cast<size_t>(b);
    if (fo.first_order[ua] != fo.first_order[ub]) return fo.first_order[ua] > fo.first_order[ub];
    return std::abs(rank.spearman[ua]) > std::abs(rank.spearman[ub]);
  });
  return order;
}

}  // namespace

void validate(const RunAnalysisOptions& o) {
  if (o.bins != 0 && o.bins < 2) {
    throw InputError("--bins", "--bins " + std::to_string(o.bins) + ": must be 2 or more (0: sqrt(n))");
  }
  if (o.resamples < 1 || o.resamples > 1000000) {
    throw InputError("--resamples", "--resamples " + std::to_string(o.resamples) + ": must be in [1, 1000000]");
  }
  if (!(o.confidence > 0.0 && o.confidence < 1.0)) {
    throw InputError("confidence", "confidence " + std::to_string(o.confidence) + ": must be in (0, 1)");
  }
}

std::vector<size_t> select_outputs(const RunColumns& c, const std::vector<std::string>& outputs) {
  std::vector<size_t> selected;
  if (outputs.empty()) {
    for (size_t k = 0; k < c.output_names.size(); ++k) selected.push_back(k);
  } else {
    for (const std::string& name : outputs) {
      const auto it = std::find(c.output_names.begin(), c.output_names.end(), name);
      if (it == c.output_names.end()) {
        throw InputError("--output", "--output " + name + ": " + c.path + " has no output " + name +
                                         " (its outputs: " + join(c.output_names) + ")");
      }
      const auto k = static_cast<size_t>(it - c.output_names.begin());
      if (std::find(selected.begin(), selected.end(), k) == selected.end()) selected.push_back(k);
    }
  }
  std::stable_partition(selected.begin(), selected.end(),
                        [&](size_t k) { return c.output_names[k] == kLimitState; });
  return selected;
}

RunAnalysis analyze_run(const RunColumns& c, const RunAnalysisOptions& options) {
  validate(options);
  const uint64_t n = c.samples();
  const size_t d = c.input_names.size();
  const int di = static_cast<int>(d);
  RunAnalysis a;
  a.source = c.path;
  a.source_format_version = kAnalyzedResultsFormatVersion;
  a.h2vtol_version = c.run.h2vtol_version;
  a.study_name = c.study_name;
  a.study_kind = c.run.study_kind;
  a.seed = c.run.seed;
  a.samples = n;
  a.inputs_stored = c.inputs_stored;
  a.input_names = c.input_names;
  a.input_units = c.input_units;
  a.bins_option = options.bins;
  a.bootstrap.resamples = options.resamples;
  a.bootstrap.seed = c.run.seed;
  a.bootstrap.confidence = options.confidence;

  const std::vector<size_t> selected = select_outputs(c, options.outputs);

  // The flown rows' inputs, column-major.
  std::vector<uint64_t> flown_rows;
  for (uint64_t j = 0; j < n; ++j) {
    if (c.status[j] == kStatusSuccess || c.status[j] == kStatusCriteriaFailed) flown_rows.push_back(j);
  }
  a.flown = flown_rows.size();
  const size_t nf = flown_rows.size();
  std::vector<double> x_flown(d * nf);
  for (size_t k = 0; k < d; ++k) {
    for (size_t j = 0; j < nf; ++j) x_flown[k * nf + j] = c.inputs[k * n + flown_rows[j]];
  }

  BinningOptions binning;
  binning.bins = options.bins;
  binning.bootstrap = a.bootstrap;
  std::vector<double> y;
  for (size_t k : selected) {
    const std::string& name = c.output_names[k];
    const std::vector<double>& column = c.outputs[k];
    const bool all = name == kLimitState;
    const size_t rows = all ? n : nf;
    if (all) {
      y = column;
    } else {
      y.resize(nf);
      for (size_t j = 0; j < nf; ++j) y[j] = column[flown_rows[j]];
    }
    const char* over = all ? "samples" : "flown samples";
    if (rows < 4) {
      a.skipped.push_back({name, "only " + std::to_string(rows) + " " + over + " (4 at least)"});
      continue;
    }
    const auto [lo, hi] = std::minmax_element(y.begin(), y.end());
    if (*lo == *hi) {
      a.skipped.push_back({name, format_printf("constant over the %zu %s (%.6g)", rows, over, *lo)});
      continue;
    }
    const double* x = all ? c.inputs.data() : x_flown.data();
    OutputSensitivity o;
    o.name = name;
    o.unit = c.output_units[k];
    o.all_samples = all;
    o.rows = rows;
    o.first_order = binned_first_order(x, rows, di, y.data(), binning);
    o.rank = spearman_correlations(x, rows, di, y.data(), options.confidence);
    o.regression = standardised_regression(x, rows, di, y.data());
    o.ranking = rank_by_first_order(o.first_order, o.rank);
    a.outputs.push_back(std::move(o));
  }

  std::vector<uint8_t> failed(n);
  for (uint64_t j = 0; j < n; ++j) failed[j] = c.status[j] != kStatusSuccess ? 1 : 0;
  a.failure = failure_attribution(c.inputs.data(), n, di, failed.data(), options.confidence);
  a.p_fail_ci95 = wilson_interval(a.failure.failures, n, options.confidence);
  a.failure_mode_names = c.failure_bit_names;
  a.failure_mode_counts.assign(c.failure_bit_names.size(), 0);
  for (uint64_t j = 0; j < n; ++j) {
    for (size_t b = 0; b < a.failure_mode_counts.size(); ++b) {
      if (c.failure_modes[j] & (uint32_t{1} << b)) ++a.failure_mode_counts[b];
    }
  }
  return a;
}

// ---------------------------------------------------------------------------------------------
// Text
// ---------------------------------------------------------------------------------------------

namespace {

std::string interval_text(double v, Interval ci, const char* f) {
  const std::string fmt = std::string(f) + " [" + f + ", " + f + "]";
  return format_printf(fmt.c_str(), v, ci.lo, ci.hi);
}

std::string unit_suffix(const std::string& unit) {
  return unit.empty() || unit == "-" ? "" : " " + unit;
}

// "2.10 sd above", "0.40 sd below".
std::string sd_text(double diff) {
  return format_printf("%.2f sd %s", std::abs(diff), diff >= 0 ? "above" : "below");
}

}  // namespace

std::string run_analysis_text(const RunAnalysis& a, const std::string& analysis_file) {
  std::string out;
  out += format_printf("h2vtol analyze-run: %s (study %s, %s, seed %llu): %llu samples, %llu flown; "
                       "inputs %s\n",
                       a.source.c_str(), a.study_name.c_str(), a.study_kind.c_str(),
                       static_cast<unsigned long long>(a.seed), static_cast<unsigned long long>(a.samples),
                       static_cast<unsigned long long>(a.flown),
                       a.inputs_stored ? "as stored" : "drawn again from the stored study and seed (--no-inputs file)");
  out += format_printf("intervals: %.0f %%; first-order index by binning (bias-corrected correlation "
                       "ratio, %s bins, %d bootstrap resamples), Spearman (Fisher z), SRC by least "
                       "squares on standardised inputs\n",
                       100.0 * a.bootstrap.confidence,
                       a.bins_option ? std::to_string(a.bins_option).c_str() : "sqrt(n)",
                       a.bootstrap.resamples);
  const size_t w = std::max<size_t>(
      24, 2 + std::max_element(a.input_names.begin(), a.input_names.end(),
                               [](const std::string& p, const std::string& q) { return p.size() < q.size(); })
                  ->size());

  // Failures first: what the reliability study is for.
  const FailureAttribution& f = a.failure;
  out += format_printf("\nFailures (status other than success): %zu of %llu samples, P(fail) = %.5f "
                       "[%.5f, %.5f] (Wilson)\n",
                       f.failures, static_cast<unsigned long long>(a.samples), a.p_fail(),
                       a.p_fail_ci95.lo, a.p_fail_ci95.hi);
  std::string modes;
  for (size_t b = 0; b < a.failure_mode_counts.size(); ++b) {
    if (a.failure_mode_counts[b] == 0) continue;
    modes += format_printf("%s%s %llu", modes.empty() ? "" : ", ", a.failure_mode_names[b].c_str(),
                           static_cast<unsigned long long>(a.failure_mode_counts[b]));
  }
  out += "failure modes (a sample may have several): " + (modes.empty() ? std::string("none") : modes) + "\n";
  if (!f.contrast) {
    out += f.failures == 0 ? "no sample failed: nothing to attribute\n"
                           : "every sample failed: nothing to contrast\n";
  } else {
    out += "failure attribution: standardised difference (failed mean - successful mean) / pooled sd "
           "[Welch interval], ranked by its size\n";
    out += format_printf("  %-*s %14s %16s  %-8s %s\n", static_cast<int>(w), "input", "failed mean",
                         "successful mean", "unit", "std. difference [ci]");
    for (int i : f.ranking) {
      const auto k = static_cast<size_t>(i);
      const std::string diff =
          f.separating[k] ? std::string(f.standardised_difference[k] > 0 ? "+inf (separating)" : "-inf (separating)")
                          : interval_text(f.standardised_difference[k], f.standardised_difference_ci[k], "%+.3f");
      out += format_printf("  %-*s %14.6g %16.6g  %-8s %s\n", static_cast<int>(w), a.input_names[k].c_str(),
                           f.failed_mean[k], f.successful_mean[k], a.input_units[k].c_str(), diff.c_str());
    }
    // The leading inputs in words: up to three whose interval excludes 0.
    int said = 0;
    for (size_t r = 0; r < f.ranking.size() && said < 3; ++r) {
      const auto k = static_cast<size_t>(f.ranking[r]);
      const Interval ci = f.standardised_difference_ci[k];
      if (!f.separating[k] && ci.lo <= 0.0 && ci.hi >= 0.0) continue;
      ++said;
      const std::string unit = unit_suffix(a.input_units[k]);
      if (f.separating[k]) {
        out += format_printf("  %s separates the failed samples (all %.6g%s) from the successful ones (all %.6g%s)\n",
                             a.input_names[k].c_str(), f.failed_mean[k], unit.c_str(),
                             f.successful_mean[k], unit.c_str());
      } else {
        out += format_printf("  the failed samples had a %s %s the successful ones' (%.4g against %.4g%s; "
                             "[%+.2f, %+.2f] sd)\n",
                             a.input_names[k].c_str(), sd_text(f.standardised_difference[k]).c_str(),
                             f.failed_mean[k], f.successful_mean[k], unit.c_str(),
                             ci.lo, ci.hi);
      }
    }
    if (said == 0) out += "  no input's interval excludes 0: no input stands out among the failures\n";
  }

  for (const OutputSensitivity& o : a.outputs) {
    out += format_printf("\n%s%s over %s %llu %s: R^2 = %.4f (linear fit on the inputs)%s\n", o.name.c_str(),
                         o.unit.empty() || o.unit == "-" ? "" : (" [" + o.unit + "]").c_str(),
                         o.all_samples ? "all" : "the", static_cast<unsigned long long>(o.rows),
                         o.all_samples ? "samples" : "flown samples", o.regression.r_squared,
                         o.regression.rank_deficient ? " (collinear inputs)" : "");
    out += format_printf("  %-*s %-28s %-28s %s\n", static_cast<int>(w), "input", "first order [ci]",
                         "Spearman [ci]", "SRC");
    for (int i : o.ranking) {
      const auto k = static_cast<size_t>(i);
      out += format_printf("  %-*s %-28s %-28s %+.4f%s\n", static_cast<int>(w), a.input_names[k].c_str(),
                           interval_text(o.first_order.first_order[k], o.first_order.first_order_ci[k], "%.4f").c_str(),
                           interval_text(o.rank.spearman[k], o.rank.spearman_ci[k], "%+.4f").c_str(),
                           o.regression.src[k], o.first_order.constant_input[k] ? " (constant)" : "");
    }
  }
  if (!a.skipped.empty()) {
    out += "\nnot analysed:\n";
    for (const SkippedOutput& s : a.skipped) out += "  " + s.name + ": " + s.reason + "\n";
  }
  if (!analysis_file.empty()) out += "\nwrote " + analysis_file + "\n";
  return out;
}

// ---------------------------------------------------------------------------------------------
// JSON
// ---------------------------------------------------------------------------------------------

namespace {

void interval_json(JsonWriter& j, const char* key, Interval ci) {
  j.key(key).begin_array().value(ci.lo).value(ci.hi).end_array();
}

void names_json(JsonWriter& j, const char* key, const std::vector<std::string>& names) {
  j.key(key).begin_array();
  for (const std::string& n : names) j.value(n);
  j.end_array();
}

}  // namespace

std::string run_analysis_json(const RunAnalysis& a, const std::string& analysis_file) {
  JsonWriter j;
  j.begin_object();
  j.field("source", a.source);
  j.field("analysis_file", analysis_file);
  j.field("format_version", kRunAnalysisFormatVersion);
  j.field("study", a.study_name);
  j.field("study_kind", a.study_kind);
  j.field("seed", static_cast<double>(a.seed));
  j.field("samples", static_cast<double>(a.samples));
  j.field("flown", static_cast<double>(a.flown));
  j.field("inputs_stored", a.inputs_stored);
  names_json(j, "inputs", a.input_names);
  names_json(j, "input_units", a.input_units);
  j.field("bins", a.bins_option);
  j.field("resamples", a.bootstrap.resamples);
  j.field("confidence", a.bootstrap.confidence);

  j.key("outputs").begin_array();
  for (const OutputSensitivity& o : a.outputs) {
    j.begin_object();
    j.field("name", o.name);
    j.field("unit", o.unit);
    j.field("rows", o.all_samples ? "all" : "flown");
    j.field("samples", static_cast<double>(o.rows));
    j.field("r_squared", o.regression.r_squared);
    j.field("rank_deficient", o.regression.rank_deficient);
    j.key("inputs").begin_array();  // ranked
    for (int i : o.ranking) {
      const auto k = static_cast<size_t>(i);
      j.begin_object();
      j.field("name", a.input_names[k]);
      j.field("first_order", o.first_order.first_order[k]);
      interval_json(j, "first_order_ci95", o.first_order.first_order_ci[k]);
      j.field("spearman", o.rank.spearman[k]);
      interval_json(j, "spearman_ci95", o.rank.spearman_ci[k]);
      j.field("src", o.regression.src[k]);
      j.field("bins", o.first_order.bins[k]);
      j.field("constant", o.first_order.constant_input[k] != 0);
      j.end_object();
    }
    j.end_array();
    j.end_object();
  }
  j.end_array();

  j.key("skipped").begin_array();
  for (const SkippedOutput& s : a.skipped) {
    j.begin_object().field("name", s.name).field("reason", s.reason).end_object();
  }
  j.end_array();

  const FailureAttribution& f = a.failure;
  j.key("failure_attribution").begin_object();
  j.field("failures", static_cast<double>(f.failures));
  j.field("successes", static_cast<double>(f.successes));
  j.field("p_fail", a.p_fail());
  interval_json(j, "p_fail_ci95", a.p_fail_ci95);
  j.field("contrast", f.contrast);
  j.key("failure_modes").begin_object();
  for (size_t b = 0; b < a.failure_mode_counts.size(); ++b) {
    j.field(a.failure_mode_names[b], static_cast<double>(a.failure_mode_counts[b]));
  }
  j.end_object();
  j.key("inputs").begin_array();  // ranked
  for (int i : f.ranking) {
    const auto k = static_cast<size_t>(i);
    j.begin_object();
    j.field("name", a.input_names[k]);
    j.field("unit", a.input_units[k]);
    j.field("failed_mean", f.failed_mean[k]);
    j.field("successful_mean", f.successful_mean[k]);
    j.field("standardised_difference", stored_standardised_difference(f.standardised_difference[k]));
    interval_json(j, "standardised_difference_ci95",
                  {stored_standardised_difference(f.standardised_difference_ci[k].lo),
                   stored_standardised_difference(f.standardised_difference_ci[k].hi)});
    j.field("separating", f.separating[k] != 0);
    j.field("constant", f.constant_input[k] != 0);
    j.end_object();
  }
  j.end_array();
  j.end_object();
  j.end_object();
  return j.str() + "\n";
}

}  // namespace h2vtol
