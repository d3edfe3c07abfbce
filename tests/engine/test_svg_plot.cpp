// h2vtol report's builders (report/svg_plot.hpp, report/html_report.hpp): pure string functions.
// The histogram's bars sum to its count, axes cover their data with round ticks, the CDF ends at 1,
// non-finite values are left out, text is escaped, and every output is well-formed XML (a small
// checker here; the ctest report_pages_render parses whole pages with Python's xml.etree).
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <regex>
#include <string>
#include <vector>

#include "h2vtol/engine/report/html_report.hpp"
#include "h2vtol/engine/report/svg_plot.hpp"

namespace h2vtol {
namespace {

// Element nesting balanced, every attribute value quoted, no bare '&' or '<' in text. Returns ""
// when well-formed, else what is wrong.
std::string xml_problem(const std::string& s) {
  std::vector<std::string> open;
  size_t at = 0;
  while (at < s.size()) {
    const size_t lt = s.find('<', at);
    const std::string text = s.substr(at, (lt == std::string::npos ? s.size() : lt) - at);
    for (size_t k = text.find('&'); k != std::string::npos; k = text.find('&', k + 1)) {
      const size_t semi = text.find(';', k);
      if (semi == std::string::npos || semi - k > 8) return "bare & in text: " + text.substr(k, 20);
    }
    if (text.find('>') != std::string::npos) return "bare > in text: " + text;
    if (lt == std::string::npos) break;
    const size_t gt = s.find('>', lt);
    if (gt == std::string::npos) return "unterminated tag at " + std::to_string(lt);
    const std::string tag = s.substr(lt + 1, gt - lt - 1);
    at = gt + 1;
    if (tag.starts_with("!") || tag.starts_with("?")) continue;
    if (tag.find('<') != std::string::npos) return "< inside a tag: " + tag;
    if (tag.starts_with("/")) {
      if (open.empty() || open.back() != tag.substr(1)) {
        return "closing " + tag + " but open " + (open.empty() ? std::string("nothing") : open.back());
      }
      open.pop_back();
      continue;
    }
    const bool self_closing = tag.ends_with("/");
    const std::string body = self_closing ? tag.substr(0, tag.size() - 1) : tag;
    const std::string name = body.substr(0, body.find_first_of(" \n\t"));
    // Attributes: name="value" pairs only.
    static const std::regex attrs(R"(^[A-Za-z][\w:-]*(\s+[A-Za-z][\w:-]*="[^"<]*")*\s*$)");
    if (!std::regex_match(body, attrs)) return "bad attributes: <" + tag + ">";
    if (!self_closing) open.push_back(name);
  }
  return open.empty() ? "" : "unclosed <" + open.back() + ">";
}

std::vector<double> attribute_values(const std::string& svg, const std::string& element_class,
                                     const std::string& attr) {
  std::vector<double> v;
  const std::regex re("class=\"" + element_class + "\"[^>]*?" + attr + "=\"([-0-9.e+]+)\"");
  for (std::sregex_iterator it(svg.begin(), svg.end(), re), end; it != end; ++it) {
    v.push_back(std::stod((*it)[1]));
  }
  return v;
}

size_t occurrences(const std::string& s, const std::string& what) {
  size_t n = 0;
  for (size_t at = s.find(what); at != std::string::npos; at = s.find(what, at + 1)) ++n;
  return n;
}

TEST(SvgPlot, HistogramBarsSumToTheCount) {
  HistogramPlot p;
  p.title = "takeoff_mass_kg";
  p.x_label = "takeoff_mass_kg (kg)";
  p.data.lo = 8.5;
  p.data.hi = 9.7;
  p.data.counts = {0, 3, 17, 140, 2300, 0, 120, 9, 1, 0};
  p.markers = {{9.0, false, 0, 0, "q50"}, {9.4, false, 0, 0, "q95"}};
  const std::string svg = svg_histogram(p);
  EXPECT_EQ(xml_problem(svg), "");
  const std::vector<double> counts = attribute_values(svg, "bar", "data-count");
  ASSERT_EQ(counts.size(), 7u);  // the non-empty bins
  double sum = 0;
  for (double c : counts) sum += c;
  EXPECT_EQ(sum, static_cast<double>(p.data.total()));
  EXPECT_EQ(p.data.total(), 2590u);
  EXPECT_EQ(occurrences(svg, "class=\"marker\""), 2u);
  // Bars inside the plot area (x from its left edge, widths positive).
  for (double x : attribute_values(svg, "bar", "x")) {
    EXPECT_GE(x, 66.0 - 1e-9);
    EXPECT_LE(x, 520.0 - 16.0 + 1e-9);
  }
  for (double w : attribute_values(svg, "bar", "width")) EXPECT_GT(w, 0.0);
  // The tallest bar reaches the top tick's height or below it, the shortest is above 0 height.
  for (double h : attribute_values(svg, "bar", "height")) EXPECT_GT(h, 0.0);
}

TEST(SvgPlot, HistogramOfOneValueAndOfNothing) {
  HistogramPlot p;
  p.data.lo = p.data.hi = 5.0;
  p.data.counts = {12};
  const std::string svg = svg_histogram(p);
  EXPECT_EQ(xml_problem(svg), "");
  EXPECT_EQ(attribute_values(svg, "bar", "data-count"), std::vector<double>{12});
  HistogramPlot empty;
  const std::string none = svg_histogram(empty);
  EXPECT_EQ(xml_problem(none), "");
  EXPECT_EQ(occurrences(none, "class=\"bar\""), 0u);
}

TEST(SvgPlot, LinearAxisCoversTheDataWithRoundTicks) {
  struct Case {
    double lo, hi;
  };
  for (const Case c : {Case{0.0, 1.0}, Case{8.53, 9.71}, Case{-3.2, 17.0}, Case{0.99632, 0.99634},
                       Case{1e-7, 3e-5}, Case{-1.0, -0.2}, Case{1234.0, 98765.0}}) {
    const AxisScale a = linear_axis(c.lo, c.hi);
    EXPECT_FALSE(a.log);
    EXPECT_LE(a.lo, c.lo) << c.lo;
    EXPECT_GE(a.hi, c.hi) << c.hi;
    ASSERT_GE(a.ticks.size(), 2u);
    EXPECT_LE(a.ticks.size(), 12u);
    EXPECT_NEAR(a.ticks.front(), a.lo, (a.hi - a.lo) * 1e-9);
    EXPECT_NEAR(a.ticks.back(), a.hi, (a.hi - a.lo) * 1e-9);
    const double step = a.ticks[1] - a.ticks[0];
    const double mantissa = step / std::pow(10.0, std::floor(std::log10(step)));
    EXPECT_TRUE(std::fabs(mantissa - 1) < 1e-6 || std::fabs(mantissa - 2) < 1e-6 ||
                std::fabs(mantissa - 2.5) < 1e-6 || std::fabs(mantissa - 5) < 1e-6)
        << step;
    // Not much wider than the data: at most two steps of padding.
    EXPECT_LE(a.hi - a.lo, (c.hi - c.lo) + 2 * step + 1e-12);
  }
  const AxisScale one = linear_axis(3.0, 3.0);  // one value: a range around it
  EXPECT_LT(one.lo, 3.0);
  EXPECT_GT(one.hi, 3.0);
  const AxisScale zero = linear_axis(0.0, 0.0);
  EXPECT_LT(zero.lo, 0.0);
  EXPECT_GT(zero.hi, 0.0);
  const AxisScale bad = linear_axis(std::nan(""), std::numeric_limits<double>::infinity());
  EXPECT_LE(bad.lo, 0.0);
  EXPECT_GE(bad.hi, 1.0);
}

TEST(SvgPlot, LogAxisAtPowersOfTen) {
  const AxisScale a = log_axis(1024.0, 100000.0);
  EXPECT_TRUE(a.log);
  EXPECT_DOUBLE_EQ(a.lo, 1000.0);
  EXPECT_DOUBLE_EQ(a.hi, 100000.0);
  EXPECT_EQ(a.ticks.size(), 3u);
  const AxisScale wide = log_axis(1e-12, 1.0);
  EXPECT_LE(wide.ticks.size(), 13u);
  EXPECT_FALSE(log_axis(0.0, 10.0).log);  // not positive: linear
}

TEST(SvgPlot, CdfRisesFromZeroToOne) {
  HistogramPlot p;
  p.data.lo = 0.0;
  p.data.hi = 4.0;
  p.data.counts = {1, 2, 3, 4};
  p.markers = {{2.0, true, 1.5, 2.5, "q50"}};
  const std::string svg = svg_cdf(p);
  EXPECT_EQ(xml_problem(svg), "");
  std::smatch m;
  ASSERT_TRUE(std::regex_search(svg, m, std::regex("class=\"cdf\" d=\"([^\"]+)\"")));
  const std::string d = m[1];
  std::vector<double> ys;
  const std::regex point("[ML]([-0-9.]+) ([-0-9.]+)");
  for (std::sregex_iterator it(d.begin(), d.end(), point), end; it != end; ++it) ys.push_back(std::stod((*it)[2]));
  ASSERT_EQ(ys.size(), 5u);  // lo, then each bin's upper edge
  for (size_t k = 1; k < ys.size(); ++k) EXPECT_LT(ys[k], ys[k - 1]);  // rising (SVG y grows down)
  // From y of share 0 (the plot's bottom, 300 - 46) to y of share 1 (its top, 30).
  EXPECT_NEAR(ys.front(), 254.0, 0.01);
  EXPECT_NEAR(ys.back(), 30.0, 0.01);
  EXPECT_EQ(occurrences(svg, "class=\"marker-band\""), 1u);
}

TEST(SvgPlot, LinePlotLeavesOutNonFinitePoints) {
  LinePlot p;
  p.title = "P(success) with the samples";
  p.log_x = true;
  LineSeries s;
  s.name = "p";
  s.x = {1024, 2048, 4096, 8192, 0.0};
  s.y = {0.99, std::nan(""), 0.995, 0.996, 0.5};  // a NaN, and x = 0 on a log axis
  s.lo = {0.98, 0.0, 0.99, 0.993, 0.4};
  s.hi = {0.995, 1.0, 0.998, 0.998, 0.6};
  s.dots = true;
  p.series = {s};
  const std::string svg = svg_line_plot(p);
  EXPECT_EQ(xml_problem(svg), "");
  EXPECT_EQ(occurrences(svg, "class=\"point\""), 3u);
  EXPECT_EQ(occurrences(svg, "class=\"errorbar\""), 3u);
  EXPECT_EQ(svg.find("nan"), std::string::npos);
  // The path breaks at the NaN: two moves.
  std::smatch m;
  ASSERT_TRUE(std::regex_search(svg, m, std::regex("class=\"series\" d=\"([^\"]+)\"")));
  EXPECT_EQ(occurrences(m[1], "M"), 2u);
  s.band = true;
  p.series = {s};
  EXPECT_EQ(occurrences(svg_line_plot(p), "class=\"band\""), 1u);
}

TEST(SvgPlot, BarChartErrorBarsAndNegativeValues) {
  BarChart c;
  c.title = "Sobol indices";
  c.categories = {"airframe.mass_kg", "wind.speed_m_s", "payload.mass_kg"};
  c.series = {{"first order", {0.6, 0.3, -0.01}, {0.55, 0.25, -0.03}, {0.65, 0.35, 0.01}, ""},
              {"total", {0.65, 0.33, 0.0}, {}, {}, ""}};
  const std::string svg = svg_bar_chart(c);
  EXPECT_EQ(xml_problem(svg), "");
  EXPECT_EQ(occurrences(svg, "class=\"bar\""), 6u);
  EXPECT_EQ(occurrences(svg, "class=\"errorbar\""), 3u);
  // The axis reaches below 0 for the negative index.
  EXPECT_NE(svg.find(">-0.2<"), std::string::npos) << svg;  // ticks of 0.2 from -0.2
  c.log_x = true;  // values <= 0 are left out on a log axis
  EXPECT_EQ(occurrences(svg_bar_chart(c), "class=\"bar\""), 4u);
}

TEST(SvgPlot, ScatterGroupsAndLegend) {
  ScatterPlot p;
  p.x = {1, 2, 3, 4, std::nan("")};
  p.y = {1, 4, 9, 16, 25};
  p.group = {0, 0, 1, 0, 1};
  p.group_names = {"success", "failed"};
  const std::string svg = svg_scatter(p);
  EXPECT_EQ(xml_problem(svg), "");
  std::smatch m;
  ASSERT_TRUE(std::regex_search(svg, m, std::regex("data-group=\"0\"[^>]*>(.*?)</g>")));
  EXPECT_EQ(occurrences(m[1], "class=\"point\""), 3u);
  ASSERT_TRUE(std::regex_search(svg, m, std::regex("data-group=\"1\"[^>]*>(.*?)</g>")));
  EXPECT_EQ(occurrences(m[1], "class=\"point\""), 1u);
  EXPECT_EQ(occurrences(svg, "class=\"legend\""), 1u);
}

TEST(SvgPlot, TextIsEscaped) {
  EXPECT_EQ(xml_escape("a < b & c > \"d\" 'e'"), "a &lt; b &amp; c &gt; &quot;d&quot; &#39;e&#39;");
  EXPECT_EQ(xml_escape(std::string("x\x01y")), "x y");
  HistogramPlot p;
  p.title = "<script>alert(1)</script> & co";
  p.data.counts = {1};
  const std::string svg = svg_histogram(p);
  EXPECT_EQ(svg.find("<script>"), std::string::npos);
  EXPECT_EQ(xml_problem(svg), "");
  EXPECT_EQ(plot_number(-0.0), "0");
  EXPECT_EQ(plot_number(0.00123456), "0.001235");
}

TEST(HtmlReport, PageAndSummaryHoldTheDocument) {
  ReportDoc doc;
  doc.title = "h2vtol report: a | b <test>";
  doc.facts = {{"file", "results/x.h5"}, {"seed", "7"}};
  doc.notes = {"rows read in blocks"};
  ReportSection s;
  s.title = "Probability of success";
  s.headline("P(success) = 0.9 [0.8, 0.95]");
  s.text("Plain & simple.");
  ReportTable t;
  t.header = {"mode", "count"};
  t.rows = {{"hydrogen|wind", "3"}};
  s.table(t);
  HistogramPlot h;
  h.data.counts = {1, 2};
  s.figures({{svg_histogram(h), "a histogram"}});
  doc.sections.push_back(s);
  ReportSection hidden = s;
  hidden.title = "More";
  hidden.collapsed = true;
  doc.sections.push_back(hidden);
  const std::string html = html_page(doc);
  EXPECT_EQ(xml_problem(html), "");
  EXPECT_TRUE(html.starts_with("<!DOCTYPE html>"));
  EXPECT_NE(html.find("xmlns=\"http://www.w3.org/1999/xhtml\""), std::string::npos);
  EXPECT_EQ(html.find("<script"), std::string::npos);
  EXPECT_EQ(occurrences(html, "<svg "), 2u);
  EXPECT_EQ(occurrences(html, "<details>"), 1u);
  EXPECT_NE(html.find("a | b &lt;test&gt;"), std::string::npos);
  const std::string md = markdown_summary(doc);
  EXPECT_TRUE(md.starts_with("# h2vtol report: a | b <test>\n"));
  EXPECT_NE(md.find("**P(success) = 0.9 [0.8, 0.95]**"), std::string::npos);
  EXPECT_NE(md.find("| hydrogen\\|wind | 3 |"), std::string::npos);
  EXPECT_NE(md.find("- Figure: a histogram (in index.html)"), std::string::npos);
  EXPECT_EQ(md.find("<svg"), std::string::npos);
  EXPECT_NE(md.find("## More"), std::string::npos);
}

}  // namespace
}  // namespace h2vtol
