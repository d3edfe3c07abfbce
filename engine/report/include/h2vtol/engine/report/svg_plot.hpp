#pragma once
// Plots as inline SVG for `h2vtol report` (report/html_report.hpp): pure string functions of
// their data, no file, no network, no script. Each returns one <svg> element (XML well-formed,
// xmlns set, so the page parses as XHTML) of a fixed width, with presentation attributes only
// (no CSS needed) and a <title> per mark, shown as a tooltip by browsers. Non-finite values are
// left out (a point, a bar) rather than drawn.
#include <cstdint>
#include <string>
#include <vector>

namespace h2vtol {

// Text for XML character data and attribute values: & < > " ' escaped.
std::string xml_escape(const std::string& text);

// A number for an axis or a tooltip: %.4g ("0.0012", "1.5e+06"), "-0" written "0".
std::string plot_number(double v);

// An axis' shown range and its ticks.
struct AxisScale {
  double lo = 0.0, hi = 1.0;  // the range drawn (ticks at its ends when "nice")
  bool log = false;           // log10 (lo > 0)
  std::vector<double> ticks;  // within [lo, hi]
};
// A linear axis covering [lo, hi] (data), extended to round tick values (1, 2, 2.5 or 5 x 10^k),
// about `target` ticks; lo == hi gets a range around the value. Non-finite ends: [0, 1].
AxisScale linear_axis(double lo, double hi, int target = 5);
// A log10 axis covering [lo, hi] (lo > 0; otherwise a linear axis), extended to powers of ten,
// a tick at each (thinned to at most 8).
AxisScale log_axis(double lo, double hi);

// A marked value on the x axis: a vertical line at x, with a shaded band [lo, hi] when band.
struct PlotMarker {
  double x = 0.0;
  bool band = false;
  double lo = 0.0, hi = 0.0;
  std::string label;  // e.g. "q95"
};

// Equal-width bins over [lo, hi]: bin k is [lo + k w, lo + (k + 1) w), w = (hi - lo) / bins
// (the last bin includes hi).
struct HistogramData {
  double lo = 0.0, hi = 1.0;
  std::vector<uint64_t> counts;
  uint64_t total() const;
};

struct HistogramPlot {
  std::string title, x_label;
  HistogramData data;
  std::vector<PlotMarker> markers;
};
// Bars (<rect class="bar" data-count="N">, one per non-empty bin, N its count: the counts of the
// bars sum to data.total()), y = count, with the markers over them.
std::string svg_histogram(const HistogramPlot& plot);
// The empirical CDF of the binned values: a step line through (bin edge, share at or below it),
// from 0 at lo to 1 at hi (<path class="cdf">), y = share in [0, 1], with the markers (the
// stored quantiles: line and interval band).
std::string svg_cdf(const HistogramPlot& plot);

// One series of a line plot: points (x[i], y[i]); lo/hi (empty, or one per point): the interval
// of each y, drawn as a band (band = true) or as error bars.
struct LineSeries {
  std::string name;
  std::vector<double> x, y, lo, hi;
  std::string colour;      // "" : a palette colour by position
  bool line = true;        // join the points
  bool dots = false;       // a circle at each point
  bool band = false;       // the interval as a shaded band (else error bars, when given)
  std::vector<std::string> tips;  // one tooltip per point ("" : "x, y [lo, hi]")
};
struct LinePlot {
  std::string title, x_label, y_label;
  std::vector<LineSeries> series;
  bool log_x = false, log_y = false;
  // Fixed y range when y_lo < y_hi (e.g. [0, 1] for a probability), else from the data.
  double y_lo = 0.0, y_hi = 0.0;
  std::vector<PlotMarker> markers;  // vertical lines
};
// <path class="series"> per series with a line, <circle class="point"> per dot, <line
// class="errorbar"> per error bar, <path class="band"> per band; a legend when several series.
std::string svg_line_plot(const LinePlot& plot);

// Points in groups (group[i] indexes group_names, e.g. 0 "success", 1 "failed").
struct ScatterPlot {
  std::string title, x_label, y_label;
  std::vector<double> x, y;
  std::vector<uint8_t> group;
  std::vector<std::string> group_names;
  std::vector<std::string> group_colours;  // "" or missing: the palette
};
// <g class="group" data-group="g"> per group holding its <circle class="point">, later groups
// drawn on top, a legend.
std::string svg_scatter(const ScatterPlot& plot);

// Horizontal bars: one row per category, one bar per series in each row, value from 0, with an
// optional interval (error bar) per bar.
struct BarSeries {
  std::string name;
  std::vector<double> values, lo, hi;  // lo/hi empty or one per category
  std::string colour;
  // One bar with its interval [lo_end, hi_end].
  void add(double value, double lo_end, double hi_end) {
    values.push_back(value);
    lo.push_back(lo_end);
    hi.push_back(hi_end);
  }
};
struct BarChart {
  std::string title, x_label;
  std::vector<std::string> categories;
  std::vector<BarSeries> series;
  bool log_x = false;  // log10 values axis (bars from its lower end; values <= 0 left out)
};
// <rect class="bar"> per bar, <line class="errorbar"> per interval, a legend when several series.
std::string svg_bar_chart(const BarChart& chart);

}  // namespace h2vtol
