#pragma once
// h2vtol report FILE.h5: a self-contained HTML page and a Markdown summary of any file h2vtol
// writes (engine/report/file_report.hpp).
#include <CLI/CLI.hpp>

#include <string>

namespace h2vtol::cli {

struct ReportCommand {
  CLI::App* app = nullptr;  // the subcommand
  std::string file;
  std::string out;  // the folder; default: next to FILE, FILE's name without .h5 + "_report"
  bool force = false;
};

void add_report_command(CLI::App& app, ReportCommand& command);

// The report folder of `file` when --out is not given: results/baseline.h5 -> results/baseline_report.
std::string default_report_folder(const std::string& file);

// Writes OUT/index.html and OUT/summary.md atomically (OUT.partial renamed; an existing OUT only
// with --force, and only a report folder). 0 when written; InputError (exit 2) for a file that is
// missing, not HDF5, truncated, not h2vtol's, of an unknown format_version or unfinished, and for
// an OUT that exists without --force or is not a report folder; OutputError (exit 6) when it
// cannot be written.
int run_report_command(const ReportCommand& command);

}  // namespace h2vtol::cli
