#include "h2vtol/engine/report/svg_plot.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

namespace h2vtol {
namespace {

constexpr const char* kPalette[] = {"#1f77b4", "#d62728", "#2ca02c", "#ff7f0e",
                                    "#9467bd", "#8c564b", "#e377c2", "#7f7f7f"};
constexpr size_t kPaletteSize = sizeof kPalette / sizeof kPalette[0];

std::string palette(size_t k) { return kPalette[k % kPaletteSize]; }

// Pixel coordinates: two decimals are plenty.
std::string px(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.2f", v);
  return buf;
}

bool finite(double v) { return std::isfinite(v); }

// The plot area inside an SVG of width x height, and the data -> pixel maps of its axes.
struct Frame {
  double width = 520.0, height = 300.0;
  double left = 66.0, right = 16.0, top = 30.0, bottom = 46.0;
  AxisScale x, y;

  double x0() const { return left; }
  double x1() const { return width - right; }
  double y0() const { return height - bottom; }  // the bottom of the plot area
  double y1() const { return top; }
  static double frac(const AxisScale& a, double v) {
    if (a.log) {
      const double l = std::log10(a.lo), h = std::log10(a.hi);
      return h > l ? (std::log10(std::max(v, a.lo * 1e-3)) - l) / (h - l) : 0.5;
    }
    return a.hi > a.lo ? (v - a.lo) / (a.hi - a.lo) : 0.5;
  }
  double px_x(double v) const { return x0() + frac(x, v) * (x1() - x0()); }
  double px_y(double v) const { return y0() - frac(y, v) * (y0() - y1()); }
  // A pixel clamped into the plot area (marks outside the axis range are drawn at its edge).
  double cx(double v) const { return std::clamp(px_x(v), x0(), x1()); }
  double cy(double v) const { return std::clamp(px_y(v), y1(), y0()); }
};

std::string svg_open(const Frame& f, const std::string& title) {
  std::string s = "<svg xmlns=\"http://www.w3.org/2000/svg\" class=\"plot\" width=\"" + px(f.width) +
                  "\" height=\"" + px(f.height) + "\" viewBox=\"0 0 " + px(f.width) + " " +
                  px(f.height) + "\" font-family=\"sans-serif\" font-size=\"11\">";
  s += "<rect x=\"0\" y=\"0\" width=\"" + px(f.width) + "\" height=\"" + px(f.height) +
       "\" fill=\"#ffffff\"/>";
  if (!title.empty()) {
    s += "<text class=\"title\" x=\"" + px(f.width / 2) +
         "\" y=\"17\" text-anchor=\"middle\" font-size=\"12\" font-weight=\"bold\">" +
         xml_escape(title) + "</text>";
  }
  return s;
}

std::string text(double x, double y, const std::string& t, const char* anchor = "middle",
                 const std::string& extra = "") {
  return "<text x=\"" + px(x) + "\" y=\"" + px(y) + "\" text-anchor=\"" + anchor + "\"" + extra +
         ">" + xml_escape(t) + "</text>";
}

std::string line(double x1, double y1, double x2, double y2, const std::string& attrs) {
  return "<line x1=\"" + px(x1) + "\" y1=\"" + px(y1) + "\" x2=\"" + px(x2) + "\" y2=\"" + px(y2) +
         "\" " + attrs + "/>";
}

std::string tick_label(const AxisScale& a, double v) {
  if (a.log) {
    const double e = std::round(std::log10(v));
    if (std::fabs(e) <= 3) return plot_number(v);
    return "1e" + plot_number(e);
  }
  // Enough significant digits that neighbouring ticks differ (29.9985 and 29.999, not 30 twice).
  if (a.ticks.size() >= 2 && v != 0.0) {
    const double step = std::fabs(a.ticks[1] - a.ticks[0]);
    const double big = std::max(std::fabs(a.lo), std::fabs(a.hi));
    if (step >= 1 && big < 1e12 && std::floor(step) == step) {  // whole numbers: no exponent
      char buf[40];
      std::snprintf(buf, sizeof buf, "%.0f", v);
      return buf;
    }
    if (step > 0 && big > 0) {
      const int digits = std::clamp(static_cast<int>(std::ceil(std::log10(big / step))) + 2, 1, 15);
      char buf[40];
      std::snprintf(buf, sizeof buf, "%.*g", digits, v);
      return buf;
    }
  }
  return plot_number(v);
}

// Grid, ticks and labels of both axes; the plot area's frame.
std::string axes(const Frame& f, const std::string& x_label, const std::string& y_label,
                 bool x_ticks = true) {
  std::string s;
  const std::string grid = "stroke=\"#e6e6e6\" stroke-width=\"1\"";
  for (double t : f.y.ticks) {
    const double y = f.px_y(t);
    s += line(f.x0(), y, f.x1(), y, grid);
    s += text(f.x0() - 5, y + 3.5, tick_label(f.y, t), "end");
  }
  if (x_ticks) {
    for (double t : f.x.ticks) {
      const double x = f.px_x(t);
      s += line(x, f.y1(), x, f.y0(), grid);
      s += text(x, f.y0() + 14, tick_label(f.x, t));
    }
  }
  s += "<rect class=\"frame\" x=\"" + px(f.x0()) + "\" y=\"" + px(f.y1()) + "\" width=\"" +
       px(f.x1() - f.x0()) + "\" height=\"" + px(f.y0() - f.y1()) +
       "\" fill=\"none\" stroke=\"#888888\" stroke-width=\"1\"/>";
  if (!x_label.empty()) s += text((f.x0() + f.x1()) / 2, f.height - 10, x_label);
  if (!y_label.empty()) {
    const double x = 14, y = (f.y0() + f.y1()) / 2;
    s += "<text x=\"" + px(x) + "\" y=\"" + px(y) + "\" text-anchor=\"middle\" transform=\"rotate(-90 " +
         px(x) + " " + px(y) + ")\">" + xml_escape(y_label) + "</text>";
  }
  return s;
}

std::string markers_svg(const Frame& f, const std::vector<PlotMarker>& markers) {
  std::string s;
  for (size_t k = 0; k < markers.size(); ++k) {
    const PlotMarker& m = markers[k];
    if (!finite(m.x)) continue;
    if (m.band && finite(m.lo) && finite(m.hi)) {
      const double a = f.cx(std::min(m.lo, m.hi)), b = f.cx(std::max(m.lo, m.hi));
      s += "<rect class=\"marker-band\" x=\"" + px(a) + "\" y=\"" + px(f.y1()) + "\" width=\"" +
           px(std::max(b - a, 0.8)) + "\" height=\"" + px(f.y0() - f.y1()) +
           "\" fill=\"#ff7f0e\" fill-opacity=\"0.18\"/>";
    }
    const double x = f.cx(m.x);
    std::string tip = m.label + " = " + plot_number(m.x);
    if (m.band) tip += " [" + plot_number(m.lo) + ", " + plot_number(m.hi) + "]";
    s += "<line class=\"marker\" x1=\"" + px(x) + "\" y1=\"" + px(f.y1()) + "\" x2=\"" + px(x) +
         "\" y2=\"" + px(f.y0()) + "\" stroke=\"#e6550d\" stroke-width=\"1.2\" stroke-dasharray=\"4 3\"><title>" +
         xml_escape(tip) + "</title></line>";
    if (!m.label.empty()) {  // right of the line, or left of it near the right edge
      const bool left = x > f.x1() - 28;
      s += text(left ? x - 2 : x + 2, f.y1() + 11 + 11 * static_cast<double>(k % 4), m.label, left ? "end" : "start",
                " fill=\"#a63603\" font-size=\"10\"");
    }
  }
  return s;
}

std::string legend(const Frame& f, const std::vector<std::string>& names,
                   const std::vector<std::string>& colours) {
  if (names.size() < 2) return "";
  size_t longest = 0;
  for (const std::string& n : names) longest = std::max(longest, n.size());
  const double w = 26 + 6.0 * static_cast<double>(longest), h = 6 + 14.0 * static_cast<double>(names.size());
  const double x = f.x1() - w - 6, y = f.y1() + 6;
  std::string s = "<g class=\"legend\"><rect x=\"" + px(x) + "\" y=\"" + px(y) + "\" width=\"" + px(w) +
                  "\" height=\"" + px(h) + "\" fill=\"#ffffff\" fill-opacity=\"0.85\" stroke=\"#cccccc\"/>";
  for (size_t k = 0; k < names.size(); ++k) {
    const double yy = y + 13 + 14.0 * static_cast<double>(k);
    s += "<rect x=\"" + px(x + 6) + "\" y=\"" + px(yy - 8) + "\" width=\"12\" height=\"8\" fill=\"" +
         colours[k] + "\"/>";
    s += text(x + 22, yy, names[k], "start");
  }
  return s + "</g>";
}

void widen(double v, double* lo, double* hi) {
  if (!finite(v)) return;
  *lo = std::min(*lo, v);
  *hi = std::max(*hi, v);
}

AxisScale axis_of(double lo, double hi, bool log) {
  if (!(lo <= hi)) {
    lo = 0.0;
    hi = 1.0;
  }
  return log ? log_axis(lo, hi) : linear_axis(lo, hi);
}

}  // namespace

std::string xml_escape(const std::string& t) {
  std::string s;
  s.reserve(t.size());
  for (char c : t) {
    switch (c) {
      case '&': s += "&amp;"; break;
      case '<': s += "&lt;"; break;
      case '>': s += "&gt;"; break;
      case '"': s += "&quot;"; break;
      case '\'': s += "&#39;"; break;
      default:
        // XML 1.0 allows no control character but tab, newline and carriage return.
        if (static_cast<unsigned char>(c) < 0x20 && c != '\t' && c != '\n' && c != '\r') {
          s += ' ';
        } else {
          s += c;
        }
    }
  }
  return s;
}

std::string plot_number(double v) {
  if (!finite(v)) return std::isnan(v) ? "nan" : (v > 0 ? "inf" : "-inf");
  if (v == 0.0) return "0";
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.4g", v);
  return buf;
}

uint64_t HistogramData::total() const {
  uint64_t n = 0;
  for (uint64_t c : counts) n += c;
  return n;
}

AxisScale linear_axis(double lo, double hi, int target) {
  AxisScale a;
  if (!finite(lo) || !finite(hi)) {
    lo = 0.0;
    hi = 1.0;
  }
  if (lo > hi) std::swap(lo, hi);
  lo = std::max(lo, -1e300);  // hi - lo stays finite
  hi = std::min(hi, 1e300);
  const double scale = std::max(std::fabs(lo), std::fabs(hi));
  if (hi - lo <= scale * 1e-12) {  // one value: a range around it
    const double half = scale > 0 ? scale * 0.05 : 1.0;
    lo -= half;
    hi += half;
  }
  target = std::max(target, 2);
  const double raw = (hi - lo) / target;
  const double mag = std::pow(10.0, std::floor(std::log10(raw)));
  double step = mag;
  for (double m : {1.0, 2.0, 2.5, 5.0, 10.0}) {
    step = m * mag;
    if (step >= raw) break;
  }
  const double first = std::floor(lo / step + 1e-9), last = std::ceil(hi / step - 1e-9);
  // The ends cover the data (a tick's product may fall an ulp inside it).
  a.lo = std::min(first * step, lo);
  a.hi = std::max(last * step, hi);
  for (double k = first; k <= last + 0.5; k += 1.0) {
    double t = k * step;
    if (std::fabs(t) < step * 1e-9) t = 0.0;
    a.ticks.push_back(t);
  }
  return a;
}

AxisScale log_axis(double lo, double hi) {
  if (!(lo > 0) || !finite(lo) || !finite(hi) || hi < lo) return linear_axis(lo, hi);
  AxisScale a;
  a.log = true;
  double e0 = std::floor(std::log10(lo) + 1e-9), e1 = std::ceil(std::log10(hi) - 1e-9);
  if (e1 <= e0) e1 = e0 + 1;
  a.lo = std::pow(10.0, e0);
  a.hi = std::pow(10.0, e1);
  const double every = std::ceil((e1 - e0 + 1) / 8.0);
  for (double e = e0; e <= e1 + 0.5; e += every) a.ticks.push_back(std::pow(10.0, e));
  return a;
}

// The histogram's and the CDF's frame: the bins' range [*lo, *hi] (widened to a small interval
// when empty) and an x axis that also shows the markers.
static Frame binned_frame(const HistogramPlot& p, double* lo, double* hi) {
  Frame f;
  *lo = p.data.lo;
  *hi = p.data.hi;
  if (!(*hi > *lo)) *hi = *lo + (*lo != 0 ? std::fabs(*lo) * 1e-3 : 1.0);
  double x_lo = *lo, x_hi = *hi;
  for (const PlotMarker& m : p.markers) widen(m.x, &x_lo, &x_hi);
  f.x = linear_axis(x_lo, x_hi);
  return f;
}

std::string svg_histogram(const HistogramPlot& p) {
  const HistogramData& d = p.data;
  double lo = 0, hi = 0;
  Frame f = binned_frame(p, &lo, &hi);
  uint64_t top = 0;
  for (uint64_t c : d.counts) top = std::max(top, c);
  f.y = linear_axis(0.0, static_cast<double>(std::max<uint64_t>(top, 1)));
  std::string s = svg_open(f, p.title) + axes(f, p.x_label, "samples");
  const size_t bins = d.counts.size();
  const double w = bins ? (hi - lo) / static_cast<double>(bins) : 0.0;
  s += "<g class=\"bars\">";
  for (size_t k = 0; k < bins; ++k) {
    const uint64_t c = d.counts[k];
    if (c == 0) continue;
    const double a = lo + w * static_cast<double>(k), b = k + 1 == bins ? hi : a + w;
    const double xa = f.cx(a), xb = f.cx(b), yt = f.cy(static_cast<double>(c));
    s += "<rect class=\"bar\" data-count=\"" + std::to_string(c) + "\" x=\"" + px(xa) + "\" y=\"" + px(yt) +
         "\" width=\"" + px(std::max(xb - xa, 0.6)) + "\" height=\"" + px(f.y0() - yt) +
         "\" fill=\"#4c8fc9\" stroke=\"#ffffff\" stroke-width=\"0.3\"><title>[" + plot_number(a) + ", " +
         plot_number(b) + (k + 1 == bins ? "]" : ")") + ": " + std::to_string(c) + "</title></rect>";
  }
  s += "</g>" + markers_svg(f, p.markers) + "</svg>";
  return s;
}

std::string svg_cdf(const HistogramPlot& p) {
  const HistogramData& d = p.data;
  double lo = 0, hi = 0;
  Frame f = binned_frame(p, &lo, &hi);
  f.y = linear_axis(0.0, 1.0);
  std::string s = svg_open(f, p.title) + axes(f, p.x_label, "share at or below");
  const uint64_t n = d.total();
  const size_t bins = d.counts.size();
  if (n > 0 && bins > 0) {
    const double w = (hi - lo) / static_cast<double>(bins);
    std::string path = "M" + px(f.cx(lo)) + " " + px(f.cy(0.0));
    uint64_t below = 0;
    for (size_t k = 0; k < bins; ++k) {
      below += d.counts[k];
      const double edge = k + 1 == bins ? hi : lo + w * static_cast<double>(k + 1);
      path += " L" + px(f.cx(edge)) + " " + px(f.cy(static_cast<double>(below) / static_cast<double>(n)));
    }
    s += "<path class=\"cdf\" d=\"" + path + "\" fill=\"none\" stroke=\"#1f77b4\" stroke-width=\"1.6\"/>";
  }
  s += markers_svg(f, p.markers) + "</svg>";
  return s;
}

std::string svg_line_plot(const LinePlot& p) {
  Frame f;
  double x_lo = std::numeric_limits<double>::infinity(), x_hi = -x_lo;
  double y_lo = x_lo, y_hi = -x_lo;
  for (const LineSeries& s : p.series) {
    for (size_t i = 0; i < s.x.size() && i < s.y.size(); ++i) {
      if (!finite(s.x[i]) || !finite(s.y[i])) continue;
      if (p.log_x && s.x[i] <= 0) continue;
      widen(s.x[i], &x_lo, &x_hi);
      if (!(p.log_y && s.y[i] <= 0)) widen(s.y[i], &y_lo, &y_hi);
      if (i < s.lo.size() && !(p.log_y && s.lo[i] <= 0)) widen(s.lo[i], &y_lo, &y_hi);
      if (i < s.hi.size() && !(p.log_y && s.hi[i] <= 0)) widen(s.hi[i], &y_lo, &y_hi);
    }
  }
  for (const PlotMarker& m : p.markers) widen(m.x, &x_lo, &x_hi);
  if (p.y_lo < p.y_hi) {
    y_lo = p.y_lo;
    y_hi = p.y_hi;
  }
  f.x = axis_of(x_lo, x_hi, p.log_x);
  f.y = axis_of(y_lo, y_hi, p.log_y);
  std::string out = svg_open(f, p.title) + axes(f, p.x_label, p.y_label);
  std::vector<std::string> names, colours;
  auto ok = [&](double x, double y) {
    return finite(x) && finite(y) && !(p.log_x && x <= 0) && !(p.log_y && y <= 0);
  };
  for (size_t k = 0; k < p.series.size(); ++k) {
    const LineSeries& s = p.series[k];
    const std::string colour = s.colour.empty() ? palette(k) : s.colour;
    names.push_back(s.name);
    colours.push_back(colour);
    const size_t n = std::min(s.x.size(), s.y.size());
    const bool has_ci = s.lo.size() == n && s.hi.size() == n && n > 0;
    if (has_ci && s.band) {
      std::string upper, lower;
      for (size_t i = 0; i < n; ++i) {
        if (!ok(s.x[i], s.hi[i]) || !ok(s.x[i], s.lo[i])) continue;
        upper += (upper.empty() ? "M" : " L") + px(f.cx(s.x[i])) + " " + px(f.cy(s.hi[i]));
      }
      for (size_t i = n; i-- > 0;) {
        if (!ok(s.x[i], s.hi[i]) || !ok(s.x[i], s.lo[i])) continue;
        lower += " L" + px(f.cx(s.x[i])) + " " + px(f.cy(s.lo[i]));
      }
      if (!upper.empty()) {
        out += "<path class=\"band\" d=\"" + upper + lower + " Z\" fill=\"" + colour +
               "\" fill-opacity=\"0.2\" stroke=\"none\"/>";
      }
    }
    if (s.line) {
      std::string path;
      bool pen = false;
      for (size_t i = 0; i < n; ++i) {
        if (!ok(s.x[i], s.y[i])) {
          pen = false;
          continue;
        }
        path += (pen ? " L" : (path.empty() ? "M" : " M")) + px(f.cx(s.x[i])) + " " + px(f.cy(s.y[i]));
        pen = true;
      }
      if (!path.empty()) {
        out += "<path class=\"series\" d=\"" + path + "\" fill=\"none\" stroke=\"" + colour +
               "\" stroke-width=\"1.5\"><title>" + xml_escape(s.name) + "</title></path>";
      }
    }
    for (size_t i = 0; i < n; ++i) {
      if (!ok(s.x[i], s.y[i])) continue;
      const double x = f.cx(s.x[i]);
      std::string tip = i < s.tips.size() && !s.tips[i].empty()
                            ? s.tips[i]
                            : plot_number(s.x[i]) + ", " + plot_number(s.y[i]) +
                                  (has_ci ? " [" + plot_number(s.lo[i]) + ", " + plot_number(s.hi[i]) + "]" : "");
      if (has_ci && !s.band && ok(s.x[i], s.lo[i]) && ok(s.x[i], s.hi[i])) {
        const double a = f.cy(s.lo[i]), b = f.cy(s.hi[i]);
        const std::string st = "stroke=\"" + colour + "\" stroke-width=\"1\"";
        out += "<g class=\"errorbar\">" + line(x, a, x, b, st) + line(x - 3, a, x + 3, a, st) +
               line(x - 3, b, x + 3, b, st) + "</g>";
      }
      if (s.dots) {
        out += "<circle class=\"point\" cx=\"" + px(x) + "\" cy=\"" + px(f.cy(s.y[i])) + "\" r=\"2.6\" fill=\"" +
               colour + "\"><title>" + xml_escape(tip) + "</title></circle>";
      }
    }
  }
  out += markers_svg(f, p.markers) + legend(f, names, colours) + "</svg>";
  return out;
}

std::string svg_scatter(const ScatterPlot& p) {
  Frame f;
  double x_lo = std::numeric_limits<double>::infinity(), x_hi = -x_lo, y_lo = x_lo, y_hi = -x_lo;
  const size_t n = std::min(p.x.size(), p.y.size());
  for (size_t i = 0; i < n; ++i) {
    if (!finite(p.x[i]) || !finite(p.y[i])) continue;
    widen(p.x[i], &x_lo, &x_hi);
    widen(p.y[i], &y_lo, &y_hi);
  }
  f.x = axis_of(x_lo, x_hi, false);
  f.y = axis_of(y_lo, y_hi, false);
  std::string out = svg_open(f, p.title) + axes(f, p.x_label, p.y_label);
  size_t groups = p.group_names.size();
  for (uint8_t g : p.group) groups = std::max(groups, static_cast<size_t>(g) + 1);
  std::vector<std::string> names, colours;
  for (size_t g = 0; g < groups; ++g) {
    names.push_back(g < p.group_names.size() ? p.group_names[g] : "group " + std::to_string(g));
    colours.push_back(g < p.group_colours.size() && !p.group_colours[g].empty() ? p.group_colours[g] : palette(g));
  }
  for (size_t g = 0; g < groups; ++g) {  // later groups on top (the failures over the successes)
    out += "<g class=\"group\" data-group=\"" + std::to_string(g) + "\" fill=\"" + colours[g] +
           "\" fill-opacity=\"0.55\">";
    for (size_t i = 0; i < n; ++i) {
      const size_t gi = i < p.group.size() ? p.group[i] : 0;
      if (gi != g || !finite(p.x[i]) || !finite(p.y[i])) continue;
      out += "<circle class=\"point\" cx=\"" + px(f.cx(p.x[i])) + "\" cy=\"" + px(f.cy(p.y[i])) + "\" r=\"2.2\"/>";
    }
    out += "</g>";
  }
  if (groups >= 2) {
    out += legend(f, names, colours);
  }
  return out + "</svg>";
}

std::string svg_bar_chart(const BarChart& c) {
  Frame f;
  size_t longest = 0;
  for (const std::string& s : c.categories) longest = std::max(longest, s.size());
  f.left = std::min(300.0, 14.0 + 6.1 * static_cast<double>(longest));
  const size_t series = std::max<size_t>(c.series.size(), 1);
  const double bar_h = 11.0, row_h = bar_h * static_cast<double>(series) + 8.0;
  f.top = 30.0 + (c.series.size() > 1 ? 16.0 : 0.0);
  f.height = f.top + f.bottom + row_h * static_cast<double>(std::max<size_t>(c.categories.size(), 1));
  double lo = c.log_x ? std::numeric_limits<double>::infinity() : 0.0, hi = c.log_x ? -lo : 0.0;
  auto usable = [&](double v) { return finite(v) && !(c.log_x && v <= 0); };
  for (const BarSeries& s : c.series) {
    for (size_t i = 0; i < s.values.size(); ++i) {
      if (usable(s.values[i])) widen(s.values[i], &lo, &hi);
      if (i < s.lo.size() && usable(s.lo[i])) widen(s.lo[i], &lo, &hi);
      if (i < s.hi.size() && usable(s.hi[i])) widen(s.hi[i], &lo, &hi);
    }
  }
  f.x = axis_of(lo, hi, c.log_x);
  f.y = linear_axis(0.0, 1.0);
  f.y.ticks.clear();
  std::string out = svg_open(f, c.title);
  // Value ticks and grid only (categories label the rows).
  const std::string grid = "stroke=\"#e6e6e6\" stroke-width=\"1\"";
  for (double t : f.x.ticks) {
    const double x = f.px_x(t);
    out += line(x, f.y1(), x, f.y0(), grid);
    out += text(x, f.y0() + 14, tick_label(f.x, t));
  }
  out += "<rect class=\"frame\" x=\"" + px(f.x0()) + "\" y=\"" + px(f.y1()) + "\" width=\"" +
         px(f.x1() - f.x0()) + "\" height=\"" + px(f.y0() - f.y1()) +
         "\" fill=\"none\" stroke=\"#888888\" stroke-width=\"1\"/>";
  if (!c.x_label.empty()) out += text((f.x0() + f.x1()) / 2, f.height - 10, c.x_label);
  const double base = c.log_x ? f.x.lo : 0.0;
  const double x_base = f.cx(base);
  if (!c.log_x) out += line(x_base, f.y1(), x_base, f.y0(), "stroke=\"#444444\" stroke-width=\"1\"");
  std::vector<std::string> names, colours;
  for (size_t k = 0; k < c.series.size(); ++k) {
    names.push_back(c.series[k].name);
    colours.push_back(c.series[k].colour.empty() ? palette(k) : c.series[k].colour);
  }
  for (size_t r = 0; r < c.categories.size(); ++r) {
    const double row_top = f.y1() + row_h * static_cast<double>(r) + 4.0;
    out += text(f.x0() - 5, row_top + row_h / 2 - 1, c.categories[r], "end");
    for (size_t k = 0; k < c.series.size(); ++k) {
      const BarSeries& s = c.series[k];
      if (r >= s.values.size() || !usable(s.values[r])) continue;
      const double v = s.values[r];
      const double y = row_top + bar_h * static_cast<double>(k);
      const double a = std::min(x_base, f.cx(v)), b = std::max(x_base, f.cx(v));
      const bool ci = r < s.lo.size() && r < s.hi.size() && usable(s.lo[r]) && usable(s.hi[r]);
      std::string tip = c.categories[r] + (s.name.empty() ? "" : " (" + s.name + ")") + ": " + plot_number(v);
      if (ci) tip += " [" + plot_number(s.lo[r]) + ", " + plot_number(s.hi[r]) + "]";
      out += "<rect class=\"bar\" x=\"" + px(a) + "\" y=\"" + px(y) + "\" width=\"" + px(std::max(b - a, 0.6)) +
             "\" height=\"" + px(bar_h - 2) + "\" fill=\"" + colours[k] + "\" fill-opacity=\"0.8\"><title>" +
             xml_escape(tip) + "</title></rect>";
      if (ci) {
        const double l = f.cx(s.lo[r]), h = f.cx(s.hi[r]), ym = y + (bar_h - 2) / 2;
        const std::string st = "stroke=\"#222222\" stroke-width=\"1\"";
        out += "<g class=\"errorbar\">" + line(l, ym, h, ym, st) + line(l, ym - 3, l, ym + 3, st) +
               line(h, ym - 3, h, ym + 3, st) + "</g>";
      }
    }
  }
  if (c.series.size() > 1) {
    double x = f.x0();
    for (size_t k = 0; k < names.size(); ++k) {
      out += "<rect x=\"" + px(x) + "\" y=\"" + px(f.top - 14) + "\" width=\"12\" height=\"8\" fill=\"" +
             colours[k] + "\"/>";
      out += text(x + 16, f.top - 6, names[k], "start");
      x += 30 + 6.0 * static_cast<double>(names[k].size());
    }
  }
  return out + "</svg>";
}

}  // namespace h2vtol
