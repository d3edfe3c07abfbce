#pragma once
// Monte Carlo runs: the study's sample kernel (engine/evaluation/kernels.hpp) over the index range
// [0, samples) in the sample loop (sample_loop.hpp): each block's rows go to a sink (the HDF5
// results file of engine/io) and its statistics are merged in sample order, so the summary,
// like every per-sample value, is the same whatever the thread count.
#include <array>
#include <atomic>
#include <cstdint>
#include <string>
#include <vector>

#include "h2vtol/engine/evaluation/kernels.hpp"
#include "h2vtol/engine/uq/statistics.hpp"
#include "h2vtol/engine/study/study.hpp"

namespace h2vtol {

struct RunOptions {
  uint64_t samples = 0;       // 0: study.samples
  bool has_seed = false;      // override study.seed
  uint64_t seed = 0;
  int threads = 0;            // 0: all cores
  uint64_t chunk = 4096;      // samples per block (nested: designs per block = chunk / inner)
  bool progress = false;      // live progress on stderr
  // Set (from a signal handler: SIGINT, SIGTERM) to stop the run: no block is started any more,
  // those in flight are finished and the sink is suspended (RunSink::suspend) instead of finished.
  const std::atomic<bool>* stop = nullptr;
};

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
  // Rows [0, completed) are done: `samples` unless the run was stopped (`interrupted`). A resumed
  // run re-reduced rows [0, resumed_from) from its file and evaluated the rest.
  uint64_t completed = 0;
  bool interrupted = false;
  uint64_t resumed_from = 0;
  bool has_nominal = false;
  SizingResult nominal{};   // reliability: the nominal design
  double p_success() const { return trials ? static_cast<double>(successes) / static_cast<double>(trials) : 0.0; }
};

// What a run's rows are: the sampled fields drawn (indices into study.sampled) and the outputs.
struct RunLayout {
  uint64_t samples = 0;
  uint64_t chunk = 0;  // RunOptions::chunk (a resumed run must use the same: its blocks follow)
  std::vector<int> input_fields;
  std::vector<OutputColumn> outputs;
};

// Where a run's rows go (engine/io's results file). begin() before the first block, block() for
// each block in index order (inputs[k * n + j], outputs[k * n + j]: column-major), finish() after
// the last with the run's statistics, or suspend() when the run was stopped after `completed`
// rows. A sink that throws stops the run.
// A sink continuing an interrupted run (h2vtol run --resume) already holds rows: begin() returns
// how many (0 for a new file), read_rows() gives them back for the run to re-reduce its
// statistics, and continue_at() says where the run's blocks start again (a block boundary at or
// before the rows held).
class RunSink {
 public:
  virtual ~RunSink() = default;
  virtual uint64_t begin(const Study& study, const RunLayout& layout, const RunResult& result) = 0;
  virtual void block(uint64_t first, uint64_t n, const double* inputs, const double* outputs,
                     const uint8_t* status, const uint32_t* failures) = 0;
  virtual void finish(const Study& study, const RunResult& result) = 0;
  virtual void suspend(const Study& study, const RunResult& result) = 0;
  virtual void read_rows(uint64_t first, uint64_t n, double* inputs, double* outputs,
                         uint8_t* status, uint32_t* failures) = 0;
  virtual void continue_at(uint64_t first) = 0;
};

// Runs the study. Throws InputError for a study that cannot run (kind sizing, a nominal design
// that does not converge, bad options), or for a resumed file whose rows this build does not
// reproduce (its last stored row is evaluated again and compared bit for bit).
RunResult run_study(const Study& study, const RunOptions& options, RunSink* sink = nullptr);

// Whether the study's [expect] holds for the result (message says what failed).
bool check_expectations(const Study& study, const RunResult& result, std::string* message);

}  // namespace h2vtol
