#pragma once
// h2vtol analyze-run: which sampled inputs drive a results file's outputs and its failures.
// analyze_run() computes (the given-data estimators of uq/sensitivity.hpp over the file's
// columns); run_analysis_text() and run_analysis_json() format its result; the HDF5 file is
// written by io/run_analysis_file.hpp. Keys and layout in results/README.md.
#include <cstddef>
#include <string>
#include <vector>

#include "h2vtol/engine/io/run_analysis_file.hpp"

namespace h2vtol {

struct RunAnalysisOptions {
  int bins = 0;                      // bins per input of the first-order index; 0: floor(sqrt(n))
  std::vector<std::string> outputs;  // outputs to analyse (empty: every /outputs column)
  int resamples = 500;               // bootstrap resamples of the first-order intervals
  double confidence = 0.95;
};
// Throws InputError naming the flag: bins not 0 and below 2, resamples out of [1, 1e6].
void validate(const RunAnalysisOptions& options);

// The indices into columns.output_names of the outputs to analyse: `outputs` (empty: all),
// limit_state first. Throws InputError naming the file and the output for a name it does not have.
std::vector<size_t> select_outputs(const RunColumns& columns, const std::vector<std::string>& outputs);

// For each output (limit_state first, over every sample; the others over the flown samples,
// status success or criteria_failed): the binned first-order index, Spearman's rank correlation
// (each with its interval) and the standardised regression coefficients with R^2 of every input;
// an output constant over its rows (or with fewer than 4) is skipped with the reason. Then the
// attribution of the failures (status != success) to the inputs over every sample, P(fail) with
// its Wilson interval and the count of each failure mode. The bootstrap is keyed by the run's
// seed: the same file (or its --no-inputs twin) gives the same analysis bit for bit.
// Throws InputError naming the file and the output for an --output the file does not have.
RunAnalysis analyze_run(const RunColumns& columns, const RunAnalysisOptions& options);

// The report: per output a table of the inputs ranked by first-order index, then the failure
// attribution ranked by |standardised difference| with a sentence for the leading inputs.
std::string run_analysis_text(const RunAnalysis& analysis, const std::string& analysis_file);
// One JSON object on one line (keys in results/README.md).
std::string run_analysis_json(const RunAnalysis& analysis, const std::string& analysis_file);

}  // namespace h2vtol
