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
#include "h2vtol/engine/exec/progress.hpp"
#include "h2vtol/engine/uq/statistics.hpp"
#include "h2vtol/engine/study/study.hpp"

namespace h2vtol {

class BlockDistribution;  // engine/exec/distribution.hpp

struct RunOptions {
  uint64_t samples = 0;       // 0: study.samples
  bool has_seed = false;      // override study.seed
  uint64_t seed = 0;
  int threads = 0;            // 0: all cores
  uint64_t chunk = 4096;      // samples per block (nested: designs per block = chunk / inner)
  ProgressStyle progress = ProgressStyle::none;  // progress on stderr (exec/progress.hpp)
  // run --range START:END: only the samples [range_first, range_end) of the study's N are
  // evaluated (a shard, which h2vtol merge joins); range_end 0: [0, N). Not with study.stop.
  uint64_t range_first = 0;
  uint64_t range_end = 0;
  // Set (from a signal handler: SIGINT, SIGTERM) to stop the run: no block is started any more,
  // those in flight are finished and the sink is suspended (RunSink::suspend) instead of finished.
  const std::atomic<bool>* stop = nullptr;
  // Several processes (engine/mpi under mpirun): the coordinator's run_study hands the blocks
  // out and does everything else as one process would; a worker's only computes the blocks it
  // is given (its RunResult has `worker` set and nothing else). Null or 1 process: this one.
  BlockDistribution* distribution = nullptr;
};

struct OutputStatistics {
  std::string name;
  std::string unit;
  Moments moments;        // over flown samples (status success or criteria_failed)
  QuantileSketch sketch;
  std::vector<Moments> replicate_moments;  // [replicate] (latin_hypercube, sobol)
};

// How the P(success) interval was made (RunResult::p_success_ci95_method).
enum class IntervalMethod {
  wilson,                     // Monte Carlo: iid samples, Wilson score
  student_t_over_designs,     // nested: Student t of the designs' p, widened to the pooled Wilson
  student_t_over_replicates,  // latin_hypercube, sobol: Student t of the replicates' estimates
};
const char* interval_method_name(IntervalMethod m);

// The run's statistics at one convergence checkpoint (every study.stop.every samples).
struct ConvergencePoint {
  uint64_t samples = 0;
  double p_success = 0.0;
  Interval p_success_ci95{0, 1};
  double watched = 0.0;          // study.stop's output statistic (0 when none)
  Interval watched_ci95{0, 0};
};

struct RunResult {
  StudyKind kind = StudyKind::reliability;
  uint64_t samples = 0;
  uint64_t seed = 0;
  int threads = 1;      // per process
  int processes = 1;    // RunOptions::distribution's
  bool worker = false;  // a worker process's run_study: it holds no statistics
  uint64_t successes = 0;   // status == success (nested: pooled inner flights)
  uint64_t trials = 0;      // samples (nested: inner flights flown in all)
  Interval wilson{0, 1};           // pooled binomial intervals (iid flights)
  Interval clopper_pearson{0, 1};
  // The interval of P(success) this run reports and [expect] gates (see IntervalMethod).
  Interval p_success_ci95{0, 1};
  IntervalMethod p_success_ci95_method = IntervalMethod::wilson;
  uint64_t replicates = 1;
  std::vector<uint64_t> replicate_successes, replicate_trials;  // [replicate]
  std::array<uint64_t, kStatusCount> status_counts{};
  std::array<uint64_t, kFailureBitCount> failure_counts{};
  // A transition study with [failure]: its flown samples per motor-failure cell
  // (engine/evaluation/motor_failure_cases.hpp; failure_cases() gives the cases); else empty.
  std::vector<uint64_t> failure_case_counts;
  std::vector<OutputStatistics> outputs;
  double seconds = 0.0;
  // Rows [0, completed) are done: `samples` unless the run was stopped (`interrupted`). A resumed
  // run re-reduced rows [0, resumed_from) from its file and evaluated the rest. A shard (run
  // --range) is the rows [first_row, end_row) of the N `samples`: completed is then the end of
  // its rows done (end_row when whole), and every statistic is of its rows only.
  uint64_t completed = 0;
  uint64_t first_row = 0;
  uint64_t end_row = 0;
  bool shard() const { return first_row != 0 || end_row != samples; }
  bool interrupted = false;
  uint64_t resumed_from = 0;
  // study.stop: the run stopped at `completed` < samples because its target was met
  // (stop_met), or ran all samples without meeting it (stop_needed: about how many it needs).
  bool adaptive = false;
  uint64_t max_samples = 0;  // the samples asked for (study.samples or --samples)
  bool stop_met = false;
  uint64_t stop_needed = 0;
  std::vector<ConvergencePoint> convergence;
  bool has_nominal = false;
  SizingResult nominal{};   // reliability: the nominal design
  double p_success() const { return trials ? static_cast<double>(successes) / static_cast<double>(trials) : 0.0; }
};

// What a run's rows are: the sampled fields drawn (indices into study.sampled) and the outputs.
struct RunLayout {
  uint64_t samples = 0;
  uint64_t chunk = 0;  // RunOptions::chunk (a resumed run must use the same: its blocks follow)
  uint64_t first_row = 0, end_row = 0;  // the rows of the run (a shard: RunOptions::range_*)
  std::vector<int> input_fields;
  std::vector<OutputColumn> outputs;
};

// Where a run's rows go (engine/io's results file). begin() before the first block, block() for
// each block in index order (inputs[k * n + j], outputs[k * n + j]: column-major), finish() after
// the last with the run's statistics, or suspend() when the run was stopped after `completed`
// rows. A sink that throws stops the run.
// A sink continuing an interrupted run (h2vtol run --resume) already holds rows: begin() returns
// the sample index after the last one held (first_row for a new file; all rows held: a merge
// re-reduces them), read_rows() gives them back for the run to re-reduce its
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
  // Rows [0, n) of freshly evaluated columns (inputs[k * n + j], outputs[k * n + j]) made what
  // read_rows would give back once stored (inputs not stored: 0; outputs stored as float32:
  // rounded), so that a resumed run compares its fresh last row with the stored one bit for bit.
  virtual void as_stored(uint64_t n, double* inputs, double* outputs) const {
    (void)n;
    (void)inputs;
    (void)outputs;
  }
};

// The 95 % interval of output k's mean (Student t; over replicates for latin_hypercube, sobol),
// of its q-quantile (order statistics), and of failure mode `bit`'s share of the flights (Wilson).
Interval output_mean_interval(const RunResult& r, int k);
Interval output_quantile_interval(const RunResult& r, int k, double q);
Interval failure_share_interval(const RunResult& r, int bit);
double failure_share(const RunResult& r, int bit);
// Output k's mean or `probability`-quantile and its 95 % interval (the two above).
void statistic_with_interval(const RunResult& r, int k, StopStatistic statistic, double probability,
                             double* value, Interval* ci);
// The index of the summarised output `name` in r.outputs, or -1.
int find_output(const RunResult& r, const std::string& name);

// Runs the study. Throws InputError for a study that cannot run (kind sizing, a nominal design
// that does not converge, bad options), or for a resumed file whose rows this build does not
// reproduce (its last stored row is evaluated again and compared bit for bit).
RunResult run_study(const Study& study, const RunOptions& options, RunSink* sink = nullptr);

// Whether the study's [expect] holds (P(success) by p_success_ci95, [[expect.output]] by the
// output statistic's interval) for the result (message says what failed).
bool check_expectations(const Study& study, const RunResult& result, std::string* message);

}  // namespace h2vtol
