// h2vtol report of a results file of `h2vtol run` (Monte Carlo: reliability, design_space, nested,
// transition; any sampler; inputs stored or drawn again; float64 or float32 outputs). The summary
// (/summary, /convergence) is read whole; the rows are read `block_rows` at a time in two passes:
//   A: each input's range and quantile sketch (its equal-count bins), the histograms of the
//      summarised outputs (their range is the summary's min and max), the range of the other
//      stored columns, and the rows the scatter plots show;
//   B: P(failure) per input bin, the histograms of the other columns.
// Then the scatter plots read their chosen rows only. Memory: a block of rows and fixed-size
// bins and sketches per column, whatever the number of rows.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <memory>
#include <numeric>

#include "file_report_parts.hpp"
#include "h2vtol/engine/io/inputs_file.hpp"
#include "h2vtol/engine/study/outputs.hpp"
#include "h2vtol/engine/uq/statistics.hpp"
#include "h2vtol/models/error.hpp"

namespace h2vtol::report_detail {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

struct InputColumn {
  std::string name, unit, distribution;
  std::vector<std::string> choices;  // a choice field's names, index = stored value
  int drawn = -1;                    // --no-inputs: its column in StoredInputs' draw
  // Pass A.
  QuantileSketch sketch;
  double min = kInf, max = -kInf;
  // Pass B: bins (equal count from the sketch; a choice field: one per choice).
  std::vector<double> edges;  // interior edges, ascending: bin = edges at or below x
  std::vector<uint64_t> rows, trials, failures;
  std::vector<double> x_sum, fail_sum, fail_sq, ls_sum;
  bool usable() const { return max > min || (!choices.empty() && max >= min); }
  size_t bins() const { return choices.empty() ? edges.size() + 1 : choices.size(); }
  size_t bin_of(double x) const {
    if (!choices.empty()) {
      const double r = std::round(x);
      if (!(r > 0)) return 0;
      return r >= static_cast<double>(choices.size() - 1) ? choices.size() - 1 : static_cast<size_t>(r);
    }
    return static_cast<size_t>(std::upper_bound(edges.begin(), edges.end(), x) - edges.begin());
  }
  double relevance_failure = 0.0, relevance_limit_state = 0.0;  // correlation ratios eta^2
};

struct OutputColumn {
  std::string name, unit;
  bool summarised = false;
  bool all_rows = false;   // summarised over every row (limit_state; nested p_success): else flown
  bool stored = true;      // false: summarised but not stored (run --outputs kept other columns)
  bool constant = false;   // one value (stored as the fill value, or min == max)
  double constant_value = 0.0;
  // /summary/outputs/<name>
  double count = 0, mean = 0, std = 0, min = 0, max = 0;
  std::vector<double> probabilities, quantiles, mean_ci, quantiles_ci;
  // Range (pass A for an unsummarised column) and fine bins.
  double lo = kInf, hi = -kInf;
  HistogramData fine;
};

std::vector<std::string> split(const std::string& s, char sep) {
  std::vector<std::string> out;
  size_t at = 0;
  while (at <= s.size()) {
    const size_t end = std::min(s.find(sep, at), s.size());
    out.push_back(s.substr(at, end - at));
    at = end + 1;
  }
  return out;
}

std::string quantile_label(double p) {
  char buf[16];
  std::snprintf(buf, sizeof buf, "q%02.0f", p * 100.0);
  return buf;
}

// eta^2 of y over the bins (between-bin sum of squares / total), bias-corrected as an adjusted
// R^2: 1 - (1 - eta^2) (n - 1) / (n - B), B the bins with rows (an input without effect: about 0,
// not (B - 1) / n).
double correlation_ratio(const std::vector<uint64_t>& rows, const std::vector<double>& sum, double total_sum,
                         double total_sq, uint64_t n) {
  if (n < 2) return 0.0;
  const double mean = total_sum / static_cast<double>(n);
  const double ss = total_sq - total_sum * mean;
  if (!(ss > 1e-300)) return 0.0;
  double between = 0.0;
  uint64_t bins = 0;
  for (size_t b = 0; b < rows.size(); ++b) {
    if (rows[b] == 0) continue;
    ++bins;
    const double m = sum[b] / static_cast<double>(rows[b]) - mean;
    between += static_cast<double>(rows[b]) * m * m;
  }
  const double eta2 = std::clamp(between / ss, 0.0, 1.0);
  if (n <= bins) return eta2;
  return 1.0 - (1.0 - eta2) * static_cast<double>(n - 1) / static_cast<double>(n - bins);
}

}  // namespace

void run_report(const H5Reader& file, const H2vtolFileIdentity& id, const FileReportOptions& o, ReportDoc& doc) {
  const std::string kind = id.study_kind;
  const bool nested = kind == "nested";
  const std::string study = file.string_attribute("/", "study_name");
  uint64_t n = 0, seed = 0, inner = 0, max_samples = 0, stop_met = 0, inputs_stored = 1, float32 = 0;
  file.uint64_attribute("/", "samples", &n);
  file.uint64_attribute("/", "seed", &seed);
  file.uint64_attribute("/", "inner_samples", &inner);
  const bool adaptive = file.uint64_attribute("/", "max_samples", &max_samples);
  file.uint64_attribute("/", "stop_met", &stop_met);
  file.uint64_attribute("inputs", "stored", &inputs_stored);
  file.uint64_attribute("outputs", "float32", &float32);
  if (nested && inner == 0) file.unreadable("the root attribute inner_samples of a nested run");
  // Format 1.5 (results/README.md): a shard (run --range) stores rows [first_row, end_row) of the
  // study's N and summarises them; a --failures-only file stores the failed samples' rows alone
  // (/index: their sample indices) and summarises every sample.
  uint64_t first_row = 0, end_row = n, failures_only = 0;
  const bool shard = file.uint64_attribute("/", "first_row", &first_row);
  if (shard && (!file.uint64_attribute("/", "end_row", &end_row) || !(first_row < end_row && end_row <= n))) {
    file.unreadable("the root attributes first_row, end_row of a shard");
  }
  file.uint64_attribute("/", "failures_only", &failures_only);
  const uint64_t study_samples = n;
  if (shard) n = end_row - first_row;  // the rows this file holds and summarises
  const uint64_t stored = failures_only ? file.rows("index") : n;
  if (n == 0) file.unreadable("/status (no rows)");
  for (const char* column : {"status", "failure_modes"}) {
    if (file.rows(column) != stored || file.shape(column).size() != 1) {
      file.unreadable(std::string("/") + column + " (not " + std::to_string(stored) + " rows)");
    }
  }
  doc.title = "h2vtol report: " + study + " (" + kind + ")";
  doc.facts.push_back({"study", study + " (" + kind + ", sampler " + file.string_attribute("/", "sampler") + ")"});
  doc.facts.push_back({"seed", std::to_string(seed)});
  doc.facts.push_back({"samples", nested ? count(n) + " designs x " + count(inner) + " inner flights" : count(n)});
  if (shard) {
    doc.facts.push_back({"shard", "samples " + std::to_string(first_row) + " to " + std::to_string(end_row - 1) +
                                      " of the study's " + count(study_samples) +
                                      " (run --range): this page is of these rows; h2vtol merge joins the shards"});
  }
  if (failures_only) {
    doc.facts.push_back({"rows stored", count(stored) + " failed samples (run --failures-only); the summary is of all " +
                                            count(n)});
  }
  if (adaptive) {
    doc.facts.push_back({"adaptive stop", std::string(stop_met ? "targets met" : "targets NOT met") + " at " +
                                              count(n) + " of at most " + count(max_samples)});
  }
  doc.facts.push_back({"storage", std::string(inputs_stored ? "inputs stored" : "inputs not stored (drawn again here from the study and seed, as h2vtol inputs draws them)") +
                                      ", outputs " + (float32 ? "float32" : "float64")});

  // --- /summary ---------------------------------------------------------------------------
  const std::string su = "/summary";
  const double p = file.f64_scalar(su + "/p_success");
  const std::vector<double> ci = file.f64(su + "/p_success_ci95"), wilson = file.f64(su + "/p_success_ci95_wilson"),
                            cp = file.f64(su + "/p_success_ci95_clopper_pearson");
  const std::string method = file.string_attribute(su + "/p_success_ci95", "method");
  const uint64_t trials = file.u64_scalar(su + "/trials"), successes = file.u64_scalar(su + "/successes");
  {
    ReportSection s;
    s.title = "Probability of success, failure modes, convergence";
    s.headline("P(success) = " + prob_ci(p, ci.at(0), ci.at(1)) + " (95 %, " + method + "), " +
               share_text(successes, trials) + (nested ? " inner flights" : " samples"));
    s.headline("P(failure) = " + prob_ci(1.0 - p, 1.0 - ci.at(1), 1.0 - ci.at(0)) + ", " +
               count(trials - successes) + " failed");
    ReportTable intervals;
    intervals.header = {"interval of P(success)", "95 % interval"};
    intervals.rows = {{"the sampler's method (" + method + ")", "[" + prob(ci.at(0)) + ", " + prob(ci.at(1)) + "]"},
                      {"Wilson, pooled flights as iid", "[" + prob(wilson.at(0)) + ", " + prob(wilson.at(1)) + "]"},
                      {"Clopper-Pearson (exact)", "[" + prob(cp.at(0)) + ", " + prob(cp.at(1)) + "]"}};
    s.table(intervals);
    // Status counts, each with its Wilson interval (computed here).
    const std::vector<uint64_t> sc = file.u64(su + "/status_counts");
    std::vector<std::string> status_names = file.string_array_attribute(su + "/status_counts", "names");
    for (size_t k = status_names.size(); k < sc.size(); ++k) status_names.emplace_back(status_name(static_cast<int>(k)));
    ReportTable st;
    st.header = {nested ? "status of the design" : "status", nested ? "designs" : "samples",
                 "share [Wilson 95 %, computed here]"};
    for (size_t k = 0; k < sc.size(); ++k) {
      if (sc[k] == 0) continue;
      const Interval w = wilson_interval(sc[k], n);
      st.rows.push_back({status_names[k], count(sc[k]),
                         prob_ci(static_cast<double>(sc[k]) / static_cast<double>(n), w.lo, w.hi)});
    }
    s.table(st);
    // Failure modes with the file's Wilson intervals.
    const std::vector<uint64_t> fc = file.u64(su + "/failure_mode_counts");
    std::vector<std::string> bit_names = file.string_array_attribute(su + "/failure_mode_counts", "names");
    for (size_t k = bit_names.size(); k < fc.size(); ++k) bit_names.emplace_back(failure_bit_name(static_cast<int>(k)));
    const std::vector<double> share = file.f64(su + "/failure_mode_share"), sci = file.f64(su + "/failure_mode_share_ci95");
    if (share.size() != fc.size() || sci.size() != 2 * fc.size()) file.unreadable("/summary/failure_mode_share");
    ReportTable modes;
    modes.header = {"failure mode", nested ? "inner flights" : "flights", "share [Wilson 95 %]"};
    BarChart chart;
    chart.title = "failure modes";
    chart.x_label = "share of the flights (a flight can fail in several modes)";
    BarSeries bars{"share", {}, {}, {}, "#d62728"};
    for (size_t k = 0; k < fc.size(); ++k) {
      if (fc[k] == 0) continue;
      modes.rows.push_back({bit_names[k], count(fc[k]), prob_ci(share[k], sci[2 * k], sci[2 * k + 1])});
      chart.categories.push_back(bit_names[k]);
      bars.add(share[k], sci[2 * k], sci[2 * k + 1]);
    }
    std::vector<ReportFigure> figs;
    if (modes.rows.empty()) {
      s.text("No flight failed.");
    } else {
      s.table(modes);
      chart.series = {bars};
      figs.push_back({svg_bar_chart(chart), "share of the flights failing in each mode, with its Wilson 95 % interval"});
    }
    if (file.exists(su + "/replicate_trials")) {
      const uint64_t r = file.rows(su + "/replicate_trials");
      s.text(std::to_string(r) + " independent replicates (sample i in replicate i mod " + std::to_string(r) +
             "): the interval of P(success) and of the means is Student t over their estimates.");
    }
    ReportSection convergence;
    if (file.exists("/convergence/samples")) {
      const std::vector<double> cn = file.f64("/convergence/samples"), cpv = file.f64("/convergence/p_success"),
                                cci = file.f64("/convergence/p_success_ci95");
      LinePlot plot;
      plot.title = "P(success) with the samples";
      plot.x_label = nested ? "designs" : "samples";
      plot.y_label = "P(success)";
      plot.log_x = true;
      LineSeries ls{"P(success) [95 %]", {}, {}, {}, {}, "#1f77b4", true, true, true, {}};
      ReportTable ct;
      ct.header = {nested ? "designs" : "samples", "P(success) [95 %, " + method + "]"};
      for (size_t k = 0; k < cn.size() && k < cpv.size() && 2 * k + 1 < cci.size(); ++k) {
        ls.x.push_back(cn[k]);
        ls.y.push_back(cpv[k]);
        ls.lo.push_back(cci[2 * k]);
        ls.hi.push_back(cci[2 * k + 1]);
        ct.rows.push_back({count(static_cast<uint64_t>(cn[k])), prob_ci(cpv[k], cci[2 * k], cci[2 * k + 1])});
      }
      plot.series = {ls};
      figs.push_back({svg_line_plot(plot), "P(success) and its 95 % interval at each checkpoint of /convergence"});
      if (file.exists("/convergence/watched")) {
        const std::vector<double> w = file.f64("/convergence/watched"), wci = file.f64("/convergence/watched_ci95");
        LinePlot wp;
        const std::string what = file.string_attribute("/convergence/watched", "statistic") + " of " +
                                 file.string_attribute("/convergence/watched", "output");
        wp.title = what + " with the samples";
        wp.x_label = plot.x_label;
        wp.y_label = axis_label(what, file.string_attribute("/convergence/watched", "units"));
        wp.log_x = true;
        LineSeries ws{what + " [95 %]", {}, {}, {}, {}, "#2ca02c", true, true, true, {}};
        for (size_t k = 0; k < cn.size() && k < w.size() && 2 * k + 1 < wci.size(); ++k) {
          ws.x.push_back(cn[k]);
          ws.y.push_back(w[k]);
          ws.lo.push_back(wci[2 * k]);
          ws.hi.push_back(wci[2 * k + 1]);
          if (k < ct.rows.size()) ct.rows[k].push_back(with_ci(w[k], wci[2 * k], wci[2 * k + 1]));
        }
        ct.header.push_back(what + " [95 %]");
        wp.series = {ws};
        figs.push_back({svg_line_plot(wp), "study.stop's watched statistic and its 95 % interval at each checkpoint"});
      }
      convergence.title = "Convergence (table)";
      convergence.collapsed = true;
      convergence.table(ct);
    }
    if (!figs.empty()) s.figures(figs);
    doc.sections.push_back(std::move(s));
    if (!convergence.blocks.empty()) doc.sections.push_back(std::move(convergence));
  }

  if (failures_only) {
    ReportSection s;
    s.title = "Rows";
    s.text("This file stores only the rows of the " + count(stored) +
           " samples that failed (run --failures-only): the histograms, the CDFs and P(failure) per input need "
           "every row, so they are not drawn; the numbers above are the run's summary of all " + count(n) +
           " samples. A run without --failures-only (or h2vtol export of this file for the failed rows) has them.");
    doc.sections.push_back(std::move(s));
    return;
  }

  // --- the columns -------------------------------------------------------------------------
  std::vector<OutputColumn> outputs;
  std::vector<std::string> names = file.members("outputs");
  const size_t stored_columns = names.size();
  if (file.exists(su + "/outputs")) {  // run --outputs: the summary also covers the columns not kept
    for (const std::string& name : file.members("summary/outputs")) {
      if (std::find(names.begin(), names.begin() + static_cast<std::ptrdiff_t>(stored_columns), name) ==
          names.begin() + static_cast<std::ptrdiff_t>(stored_columns)) {
        names.push_back(name);
      }
    }
  }
  for (size_t k = 0; k < names.size(); ++k) {
    const std::string& name = names[k];
    const std::string path = "outputs/" + name;
    OutputColumn c;
    c.name = name;
    c.stored = k < stored_columns;
    if (c.stored) {
      if (file.rows(path) != n) file.unreadable("/" + path + " (not " + std::to_string(n) + " rows)");
      c.unit = file.string_attribute(path, "units");
      uint64_t constant = 0;
      if (file.uint64_attribute(path, "constant", &constant) && constant == 1) {
        c.constant = true;
        file.f64_rows(path, 0, 1, &c.constant_value);
      }
    }
    const std::string g = su + "/outputs/" + name;
    if (file.exists(g)) {
      c.summarised = true;
      if (!c.stored) c.unit = file.string_attribute(g + "/mean", "units");
      c.count = file.f64_scalar(g + "/count");
      c.mean = file.f64_scalar(g + "/mean");
      c.std = file.f64_scalar(g + "/std");
      c.min = file.f64_scalar(g + "/min");
      c.max = file.f64_scalar(g + "/max");
      c.quantiles = file.f64(g + "/quantiles");
      c.probabilities = file.double_array_attribute(g + "/quantiles", "probabilities");
      c.mean_ci = file.f64(g + "/mean_ci95");
      c.quantiles_ci = file.f64(g + "/quantiles_ci95");
      if (c.probabilities.size() != c.quantiles.size() || c.quantiles_ci.size() != 2 * c.quantiles.size() ||
          c.mean_ci.size() != 2) {
        file.unreadable(g + " (its quantiles and intervals)");
      }
      c.all_rows = static_cast<uint64_t>(c.count) == n;
      c.lo = c.min;
      c.hi = c.max;
      if (!(c.max > c.min) && c.count > 0) {
        c.constant = true;
        c.constant_value = c.min;
      }
    }
    outputs.push_back(std::move(c));
  }
  if (outputs.empty()) file.unreadable("/outputs (no datasets)");
  auto output_index = [&](const std::string& name) -> int {
    for (size_t k = 0; k < outputs.size(); ++k) {
      if (outputs[k].name == name) return static_cast<int>(k);
    }
    return -1;
  };
  // The columns the row passes read: only where stored (run --outputs may have left them out).
  auto stored_index = [&](const std::string& name) {
    const int k = output_index(name);
    return k >= 0 && outputs[static_cast<size_t>(k)].stored ? k : -1;
  };
  const int limit_state = stored_index("limit_state");
  const int nested_p = nested ? stored_index("p_success") : -1;
  const bool nested_p_missing = nested && nested_p < 0;
  if (nested_p_missing && output_index("p_success") < 0) file.unreadable("/summary/outputs/p_success of a nested run");

  std::vector<InputColumn> inputs;
  std::unique_ptr<StoredInputs> drawn;
  std::string inputs_note;
  if (inputs_stored) {
    for (const std::string& name : file.members("inputs")) {
      const std::string path = "inputs/" + name;
      if (file.rows(path) != n) file.unreadable("/" + path + " (not " + std::to_string(n) + " rows)");
      InputColumn c;
      c.name = name;
      c.unit = file.string_attribute(path, "units");
      c.distribution = file.string_attribute(path, "distribution");
      const std::string choices = file.string_attribute(path, "choices");
      if (!choices.empty()) c.choices = split(choices, ',');
      inputs.push_back(std::move(c));
    }
  } else {
    try {
      drawn = std::make_unique<StoredInputs>(file.path());
      for (size_t k = 0; k < drawn->columns().size(); ++k) {
        const H5Column& h = drawn->columns()[k];
        InputColumn c;
        c.name = h.name;
        c.unit = h.unit;
        c.drawn = static_cast<int>(k);
        for (size_t a = 0; a + 1 < h.extra_string_attrs.size(); a += 2) {
          if (h.extra_string_attrs[a] == "distribution") c.distribution = h.extra_string_attrs[a + 1];
          if (h.extra_string_attrs[a] == "choices") c.choices = split(h.extra_string_attrs[a + 1], ',');
        }
        inputs.push_back(std::move(c));
      }
    } catch (const InputError& e) {
      inputs_note = std::string("The inputs could not be drawn again: ") + e.what();
      drawn.reset();
      inputs.clear();
    }
  }
  if (nested_p_missing) {  // P(failure) per input bin needs each design's p_success
    inputs_note = "The file does not store the designs' p_success column (run --outputs): P(failure) per input "
                  "needs it.";
    drawn.reset();
    inputs.clear();
  }

  // Rows of a block, read (or drawn) column by column.
  const uint64_t block = o.block_rows;
  std::vector<uint8_t> status(block);
  std::vector<double> values(block), nested_values(block), ls_values(block), drawn_values;
  auto read_inputs_block = [&](uint64_t first, uint64_t m) {
    if (drawn) {
      drawn_values.resize(drawn->columns().size() * m);
      drawn->draw(first, m, drawn_values.data());
    }
  };
  auto input_block = [&](const InputColumn& c, uint64_t first, uint64_t m) -> const double* {
    if (c.drawn >= 0) return drawn_values.data() + static_cast<size_t>(c.drawn) * m;
    file.f64_rows("inputs/" + c.name, first, m, values.data());
    return values.data();
  };
  auto flown = [](uint8_t s) {
    return s == static_cast<uint8_t>(SampleStatus::success) || s == static_cast<uint8_t>(SampleStatus::criteria_failed);
  };

  // The scatter plots' rows: every s-th row, and every f-th failed one (status != success).
  const uint64_t failed_rows = n - std::min(n, file.u64(su + "/status_counts").at(0));
  const uint64_t row_stride = std::max<uint64_t>(1, (n + o.scatter_rows - 1) / std::max<size_t>(o.scatter_rows, 1));
  const uint64_t fail_stride =
      std::max<uint64_t>(1, (failed_rows + o.scatter_failures - 1) / std::max<size_t>(o.scatter_failures, 1));
  std::vector<uint64_t> scatter_rows;
  uint64_t failed_seen = 0;

  for (OutputColumn& c : outputs) {
    if (c.constant || !c.stored) continue;
    if (c.summarised) {
      c.fine.lo = c.lo;
      c.fine.hi = c.hi;
      c.fine.counts.assign(static_cast<size_t>(o.cdf_bins), 0);
    }
  }
  // Pass A.
  for (uint64_t first = 0; first < n; first += block) {
    const uint64_t m = std::min(block, n - first);
    file.u8_rows("status", first, m, status.data());
    for (uint64_t j = 0; j < m; ++j) {
      const bool failed = status[j] != static_cast<uint8_t>(SampleStatus::success);
      const bool strided = (first + j) % row_stride == 0;
      bool kept_failure = false;
      if (failed) kept_failure = failed_seen++ % fail_stride == 0;
      if (strided || kept_failure) scatter_rows.push_back(first + j);
    }
    read_inputs_block(first, m);
    for (InputColumn& c : inputs) {
      const double* x = input_block(c, first, m);
      c.sketch.add_block(x, m);
      for (uint64_t j = 0; j < m; ++j) {
        c.min = std::min(c.min, x[j]);
        c.max = std::max(c.max, x[j]);
      }
    }
    for (OutputColumn& c : outputs) {
      if (c.constant || !c.stored) continue;
      file.f64_rows("outputs/" + c.name, first, m, values.data());
      for (uint64_t j = 0; j < m; ++j) {
        if (!c.all_rows && !flown(status[j])) continue;
        if (c.summarised) {
          ++c.fine.counts[fine_bin(values[j], c.lo, c.hi, c.fine.counts.size())];
        } else {
          c.lo = std::min(c.lo, values[j]);
          c.hi = std::max(c.hi, values[j]);
        }
      }
    }
  }
  for (OutputColumn& c : outputs) {
    if (c.constant || c.summarised || !c.stored) continue;
    if (c.hi > c.lo) {
      c.fine.lo = c.lo;
      c.fine.hi = c.hi;
      c.fine.counts.assign(static_cast<size_t>(o.cdf_bins), 0);
    } else if (c.hi == c.lo) {
      c.constant = true;  // one value over the flown rows
      c.constant_value = c.lo;
    }
  }
  for (InputColumn& c : inputs) {
    if (!c.usable()) continue;
    if (c.choices.empty()) {
      const int bins = o.input_bins;
      for (int k = 1; k < bins; ++k) {
        const double e = c.sketch.quantile(static_cast<double>(k) / bins);
        if (e > c.min && e <= c.max && (c.edges.empty() || e > c.edges.back())) c.edges.push_back(e);
      }
    }
    const size_t b = c.bins();
    c.rows.assign(b, 0);
    c.trials.assign(b, 0);
    c.failures.assign(b, 0);
    c.x_sum.assign(b, 0.0);
    c.fail_sum.assign(b, 0.0);
    c.fail_sq.assign(b, 0.0);
    c.ls_sum.assign(b, 0.0);
    c.sketch = QuantileSketch{};  // its memory back
  }
  // Pass B.
  double fail_total = 0, fail_total_sq = 0, ls_total = 0, ls_total_sq = 0;
  const bool any_input = std::any_of(inputs.begin(), inputs.end(), [](const InputColumn& c) { return c.usable(); });
  for (uint64_t first = 0; first < n; first += block) {
    const uint64_t m = std::min(block, n - first);
    file.u8_rows("status", first, m, status.data());
    if (any_input) {
      if (nested) file.f64_rows("outputs/p_success", first, m, nested_values.data());
      if (limit_state >= 0) file.f64_rows("outputs/limit_state", first, m, ls_values.data());
      for (uint64_t j = 0; j < m; ++j) {
        const double y = nested ? 1.0 - nested_values[j] : (status[j] != 0 ? 1.0 : 0.0);
        fail_total += y;
        fail_total_sq += y * y;
        if (limit_state >= 0) {
          ls_total += ls_values[j];
          ls_total_sq += ls_values[j] * ls_values[j];
        }
      }
      read_inputs_block(first, m);
      for (InputColumn& c : inputs) {
        if (!c.usable()) continue;
        const double* x = input_block(c, first, m);
        for (uint64_t j = 0; j < m; ++j) {
          const size_t b = c.bin_of(x[j]);
          ++c.rows[b];
          c.x_sum[b] += x[j];
          if (nested) {
            const uint64_t ok = static_cast<uint64_t>(std::llround(nested_values[j] * static_cast<double>(inner)));
            c.trials[b] += inner;
            c.failures[b] += inner - std::min(ok, inner);
          } else {
            ++c.trials[b];
            c.failures[b] += status[j] != 0 ? 1 : 0;
          }
          const double y = nested ? 1.0 - nested_values[j] : (status[j] != 0 ? 1.0 : 0.0);
          c.fail_sum[b] += y;
          c.fail_sq[b] += y * y;
          if (limit_state >= 0) c.ls_sum[b] += ls_values[j];
        }
      }
    }
    for (OutputColumn& c : outputs) {
      if (c.constant || c.summarised || c.fine.counts.empty()) continue;
      file.f64_rows("outputs/" + c.name, first, m, values.data());
      for (uint64_t j = 0; j < m; ++j) {
        if (!flown(status[j])) continue;
        ++c.fine.counts[fine_bin(values[j], c.lo, c.hi, c.fine.counts.size())];
      }
    }
  }
  for (InputColumn& c : inputs) {
    if (!c.usable()) continue;
    c.relevance_failure = correlation_ratio(c.rows, c.fail_sum, fail_total, fail_total_sq, n);
    c.relevance_limit_state = correlation_ratio(c.rows, c.ls_sum, ls_total, ls_total_sq, n);
  }
  const double fail_mean = fail_total / static_cast<double>(n);
  const bool failure_varies = fail_total_sq - fail_total * fail_mean > 1e-300;

  // --- outputs: tables and figures ---------------------------------------------------------------
  {
    ReportSection s;
    s.title = "Outputs";
    s.text(std::string("Over the samples that flew (status success or criteria_failed)") +
           (nested ? "; a design's p_success columns over every design" : "") +
           "; limit_state over every sample (< 0 exactly when a sample fails). The dashed lines mark the quantiles "
           "of the run's sketch (0.1 % relative accuracy), the CDF's bands their order-statistic 95 % intervals." +
           (float32 ? " The histograms read the float32 rows; the summary is of the doubles." : ""));
    // limit_state first (< 0: the sample fails), then the outputs in name order.
    std::vector<size_t> order(outputs.size());
    std::iota(order.begin(), order.end(), size_t{0});
    std::stable_partition(order.begin(), order.end(), [&](size_t k) { return outputs[k].name == "limit_state"; });
    ReportTable t1, t2;
    t1.header = {"output", "unit", "count", "mean [95 %]", "std", "min", "max"};
    t1.numeric = {false, false, true, true, true, true, true};
    t2.header = {"output"};
    bool t2_header = false;
    std::string constants, not_stored;
    std::vector<ReportFigure> figs;
    for (size_t k0 : order) {
      const OutputColumn& c = outputs[k0];
      if (!c.summarised) continue;
      t1.rows.push_back({c.name, c.unit, count(static_cast<uint64_t>(c.count)), with_ci(c.mean, c.mean_ci[0], c.mean_ci[1]),
                         num(c.std), num(c.min), num(c.max)});
      if (!t2_header) {
        for (double pr : c.probabilities) t2.header.push_back(quantile_label(pr) + " [95 %]");
        t2_header = true;
      }
      std::vector<std::string> row{c.name};
      for (size_t k = 0; k < c.quantiles.size(); ++k) {
        row.push_back(num(c.quantiles[k]) + "\n[" + num(c.quantiles_ci[2 * k]) + ", " +
                      num(c.quantiles_ci[2 * k + 1]) + "]");
      }
      t2.rows.push_back(row);
      if (c.constant) {
        constants += (constants.empty() ? "" : ", ") + c.name + " = " + num(c.constant_value);
        continue;
      }
      if (!c.stored) {
        not_stored += (not_stored.empty() ? "" : ", ") + c.name;
        continue;
      }
      std::vector<PlotMarker> markers;
      for (size_t k = 0; k < c.quantiles.size(); ++k) {
        markers.push_back({c.quantiles[k], true, c.quantiles_ci[2 * k], c.quantiles_ci[2 * k + 1],
                           quantile_label(c.probabilities[k])});
      }
      for (ReportFigure& f : histogram_and_cdf(c.name, c.unit, c.fine, o.histogram_bins, markers,
                                               c.all_rows ? "samples" : "flown samples")) {
        figs.push_back(std::move(f));
      }
    }
    if (!constants.empty()) s.text("Constant over their rows (no plot): " + constants + ".");
    if (!not_stored.empty()) {
      s.text("Summarised but not stored (run --outputs), so in the tables and not plotted: " + not_stored + ".");
    }
    s.figures(figs);
    doc.sections.push_back(std::move(s));
    ReportSection stats;
    stats.title = "Output statistics";
    stats.text("The file's /summary: the mean with its Student t 95 % interval, and the 5, 50, 95 and 99 % quantiles "
               "with their order-statistic 95 % intervals.");
    stats.table(t1);
    stats.table(t2);
    doc.sections.push_back(std::move(stats));
  }

  // --- P(failure) versus each input --------------------------------------------------------------
  std::vector<size_t> ranked;  // usable inputs by relevance
  if (!inputs.empty()) {
    ReportSection s;
    s.title = "P(failure) versus the sampled inputs";
    s.text(std::string("Each input's samples in ") + std::to_string(o.input_bins) +
           " bins of about equal count (edges from a quantile sketch of the input; a choice field: one bin per "
           "choice), the share of failed " + (nested ? "inner flights of the designs" : "samples") +
           " in each bin with its Wilson 95 % interval, drawn at the bin's mean input value.");
    ReportSection tables;
    tables.title = "P(failure) per input bin (tables)";
    tables.collapsed = true;
    std::vector<ReportFigure> figs;
    for (const InputColumn& c : inputs) {
      if (!c.usable()) {
        s.text(c.name + ": one value over every sample (" + num(c.min) + "), no bins.");
        continue;
      }
      ReportTable t;
      t.header = {c.name + " bin", "mean " + c.name, nested ? "designs" : "samples", "P(failure) [Wilson 95 %]"};
      const size_t b = c.bins();
      if (c.choices.empty()) {
        LinePlot plot;
        plot.title = "P(failure) versus " + c.name;
        plot.x_label = axis_label(c.name, c.unit);
        plot.y_label = "P(failure)";
        LineSeries ls{"P(failure) [Wilson 95 %]", {}, {}, {}, {}, "#d62728", true, true, false, {}};
        for (size_t k = 0; k < b; ++k) {
          if (c.rows[k] == 0) continue;
          const Interval w = wilson_interval(c.failures[k], c.trials[k]);
          const double pf = static_cast<double>(c.failures[k]) / static_cast<double>(c.trials[k]);
          const double lo = k == 0 ? c.min : c.edges[k - 1], hi = k + 1 == b ? c.max : c.edges[k];
          const std::string range = "[" + num(lo) + ", " + num(hi) + (k + 1 == b ? "]" : ")");
          const double mean = c.x_sum[k] / static_cast<double>(c.rows[k]);
          ls.x.push_back(mean);
          ls.y.push_back(pf);
          ls.lo.push_back(w.lo);
          ls.hi.push_back(w.hi);
          ls.tips.push_back(c.name + " in " + range + ": " + count(c.rows[k]) + " rows, P(failure) = " +
                            prob_ci(pf, w.lo, w.hi));
          t.rows.push_back({range, num(mean), count(c.rows[k]), prob_ci(pf, w.lo, w.hi)});
        }
        plot.series = {ls};
        figs.push_back({svg_line_plot(plot), "P(failure) versus " + c.name + " (" + c.distribution +
                                                 "), per bin of about equal count, Wilson 95 %"});
      } else {
        BarChart chart;
        chart.title = "P(failure) per choice of " + c.name;
        chart.x_label = "P(failure)";
        BarSeries bars{"P(failure)", {}, {}, {}, "#d62728"};
        for (size_t k = 0; k < b; ++k) {
          if (c.rows[k] == 0) continue;
          const Interval w = wilson_interval(c.failures[k], c.trials[k]);
          const double pf = static_cast<double>(c.failures[k]) / static_cast<double>(c.trials[k]);
          chart.categories.push_back(c.choices[k]);
          bars.add(pf, w.lo, w.hi);
          t.rows.push_back({c.choices[k], std::to_string(k), count(c.rows[k]), prob_ci(pf, w.lo, w.hi)});
        }
        chart.series = {bars};
        figs.push_back({svg_bar_chart(chart), "P(failure) for each choice of " + c.name + ", Wilson 95 %"});
      }
      tables.text(c.name + " (" + axis_label(c.distribution, c.unit) + "):");
      tables.table(t);
    }
    s.figures(figs);
    doc.sections.push_back(std::move(s));
    doc.sections.push_back(std::move(tables));
    for (size_t k = 0; k < inputs.size(); ++k) {
      if (inputs[k].usable()) ranked.push_back(k);
    }
    std::stable_sort(ranked.begin(), ranked.end(), [&](size_t a, size_t b) {
      const InputColumn &x = inputs[a], &y = inputs[b];
      return failure_varies ? x.relevance_failure > y.relevance_failure
                            : x.relevance_limit_state > y.relevance_limit_state;
    });
  } else {
    ReportSection s;
    s.title = "P(failure) versus the sampled inputs";
    s.text(inputs_note.empty() ? "The run samples no input: every sample is the same flight." : inputs_note);
    doc.sections.push_back(std::move(s));
  }

  // --- design space: scatter plots of the most relevant inputs ------------------------------------
  if (!ranked.empty()) {
    ReportSection s;
    s.title = "Design space";
    const std::string measure = failure_varies ? "failure indicator" : "limit_state";
    ReportTable t;
    t.header = {"input", "eta^2 of the " + measure + " over its bins (bias-corrected)"};
    for (size_t k : ranked) {
      t.rows.push_back({inputs[k].name, num(failure_varies ? inputs[k].relevance_failure : inputs[k].relevance_limit_state)});
    }
    s.text("The inputs ranked by the correlation ratio eta^2 of the " + measure +
           " over their bins above (the share of its variance the binned input explains, a given-data "
           "first-order index; bias-corrected, so an input without effect is about 0; h2vtol analyze-run "
           "gives it with bootstrap intervals); the scatter plots show the two leading ones.");
    s.table(t);
    // The chosen rows.
    std::vector<uint8_t> row_status(scatter_rows.size());
    file.u8_points("status", scatter_rows, row_status.data());
    auto input_at_rows = [&](const InputColumn& c) {
      std::vector<double> v(scatter_rows.size());
      if (c.drawn >= 0) {
        std::vector<double> row(drawn->columns().size());
        for (size_t i = 0; i < scatter_rows.size(); ++i) {
          drawn->draw(scatter_rows[i], 1, row.data());
          v[i] = row[static_cast<size_t>(c.drawn)];
        }
      } else {
        file.f64_points("inputs/" + c.name, scatter_rows, v.data());
      }
      return v;
    };
    std::vector<uint8_t> group(scatter_rows.size());
    for (size_t i = 0; i < scatter_rows.size(); ++i) group[i] = row_status[i] != 0 ? 1 : 0;
    const std::string shown = count(scatter_rows.size()) + " of " + count(n) + (nested ? " designs" : " samples") +
                              ": " + (row_stride == 1 ? std::string("all") : "one in " + count(row_stride)) +
                              (failed_rows == 0 ? std::string("")
                                                : fail_stride == 1 ? ", and every failed one"
                                                                   : ", and one failed in " + count(fail_stride));
    const std::vector<std::string> group_names{nested ? "design sized" : "success", nested ? "design failed" : "failed"};
    const std::vector<std::string> colours{"#1f77b4", "#d62728"};
    std::vector<ReportFigure> figs;
    const InputColumn& a = inputs[ranked[0]];
    const std::vector<double> xa = input_at_rows(a);
    if (ranked.size() >= 2) {
      const InputColumn& b = inputs[ranked[1]];
      ScatterPlot sp;
      sp.title = a.name + " and " + b.name;
      sp.x_label = axis_label(a.name, a.unit);
      sp.y_label = axis_label(b.name, b.unit);
      sp.x = xa;
      sp.y = input_at_rows(b);
      sp.group = group;
      sp.group_names = group_names;
      sp.group_colours = colours;
      figs.push_back({svg_scatter(sp), "the two leading inputs, coloured by status (" + shown + ")"});
    }
    const int y_out = nested ? nested_p : limit_state;
    if (y_out >= 0) {
      const OutputColumn& out = outputs[static_cast<size_t>(y_out)];
      ScatterPlot sp;
      sp.title = a.name + " and " + out.name;
      sp.x_label = axis_label(a.name, a.unit);
      sp.y_label = axis_label(out.name, out.unit);
      sp.x = xa;
      sp.y.resize(scatter_rows.size());
      if (out.constant) {
        std::fill(sp.y.begin(), sp.y.end(), out.constant_value);
      } else {
        file.f64_points("outputs/" + out.name, scatter_rows, sp.y.data());
      }
      sp.group = group;
      sp.group_names = group_names;
      sp.group_colours = colours;
      figs.push_back({svg_scatter(sp), "the leading input and " + out.name + ", coloured by status (" + shown + ")"});
    }
    s.figures(figs);
    doc.sections.push_back(std::move(s));
  }

  // --- the other stored columns (margins, inner failure counts) -------------------------------------
  {
    ReportSection s;
    s.title = "Other stored columns (not summarised)";
    s.collapsed = true;
    std::string constants, unflown;
    std::vector<ReportFigure> figs;
    for (const OutputColumn& c : outputs) {
      if (c.summarised) continue;
      if (c.constant) {
        constants += (constants.empty() ? "" : ", ") + c.name + " = " + num(c.constant_value);
        continue;
      }
      if (c.fine.counts.empty()) {
        unflown += (unflown.empty() ? "" : ", ") + c.name;
        continue;
      }
      for (ReportFigure& f : histogram_and_cdf(c.name, c.unit, c.fine, o.histogram_bins, {}, "flown samples")) {
        figs.push_back(std::move(f));
      }
    }
    if (!constants.empty()) s.text("Constant over the flown samples (no plot): " + constants + ".");
    if (!unflown.empty()) s.text("No sample flew, so no values of: " + unflown + ".");
    if (!figs.empty()) {
      s.text("Margins (< 0 exactly when the criterion fails; 0 where it does not apply) and the other stored columns, "
             "over the samples that flew.");
      s.figures(figs);
    }
    if (!s.blocks.empty()) doc.sections.push_back(std::move(s));
  }

  doc.notes.push_back("Rows read " + count(block) + " at a time in two passes (ranges and quantile sketches, then "
                      "bins): the memory held is a block of rows plus fixed-size bins per column, whatever the "
                      "number of rows.");
  doc.notes.push_back("Histograms: " + std::to_string(o.histogram_bins) + " equal-width bins between the summary's "
                      "min and max (float32 rows just outside them counted in the end bins); empirical CDFs at " +
                      std::to_string(o.cdf_bins) + " bin edges; quantile markers and their bands are the file's "
                      "/summary values.");
  doc.notes.push_back("Scatter plots: one row in " + count(row_stride) + " (at most " + std::to_string(o.scatter_rows) +
                      " rows) and one failed row in " + count(fail_stride) + " (at most " +
                      std::to_string(o.scatter_failures) + "), read by row index.");
  if (!inputs_stored && drawn) {
    doc.notes.push_back("The file stores no inputs (run --no-inputs): they were drawn again block by block from its "
                        "study and seed, as h2vtol inputs draws them (checked against the file's check rows).");
  }
}

}  // namespace h2vtol::report_detail
