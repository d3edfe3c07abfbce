#pragma once
// Monte Carlo runs: samples spread over TBB threads in blocks, each block's results written to
// HDF5 and its statistics merged in sample order (so the summary, like every per-sample
// value, is the same whatever the thread count). A run is the range [0, samples) of indices.
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "h2vtol/engine/evaluate.hpp"
#include "h2vtol/engine/statistics.hpp"
#include "h2vtol/engine/study.hpp"

namespace h2vtol {

struct RunOptions {
  uint64_t samples = 0;       // 0: study.samples
  bool has_seed = false;      // override study.seed
  uint64_t seed = 0;
  int threads = 0;            // 0: all cores
  uint64_t chunk = 4096;      // samples per block (nested: designs per block = chunk / inner)
  std::string out_path;       // "" writes no file
  bool compress = false;      // shuffle + deflate
  bool progress = false;      // live progress on stderr
};

inline constexpr std::array<double, 4> kSummaryQuantiles = {0.05, 0.50, 0.95, 0.99};

struct OutputStatistics {
  std::string name;
  std::string unit;
  Moments moments;        // over flown samples (status success or criteria_failed)
  QuantileSketch sketch;
};

struct RunResult {
  StudyKind kind = StudyKind::reliability;
  uint64_t samples = 0;
  uint64_t seed = 0;
  int threads = 1;
  uint64_t successes = 0;   // status == success (nested: pooled inner flights)
  uint64_t trials = 0;      // samples (nested: inner flights flown in all)
  Interval wilson{0, 1};
  Interval clopper_pearson{0, 1};
  std::array<uint64_t, kStatusCount> status_counts{};
  std::array<uint64_t, kFailureBitCount> failure_counts{};
  std::vector<OutputStatistics> outputs;
  double seconds = 0.0;
  bool has_nominal = false;
  SizingResult nominal{};   // reliability: the nominal design
  double p_success() const { return trials ? static_cast<double>(successes) / static_cast<double>(trials) : 0.0; }
};

// Runs the study. Throws InputError for a study that cannot run (kind sizing, a nominal design
// that does not converge, bad options); the results file, if any, exists only when the run
// finished.
RunResult run_study(const Study& study, const RunOptions& options);

// Whether the study's [expect] holds for the result (message says what failed).
bool check_expectations(const Study& study, const RunResult& result, std::string* message);

std::string run_summary_text(const Study& study, const RunResult& result);

}  // namespace h2vtol
