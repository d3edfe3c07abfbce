#pragma once
// Per-kind sample kernels: what one sample index of a study is. A kernel draws the sample's
// inputs from (seed, index) and evaluates it into its outputs, status, failure bits and limit
// state; it holds no mutable state, so any thread may evaluate any index. engine/exec runs
// kernels over index ranges (run) and over a fixed inner sample (optimize).
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "h2vtol/engine/evaluation/design.hpp"
#include "h2vtol/engine/evaluation/reliability_batch.hpp"
#include "h2vtol/engine/evaluation/sample.hpp"
#include "h2vtol/engine/evaluation/study_sampler.hpp"
#include "h2vtol/engine/study/study.hpp"

namespace h2vtol {

struct OutputColumn {
  std::string name;
  std::string unit;
};

// One sample's result as a kernel reports it.
struct SampleOutcome {
  SampleStatus status = SampleStatus::success;
  uint32_t failures = 0;
  double limit_state = 1.0;  // SampleResult::limit_state
};

// counts[bit] += flights for every failure bit set in `failures`.
inline void add_failure_bits(uint32_t failures, uint64_t flights, uint64_t* counts) {
  for (int bit = 0; bit < kFailureBitCount; ++bit) {
    if (failures & (1u << bit)) counts[bit] += flights;
  }
}

inline bool flown(SampleStatus s) {
  return s == SampleStatus::success || s == SampleStatus::criteria_failed;
}

class SampleKernel {
 public:
  virtual ~SampleKernel() = default;

  // The sampled fields drawn per sample (indices into study.sampled) and the outputs.
  virtual const std::vector<int>& input_fields() const = 0;
  virtual const std::vector<OutputColumn>& outputs() const = 0;
  // Outputs [0, flown_outputs()) are summarised over flown samples only (status success or
  // criteria_failed), the others (a nested design's p_success) over every sample.
  virtual int flown_outputs() const = 0;
  // Samples per block of a run for the requested chunk (a nested design is `inner_samples`
  // flights; a transition is tens of milliseconds).
  virtual uint64_t block_size(uint64_t chunk) const { return chunk; }
  // The nominal design the samples fly (reliability, transition), else null.
  virtual const NominalDesign* nominal() const { return nullptr; }

  // Sample `index`: inputs[k] for input_fields()[k] (a choice: its index), outputs[k] for
  // outputs()[k]: every one is written (0 where not computed). The draw, then evaluate_point.
  virtual SampleOutcome evaluate(uint64_t index, double* inputs, double* outputs) const = 0;
  // A sample given by its input values instead of drawn (values[k] for input_fields()[k]; a
  // value outside its field's range makes it input_out_of_range), whose per-sample random
  // streams (the transition's turbulence) are those of sample `index`: the sensitivity designs
  // and the rare-event estimators evaluate the kind's model at points of their own.
  virtual SampleOutcome evaluate_point(uint64_t index, const double* values,
                                       double* outputs) const = 0;
  // evaluate_point of the points values[k * stride + j], j < n (sample index first + j), into
  // columns as evaluate_block; a kernel with a batch form overrides it.
  virtual void evaluate_values(uint64_t first, uint64_t n, const double* values, size_t stride,
                               double* outputs, uint8_t* status, uint32_t* failures) const;
  // Samples [first, first + n) into columns: inputs[k * stride + j], outputs[k * stride + j],
  // status[j], failures[j] for sample first + j, each bit-identical to evaluate(first + j). The
  // default calls evaluate per sample; a kernel with a batch form (reliability) overrides it.
  virtual void evaluate_block(uint64_t first, uint64_t n, double* inputs, double* outputs,
                              size_t stride, uint8_t* status, uint32_t* failures) const;

  // The flights a stored row stands for, from its status, failure bits and outputs
  // (outputs[k * stride] for outputs()[k]): what the statistics of a run count, so that the
  // statistics of stored rows (a resumed run) are those of evaluated ones. One flight each, a
  // success when the status is, failing in the modes of its bits; a nested design: its inner
  // flights (a design that did not size fails all of them in its own modes). Adds the modes to
  // failure_counts[kFailureBitCount].
  struct RowCounts {
    uint64_t trials;
    uint64_t successes;
  };
  virtual RowCounts count_flights(SampleStatus status, uint32_t failures, const double* outputs,
                                  size_t stride, uint64_t* failure_counts) const {
    (void)outputs;
    (void)stride;
    add_failure_bits(failures, 1, failure_counts);
    return {1, status == SampleStatus::success ? uint64_t{1} : uint64_t{0}};
  }
  // Whether count_flights is the default (one flight per row, from its status and bits): the
  // run then counts a block's rows without calling it.
  virtual bool one_flight_per_row() const { return true; }
  // Counts a kernel keeps per row beside the flights (a transition study with motor failures:
  // its flown rows per cell of motor_failure_cases.hpp); 0 cells: none. count_failure_cases adds
  // the row's (outputs[k * stride]: its column k) to counts[failure_case_cells()].
  virtual int failure_case_cells() const { return 0; }
  virtual void count_failure_cases(SampleStatus status, const double* outputs, size_t stride,
                                   uint64_t* counts) const {
    (void)status;
    (void)outputs;
    (void)stride;
    (void)counts;
  }
  // Outputs [0, summarised_outputs()) get summary statistics; the rest (a nested design's inner
  // failure counts) are stored columns only.
  virtual int summarised_outputs() const { return static_cast<int>(outputs().size()); }
  // Rows per reduction leaf: a run's statistics are reduced leaf by leaf in index order (each
  // leaf's moments from its rows, then merged into the total), and its blocks are whole leaves,
  // so the summary is bit-identical at any --chunk. 1 where a block may be a single sample.
  virtual uint64_t reduction_leaf() const { return 1024; }
  // Independent randomisations of the sampler (latin_hypercube, sobol): sample i belongs to
  // replicate i mod replicates(); their spread gives the intervals. 1 for Monte Carlo.
  virtual uint64_t replicates() const { return 1; }

 protected:
  // evaluate() for each sample of the block into the columns (and each limit state into
  // limit_state[j] when not null): the per-sample form of evaluate_block.
  void evaluate_each(uint64_t first, uint64_t n, double* inputs, double* outputs, size_t stride,
                     uint8_t* status, uint32_t* failures, double* limit_state) const;
};

// A nested study's design i flies its inner sample from the seed stream_key(seed, kStreamInner,
// i) (numerics/random.hpp): the flights a reliability study of that design run from that seed
// draws.
inline constexpr uint64_t kStreamInner = 4;

// The kernel of a study's kind for a run of `samples` samples from `seed`. Throws InputError for
// a study that cannot run (kind sizing, a simulated transition in a design-space or nested study,
// a nominal design that does not size).
std::unique_ptr<SampleKernel> make_kernel(const Study& study, uint64_t samples, uint64_t seed);

// A reliability kernel flying `design` with the sampled values that `sampler` draws from every
// sampled field of `study` (optimize: the same common random numbers for every candidate). With
// `points` non-empty ([sample][field], drawn by the same sampler) the values are read instead of
// drawn.
class ReliabilityKernel final : public SampleKernel {
 public:
  ReliabilityKernel(const Study& study, NominalDesign design,
                    std::shared_ptr<const StudySampler> sampler,
                    const std::vector<double>* points = nullptr);
  const std::vector<int>& input_fields() const override { return sampler_->fields(); }
  const std::vector<OutputColumn>& outputs() const override { return outputs_; }
  int flown_outputs() const override { return kOutputCount; }
  // The mission outputs and the limit state; the margins are stored columns only (+inf where a
  // criterion does not apply).
  int summarised_outputs() const override { return kOutputCount + 1; }
  const NominalDesign* nominal() const override { return &design_; }
  uint64_t replicates() const override { return sampler_->replicates(); }
  SampleOutcome evaluate(uint64_t index, double* inputs, double* outputs) const override;
  SampleOutcome evaluate_point(uint64_t index, const double* values,
                               double* outputs) const override;
  void evaluate_values(uint64_t first, uint64_t n, const double* values, size_t stride,
                       double* outputs, uint8_t* status, uint32_t* failures) const override;
  void evaluate_block(uint64_t first, uint64_t n, double* inputs, double* outputs, size_t stride,
                      uint8_t* status, uint32_t* failures) const override;
  // The same with each sample's limit state in limit_state[j] (optimize's chance constraint).
  void evaluate_block(uint64_t first, uint64_t n, double* inputs, double* outputs, size_t stride,
                      uint8_t* status, uint32_t* failures, double* limit_state) const;
  // Whether blocks take the batch form (reliability_batch.hpp), and if not, why not.
  bool batched() const { return batch_ != nullptr; }
  const std::string& unbatched_reason() const { return unbatched_reason_; }

 private:
  std::vector<OutputColumn> outputs_;
  NominalDesign design_;
  std::shared_ptr<const StudySampler> sampler_;
  const std::vector<double>* points_;
  bool atmosphere_sampled_ = false;
  Air air_{};
  std::unique_ptr<ReliabilityBatch> batch_;
  std::string unbatched_reason_;
};

// Every sampled field of `study` (in file order) for the reliability kind.
std::vector<int> all_sampled_fields(const Study& study);
// Whether any sampled field is an atmosphere field (the air then varies per sample).
bool atmosphere_sampled(const Study& study);

}  // namespace h2vtol
