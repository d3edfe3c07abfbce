#pragma once
// h2vtol export FILE.h5 --csv [--out F.csv] [--columns a,b]: a results file's rows as CSV,
// streamed (engine/io/export_file.hpp).
#include <CLI/CLI.hpp>

#include <string>
#include <vector>

namespace h2vtol::cli {

struct ExportCommand {
  CLI::App* app = nullptr;  // the subcommand
  std::string file;
  std::string out;  // "": stdout
  std::vector<std::string> columns;
  bool csv = false;
  bool force = false;
  bool list = false;  // --list-columns
};

void add_export_command(CLI::App& app, ExportCommand& command);

// 0 when written; InputError (exit 2) for a file that is not a finished results file of
// `h2vtol run` or an unknown column; OutputError (exit 6) when the CSV cannot be written.
int run_export_command(const ExportCommand& command);

}  // namespace h2vtol::cli
