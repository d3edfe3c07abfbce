#pragma once
// h2vtol analyze-run FILE.h5: which sampled inputs drive a results file's outputs and failures.
#include <CLI/CLI.hpp>

#include <string>
#include <vector>

namespace h2vtol::cli {

struct AnalyzeRunCommand {
  CLI::App* app = nullptr;  // the subcommand
  std::string file;
  std::string out;                   // default: FILE with .h5 replaced by .analysis.h5
  bool json = false;
  int bins = 0;                      // 0: floor(sqrt(n))
  std::vector<std::string> outputs;  // empty: every output column
  bool force = false;
};

// Registers the subcommand and its options on `app`.
void add_analyze_run_command(CLI::App& app, AnalyzeRunCommand& command);

// Runs it: 0 when the analysis was printed and written. Throws h2vtol::InputError (exit 2) for a
// file that is not a finished results file of h2vtol run, an unknown --output, or an existing
// output file without --force; OutputError (exit 6) when the analysis file cannot be written.
int run_analyze_run_command(const AnalyzeRunCommand& command);

}  // namespace h2vtol::cli
