#pragma once
// The page of `h2vtol report`: a document (a title, facts, sections of text, tables and figures)
// and its two renderings, pure string functions: a self-contained HTML page (inline CSS and SVG,
// no script, no network; well-formed XML, so an XHTML parser reads it) and a Markdown summary
// (the same text and tables; a figure is named by its caption, it lives in the page).
#include <string>
#include <utility>
#include <vector>

namespace h2vtol {

struct ReportTable {
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;
  // Columns right-aligned (numbers): by index; empty: every column but the first.
  std::vector<bool> numeric;
};

struct ReportFigure {
  std::string svg;      // one <svg> element (svg_plot.hpp)
  std::string caption;  // plain text
};

struct ReportBlock {
  enum class Type { text, headline, table, figures };
  Type type = Type::text;
  std::string text;                  // text, headline: plain text
  ReportTable table;                 // table
  std::vector<ReportFigure> figures; // figures: shown side by side where the page is wide enough
};

struct ReportSection {
  std::string title;
  bool collapsed = false;  // HTML: a <details> element, closed until clicked (no script)
  std::vector<ReportBlock> blocks;

  ReportSection& text(std::string t);
  ReportSection& headline(std::string t);
  ReportSection& table(ReportTable t);
  ReportSection& figures(std::vector<ReportFigure> f);
};

struct ReportDoc {
  std::string title;                                      // "h2vtol report: baseline"
  std::vector<std::pair<std::string, std::string>> facts; // the file, its kind, seed, ...
  std::vector<std::string> notes;                         // how the page was made (bounded reads)
  std::vector<ReportSection> sections;
};

// The HTML page: <!DOCTYPE html>, <html xmlns="http://www.w3.org/1999/xhtml">, UTF-8, every text
// escaped; figures as their inline <svg>.
std::string html_page(const ReportDoc& doc);
// The Markdown summary: "# title", the facts as a table, "## section" with its text, headline
// (bold) and tables (pipe tables, | escaped); a figure as "Figure: caption (in index.html)".
std::string markdown_summary(const ReportDoc& doc, const std::string& page_name = "index.html");

}  // namespace h2vtol
