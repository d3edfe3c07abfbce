#include "export_command.hpp"

#include <chrono>
#include <cstdio>
#include <iostream>

#include "h2vtol/engine/io/export_file.hpp"
#include "h2vtol/engine/io/output_path.hpp"
#include "h2vtol/models/error.hpp"

namespace h2vtol::cli {

void add_export_command(CLI::App& app, ExportCommand& c) {
  c.app = app.add_subcommand(
      "export", "a results file's rows as CSV (index, inputs, outputs, status, failure_modes; "
                "17 significant digits), streamed in bounded memory");
  c.app->add_option("file", c.file, "results file of h2vtol run (HDF5)")->required();
  c.app->add_flag("--csv", c.csv, "CSV (the one format; Parquet is not built in)");
  c.app->add_option("--out", c.out, "write the CSV to this file (atomically) instead of stdout");
  c.app->add_option("--columns", c.columns, "only these columns, in this order (comma-separated)")
      ->delimiter(',');
  c.app->add_flag("--list-columns", c.list, "print the file's column names (one line) and stop");
  c.app->add_flag("--force", c.force, "overwrite an existing --out file");
}

int run_export_command(const ExportCommand& c) {
  if (c.list) {
    std::string line;
    for (const std::string& name : export_columns(c.file)) line += (line.empty() ? "" : ",") + name;
    std::cout << line << "\n";
    return 0;
  }
  if (!c.out.empty()) check_output_path(c.out, c.force);
  const auto start = std::chrono::steady_clock::now();
  const uint64_t rows = c.out.empty() ? export_csv(c.file, c.columns, std::cout)
                                      : export_csv_file(c.file, c.columns, c.out);
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::fprintf(stderr, "h2vtol export: %llu rows in %.3f s (%.3g rows/s)%s%s\n",
               static_cast<unsigned long long>(rows), s, s > 0 ? static_cast<double>(rows) / s : 0.0,
               c.out.empty() ? "" : "; wrote ", c.out.c_str());
  return 0;
}

}  // namespace h2vtol::cli
