#include "h2vtol/engine/report/html_report.hpp"

#include <algorithm>

#include "h2vtol/engine/report/svg_plot.hpp"

namespace h2vtol {
namespace {

// Inline CSS (no character XML would need escaped: no '<' or '&').
constexpr const char* kStyle = R"(
body { font-family: sans-serif; font-size: 14px; color: #222222; margin: 18px 28px; max-width: 1180px; }
h1 { font-size: 22px; margin: 0 0 8px 0; }
h2 { font-size: 17px; margin: 26px 0 8px 0; border-bottom: 1px solid #cccccc; padding-bottom: 3px; }
p { margin: 6px 0; line-height: 1.4; }
p.headline { font-size: 17px; font-weight: bold; color: #08306b; }
div.table { display: inline-block; vertical-align: top; max-width: 100%; overflow-x: auto; margin: 6px 18px 10px 0; }
table { border-collapse: collapse; font-size: 12.5px; }
th, td { border: 1px solid #d0d0d0; padding: 2px 7px; }
th { background: #f0f0f0; text-align: left; }
td.num { text-align: right; font-variant-numeric: tabular-nums; white-space: nowrap; }
table.facts td { border: none; padding: 1px 14px 1px 0; vertical-align: top; }
table.facts td.key { color: #555555; }
div.figures { display: flex; flex-wrap: wrap; gap: 10px 14px; }
figure { margin: 4px 0; }
figcaption { font-size: 12px; color: #444444; max-width: 520px; }
details summary { cursor: pointer; font-size: 15px; font-weight: bold; margin: 18px 0 6px 0; }
ul.notes { font-size: 12px; color: #555555; }
)";

std::string esc(const std::string& s) { return xml_escape(s); }

std::string html_table(const ReportTable& t) {
  auto numeric = [&](size_t k) { return t.numeric.empty() ? k > 0 : (k < t.numeric.size() && t.numeric[k]); };
  std::string s = "<div class=\"table\"><table>";
  if (!t.header.empty()) {
    s += "<thead><tr>";
    for (const std::string& h : t.header) s += "<th>" + esc(h) + "</th>";
    s += "</tr></thead>";
  }
  s += "<tbody>";
  for (const std::vector<std::string>& row : t.rows) {
    s += "<tr>";
    for (size_t k = 0; k < row.size(); ++k) {
      s += numeric(k) ? "<td class=\"num\">" : "<td>";
      // A line break in a cell ("value\n[lo, hi]") is a <br/>.
      const std::string cell = esc(row[k]);
      size_t at = 0;
      for (size_t nl = cell.find('\n'); nl != std::string::npos; nl = cell.find('\n', at)) {
        s += cell.substr(at, nl - at) + "<br/>";
        at = nl + 1;
      }
      s += cell.substr(at) + "</td>";
    }
    s += "</tr>";
  }
  return s + "</tbody></table></div>";
}

std::string html_block(const ReportBlock& b) {
  switch (b.type) {
    case ReportBlock::Type::text: return "<p>" + esc(b.text) + "</p>";
    case ReportBlock::Type::headline: return "<p class=\"headline\">" + esc(b.text) + "</p>";
    case ReportBlock::Type::table: return html_table(b.table);
    case ReportBlock::Type::figures: {
      std::string s = "<div class=\"figures\">";
      for (const ReportFigure& f : b.figures) {
        s += "<figure>" + f.svg;
        if (!f.caption.empty()) s += "<figcaption>" + esc(f.caption) + "</figcaption>";
        s += "</figure>";
      }
      return s + "</div>";
    }
  }
  return "";
}

// A Markdown table cell: | escaped, no line break.
std::string md_cell(const std::string& s) {
  std::string out;
  for (char c : s) {
    if (c == '|') {
      out += "\\|";
    } else if (c == '\n' || c == '\r') {
      out += ' ';
    } else {
      out += c;
    }
  }
  return out;
}

std::string md_table(const ReportTable& t) {
  auto numeric = [&](size_t k) { return t.numeric.empty() ? k > 0 : (k < t.numeric.size() && t.numeric[k]); };
  size_t cols = t.header.size();
  for (const auto& r : t.rows) cols = std::max(cols, r.size());
  if (cols == 0) return "";
  std::string s = "|";
  for (size_t k = 0; k < cols; ++k) s += " " + md_cell(k < t.header.size() ? t.header[k] : "") + " |";
  s += "\n|";
  for (size_t k = 0; k < cols; ++k) s += numeric(k) ? "---:|" : "---|";
  s += "\n";
  for (const auto& r : t.rows) {
    s += "|";
    for (size_t k = 0; k < cols; ++k) s += " " + md_cell(k < r.size() ? r[k] : "") + " |";
    s += "\n";
  }
  return s + "\n";
}

}  // namespace

ReportSection& ReportSection::text(std::string t) {
  ReportBlock b;
  b.type = ReportBlock::Type::text;
  b.text = std::move(t);
  blocks.push_back(std::move(b));
  return *this;
}

ReportSection& ReportSection::headline(std::string t) {
  ReportBlock b;
  b.type = ReportBlock::Type::headline;
  b.text = std::move(t);
  blocks.push_back(std::move(b));
  return *this;
}

ReportSection& ReportSection::table(ReportTable t) {
  ReportBlock b;
  b.type = ReportBlock::Type::table;
  b.table = std::move(t);
  blocks.push_back(std::move(b));
  return *this;
}

ReportSection& ReportSection::figures(std::vector<ReportFigure> f) {
  ReportBlock b;
  b.type = ReportBlock::Type::figures;
  b.figures = std::move(f);
  blocks.push_back(std::move(b));
  return *this;
}

std::string html_page(const ReportDoc& doc) {
  std::string s = "<!DOCTYPE html>\n<html xmlns=\"http://www.w3.org/1999/xhtml\" lang=\"en\">\n<head>\n"
                  "<meta charset=\"utf-8\"/>\n<meta name=\"generator\" content=\"h2vtol report\"/>\n<title>" +
                  esc(doc.title) + "</title>\n<style>" + kStyle + "</style>\n</head>\n<body>\n";
  s += "<h1>" + esc(doc.title) + "</h1>\n";
  if (!doc.facts.empty()) {
    // Two facts a row (the page's first screen holds more of the report).
    s += "<table class=\"facts\"><tbody>";
    for (size_t k = 0; k < doc.facts.size(); k += 2) {
      s += "<tr>";
      for (size_t j = k; j < std::min(k + 2, doc.facts.size()); ++j) {
        s += "<td class=\"key\">" + esc(doc.facts[j].first) + "</td><td>" + esc(doc.facts[j].second) + "</td>";
      }
      s += "</tr>";
    }
    s += "</tbody></table>\n";
  }
  for (const ReportSection& sec : doc.sections) {
    if (sec.collapsed) {
      s += "<details>\n<summary>" + esc(sec.title) + "</summary>\n";
    } else {
      s += "<section>\n<h2>" + esc(sec.title) + "</h2>\n";
    }
    for (const ReportBlock& b : sec.blocks) s += html_block(b) + "\n";
    s += sec.collapsed ? "</details>\n" : "</section>\n";
  }
  if (!doc.notes.empty()) {
    s += "<section>\n<h2>How this page was made</h2>\n<ul class=\"notes\">";
    for (const std::string& n : doc.notes) s += "<li>" + esc(n) + "</li>";
    s += "</ul>\n</section>\n";
  }
  return s + "</body>\n</html>\n";
}

std::string markdown_summary(const ReportDoc& doc, const std::string& page_name) {
  std::string s = "# " + doc.title + "\n\n";
  if (!doc.facts.empty()) {
    ReportTable facts;
    facts.header = {"", ""};
    facts.numeric = {false, false};
    for (const auto& [k, v] : doc.facts) facts.rows.push_back({k, v});
    s += md_table(facts);
  }
  for (const ReportSection& sec : doc.sections) {
    s += "## " + sec.title + "\n\n";
    for (const ReportBlock& b : sec.blocks) {
      switch (b.type) {
        case ReportBlock::Type::text: s += b.text + "\n\n"; break;
        case ReportBlock::Type::headline: s += "**" + b.text + "**\n\n"; break;
        case ReportBlock::Type::table: s += md_table(b.table); break;
        case ReportBlock::Type::figures:
          for (const ReportFigure& f : b.figures) {
            s += "- Figure: " + (f.caption.empty() ? std::string("(untitled)") : f.caption) + " (in " +
                 page_name + ")\n";
          }
          s += "\n";
          break;
      }
    }
  }
  if (!doc.notes.empty()) {
    s += "## How this page was made\n\n";
    for (const std::string& n : doc.notes) s += "- " + n + "\n";
    s += "\n";
  }
  return s;
}

}  // namespace h2vtol
