#include "h2vtol/engine/evaluation/kernels.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <utility>

#include "h2vtol/engine/evaluation/design_space_batch.hpp"
#include "h2vtol/engine/evaluation/motor_failure_cases.hpp"
#include "h2vtol/engine/uq/statistics.hpp"
#include "h2vtol/models/error.hpp"
#include "h2vtol/models/storage.hpp"
#include "h2vtol/numerics/random.hpp"

namespace h2vtol {
namespace {

constexpr uint64_t kStreamTurbulence = 5;  // transition: the Dryden seed of sample i
// transition with failure.model: the uniforms of sample i's motor failure (its own stream, so
// every other stream is as without failures).
constexpr uint64_t kStreamMotorFailure = 0x6d6f746f72ull;  // "motor"

std::vector<OutputColumn> mission_outputs() {
  std::vector<OutputColumn> o;
  for (int k = 0; k < kOutputCount; ++k) {
    o.push_back({std::string(output_name(k)), std::string(output_unit(k))});
  }
  return o;
}

// The columns every kind stores after its outputs: the limit state (criteria.hpp: the smallest
// margin, < 0 exactly when the sample fails) and one margin per criterion of the kind
// (margin_<criterion>: Criterion for the mission kinds, TransitionCriterion for transition).
constexpr int kCriteriaColumnsMission = 1 + kCriterionCount;
constexpr int kCriteriaColumnsTransition = 1 + kTransitionCriterionCount;

std::vector<OutputColumn> criteria_columns(bool transition) {
  std::vector<OutputColumn> o{{"limit_state", "-"}};
  const int n = transition ? kTransitionCriterionCount : kCriterionCount;
  for (int k = 0; k < n; ++k) {
    o.push_back({"margin_" + std::string(transition ? transition_criterion_name(k)
                                                     : criterion_name(k)),
                 "-"});
  }
  return o;
}

std::vector<OutputColumn> mission_columns() {
  std::vector<OutputColumn> o = mission_outputs();
  for (OutputColumn& c : criteria_columns(false)) o.push_back(std::move(c));
  return o;
}

void copy_outputs(const SampleResult& r, int n, double* outputs) {
  for (int k = 0; k < n; ++k) outputs[k] = r.outputs[k];
}

// The limit state and the first `margins` margins of r into out[0], out[1 .. margins].
void copy_criteria(const SampleResult& r, int margins, double* out) {
  out[0] = r.limit_state;
  for (int k = 0; k < margins; ++k) out[1 + k] = r.margins[static_cast<size_t>(k)];
}

// The same into the columns of row j (column k at out[k * stride + j]).
void copy_criteria(const SampleResult& r, int margins, double* out, size_t stride, uint64_t j) {
  out[j] = r.limit_state;
  for (int k = 0; k < margins; ++k) {
    out[static_cast<size_t>(1 + k) * stride + j] = r.margins[static_cast<size_t>(k)];
  }
}

SampleOutcome outcome_of(const SampleResult& r) {
  SampleOutcome o;
  o.status = r.status;
  o.failures = r.failures;
  o.limit_state = r.limit_state;
  return o;
}

// The nominal design of a reliability or transition study, sized once with the nominal values.
NominalDesign nominal_of(const Study& study) {
  NominalDesign d = size_nominal(study);
  if (d.sizing.status != SizingStatus::converged) {
    throw InputError(study.source_path + ": the nominal design does not size (status " +
                     std::string(sizing_status_name(d.sizing.status)) +
                     "); `h2vtol size` shows why");
  }
  return d;
}

// True when a sampled field changes the gas density of the storage (gas_kg_per_L: the preset's
// or the given pressure, the temperature).
bool gas_density_sampled(const Study& study) {
  for (const SampledField& sf : study.sampled) {
    if (sf.path == "storage.preset" || sf.path == "storage.pressure_bar" ||
        sf.path == "storage.temperature_K") {
      return true;
    }
  }
  return false;
}

// design_space: every sampled field is a design value; each sample is sized.
class DesignSpaceKernel final : public SampleKernel {
 public:
  DesignSpaceKernel(const Study& study, uint64_t samples, uint64_t seed)
      : study_(study),
        sampler_(study, all_sampled_fields(study), samples, seed),
        outputs_(mission_columns()),
        atmosphere_sampled_(atmosphere_sampled(study)),
        air_(study_air(study)),
        gas_density_sampled_(gas_density_sampled(study)),
        gas_kg_per_L_(gas_kg_per_L(study.aircraft.storage)) {
    if (atmosphere_sampled_) {
      unbatched_reason_ = "a sampled atmosphere";
    } else if (gas_density_sampled_) {
      unbatched_reason_ = "a sampled storage preset, pressure or temperature (the gas density)";
    } else {
      batch_ = DesignSpaceBatch::make(study, sampler_.fields(), gas_kg_per_L_, &unbatched_reason_);
    }
  }
  const std::vector<int>& input_fields() const override { return sampler_.fields(); }
  const std::vector<OutputColumn>& outputs() const override { return outputs_; }
  int flown_outputs() const override { return kOutputCount; }
  int summarised_outputs() const override { return kOutputCount + 1; }
  uint64_t replicates() const override { return sampler_.replicates(); }
  SampleOutcome evaluate(uint64_t index, double* inputs, double* outputs) const override {
    sampler_.draw(index, inputs);
    return evaluate_point(index, inputs, outputs);
  }
  SampleOutcome evaluate_point(uint64_t, const double* values, double* outputs) const override {
    ModelParams p = study_;
    const SampleResult r = sampler_.apply(values, p) ? size(p) : out_of_range_sample();
    copy_outputs(r, kOutputCount, outputs);
    copy_criteria(r, kCriterionCount, outputs + kOutputCount);
    return outcome_of(r);
  }
  // The block's values drawn at once (draw_block: the same bits as draw), then evaluate_values.
  void evaluate_block(uint64_t first, uint64_t n, double* inputs, double* outputs, size_t stride,
                      uint8_t* status, uint32_t* failures) const override {
    sampler_.draw_block(first, n, inputs, stride);
    evaluate_values(first, n, inputs, stride, outputs, status, failures);
  }
  // The designs sized in columns (DesignSpaceBatch) where the study allows, those it does not
  // close, or all, one by one.
  void evaluate_values(uint64_t, uint64_t n, const double* inputs, size_t stride, double* outputs,
                       uint8_t* status, uint32_t* failures) const override {
    const int d = sampler_.dimensions();
    ScratchValues scratch(d);
    double* v = scratch.data();
    // Row j sized one by one (size_design).
    auto size_row = [&](uint64_t j) {
      for (int k = 0; k < d; ++k) v[k] = inputs[static_cast<size_t>(k) * stride + j];
      ModelParams p = study_;
      const SampleResult r = sampler_.apply(v, p) ? size(p) : out_of_range_sample();
      for (int k = 0; k < kOutputCount; ++k) outputs[static_cast<size_t>(k) * stride + j] = r.outputs[k];
      copy_criteria(r, kCriterionCount, outputs + static_cast<size_t>(kOutputCount) * stride, stride, j);
      status[j] = static_cast<uint8_t>(r.status);
      failures[j] = r.failures;
    };
    if (batch_) {
      thread_local std::vector<uint32_t> scalar;
      scalar.clear();
      double* criteria = outputs + static_cast<size_t>(kOutputCount) * stride;
      batch_->evaluate(inputs, stride, static_cast<size_t>(n), outputs, status, failures, criteria,
                       criteria + stride, &scalar);
      for (const uint32_t j : scalar) size_row(j);
      return;
    }
    for (uint64_t j = 0; j < n; ++j) size_row(j);
  }

 private:
  // size_design of a sample's parameters: the study's air and gas density where they are not
  // sampled (computed once; the same bits as computing them per sample).
  SampleResult size(const ModelParams& p) const {
    const Air air = atmosphere_sampled_ ? study_air(p) : air_;
    return gas_density_sampled_ ? size_design(p, air) : size_design(p, air, gas_kg_per_L_);
  }

  const Study& study_;
  StudySampler sampler_;
  std::vector<OutputColumn> outputs_;
  bool atmosphere_sampled_;
  Air air_;
  bool gas_density_sampled_;
  double gas_kg_per_L_;
  std::unique_ptr<DesignSpaceBatch> batch_;  // null: every sample by size_design
  std::string unbatched_reason_;
};

// transition: the nominal design flies its 6-DOF transition with the sampled values.
class TransitionKernel final : public SampleKernel {
 public:
  TransitionKernel(const Study& study, uint64_t samples, uint64_t seed)
      : seed_(seed), design_(nominal_of(study)), sampler_(study, all_sampled_fields(study), samples, seed),
        failures_(study.flight.failure.model != FailureModel::none),
        landing_(study.flight.phase != TransitionPhase::forward),
        flown_(landing_ ? kTransitionAllOutputCount : kTransitionOutputCount),
        failure_column_(flown_ + kCriteriaColumnsTransition + (landing_ ? kLandingCriterionCount : 0)) {
    // The back-transition's outputs and margins (transition.phase "back", "both") after the
    // forward ones: a forward study's columns are as before.
    for (int k = 0; k < flown_; ++k) {
      outputs_.push_back({std::string(transition_output_name(k)),
                          std::string(transition_output_unit(k))});
    }
    for (OutputColumn& c : criteria_columns(true)) outputs_.push_back(std::move(c));
    if (landing_) {
      for (int k = 0; k < kLandingCriterionCount; ++k) {
        outputs_.push_back({"margin_" + std::string(landing_criterion_name(k)), "-"});
      }
    }
    // Motor failures (motor_failure_cases.hpp): four stored columns after the margins.
    if (failures_) {
      for (const OutputColumn& c : {OutputColumn{"failed_rotor", "-"}, OutputColumn{"failure_time_s", "s"},
                                    OutputColumn{"failure_phase", "-"}, OutputColumn{"failure_outcome", "-"}}) {
        outputs_.push_back(c);
      }
    }
  }
  int failure_case_cells() const override { return failures_ ? kFailureCaseCells : 0; }
  void count_failure_cases(SampleStatus status, const double* outputs, size_t stride,
                           uint64_t* counts) const override {
    if (!failures_ || !flown(status)) return;
    const size_t c0 = static_cast<size_t>(failure_column_);
    ++counts[failure_case_cell(outputs[c0 * stride], outputs[(c0 + 2) * stride],
                               outputs[(c0 + 3) * stride])];
  }
  const std::vector<int>& input_fields() const override { return sampler_.fields(); }
  const std::vector<OutputColumn>& outputs() const override { return outputs_; }
  int flown_outputs() const override { return flown_; }
  int summarised_outputs() const override { return flown_ + 1; }
  const NominalDesign* nominal() const override { return &design_; }
  uint64_t reduction_leaf() const override { return 1; }
  uint64_t replicates() const override { return sampler_.replicates(); }
  uint64_t block_size(uint64_t chunk) const override {
    // A transition is ~10^4 RK4 steps (tens of milliseconds, 3x longer when it never reaches
    // cruise): one sample per block at the default chunk (chunk / 4096) keeps the threads
    // balanced; 8 per block measured 67 % parallel efficiency on 2 cores, 1 per block 98 %.
    return std::max<uint64_t>(1, chunk / 4096);
  }
  SampleOutcome evaluate(uint64_t index, double* inputs, double* outputs) const override {
    sampler_.draw(index, inputs);
    return evaluate_point(index, inputs, outputs);
  }
  SampleOutcome evaluate_point(uint64_t index, const double* values, double* outputs) const override {
    ModelParams p = design_.params;
    FailureSample failure{{0.0, 0.0, 0.0}, {0.0, 0.0, 0.0, 0.0}};
    if (failures_) {
      Xoshiro256StarStar rng(stream_key(seed_, kStreamMotorFailure, index));
      for (double& u : failure.uniforms) u = rng.uniform01();
    }
    const SampleResult r =
        sampler_.apply(values, p)
            ? fly_transition(p, design_, stream_key(seed_, kStreamTurbulence, index),
                             failures_ ? &failure : nullptr)
            : out_of_range_sample();
    copy_outputs(r, flown_, outputs);
    copy_criteria(r, kTransitionCriterionCount, outputs + flown_);
    if (landing_) {
      double* out = outputs + flown_ + 1 + kTransitionCriterionCount;
      for (int k = 0; k < kLandingCriterionCount; ++k) out[k] = r.landing_margins[static_cast<size_t>(k)];
    }
    if (failures_) {
      for (int k = 0; k < 4; ++k) outputs[failure_column_ + k] = failure.outputs[k];
    }
    return outcome_of(r);
  }

 private:
  uint64_t seed_;
  NominalDesign design_;
  StudySampler sampler_;
  bool failures_;
  bool landing_;
  int flown_;
  int failure_column_;  // the first of the four motor-failure columns
  std::vector<OutputColumn> outputs_;
};

// nested: the design-stage fields drawn and sized, then flown by the design's own inner
// reliability sample of the flight-stage fields; its p_success and Wilson interval are outputs.
class NestedKernel final : public SampleKernel {
 public:
  // p_success, p_success_ci95_lo, p_success_ci95_hi, the design's limit state (its sizing's
  // criteria), then per failure mode the count of inner flights that failed with it
  // (inner_failures_<mode>), then the design's margins (margin_<criterion>).
  static constexpr int kSummarised = kOutputCount + 4;
  static constexpr int kMargins = kSummarised + kMissionFailureBitCount;

  NestedKernel(const Study& study, uint64_t samples, uint64_t seed)
      : study_(study), seed_(seed), outputs_(mission_outputs()),
        atmosphere_sampled_(atmosphere_sampled(study)), air_(study_air(study)) {
    std::vector<int> design;
    for (size_t k = 0; k < study.sampled.size(); ++k) {
      (study.sampled[k].stage == Stage::design ? design : flight_fields_).push_back(static_cast<int>(k));
    }
    outer_ = std::make_unique<StudySampler>(study, design, samples, seed);
    for (const char* name : {"p_success", "p_success_ci95_lo", "p_success_ci95_hi"}) {
      outputs_.push_back({name, "-"});
    }
    std::vector<OutputColumn> criteria = criteria_columns(false);
    outputs_.push_back(criteria.front());
    for (int bit = 0; bit < kMissionFailureBitCount; ++bit) {
      outputs_.push_back({"inner_failures_" + std::string(failure_bit_name(bit)), "-"});
    }
    for (size_t k = 1; k < criteria.size(); ++k) outputs_.push_back(criteria[k]);
  }
  int summarised_outputs() const override { return kSummarised; }
  bool one_flight_per_row() const override { return false; }
  uint64_t replicates() const override { return outer_->replicates(); }
  uint64_t reduction_leaf() const override { return 1; }
  const std::vector<int>& input_fields() const override { return outer_->fields(); }
  const std::vector<OutputColumn>& outputs() const override { return outputs_; }
  int flown_outputs() const override { return kOutputCount; }
  uint64_t block_size(uint64_t chunk) const override {
    return std::max<uint64_t>(1, chunk / static_cast<uint64_t>(study_.run.inner_samples));
  }
  // p_success (outputs[kOutputCount]) is successes / inner_samples, so the count is its product
  // rounded (exact for any inner sample below 2^52); the modes are the inner_failures columns.
  RowCounts count_flights(SampleStatus status, uint32_t failures, const double* outputs,
                          size_t stride, uint64_t* failure_counts) const override {
    const uint64_t inner = static_cast<uint64_t>(study_.run.inner_samples);
    if (!flown(status)) {
      add_failure_bits(failures, inner, failure_counts);
    } else {
      for (int bit = 0; bit < kMissionFailureBitCount; ++bit) {
        failure_counts[bit] += static_cast<uint64_t>(
            std::llround(outputs[static_cast<size_t>(kSummarised + bit) * stride]));
      }
    }
    const double p = outputs[static_cast<size_t>(kOutputCount) * stride];
    return {inner, static_cast<uint64_t>(std::llround(p * static_cast<double>(inner)))};
  }
  SampleOutcome evaluate(uint64_t index, double* inputs, double* outputs) const override {
    outer_->draw(index, inputs);
    return evaluate_point(index, inputs, outputs);
  }
  SampleOutcome evaluate_point(uint64_t index, const double* values, double* outputs) const override {
    ModelParams p = study_;
    SizingResult sizing;
    const SampleResult r =
        outer_->apply(values, p) ? size_design(p, air_of(p), &sizing) : out_of_range_sample();
    copy_outputs(r, kOutputCount, outputs);
    outputs[kSummarised - 1] = r.limit_state;
    for (int k = 0; k < kCriterionCount; ++k) outputs[kMargins + k] = r.margins[static_cast<size_t>(k)];
    const SampleOutcome o = outcome_of(r);
    const uint64_t inner = static_cast<uint64_t>(study_.run.inner_samples);
    uint64_t ok = 0;
    uint64_t failed[kMissionFailureBitCount] = {};
    if (flown(r.status)) {
      // The design as sized (its components: stack rating, battery, motors, tank volume).
      const NominalDesign design{p, std::move(sizing),
                                 r.outputs[static_cast<int>(Output::hydrogen_loaded_kg)]};
      const StudySampler sampler(study_, flight_fields_, inner,
                                 stream_key(seed_, kStreamInner, index), 1);
      std::string why;
      const std::unique_ptr<ReliabilityBatch> batch =
          atmosphere_sampled_ ? nullptr : ReliabilityBatch::make(study_, design, flight_fields_, &why);
      if (batch) {
        // The inner flights in blocks, as columns (bit-identical to the loop below).
        constexpr uint64_t kInnerBlock = 1024;
        const size_t dims = static_cast<size_t>(sampler.dimensions());
        std::vector<double> drawn(dims * kInnerBlock), flights(kOutputCount * kInnerBlock);
        std::vector<uint8_t> status(kInnerBlock);
        std::vector<uint32_t> bits(kInnerBlock);
        for (uint64_t first = 0; first < inner; first += kInnerBlock) {
          const uint64_t n = std::min(kInnerBlock, inner - first);
          sampler.draw_block(first, n, drawn.data(), n);
          batch->evaluate(drawn.data(), n, n, flights.data(), status.data(), bits.data(), nullptr);
          for (uint64_t i = 0; i < n; ++i) {
            ok += status[i] == static_cast<uint8_t>(SampleStatus::success) ? 1 : 0;
            for (uint32_t f = bits[i]; f != 0; f &= f - 1) ++failed[std::countr_zero(f)];
          }
        }
      } else {
        ScratchValues scratch(sampler.dimensions());
        double* v = scratch.data();
        for (uint64_t i = 0; i < inner; ++i) {
          sampler.draw(i, v);
          ModelParams q = p;
          const SampleResult f =
              sampler.apply(v, q) ? fly_design(q, design, air_of(q)) : out_of_range_sample();
          if (f.status == SampleStatus::success) ++ok;
          add_failure_bits(f.failures, 1, failed);
        }
      }
    }
    const Interval ci = wilson_interval(ok, inner);
    outputs[kOutputCount] = static_cast<double>(ok) / static_cast<double>(inner);
    outputs[kOutputCount + 1] = ci.lo;
    outputs[kOutputCount + 2] = ci.hi;
    for (int bit = 0; bit < kMissionFailureBitCount; ++bit) {
      outputs[kSummarised + bit] = static_cast<double>(failed[bit]);
    }
    return o;
  }

 private:
  Air air_of(const ModelParams& p) const { return atmosphere_sampled_ ? study_air(p) : air_; }

  const Study& study_;
  uint64_t seed_;
  std::vector<OutputColumn> outputs_;
  bool atmosphere_sampled_;
  Air air_;
  std::unique_ptr<StudySampler> outer_;
  std::vector<int> flight_fields_;
};

}  // namespace

void SampleKernel::evaluate_block(uint64_t first, uint64_t n, double* inputs, double* outputs,
                                  size_t stride, uint8_t* status, uint32_t* failures) const {
  evaluate_each(first, n, inputs, outputs, stride, status, failures, nullptr);
}

namespace {

// The rows j < n of a block one by one: row(j, in, out) evaluates row j with its inputs in
// `in` (d values: read or written by `row`) and its outputs into `out`; the outputs, status,
// failure bits (and limit state when not null) then go into the block's columns.
template <class Row>
void rows_into_columns(int d, int k_out, uint64_t n, size_t stride, double* outputs,
                       uint8_t* status, uint32_t* failures, double* limit_state, const Row& row) {
  ScratchValues in_scratch(d);
  ScratchValues out_scratch(k_out);
  double* in = in_scratch.data();
  double* out = out_scratch.data();
  for (uint64_t j = 0; j < n; ++j) {
    const SampleOutcome r = row(j, in, out);
    for (int k = 0; k < k_out; ++k) outputs[static_cast<size_t>(k) * stride + j] = out[k];
    status[j] = static_cast<uint8_t>(r.status);
    failures[j] = r.failures;
    if (limit_state) limit_state[j] = r.limit_state;
  }
}

}  // namespace

void SampleKernel::evaluate_values(uint64_t first, uint64_t n, const double* values, size_t stride,
                                   double* outputs, uint8_t* status, uint32_t* failures) const {
  const int d = static_cast<int>(input_fields().size());
  rows_into_columns(d, static_cast<int>(this->outputs().size()), n, stride, outputs, status,
                    failures, nullptr, [&](uint64_t j, double* in, double* out) {
                      for (int k = 0; k < d; ++k) in[k] = values[static_cast<size_t>(k) * stride + j];
                      return evaluate_point(first + j, in, out);
                    });
}

void SampleKernel::evaluate_each(uint64_t first, uint64_t n, double* inputs, double* outputs,
                                 size_t stride, uint8_t* status, uint32_t* failures,
                                 double* limit_state) const {
  const int d = static_cast<int>(input_fields().size());
  rows_into_columns(d, static_cast<int>(this->outputs().size()), n, stride, outputs, status,
                    failures, limit_state, [&](uint64_t j, double* in, double* out) {
                      const SampleOutcome r = evaluate(first + j, in, out);
                      for (int k = 0; k < d; ++k) inputs[static_cast<size_t>(k) * stride + j] = in[k];
                      return r;
                    });
}

std::vector<int> all_sampled_fields(const Study& study) {
  std::vector<int> fields;
  for (size_t k = 0; k < study.sampled.size(); ++k) fields.push_back(static_cast<int>(k));
  return fields;
}

bool atmosphere_sampled(const Study& study) {
  for (const SampledField& sf : study.sampled) {
    if (sf.path.starts_with("atmosphere.")) return true;
  }
  return false;
}

ReliabilityKernel::ReliabilityKernel(const Study& study, NominalDesign design,
                                     std::shared_ptr<const StudySampler> sampler,
                                     const std::vector<double>* points)
    : outputs_(mission_columns()),
      design_(std::move(design)),
      sampler_(std::move(sampler)),
      points_(points),
      atmosphere_sampled_(atmosphere_sampled(study)),
      air_(study_air(study)) {
  if (atmosphere_sampled_) {
    unbatched_reason_ = "a sampled atmosphere";
  } else {
    batch_ = ReliabilityBatch::make(study, design_, sampler_->fields(), &unbatched_reason_);
  }
}

void ReliabilityKernel::evaluate_block(uint64_t first, uint64_t n, double* inputs,
                                       double* outputs, size_t stride, uint8_t* status,
                                       uint32_t* failures) const {
  evaluate_block(first, n, inputs, outputs, stride, status, failures, nullptr);
}

void ReliabilityKernel::evaluate_block(uint64_t first, uint64_t n, double* inputs,
                                       double* outputs, size_t stride, uint8_t* status,
                                       uint32_t* failures, double* limit_state) const {
  double* criteria = outputs + static_cast<size_t>(kOutputCount) * stride;  // limit state, margins
  if (!batch_) {
    evaluate_each(first, n, inputs, outputs, stride, status, failures, limit_state);
    return;
  }
  const int d = sampler_->dimensions();
  if (points_ != nullptr && !points_->empty()) {
    for (uint64_t j = 0; j < n; ++j) {
      const double* point = points_->data() + (first + j) * static_cast<uint64_t>(d);
      for (int k = 0; k < d; ++k) inputs[static_cast<size_t>(k) * stride + j] = point[k];
    }
    batch_->evaluate(inputs, stride, n, outputs, status, failures, criteria, criteria + stride);
    if (limit_state) std::copy(criteria, criteria + n, limit_state);
    return;
  }
  // Drawn and flown in slices, so that a slice's columns are still in the core's caches when
  // the mission reads them (draw_block gives the same bits at any slicing).
  constexpr uint64_t kSlice = 512;
  for (uint64_t s = 0; s < n; s += kSlice) {
    const uint64_t m = std::min(kSlice, n - s);
    sampler_->draw_block(first + s, m, inputs + s, stride);
    batch_->evaluate(inputs + s, stride, m, outputs + s, status + s, failures + s, criteria + s,
                     criteria + stride + s);
  }
  if (limit_state) std::copy(criteria, criteria + n, limit_state);
}

SampleOutcome ReliabilityKernel::evaluate(uint64_t index, double* inputs, double* outputs) const {
  const int d = sampler_->dimensions();
  if (points_ != nullptr && !points_->empty()) {
    const double* point = points_->data() + index * static_cast<uint64_t>(d);
    std::copy(point, point + d, inputs);
  } else {
    sampler_->draw(index, inputs);
  }
  return evaluate_point(index, inputs, outputs);
}

void ReliabilityKernel::evaluate_values(uint64_t first, uint64_t n, const double* values,
                                        size_t stride, double* outputs, uint8_t* status,
                                        uint32_t* failures) const {
  if (!batch_) {
    SampleKernel::evaluate_values(first, n, values, stride, outputs, status, failures);
    return;
  }
  double* criteria = outputs + static_cast<size_t>(kOutputCount) * stride;  // limit state, margins
  batch_->evaluate(values, stride, n, outputs, status, failures, criteria, criteria + stride);
}

SampleOutcome ReliabilityKernel::evaluate_point(uint64_t, const double* values,
                                                double* outputs) const {
  ModelParams p = design_.params;
  const SampleResult r =
      sampler_->apply(values, p)
          ? fly_design(p, design_, atmosphere_sampled_ ? study_air(p) : air_)
          : out_of_range_sample();
  copy_outputs(r, kOutputCount, outputs);
  copy_criteria(r, kCriterionCount, outputs + kOutputCount);
  return outcome_of(r);
}

std::unique_ptr<SampleKernel> make_kernel(const Study& study, uint64_t samples, uint64_t seed) {
  if (study.run.kind == StudyKind::sizing) {
    throw InputError(study.source_path + ": study.kind = \"sizing\" has nothing to sample: " +
                     "use `h2vtol size`, or set study.kind to design_space, reliability or nested");
  }
  if (study.flight.transition_model == TransitionModel::simulated &&
      (model_kind(study.run) == StudyKind::design_space || study.run.kind == StudyKind::nested)) {
    throw InputError(study.source_path + ": mission.transition_model = \"simulated\" sizes each "
                     "design with repeated 6-DOF transitions; it is available for sizing, "
                     "reliability and transition studies, not " + std::string(study_kind_name(study.run.kind)));
  }
  switch (model_kind(study.run)) {  // a sensitivity study: its base kind's kernel
    case StudyKind::design_space: return std::make_unique<DesignSpaceKernel>(study, samples, seed);
    case StudyKind::reliability:
      return std::make_unique<ReliabilityKernel>(
          study, nominal_of(study),
          std::make_shared<const StudySampler>(study, all_sampled_fields(study), samples, seed));
    case StudyKind::transition: return std::make_unique<TransitionKernel>(study, samples, seed);
    case StudyKind::nested: return std::make_unique<NestedKernel>(study, samples, seed);
    case StudyKind::sizing:
    case StudyKind::sensitivity: break;
  }
  throw InputError(study.source_path + ": unknown study.kind");
}

}  // namespace h2vtol
