#include "report_command.hpp"

#include <filesystem>
#include <iostream>

#include "h2vtol/engine/io/file_kind.hpp"
#include "h2vtol/engine/io/h5_reader.hpp"
#include "h2vtol/engine/io/output_path.hpp"
#include "h2vtol/engine/report/file_report.hpp"
#include "h2vtol/engine/report/html_report.hpp"

namespace h2vtol::cli {
namespace {

constexpr const char* kPage = "index.html";
constexpr const char* kSummary = "summary.md";

}  // namespace

void add_report_command(CLI::App& app, ReportCommand& c) {
  c.app = app.add_subcommand(
      "report", "an HTML page (inline SVG plots, no script) and a Markdown summary of any file h2vtol writes");
  c.app->add_option("file", c.file, "a file of h2vtol run, optimize, simulate --out, analyze-run or inputs --out")
      ->required();
  c.app->add_option("--out", c.out,
                    "the report folder (index.html, summary.md); default next to FILE: FILE without .h5 + _report");
  c.app->add_flag("--force", c.force, "replace an existing report folder");
}

std::string default_report_folder(const std::string& file) {
  const std::filesystem::path p(file);
  std::string stem = p.filename().string();
  if (stem.size() > 3 && stem.ends_with(".h5")) stem.resize(stem.size() - 3);
  return (p.parent_path() / (stem + "_report")).string();
}

int run_report_command(const ReportCommand& c) {
  {
    const H5Reader file(c.file);  // the input's errors first: missing, not HDF5, truncated ...
    identify_h2vtol_file(file);   // ... not ours, unknown format_version, unfinished
  }
  const std::string out = c.out.empty() ? default_report_folder(c.file) : c.out;
  check_output_folder(out, {kPage, kSummary}, c.force);
  const ReportDoc doc = file_report(c.file);
  write_text_folder(out, {{kPage, html_page(doc)}, {kSummary, markdown_summary(doc, kPage)}});
  const std::filesystem::path dir(out);
  std::cout << "wrote " << (dir / kPage).string() << " and " << (dir / kSummary).string() << "\n";
  return 0;
}

}  // namespace h2vtol::cli
