// h2vtol report: the file checked (io/file_kind.hpp), then the reader of its kind. The results
// file of `h2vtol run` is file_report_run.cpp's; the other kinds, small files read whole, are here.
#include "h2vtol/engine/report/file_report.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numeric>
#include <stdexcept>

#include "file_report_parts.hpp"
#include "h2vtol/engine/study/outputs.hpp"
#include "h2vtol/engine/uq/statistics.hpp"
#include "h2vtol/models/error.hpp"

namespace h2vtol {
namespace report_detail {

std::string num(double v) {
  if (!std::isfinite(v)) return std::isnan(v) ? "nan" : (v > 0 ? "inf" : "-inf");
  if (v == 0.0) return "0";
  char buf[48];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}

std::string with_ci(double v, double lo, double hi) { return num(v) + " [" + num(lo) + ", " + num(hi) + "]"; }

std::string prob(double p) {
  if (p > 0 && p < 1e-3) {
    char buf[48];
    std::snprintf(buf, sizeof buf, "%.3e", p);
    return buf;
  }
  return num(p);
}

std::string prob_ci(double p, double lo, double hi) {
  // One style for the three: the estimate's (a rare one in %.3e, its interval too).
  if (p > 0 && p < 1e-3) {
    char buf[96];
    std::snprintf(buf, sizeof buf, "%.3e [%.3e, %.3e]", p, lo, hi);
    return buf;
  }
  return num(p) + " [" + num(lo) + ", " + num(hi) + "]";
}

std::string count(uint64_t n) {
  std::string digits = std::to_string(n), out;
  for (size_t k = 0; k < digits.size(); ++k) {
    if (k > 0 && (digits.size() - k) % 3 == 0) out += ' ';
    out += digits[k];
  }
  return out;
}

std::string share_text(uint64_t k, uint64_t n) {
  char buf[48];
  std::snprintf(buf, sizeof buf, " (%.3g %%)", n ? 100.0 * static_cast<double>(k) / static_cast<double>(n) : 0.0);
  return count(k) + " of " + count(n) + buf;
}

void common_facts(const H5Reader& file, const H2vtolFileIdentity& id, ReportDoc& doc) {
  doc.facts.push_back({"file", file.path()});
  doc.facts.push_back({"kind", id.description});
  doc.facts.push_back({"format_version", id.format_version});
  const std::string version = file.string_attribute("/", "h2vtol_version");
  if (!version.empty()) doc.facts.push_back({"written by", "h2vtol " + version});
  const std::string created = file.string_attribute("/", "created_utc");
  if (!created.empty()) doc.facts.push_back({"created", created});
}

std::vector<size_t> thinned(size_t n, size_t points) {
  std::vector<size_t> rows;
  if (n == 0) return rows;
  const size_t every = points > 0 && n > points ? (n + points - 1) / points : 1;
  for (size_t i = 0; i < n; i += every) rows.push_back(i);
  if (rows.back() != n - 1) rows.push_back(n - 1);
  return rows;
}

size_t fine_bin(double x, double lo, double hi, size_t bins) {
  if (!(hi > lo) || bins == 0) return 0;
  const double f = (x - lo) / (hi - lo) * static_cast<double>(bins);
  if (!(f > 0)) return 0;  // below lo, or not a number
  if (f >= static_cast<double>(bins)) return bins - 1;
  return static_cast<size_t>(f);
}

std::string axis_label(const std::string& name, const std::string& unit) {
  return unit.empty() || unit == "-" ? name : name + " (" + unit + ")";
}

std::vector<ReportFigure> histogram_and_cdf(const std::string& name, const std::string& unit,
                                            const HistogramData& fine, int histogram_bins,
                                            const std::vector<PlotMarker>& markers,
                                            const std::string& rows_note) {
  HistogramPlot h;
  h.title = name;
  h.x_label = axis_label(name, unit);
  h.data.lo = fine.lo;
  h.data.hi = fine.hi;
  const size_t per = std::max<size_t>(1, fine.counts.size() / static_cast<size_t>(std::max(histogram_bins, 1)));
  for (size_t k = 0; k < fine.counts.size(); k += per) {
    uint64_t c = 0;
    for (size_t j = k; j < std::min(k + per, fine.counts.size()); ++j) c += fine.counts[j];
    h.data.counts.push_back(c);
  }
  for (PlotMarker m : markers) {
    m.band = false;
    h.markers.push_back(m);
  }
  HistogramPlot c;
  c.title = name + ": empirical CDF";
  c.x_label = h.x_label;
  c.data = fine;
  c.markers = markers;
  const std::string n = count(fine.total());
  return {{svg_histogram(h), name + ": histogram of " + n + " " + rows_note + " (" +
                                 std::to_string(h.data.counts.size()) + " bins)"},
          {svg_cdf(c), name + ": empirical CDF (at " + std::to_string(fine.counts.size()) +
                           " bin edges)" + (markers.empty() ? "" : ", the stored quantiles with their 95 % intervals")}};
}

namespace {

// --- optimize -------------------------------------------------------------------------------

std::vector<std::string> names_or(const std::vector<std::string>& names, size_t n,
                                  std::string_view (*fallback)(int)) {
  std::vector<std::string> v = names;
  for (size_t k = v.size(); k < n; ++k) v.emplace_back(fallback(static_cast<int>(k)));
  return v;
}

ReportTable design_outputs_table(const H5Reader& file, const std::string& g) {
  ReportTable t;
  t.header = {"output", "unit", "count", "mean", "std", "min", "max", "q05", "q50", "q95", "q99"};
  t.numeric = {false, false, true, true, true, true, true, true, true, true, true};
  for (const std::string& o : file.members(g + "/outputs")) {
    const std::string p = g + "/outputs/" + o;
    const std::vector<double> q = file.f64(p + "/quantiles");
    std::vector<std::string> row{o, file.string_attribute(p + "/mean", "units"),
                                 count(static_cast<uint64_t>(file.f64_scalar(p + "/count"))),
                                 num(file.f64_scalar(p + "/mean")), num(file.f64_scalar(p + "/std")),
                                 num(file.f64_scalar(p + "/min")), num(file.f64_scalar(p + "/max"))};
    for (size_t k = 0; k < 4; ++k) row.push_back(k < q.size() ? num(q[k]) : "");
    t.rows.push_back(row);
  }
  return t;
}

// /optimization/best or /check: P(success) with its intervals, the failure modes with Wilson.
void design_section(const H5Reader& file, const std::string& g, const std::string& title, ReportDoc& doc) {
  if (!file.exists(g)) return;
  ReportSection s;
  s.title = title;
  const double p = file.f64_scalar(g + "/p_success");
  const std::vector<double> w = file.f64(g + "/p_success_ci95");
  const std::vector<double> cp = file.f64(g + "/p_success_ci95_clopper_pearson");
  const uint64_t trials = file.u64_scalar(g + "/trials"), successes = file.u64_scalar(g + "/successes");
  uint64_t seed = 0;
  file.uint64_attribute(g, "seed", &seed);
  s.headline("P(success) = " + prob_ci(p, w.at(0), w.at(1)) + " (Wilson 95 %), " + share_text(successes, trials) +
             " samples, seed " + std::to_string(seed));
  s.text("Clopper-Pearson 95 %: [" + prob(cp.at(0)) + ", " + prob(cp.at(1)) + "]; objective " +
         num(file.f64_scalar(g + "/objective")) + " " + file.string_attribute(g + "/objective", "units") +
         " (" + file.string_attribute(g + "/objective", "statistic") + "); nominal takeoff mass " +
         num(file.f64_scalar(g + "/nominal_takeoff_mass_kg")) + " kg, hydrogen " +
         num(file.f64_scalar(g + "/hydrogen_loaded_kg")) + " kg; feasible " +
         (file.u64_scalar(g + "/feasible") ? "yes" : "no"));
  const std::vector<uint64_t> fc = file.u64(g + "/failure_mode_counts");
  const std::vector<std::string> names =
      names_or(file.string_array_attribute(g + "/failure_mode_counts", "names"), fc.size(), failure_bit_name);
  ReportTable t;
  t.header = {"failure mode", "flights", "share [Wilson 95 %, computed here]"};
  BarChart chart;
  chart.title = title + ": failure modes";
  chart.x_label = "share of the flights";
  BarSeries share{"share", {}, {}, {}, "#d62728"};
  for (size_t k = 0; k < fc.size(); ++k) {
    if (fc[k] == 0) continue;
    const Interval ci = wilson_interval(fc[k], trials);
    const double sh = trials ? static_cast<double>(fc[k]) / static_cast<double>(trials) : 0.0;
    t.rows.push_back({names[k], count(fc[k]), prob_ci(sh, ci.lo, ci.hi)});
    chart.categories.push_back(names[k]);
    share.add(sh, ci.lo, ci.hi);
  }
  if (t.rows.empty()) {
    s.text("No flight failed.");
  } else {
    s.table(t);
    chart.series.push_back(share);
    s.figures({{svg_bar_chart(chart), "failure modes of the " + count(trials) + " flights, with Wilson 95 % intervals"}});
  }
  s.text("Outputs over the samples that flew (the file stores no intervals of these):");
  s.table(design_outputs_table(file, g));
  doc.sections.push_back(std::move(s));
}

}  // namespace

void optimize_report(const H5Reader& file, const FileReportOptions& o, ReportDoc& doc) {
  const std::string g = "/optimization";
  if (!file.exists(g + "/history")) file.unreadable("/optimization/history (missing)");
  doc.title = "h2vtol report: " + file.string_attribute("/", "study_name") + " (optimize)";
  auto attr = [&](const char* name) { return file.string_attribute(g, name); };
  auto attr_num = [&](const char* name) {
    double v = 0;
    return file.double_attribute(g, name, &v) ? num(v) : std::string("-");
  };
  auto attr_u64 = [&](const char* name) {
    uint64_t v = 0;
    return file.uint64_attribute(g, name, &v) ? count(v) : std::string("-");
  };
  doc.facts.push_back({"study", file.string_attribute("/", "study_name")});
  doc.facts.push_back({"objective", attr("objective") + " (" + attr("sense") + ")"});
  doc.facts.push_back({"algorithm", attr("algorithm") + ", polish " + attr("local_algorithm") +
                                        ", constraints " + attr("constraint_handling")});
  doc.facts.push_back({"chance constraint", "form " + attr("chance_form") + ", bound " + attr("chance_bound") +
                                                ", target P(success) " + attr_num("p_success_target")});
  uint64_t seed = 0;
  file.uint64_attribute(g, "seed", &seed);
  doc.facts.push_back({"inner samples, seed", attr_u64("inner_samples") + ", seed " + std::to_string(seed)});
  doc.facts.push_back({"evaluations", attr_u64("evaluations") + " of at most " + attr_u64("max_evaluations") +
                                          " in " + attr_num("seconds") + " s"});

  ReportSection head;
  head.title = "Result";
  head.headline(std::string(attr("feasible") == "true" ? "Feasible" : "Not feasible") + ": " + attr("message"));
  // The design variables: start, best, bounds.
  ReportTable vars;
  vars.header = {"variable", "unit", "start", "best", "min", "max"};
  const std::string hv = g + "/history/variables";
  for (const std::string& v : file.members(hv)) {
    double start = 0, lo = 0, hi = 0;
    file.double_attribute(hv + "/" + v, "start", &start);
    file.double_attribute(hv + "/" + v, "min", &lo);
    file.double_attribute(hv + "/" + v, "max", &hi);
    const std::string best = g + "/best/variables/" + v;
    vars.rows.push_back({v, file.string_attribute(hv + "/" + v, "units"), num(start),
                         file.exists(best) ? num(file.f64_scalar(best)) : "-", num(lo), num(hi)});
  }
  head.table(vars);
  // The constraints at the best design.
  const std::string hc = g + "/history/constraints";
  ReportTable cons;
  cons.header = {"constraint", "kind", "bound", "limit", "value at best", "violation (<= 0 holds)"};
  for (const std::string& c : file.members(hc)) {
    double limit = 0;
    file.double_attribute(hc + "/" + c, "limit", &limit);
    const std::string b = g + "/best/constraints/" + c, bv = g + "/best/violations/" + c;
    cons.rows.push_back({c, file.string_attribute(hc + "/" + c, "kind"), file.string_attribute(hc + "/" + c, "bound"),
                         num(limit), file.exists(b) ? num(file.f64_scalar(b)) : "-",
                         file.exists(bv) ? num(file.f64_scalar(bv)) : "-"});
  }
  if (!cons.rows.empty()) head.table(cons);
  doc.sections.push_back(std::move(head));

  // The out-of-sample check seeds, pooled.
  const std::string cs = g + "/check_seeds";
  if (file.exists(cs)) {
    ReportSection s;
    s.title = "Out-of-sample check";
    const std::vector<double> pooled = file.f64(cs + "/pooled_p_success_ci95");
    double target = 0;
    file.double_attribute(cs, "target", &target);
    s.headline("pooled P(success) = " +
               prob_ci(file.f64_scalar(cs + "/pooled_p_success"), pooled.at(0), pooled.at(1)) +
               " (Wilson 95 %), " +
               share_text(file.u64_scalar(cs + "/pooled_successes"), file.u64_scalar(cs + "/pooled_trials")) +
               " fresh samples; target " + num(target) + ": " + file.string_attribute(cs, "verdict"));
    const std::vector<uint64_t> seeds = file.u64(cs + "/seed"), succ = file.u64(cs + "/successes"),
                                trials = file.u64(cs + "/trials");
    const std::vector<double> p = file.f64(cs + "/p_success"), lo = file.f64(cs + "/p_success_ci95_lo"),
                              hi = file.f64(cs + "/p_success_ci95_hi");
    ReportTable t;
    t.header = {"check seed", "successes", "P(success) [Wilson 95 %]"};
    LinePlot plot;
    plot.title = "P(success) on each check seed";
    plot.x_label = "check seed (index)";
    plot.y_label = "P(success)";
    LineSeries est{"P(success) [Wilson 95 %]", {}, {}, {}, {}, "#1f77b4", false, true, false, {}};
    LineSeries tgt{"target", {}, {}, {}, {}, "#d62728", true, false, false, {}};
    for (size_t j = 0; j < seeds.size() && j < p.size() && j < lo.size() && j < hi.size(); ++j) {
      t.rows.push_back({std::to_string(seeds[j]), share_text(succ.at(j), trials.at(j)), prob_ci(p[j], lo[j], hi[j])});
      est.x.push_back(static_cast<double>(j));
      est.y.push_back(p[j]);
      est.lo.push_back(lo[j]);
      est.hi.push_back(hi[j]);
      tgt.x.push_back(static_cast<double>(j));
      tgt.y.push_back(target);
    }
    s.table(t);
    plot.series = {est};
    if (target > 0) plot.series.push_back(tgt);
    s.figures({{svg_line_plot(plot), "each check seed's P(success) with its Wilson 95 % interval"}});
    doc.sections.push_back(std::move(s));
  }
  design_section(file, g + "/best", "Best design on the optimiser's sample (in-sample)", doc);
  design_section(file, g + "/check", "Best design on the first check seed (out-of-sample)", doc);

  // The history: objective, violation, P(success) and each variable per evaluation.
  const std::string h = g + "/history";
  const std::vector<double> objective = file.f64(h + "/objective"), violation = file.f64(h + "/total_violation");
  const std::vector<uint64_t> feasible = file.u64(h + "/feasible"), succ = file.u64(h + "/successes"),
                              trials = file.u64(h + "/trials"), phase = file.u64(h + "/phase"),
                              status = file.u64(h + "/candidate_status");
  const size_t n = objective.size();
  if (violation.size() != n || feasible.size() != n || succ.size() != n || trials.size() != n) {
    file.unreadable(h + " (columns of different lengths)");
  }
  const std::vector<size_t> rows = thinned(n, o.line_points);
  ReportSection s;
  s.title = "Optimisation history";
  s.text(std::to_string(n) + " evaluations in order (phase " +
         [&] {
           std::string names;
           for (const std::string& p : file.string_array_attribute(h + "/phase", "code_names")) {
             names += (names.empty() ? "" : ", ") + p;
           }
           return names;
         }() +
         "); the in-sample P(success) of each with its Wilson 95 % interval (computed here from the "
         "successes and trials the file stores).");
  LinePlot obj;
  obj.title = "objective per evaluation";
  obj.x_label = "evaluation";
  obj.y_label = axis_label(file.string_attribute(h + "/objective", "statistic"),
                           file.string_attribute(h + "/objective", "units"));
  LineSeries fe{"feasible", {}, {}, {}, {}, "#1f77b4", false, true, false, {}};
  LineSeries inf{"infeasible", {}, {}, {}, {}, "#d62728", false, true, false, {}};
  LineSeries ps{"P(success) [Wilson 95 %]", {}, {}, {}, {}, "#2ca02c", false, true, false, {}};
  LineSeries viol{"total violation", {}, {}, {}, {}, "#ff7f0e", true, true, false, {}};
  for (size_t i : rows) {
    const double x = static_cast<double>(i + 1);
    (feasible[i] ? fe : inf).x.push_back(x);
    (feasible[i] ? fe : inf).y.push_back(objective[i]);
    if (trials[i] > 0) {
      const Interval ci = wilson_interval(succ[i], trials[i]);
      ps.x.push_back(x);
      ps.y.push_back(static_cast<double>(succ[i]) / static_cast<double>(trials[i]));
      ps.lo.push_back(ci.lo);
      ps.hi.push_back(ci.hi);
    }
    viol.x.push_back(x);
    viol.y.push_back(violation[i]);
  }
  obj.series = {fe, inf};
  LinePlot pplot;
  pplot.title = "in-sample P(success) per evaluation";
  pplot.x_label = "evaluation";
  pplot.y_label = "P(success)";
  pplot.series = {ps};
  LinePlot vplot;
  vplot.title = "total constraint violation per evaluation";
  vplot.x_label = "evaluation";
  vplot.y_label = "sum of max(0, c)";
  vplot.series = {viol};
  std::vector<ReportFigure> figs{{svg_line_plot(obj), "objective of each evaluation, feasible or not"},
                                 {svg_line_plot(pplot), "in-sample P(success) of each evaluation, Wilson 95 %"},
                                 {svg_line_plot(vplot), "total violation (0: every constraint holds)"}};
  for (const std::string& v : file.members(hv)) {
    const std::vector<double> x = file.f64(hv + "/" + v);
    LinePlot vp;
    vp.title = v + " per evaluation";
    vp.x_label = "evaluation";
    vp.y_label = axis_label(v, file.string_attribute(hv + "/" + v, "units"));
    LineSeries sv{v, {}, {}, {}, {}, "#9467bd", true, true, false, {}};
    for (size_t i : rows) {
      if (i >= x.size()) break;
      sv.x.push_back(static_cast<double>(i + 1));
      sv.y.push_back(x[i]);
    }
    vp.series = {sv};
    figs.push_back({svg_line_plot(vp), "design variable " + v + " per evaluation"});
  }
  s.figures(figs);
  doc.sections.push_back(std::move(s));

  ReportSection table;
  table.title = "Every evaluation";
  table.collapsed = true;
  ReportTable t;
  t.header = {"evaluation", "phase", "status", "feasible", "objective", "P(success) [Wilson 95 %]", "total violation"};
  const std::vector<std::string> phase_names = file.string_array_attribute(h + "/phase", "code_names");
  const std::vector<std::string> status_names = file.string_array_attribute(h + "/candidate_status", "code_names");
  for (size_t i = 0; i < n; ++i) {
    const Interval ci = wilson_interval(succ[i], trials[i]);
    t.rows.push_back({std::to_string(i + 1), i < phase.size() && phase[i] < phase_names.size() ? phase_names[phase[i]] : "?",
                      i < status.size() && status[i] < status_names.size() ? status_names[status[i]] : "?",
                      feasible[i] ? "yes" : "no", num(objective[i]),
                      trials[i] ? prob_ci(static_cast<double>(succ[i]) / static_cast<double>(trials[i]), ci.lo, ci.hi) : "-",
                      num(violation[i])});
  }
  table.table(t);
  const std::string runs = g + "/runs";
  if (file.exists(runs + "/evaluations")) {
    ReportTable rt;
    rt.header = {"NLopt run", "algorithm", "termination", "evaluations", "nlopt_result"};
    const std::vector<std::string> alg = file.string_array_attribute(runs, "algorithm"),
                                   term = file.string_array_attribute(runs, "termination");
    const std::vector<uint64_t> ev = file.u64(runs + "/evaluations");
    const std::vector<double> code = file.f64(runs + "/nlopt_result");
    for (size_t r = 0; r < ev.size(); ++r) {
      rt.rows.push_back({std::to_string(r + 1), r < alg.size() ? alg[r] : "", r < term.size() ? term[r] : "",
                         count(ev[r]), r < code.size() ? num(code[r]) : ""});
    }
    table.table(rt);
  }
  doc.sections.push_back(std::move(table));
}

// --- transition time history ------------------------------------------------------------------

void transition_history_report(const H5Reader& file, const FileReportOptions& o, ReportDoc& doc) {
  doc.title = "h2vtol report: " + file.string_attribute("/", "study_name") + " (transition time history)";
  auto a = [&](const char* name) {
    double v = 0;
    file.double_attribute("/", name, &v);
    return v;
  };
  constexpr double kDeg = 180.0 / 3.14159265358979323846;
  doc.facts.push_back({"study", file.string_attribute("/", "study_name")});
  ReportSection head;
  head.title = "Transition";
  head.headline(std::string(a("success") > 0.5 ? "Reached cruise" : "Failed") + ": status " +
                file.string_attribute("/", "status"));
  ReportTable t;
  t.header = {"quantity", "value", "unit"};
  t.numeric = {false, true, false};
  t.rows = {{"mass", num(a("mass_kg")), "kg"},
            {"integration step", num(a("step_s")), "s"},
            {"time to cruise", num(a("time_to_cruise_s")), "s"},
            {"energy", num(a("energy_J") / 3600.0), "Wh"},
            {"altitude loss", num(a("altitude_loss_m")), "m"},
            {"max pitch", num(a("max_pitch_rad") * kDeg), "deg"},
            {"saturation time", num(a("saturation_time_s")), "s"}};
  head.table(t);
  head.text("One deterministic simulation: its numbers have no sampling interval.");
  doc.sections.push_back(std::move(head));

  const std::vector<double> time = file.f64("/time_s");
  const size_t n = time.size();
  const std::vector<size_t> rows = thinned(n, o.line_points);
  auto column = [&](const std::string& path, double scale = 1.0, double offset = 0.0) {
    std::vector<double> v = file.f64(path);
    if (v.size() != n) file.unreadable(path + " (not as many rows as /time_s)");
    for (double& x : v) x = x * scale + offset;
    return v;
  };
  auto plot = [&](const std::string& title, const std::string& y_label,
                  const std::vector<std::pair<std::string, std::vector<double>>>& series) {
    LinePlot p;
    p.title = title;
    p.x_label = "time (s)";
    p.y_label = y_label;
    for (const auto& [name, v] : series) {
      LineSeries s;
      s.name = name;
      for (size_t i : rows) {
        s.x.push_back(time[i]);
        s.y.push_back(v[i]);
      }
      p.series.push_back(s);
    }
    if (a("time_to_cruise_s") > 0) p.markers.push_back({a("time_to_cruise_s"), false, 0, 0, "cruise"});
    return ReportFigure{svg_line_plot(p), title + " (" + std::to_string(rows.size()) + " of " +
                                              std::to_string(n) + " rows)"};
  };
  // A matrix [n x cols] as `cols` series.
  auto matrix = [&](const std::string& path, size_t cols, double scale, const std::string& name) {
    const std::vector<double> m = file.f64(path);
    if (m.size() != n * cols) file.unreadable(path + " (not [rows x " + std::to_string(cols) + "])");
    std::vector<std::pair<std::string, std::vector<double>>> out;
    for (size_t c = 0; c < cols; ++c) {
      std::vector<double> v(n);
      for (size_t i = 0; i < n; ++i) v[i] = m[i * cols + c] * scale;
      out.push_back({name + " " + std::to_string(c + 1), v});
    }
    return out;
  };
  ReportSection s;
  s.title = "Time histories";
  s.text("A dashed line marks the time to cruise. Altitude is -z_N (NED axes); angles in degrees.");
  s.figures({plot("airspeed", "m/s", {{"airspeed", column("/airspeed_m_s")}}),
             plot("altitude -z_N", "m", {{"altitude", column("/state/z_N", -1.0)}}),
             plot("pitch angle", "deg", {{"theta", column("/state/theta", kDeg)}}),
             plot("body velocities", "m/s", {{"u", column("/state/u")}, {"w", column("/state/w")}}),
             plot("electrical power", "W", {{"power", column("/power_W")}}),
             plot("rotor thrust (allocated)", "N", matrix("/thrust_N", 5, 1.0, "rotor")),
             plot("tilt of rotors 1-3", "deg", matrix("/tilt_rad", 3, kDeg, "rotor")),
             plot("elevator", "deg", {{"elevator", column("/elevator_rad", kDeg)}}),
             plot("actuator saturated", "1: at a limit", {{"saturated", column("/saturated")}})});
  doc.sections.push_back(std::move(s));
  doc.notes.push_back("Each series shows every k-th stored row (at most " + std::to_string(o.line_points) +
                      " points, the last row kept).");
}

// --- sensitivity ------------------------------------------------------------------------------

void sensitivity_file_report(const H5Reader& file, ReportDoc& doc) {
  const std::string g = "/sensitivity";
  doc.title = "h2vtol report: " + file.string_attribute("/", "study_name") + " (Sobol sensitivity)";
  uint64_t seed = 0, base = 0, evals = 0, resamples = 0;
  file.uint64_attribute("/", "seed", &seed);
  file.uint64_attribute("/", "base_samples", &base);
  file.uint64_attribute("/", "evaluations", &evals);
  file.uint64_attribute("/", "bootstrap_resamples", &resamples);
  doc.facts.push_back({"study", file.string_attribute("/", "study_name")});
  doc.facts.push_back({"base kind, sampler", file.string_attribute("/", "base_kind") + ", " +
                                                 file.string_attribute("/", "sampler")});
  doc.facts.push_back({"seed", std::to_string(seed)});
  doc.facts.push_back({"design", count(base) + " base rows, " + count(evals) + " evaluations, " + count(resamples) +
                                     " bootstrap resamples"});
  const std::vector<std::string> inputs = file.string_array_attribute(g, "inputs");
  const std::vector<std::string> units = file.string_array_attribute(g, "input_units");
  if (inputs.empty()) file.unreadable("/sensitivity's attribute inputs");
  ReportSection head;
  head.title = "Failures of the A rows";
  const std::vector<double> ci = file.f64(g + "/p_failure_a_ci95");
  head.headline("P(failure) = " + prob_ci(file.f64_scalar(g + "/p_failure_a"), ci.at(0), ci.at(1)) + " (" +
                file.string_attribute(g + "/p_failure_a_ci95", "method") + "), " +
                count(static_cast<uint64_t>(file.f64_scalar(g + "/failures_a"))) + " of " + count(base) + " A rows");
  head.text("First order: " + file.string_attribute(g, "first_order_estimator") + "; total: " +
            file.string_attribute(g, "total_estimator") + "; intervals: " + file.string_attribute(g, "interval") +
            ". Indices are not clipped: a small one can be slightly negative.");
  doc.sections.push_back(std::move(head));

  // limit_state and failure first, then the outputs in name order.
  std::vector<std::string> outputs;
  for (const char* first : {"limit_state", "failure"}) {
    if (file.exists(g + "/" + first) && !file.is_dataset(g + "/" + first)) outputs.push_back(first);
  }
  for (const std::string& m : file.members(g)) {
    if (m == "limit_state" || m == "failure" || file.is_dataset(g + "/" + m)) continue;
    outputs.push_back(m);
  }
  std::vector<std::string> constant;
  ReportSection s;
  s.title = "Sobol indices";
  s.text("Per output: the first-order index S_i (the share of the output's variance due to input i alone) "
         "and the total index ST_i (with its interactions), each with its 95 % bootstrap interval.");
  doc.sections.push_back(std::move(s));
  for (const std::string& o : outputs) {
    const std::string p = g + "/" + o;
    uint64_t is_constant = 0;
    file.uint64_attribute(p, "constant", &is_constant);
    if (is_constant) {
      constant.push_back(o);
      continue;
    }
    const std::vector<double> s1 = file.f64(p + "/first_order"), st = file.f64(p + "/total");
    const std::vector<double> s1c = file.f64(p + "/first_order_ci95"), stc = file.f64(p + "/total_ci95");
    const size_t d = inputs.size();
    if (s1.size() != d || st.size() != d || s1c.size() != 2 * d || stc.size() != 2 * d) {
      file.unreadable(p + " (not one index per input)");
    }
    std::vector<size_t> order(d);
    std::iota(order.begin(), order.end(), size_t{0});
    std::stable_sort(order.begin(), order.end(), [&](size_t a, size_t b) { return st[a] > st[b]; });
    ReportTable t;
    t.header = {"input", "unit", "first order [95 %]", "total [95 %]"};
    BarChart chart;
    chart.title = o + ": Sobol indices";
    chart.x_label = "index";
    BarSeries b1{"first order", {}, {}, {}, "#1f77b4"}, bt{"total", {}, {}, {}, "#ff7f0e"};
    for (size_t k : order) {
      t.rows.push_back({inputs[k], k < units.size() ? units[k] : "", with_ci(s1[k], s1c[2 * k], s1c[2 * k + 1]),
                        with_ci(st[k], stc[2 * k], stc[2 * k + 1])});
      chart.categories.push_back(inputs[k]);
      b1.add(s1[k], s1c[2 * k], s1c[2 * k + 1]);
      bt.add(st[k], stc[2 * k], stc[2 * k + 1]);
    }
    chart.series = {b1, bt};
    double mean = 0, variance = 0;
    file.double_attribute(p, "mean", &mean);
    file.double_attribute(p, "variance", &variance);
    ReportSection os;
    os.title = "Sobol indices of " + o;
    os.text(o + " (" + file.string_attribute(p, "units") + "): mean " + num(mean) + ", variance " + num(variance) +
            " over the A and B rows; inputs by total index.");
    os.table(t);
    os.figures({{svg_bar_chart(chart), o + ": first-order and total indices with 95 % bootstrap intervals"}});
    doc.sections.push_back(std::move(os));
  }
  if (!constant.empty()) {
    std::string list;
    for (const std::string& c : constant) list += (list.empty() ? "" : ", ") + c;
    ReportSection cs;
    cs.title = "Constant outputs";
    cs.text("Did not vary over the design (every index 0): " + list + ".");
    doc.sections.push_back(std::move(cs));
  }
}

// --- rare event ---------------------------------------------------------------------------------

void rare_event_file_report(const H5Reader& file, ReportDoc& doc) {
  const std::string g = "/rare_event";
  const std::string estimator = file.string_attribute("/", "estimator");
  doc.title = "h2vtol report: " + file.string_attribute("/", "study_name") + " (rare event, " + estimator + ")";
  uint64_t seed = 0, threads = 0;
  file.uint64_attribute("/", "seed", &seed);
  file.uint64_attribute("/", "threads", &threads);
  doc.facts.push_back({"study", file.string_attribute("/", "study_name")});
  doc.facts.push_back({"study kind, estimator", file.string_attribute("/", "kind") + ", " + estimator});
  doc.facts.push_back({"seed, threads", std::to_string(seed) + ", " + std::to_string(threads)});
  ReportSection head;
  head.title = "Probability of failure";
  const std::vector<double> ci = file.f64(g + "/ci95");
  const double p = file.f64_scalar(g + "/probability");
  uint64_t cov_inf = 0, mc_available = 0;
  file.uint64_attribute(g + "/cov", "cov_infinite", &cov_inf);
  file.uint64_attribute(g + "/monte_carlo_samples_for_same_cov", "available", &mc_available);
  head.headline("P(failure) = " + prob_ci(p, ci.at(0), ci.at(1)) + " (95 %" +
                (estimator == "form" ? ": FORM/SORM is an approximation, no sampling interval" : "") + ")");
  const double cov = file.f64_scalar(g + "/cov");
  const std::string message = file.string_attribute(g, "message");
  head.text("status " + file.string_attribute(g, "status") + (message.empty() ? "" : ": " + message));
  ReportTable t;
  t.header = {"quantity", "value"};
  t.rows = {{"coefficient of variation", cov_inf ? std::string("infinite (no failure observed)") : num(cov)},
            {"limit-state evaluations", count(file.u64_scalar(g + "/evaluations"))},
            {"seconds", num(file.f64_scalar(g + "/seconds"))}};
  if (mc_available) {
    double mc_cov = 0;
    file.double_attribute(g + "/monte_carlo_samples_for_same_cov", "cov", &mc_cov);
    t.rows.push_back({"plain Monte Carlo samples for CoV " + num(mc_cov),
                      num(file.f64_scalar(g + "/monte_carlo_samples_for_same_cov"))});
    t.rows.push_back({"their seconds at this run's rate", num(file.f64_scalar(g + "/monte_carlo_seconds_for_same_cov"))});
  }
  head.table(t);
  doc.sections.push_back(std::move(head));

  const std::vector<std::string> names = file.string_array_attribute(g + "/inputs", "names");
  const std::vector<std::string> units = file.string_array_attribute(g + "/inputs", "units");
  const std::string f = g + "/form";
  if (file.exists(f)) {
    ReportSection s;
    s.title = "FORM and SORM";
    uint64_t beta_inf = 0;
    file.uint64_attribute(f + "/beta", "beta_infinite", &beta_inf);
    s.headline("beta = " + (beta_inf ? std::string("infinite") : num(file.f64_scalar(f + "/beta"))) +
               " (FORM " + file.string_attribute(f, "status") + ", SORM " + file.string_attribute(f, "sorm_status") +
               "), design point on " + file.string_attribute(f, "criterion"));
    ReportTable pt;
    pt.header = {"approximation", "P(failure)"};
    pt.rows = {{"FORM Phi(-beta)", prob(file.f64_scalar(f + "/probability_form"))},
               {"SORM Breitung", prob(file.f64_scalar(f + "/probability_breitung"))},
               {"SORM Hohenbichler-Rackwitz", prob(file.f64_scalar(f + "/probability_hohenbichler_rackwitz"))},
               {"SORM Tvedt", prob(file.f64_scalar(f + "/probability_tvedt"))}};
    s.table(pt);
    const std::vector<double> u = file.f64(f + "/design_point_u"), x = file.f64(f + "/design_point_x"),
                              alpha = file.f64(f + "/alpha"), imp = file.f64(f + "/importance_factors");
    ReportTable it;
    it.header = {"input", "unit", "design point x*", "u*", "alpha", "importance alpha^2"};
    BarChart chart;
    chart.title = "importance factors alpha^2";
    chart.x_label = "alpha^2 (sum 1)";
    BarSeries bars{"alpha^2", {}, {}, {}, "#1f77b4"};
    std::vector<size_t> order(names.size());
    std::iota(order.begin(), order.end(), size_t{0});
    std::stable_sort(order.begin(), order.end(), [&](size_t a, size_t b) {
      return (a < imp.size() ? imp[a] : 0) > (b < imp.size() ? imp[b] : 0);
    });
    for (size_t k : order) {
      if (k >= u.size() || k >= x.size() || k >= alpha.size() || k >= imp.size()) break;
      it.rows.push_back({names[k], k < units.size() ? units[k] : "", num(x[k]), num(u[k]), num(alpha[k]), num(imp[k])});
      chart.categories.push_back(names[k]);
      bars.values.push_back(imp[k]);
    }
    s.table(it);
    chart.series = {bars};
    std::vector<ReportFigure> figs{{svg_bar_chart(chart), "FORM importance factors (no intervals: FORM is deterministic)"}};
    const std::vector<double> mode_beta = file.f64(f + "/mode_beta");
    const std::vector<std::string> criteria = file.string_array_attribute(f + "/mode_beta", "criteria");
    if (!mode_beta.empty()) {
      ReportTable mt;
      mt.header = {"failure mode (criterion)", "beta"};
      BarChart mc;
      mc.title = "beta of each failure mode";
      mc.x_label = "beta";
      BarSeries mb{"beta", {}, {}, {}, "#9467bd"};
      for (size_t k = 0; k < mode_beta.size(); ++k) {
        const std::string name = k < criteria.size() ? criteria[k] : std::to_string(k);
        mt.rows.push_back({name, std::fabs(mode_beta[k]) > 1e300 ? "infinite" : num(mode_beta[k])});
        if (std::fabs(mode_beta[k]) < 1e300) {
          mc.categories.push_back(name);
          mb.values.push_back(mode_beta[k]);
        }
      }
      s.table(mt);
      mc.series = {mb};
      if (!mc.categories.empty()) figs.push_back({svg_bar_chart(mc), "FORM's beta on each varying criterion's margin"});
    }
    s.text("limit state at the design point " + num(file.f64_scalar(f + "/limit_state_at_design_point")) +
           "; " + count(file.u64_scalar(f + "/evaluations")) + " FORM and SORM evaluations.");
    s.figures(figs);
    doc.sections.push_back(std::move(s));
  }
  const std::string is = g + "/importance_sampling";
  if (file.exists(is)) {
    ReportSection s;
    s.title = "Importance sampling";
    s.text("status " + file.string_attribute(is, "status") + ": " + count(file.u64_scalar(is + "/failures")) +
           " failures in " + count(file.u64_scalar(is + "/evaluations")) + " evaluations (" +
           count(file.u64_scalar(is + "/nan_evaluations")) + " not a number), around the FORM design point.");
    doc.sections.push_back(std::move(s));
  }
  const std::string ss = g + "/subset";
  if (file.exists(ss)) {
    ReportSection s;
    s.title = "Subset simulation";
    const std::vector<double> th = file.f64(ss + "/level_thresholds"), lp = file.f64(ss + "/level_probabilities"),
                              lc = file.f64(ss + "/level_cov"), est = file.f64(ss + "/repetition_estimates"),
                              rc = file.f64(ss + "/repetition_cov");
    ReportTable lt;
    lt.header = {"level", "threshold", "conditional probability", "CoV", "P(g < threshold)"};
    LinePlot lplot;
    lplot.title = "subset levels (repetition 0)";
    lplot.x_label = "threshold of the limit state";
    lplot.y_label = "P(g < threshold)";
    lplot.log_y = true;
    LineSeries cum{"P(g < threshold)", {}, {}, {}, {}, "#1f77b4", true, true, false, {}};
    double pc = 1.0;
    for (size_t k = 0; k < th.size() && k < lp.size() && k < lc.size(); ++k) {
      pc *= lp[k];
      lt.rows.push_back({std::to_string(k + 1), num(th[k]), prob(lp[k]), num(lc[k]), prob(pc)});
      cum.x.push_back(th[k]);
      cum.y.push_back(pc);
    }
    s.table(lt);
    lplot.series = {cum};
    LinePlot rplot;
    rplot.title = "repetition estimates";
    rplot.x_label = "repetition";
    rplot.y_label = "P(failure)";
    LineSeries re{"estimate", {}, {}, {}, {}, "#d62728", false, true, false, {}};
    LineSeries mean{"mean [95 %]", {}, {}, {}, {}, "#1f77b4", true, false, true, {}};
    ReportTable rt;
    rt.header = {"repetition", "estimate", "Au-Beck CoV"};
    for (size_t r = 0; r < est.size(); ++r) {
      rt.rows.push_back({std::to_string(r + 1), prob(est[r]), r < rc.size() ? num(rc[r]) : ""});
      re.x.push_back(static_cast<double>(r + 1));
      re.y.push_back(est[r]);
      mean.x.push_back(static_cast<double>(r + 1));
      mean.y.push_back(p);
      mean.lo.push_back(ci.at(0));
      mean.hi.push_back(ci.at(1));
    }
    rplot.series = {mean, re};
    s.text("one run's CoV from the repetitions' spread " + num(file.f64_scalar(ss + "/spread_cov")) +
           "; mean Au-Beck CoV " + num(file.f64_scalar(ss + "/mean_reported_cov")) + " (upper bound " +
           num(file.f64_scalar(ss + "/mean_reported_cov_upper")) + ")");
    s.figures({{svg_line_plot(lplot), "P(g < threshold) at each level of repetition 0 (log scale)"},
               {svg_line_plot(rplot), "each repetition's estimate, and their mean with its Student t 95 % interval"}});
    s.table(rt);
    doc.sections.push_back(std::move(s));
  }
}

// --- analysis file ------------------------------------------------------------------------------

void run_analysis_file_report(const H5Reader& file, ReportDoc& doc) {
  const std::string g = "/analysis";
  doc.title = "h2vtol report: " + file.string_attribute("/", "study_name") + " (analyze-run)";
  uint64_t seed = 0, samples = 0, flown = 0, failures = 0, bins = 0, resamples = 0;
  file.uint64_attribute("/", "seed", &seed);
  file.uint64_attribute("/", "samples", &samples);
  file.uint64_attribute("/", "flown", &flown);
  file.uint64_attribute("/", "failures", &failures);
  file.uint64_attribute("/", "bins", &bins);
  file.uint64_attribute("/", "resamples", &resamples);
  doc.facts.push_back({"source", file.string_attribute("/", "source") + " (format_version " +
                                     file.string_attribute("/", "source_format_version") + ")"});
  doc.facts.push_back({"study", file.string_attribute("/", "study_name") + " (" +
                                    file.string_attribute("/", "study_kind") + "), seed " + std::to_string(seed)});
  doc.facts.push_back({"samples", count(samples) + ", " + count(flown) + " flown, " + count(failures) + " failed"});
  doc.facts.push_back({"estimators", "bins " + (bins ? std::to_string(bins) : std::string("sqrt(n)")) + ", " +
                                         count(resamples) + " bootstrap resamples"});
  const std::vector<std::string> inputs = file.string_array_attribute(g, "inputs");
  const std::vector<std::string> units = file.string_array_attribute(g, "units");
  const size_t d = inputs.size();
  const std::string fa = g + "/failure_attribution";
  {
    ReportSection s;
    s.title = "What drives the failures";
    const std::vector<double> ci = file.f64(fa + "/p_fail_ci95");
    s.headline("P(failure) = " + prob_ci(file.f64_scalar(fa + "/p_fail"), ci.at(0), ci.at(1)) + " (Wilson 95 %), " +
               share_text(file.u64_scalar(fa + "/failures"), samples) + " samples");
    const std::vector<double> fm = file.f64(fa + "/failed_mean"), sm = file.f64(fa + "/successful_mean"),
                              sd = file.f64(fa + "/standardised_difference"),
                              sdc = file.f64(fa + "/standardised_difference_ci95");
    const std::vector<uint64_t> sep = file.u64(fa + "/separating");
    const std::vector<double> rank = file.f64(fa + "/ranking");
    if (fm.size() != d || sm.size() != d || sd.size() != d || sdc.size() != 2 * d || sep.size() != d) {
      file.unreadable(fa + " (not one value per input)");
    }
    uint64_t contrast = 0;
    file.uint64_attribute(fa, "contrast", &contrast);
    ReportTable t;
    t.header = {"input", "unit", "failed mean", "successful mean", "standardised difference [Welch 95 %]"};
    BarChart chart;
    chart.title = "standardised difference, failed - successful";
    chart.x_label = "(failed mean - successful mean) / pooled sd";
    BarSeries bars{"difference", {}, {}, {}, "#d62728"};
    for (double r : rank) {
      const size_t k = static_cast<size_t>(r);
      if (k >= d) continue;
      const bool separating = sep[k] != 0;
      t.rows.push_back({inputs[k], k < units.size() ? units[k] : "", num(fm[k]), num(sm[k]),
                        separating ? std::string(sd[k] > 0 ? "+" : "-") + "infinite (separating)"
                                   : with_ci(sd[k], sdc[2 * k], sdc[2 * k + 1])});
      if (!separating) {
        chart.categories.push_back(inputs[k]);
        bars.add(sd[k], sdc[2 * k], sdc[2 * k + 1]);
      }
    }
    if (!contrast) s.text("No contrast: no sample or every sample failed, so the differences are 0.");
    s.table(t);
    chart.series = {bars};
    std::vector<ReportFigure> figs;
    if (!chart.categories.empty()) figs.push_back({svg_bar_chart(chart), "inputs ranked by the size of the difference, Welch 95 % intervals"});
    const std::vector<uint64_t> modes = file.u64(fa + "/failure_mode_counts");
    const std::vector<std::string> mode_names =
        names_or(file.string_array_attribute(fa + "/failure_mode_counts", "names"), modes.size(), failure_bit_name);
    ReportTable mt;
    mt.header = {"failure mode", "samples", "share [Wilson 95 %, computed here]"};
    for (size_t k = 0; k < modes.size(); ++k) {
      if (modes[k] == 0) continue;
      const Interval w = wilson_interval(modes[k], samples);
      mt.rows.push_back({mode_names[k], count(modes[k]),
                         prob_ci(samples ? static_cast<double>(modes[k]) / static_cast<double>(samples) : 0.0, w.lo, w.hi)});
    }
    if (!mt.rows.empty()) s.table(mt);
    if (!figs.empty()) s.figures(figs);
    doc.sections.push_back(std::move(s));
  }
  std::vector<std::string> outputs;
  {
    const std::string list = file.string_attribute(g, "outputs");
    size_t at = 0;
    while (at <= list.size() && !list.empty()) {
      const size_t end = std::min(list.find(',', at), list.size());
      if (end > at) outputs.push_back(list.substr(at, end - at));
      at = end + 1;
    }
  }
  for (const std::string& o : outputs) {
    const std::string p = g + "/" + o;
    if (!file.exists(p)) file.unreadable(p + " (missing)");
    const std::vector<double> s1 = file.f64(p + "/first_order"), s1c = file.f64(p + "/first_order_ci95"),
                              rho = file.f64(p + "/spearman"), rhoc = file.f64(p + "/spearman_ci95"),
                              src = file.f64(p + "/src"), rank = file.f64(p + "/ranking");
    if (s1.size() != d || s1c.size() != 2 * d || rho.size() != d || rhoc.size() != 2 * d || src.size() != d) {
      file.unreadable(p + " (not one value per input)");
    }
    uint64_t rows = 0;
    file.uint64_attribute(p, "samples", &rows);
    ReportSection s;
    s.title = "Sensitivity of " + o;
    s.text(o + " (" + file.string_attribute(p, "units") + ") over " + count(rows) + " samples (" +
           file.string_attribute(p, "rows") + "); regression R^2 = " + num(file.f64_scalar(p + "/r_squared")) +
           "; inputs ranked by first-order index.");
    ReportTable t;
    t.header = {"input", "first order [bootstrap 95 %]", "Spearman rho [Fisher z 95 %]", "SRC"};
    BarChart chart;
    chart.title = o + ": first-order index and Spearman rho";
    chart.x_label = "index / correlation";
    BarSeries b1{"first order", {}, {}, {}, "#1f77b4"}, br{"Spearman rho", {}, {}, {}, "#2ca02c"};
    for (double r : rank) {
      const size_t k = static_cast<size_t>(r);
      if (k >= d) continue;
      t.rows.push_back({inputs[k], with_ci(s1[k], s1c[2 * k], s1c[2 * k + 1]),
                        with_ci(rho[k], rhoc[2 * k], rhoc[2 * k + 1]), num(src[k])});
      chart.categories.push_back(inputs[k]);
      b1.add(s1[k], s1c[2 * k], s1c[2 * k + 1]);
      br.add(rho[k], rhoc[2 * k], rhoc[2 * k + 1]);
    }
    chart.series = {b1, br};
    s.table(t);
    s.figures({{svg_bar_chart(chart), o + ": first-order index and Spearman's rho with their 95 % intervals"}});
    doc.sections.push_back(std::move(s));
  }
  const std::string skipped = file.string_attribute(g, "skipped");
  if (!skipped.empty()) {
    ReportSection s;
    s.title = "Outputs not analysed";
    s.text(skipped);
    doc.sections.push_back(std::move(s));
  }
}

// --- inputs file --------------------------------------------------------------------------------

void inputs_file_report(const H5Reader& file, const FileReportOptions& o, ReportDoc& doc) {
  doc.title = "h2vtol report: " + file.string_attribute("/", "study_name") + " (inputs)";
  uint64_t seed = 0, samples = 0, first = 0, end = 0;
  file.uint64_attribute("/", "seed", &seed);
  file.uint64_attribute("/", "samples", &samples);
  file.uint64_attribute("/", "first_row", &first);
  file.uint64_attribute("/", "end_row", &end);
  doc.facts.push_back({"source", file.string_attribute("/", "source")});
  doc.facts.push_back({"rows", "[" + std::to_string(first) + ", " + std::to_string(end) + ") of " + count(samples) +
                                   " samples, seed " + std::to_string(seed)});
  ReportSection s;
  s.title = "Sampled inputs";
  s.text("The inputs as h2vtol inputs drew them again from the results file's study and seed.");
  const uint64_t n = file.rows("/index");
  std::vector<ReportFigure> figs;
  ReportTable t;
  t.header = {"input", "unit", "distribution", "rows", "min", "max"};
  std::vector<double> block;
  for (const std::string& name : file.members("/inputs")) {
    const std::string p = "/inputs/" + name;
    if (file.rows(p) != n) file.unreadable(p + " (not as many rows as /index)");
    double lo = INFINITY, hi = -INFINITY;
    for (uint64_t at = 0; at < n; at += o.block_rows) {  // pass 1: the range
      const uint64_t k = std::min(o.block_rows, n - at);
      block.resize(k);
      file.f64_rows(p, at, k, block.data());
      for (double x : block) {
        lo = std::min(lo, x);
        hi = std::max(hi, x);
      }
    }
    const std::string unit = file.string_attribute(p, "units");
    t.rows.push_back({name, unit, file.string_attribute(p, "distribution"), count(n), num(lo), num(hi)});
    if (!(hi > lo)) continue;
    HistogramData fine;
    fine.lo = lo;
    fine.hi = hi;
    fine.counts.assign(static_cast<size_t>(o.cdf_bins), 0);
    for (uint64_t at = 0; at < n; at += o.block_rows) {  // pass 2: the bins
      const uint64_t k = std::min(o.block_rows, n - at);
      block.resize(k);
      file.f64_rows(p, at, k, block.data());
      for (double x : block) ++fine.counts[fine_bin(x, lo, hi, fine.counts.size())];
    }
    for (ReportFigure& f : histogram_and_cdf(name, unit, fine, o.histogram_bins, {}, "rows")) figs.push_back(f);
  }
  s.table(t);
  s.figures(figs);
  doc.sections.push_back(std::move(s));
  doc.notes.push_back("Columns read " + std::to_string(o.block_rows) + " rows at a time, in two passes (range, bins).");
}

}  // namespace report_detail

ReportDoc file_report(const std::string& path, const FileReportOptions& options) {
  using namespace report_detail;
  FileReportOptions o = options;
  o.block_rows = std::max<uint64_t>(o.block_rows, 1);
  o.histogram_bins = std::max(o.histogram_bins, 1);
  o.cdf_bins = std::max(o.cdf_bins / o.histogram_bins, 1) * o.histogram_bins;
  o.input_bins = std::max(o.input_bins, 1);
  const H5Reader file(path);
  const H2vtolFileIdentity id = identify_h2vtol_file(file);
  ReportDoc doc;
  common_facts(file, id, doc);
  try {
    switch (id.kind) {
      case H2vtolFileKind::run: run_report(file, id, o, doc); break;
      case H2vtolFileKind::optimize: optimize_report(file, o, doc); break;
      case H2vtolFileKind::transition_history: transition_history_report(file, o, doc); break;
      case H2vtolFileKind::sensitivity: sensitivity_file_report(file, doc); break;
      case H2vtolFileKind::rare_event: rare_event_file_report(file, doc); break;
      case H2vtolFileKind::run_analysis: run_analysis_file_report(file, doc); break;
      case H2vtolFileKind::inputs: inputs_file_report(file, o, doc); break;
    }
  } catch (const std::out_of_range&) {
    // An interval or array with fewer values than its kind always stores (vector::at).
    throw InputError(path + ": a dataset of the " + id.description +
                     " holds fewer values than its layout has (a damaged file?)");
  }
  return doc;
}

}  // namespace h2vtol
