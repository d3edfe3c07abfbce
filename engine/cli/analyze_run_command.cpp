#include "analyze_run_command.hpp"

#include <filesystem>
#include <iostream>

#include "h2vtol/engine/io/output_path.hpp"
#include "h2vtol/engine/io/run_analysis_file.hpp"
#include "h2vtol/engine/report/run_analysis.hpp"
#include "h2vtol/models/error.hpp"

namespace h2vtol::cli {

void add_analyze_run_command(CLI::App& app, AnalyzeRunCommand& c) {
  c.app = app.add_subcommand(
      "analyze-run", "sensitivity of a results file's outputs to its inputs, and what drives its failures");
  c.app->add_option("file", c.file, "results file of h2vtol run (HDF5)")->required();
  c.app->add_option("--out", c.out, "analysis file (HDF5; default FILE with .h5 replaced by .analysis.h5)");
  c.app->add_flag("--json", c.json, "print one JSON object instead of the text report");
  c.app->add_option("--bins", c.bins, "bins per input of the first-order index (default sqrt(n))")
      ->check(CLI::Range(2, 1000000));
  c.app->add_option("--output", c.outputs, "analyse this output only (repeatable; default all)");
  c.app->add_flag("--force", c.force, "overwrite an existing analysis file");
}

int run_analyze_run_command(const AnalyzeRunCommand& c) {
  RunAnalysisOptions options;
  options.bins = c.bins;
  options.outputs = c.outputs;
  validate(options);
  const std::string out = c.out.empty() ? default_analysis_path(c.file) : c.out;
  std::error_code ec;
  if (std::filesystem::equivalent(out, c.file, ec)) {
    throw InputError(out + ": is the results file analysed (" + c.file + "); give another --out");
  }
  const RunColumns columns = read_run_columns(c.file);
  select_outputs(columns, options.outputs);  // an unknown --output, before the output's check
  check_output_path(out, c.force);
  const RunAnalysis analysis = analyze_run(columns, options);
  write_run_analysis_file(analysis, out);
  std::cout << (c.json ? run_analysis_json(analysis, out) : run_analysis_text(analysis, out));
  return 0;
}

}  // namespace h2vtol::cli
