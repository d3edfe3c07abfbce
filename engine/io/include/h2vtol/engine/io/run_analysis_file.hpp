#pragma once
// `h2vtol analyze-run`: the columns of a finished results file of `h2vtol run` read back (the
// inputs as stored, or drawn again from the stored study and seed for a file of
// `run --no-inputs`), the sensitivity analysis of its outputs to its inputs and the attribution
// of its failures (computed in report/run_analysis.hpp), and the HDF5 file that stores that
// analysis (layout in results/README.md, "Sensitivity analysis of a results file").
#include <cstdint>
#include <string>
#include <vector>

#include "h2vtol/engine/io/h5file.hpp"
#include "h2vtol/engine/io/results_file.hpp"
#include "h2vtol/engine/uq/sensitivity.hpp"
#include "h2vtol/engine/uq/statistics.hpp"

namespace h2vtol {

// The format_version of the results files analyze-run reads: the one this build writes.
inline constexpr const char* kAnalyzedResultsFormatVersion = kResultsFormatVersion;
// The format_version of the analysis file it writes.
inline constexpr const char* kRunAnalysisFormatVersion = "1.0";
// Its root attribute `format`.
inline constexpr const char* kRunAnalysisFormat = "h2vtol-run-analysis";

// A finished results file's rows. Inputs are in the order of their names (sorted), whichever way
// they were obtained, so a file and its --no-inputs twin give the same columns in the same order.
struct RunColumns {
  std::string path;
  StoredRun run;
  std::string study_name;
  bool inputs_stored = true;  // false: drawn again (`h2vtol inputs`' StoredInputs)
  std::vector<std::string> input_names, input_units;
  std::vector<double> inputs;  // inputs[k * samples + j]: input k of row j
  std::vector<std::string> output_names, output_units;  // the /outputs datasets, by name
  std::vector<std::vector<double>> outputs;             // as float64 (a --float32 file: widened)
  std::vector<uint8_t> status;
  std::vector<uint32_t> failure_modes;
  std::vector<std::string> failure_bit_names;  // /failure_modes' bit_names, index = bit
  uint64_t samples() const { return run.samples; }
};

// Reads a results file of `h2vtol run` whole. Throws InputError naming `path` when it is missing,
// not HDF5, truncated or damaged, not a results file of `h2vtol run` (an optimize or simulate
// file, an inputs file, another program's), unfinished (a ".partial" or complete = 0), of another
// format_version than kAnalyzedResultsFormatVersion, of another study kind than reliability,
// design_space, transition or nested, or without rows or sampled inputs.
RunColumns read_run_columns(const std::string& path);

// ---------------------------------------------------------------------------------------------
// The analysis (computed by analyze_run, report/run_analysis.hpp)
// ---------------------------------------------------------------------------------------------

// One output's sensitivity to the d inputs (RunAnalysis::input_names' order).
struct OutputSensitivity {
  std::string name, unit;
  bool all_samples = false;  // limit_state: over every sample; else over the flown ones
  uint64_t rows = 0;         // samples used
  BinnedFirstOrder first_order;
  RankCorrelations rank;
  RegressionCoefficients regression;
  // Inputs by decreasing first-order index (ties: by decreasing |Spearman|, then lower index).
  std::vector<int> ranking;
};

struct SkippedOutput {
  std::string name;
  std::string reason;  // "constant over the 19800 flown samples (value 0.1234)"
};

struct RunAnalysis {
  std::string source;  // the results file as named
  std::string source_format_version, h2vtol_version, study_name, study_kind;
  uint64_t seed = 0;
  uint64_t samples = 0;
  uint64_t flown = 0;  // status success or criteria_failed
  bool inputs_stored = true;
  std::vector<std::string> input_names, input_units;
  int bins_option = 0;  // --bins (0: floor(sqrt(n)))
  BootstrapOptions bootstrap;
  std::vector<OutputSensitivity> outputs;
  std::vector<SkippedOutput> skipped;
  // Failed = status != success, over every sample.
  FailureAttribution failure;
  Interval p_fail_ci95{0.0, 0.0};  // Wilson
  std::vector<std::string> failure_mode_names;
  std::vector<uint64_t> failure_mode_counts;  // samples with each /failure_modes bit set
  double p_fail() const {
    return samples ? static_cast<double>(failure.failures) / static_cast<double>(samples) : 0.0;
  }
};

// What a separating input's infinite standardised difference (and its interval's ends) is stored
// as, with its sign: the largest finite double; its `separating` flag is 1.
double stored_standardised_difference(double value);

// Writes the analysis file `out` (layout in results/README.md) through "<out>.partial" renamed
// when complete, under the output's lock (output_path.hpp). The caller checks `out` first
// (check_output_path). Throws OutputError when it cannot be written.
void write_run_analysis_file(const RunAnalysis& analysis, const std::string& out);

// The default analysis file of `results`: its ".h5" replaced by ".analysis.h5" (appended when it
// does not end in ".h5").
std::string default_analysis_path(const std::string& results);

}  // namespace h2vtol
