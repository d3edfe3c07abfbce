#pragma once
// The HDF5 results file of `h2vtol run` (layout in results/README.md): a sink of the run's rows,
// written to "<path>.partial" and renamed onto <path> only when the run finished. A run stopped
// by SIGINT or SIGTERM (or killed) leaves the temporary, a valid HDF5 file marked incomplete
// (root attribute complete = 0, /progress/completed_rows), which `h2vtol run --resume` continues.
#include <memory>
#include <string>

#include "h2vtol/engine/exec/run.hpp"
#include "h2vtol/engine/io/h5file.hpp"

namespace h2vtol {

// The results file's format_version (results/README.md): 1.1 added the root attributes chunk
// and complete and /progress; 1.3 the row layouts of run --no-inputs and --float32 and constant
// columns stored as a fill value; 1.4 /outputs/limit_state and /outputs/margin_<criterion>; 1.5
// shards (run --range: root attributes first_row, end_row), run --outputs (output_columns) and
// --failures-only (failures_only, /index).
inline constexpr const char* kResultsFormatVersion = "1.5";

// Which rows and output columns a results file stores (run --outputs, --failures-only); the
// summary is always of every output over every sample (computed before the rows are stored).
struct StoredRows {
  std::vector<std::string> outputs;  // the /outputs columns kept (empty: all)
  bool failures_only = false;        // only the samples whose status is not success, and /index
};

// Seconds between two checkpoints of a results file at most (run --checkpoint).
constexpr double kDefaultCheckpointSeconds = 10.0;

class ResultsFile final : public RunSink {
 public:
  // A new results file; `compress`: shuffle + deflate; a checkpoint at least every
  // `checkpoint_s` seconds (H5ResultWriter::set_checkpoint_interval).
  ResultsFile(std::string path, bool compress, double checkpoint_s = kDefaultCheckpointSeconds);
  // The same with the rows stored as `layout` says (run --no-inputs, --float32, --compress).
  ResultsFile(std::string path, const H5RowLayout& layout,
              double checkpoint_s = kDefaultCheckpointSeconds);
  // The interrupted run of `path` (its temporary "<path>.partial"), to continue: takes the
  // output's lock; partial() says what the run was. Throws InputError when there is none.
  static std::unique_ptr<ResultsFile> resume(const std::string& path,
                                             double checkpoint_s = kDefaultCheckpointSeconds);
  ~ResultsFile() override;

  const PartialRun& partial() const { return writer_->partial(); }
  // run --outputs, --failures-only: before the run (begin() checks the output names).
  void set_stored_rows(const StoredRows& rows) { stored_rows_ = rows; }

  uint64_t begin(const Study& study, const RunLayout& layout, const RunResult& result) override;
  void block(uint64_t first, uint64_t n, const double* inputs, const double* outputs,
             const uint8_t* status, const uint32_t* failures) override;
  void finish(const Study& study, const RunResult& result) override;
  void suspend(const Study& study, const RunResult& result) override;
  void read_rows(uint64_t first, uint64_t n, double* inputs, double* outputs, uint8_t* status,
                 uint32_t* failures) override;
  void continue_at(uint64_t first) override;
  void as_stored(uint64_t n, double* inputs, double* outputs) const override;

 private:
  ResultsFile(std::string path, std::unique_ptr<H5ResultWriter> resumed, double checkpoint_s);
  void write_summary(const Study& study, const RunResult& result);
  void write_failure_summary(const RunResult& result);  // /summary/motor_failure
  std::string path_;
  H5RowLayout layout_;
  double checkpoint_s_;
  size_t input_columns_ = 0, output_columns_ = 0;  // of a row (begin)
  uint64_t first_row_ = 0;                          // a shard's first sample (run --range)
  StoredRows stored_rows_;
  std::vector<size_t> kept_outputs_;   // --outputs: the indices of the kept output columns
  std::vector<uint64_t> index_;        // --failures-only: the samples of the rows stored
  uint64_t rows_written_ = 0;          // --failures-only: rows stored so far
  // Scratch of a block's kept columns / failed rows (block()).
  std::vector<double> scratch_in_, scratch_out_;
  std::vector<uint8_t> scratch_status_;
  std::vector<uint32_t> scratch_failures_;
  std::vector<std::string> status_names_, bit_names_;
  std::unique_ptr<H5ResultWriter> writer_;
};

// The /inputs columns of the sampled fields `fields` (indices into study.sampled): name (the
// dotted path), units, distribution, choices.
std::vector<H5Column> input_columns(const Study& study, const std::vector<int>& fields);

// run_study writing its results file: `path` ("" writes none).
RunResult run_study_to_file(const Study& study, const RunOptions& options,
                            const std::string& path, bool compress = false,
                            double checkpoint_s = kDefaultCheckpointSeconds);
RunResult run_study_to_file(const Study& study, const RunOptions& options,
                            const std::string& path, const H5RowLayout& layout,
                            double checkpoint_s = kDefaultCheckpointSeconds);
RunResult run_study_to_file(const Study& study, const RunOptions& options,
                            const std::string& path, const H5RowLayout& layout,
                            const StoredRows& rows, double checkpoint_s);

// Before a new run onto `path`: its temporary holds an interrupted run (resumable) -> InputError
// naming it and `h2vtol run --resume`, unless `force` (it is then started again). A temporary
// that is not one (left by a run killed before its first checkpoint) is no obstacle.
void check_no_interrupted_run(const std::string& path, bool force);

}  // namespace h2vtol
