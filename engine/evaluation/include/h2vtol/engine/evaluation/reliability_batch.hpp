#pragma once
// The reliability kind's samples in blocks, as columns (structure of arrays): the sampled values
// applied as per-sample lanes of the batch mission (models/mission_batch.hpp), then the outputs,
// the success criteria (criteria.hpp) and the finite-value guard of sample.cpp over the block.
// Each entry is bit-identical to fly_design + judge for the same sample (the scalar path stays
// the reference; tests/engine/test_reliability_batch.cpp compares them sample by sample). For a
// study it does not cover (`make` says why) the kernel evaluates sample by sample.
#include <array>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "h2vtol/engine/evaluation/design.hpp"
#include "h2vtol/engine/evaluation/batch_lanes.hpp"
#include "h2vtol/engine/study/study.hpp"
#include "h2vtol/models/mission_batch.hpp"

namespace h2vtol {

class ReliabilityBatch {
 public:
  // The batch form of `design` flown with the sampled fields `fields` (indices into
  // study.sampled, in column order); null when it does not cover them, with the reason in *why.
  static std::unique_ptr<ReliabilityBatch> make(const Study& study, const NominalDesign& design,
                                                const std::vector<int>& fields, std::string* why);

  // Samples j < n with the value of field k at values[k * stride + j]: outputs[k * stride + j]
  // for the kOutputCount mission outputs, status[j], failures[j], limit_state[j] when not
  // null, and the criteria's margins (SampleResult::margins) at margins[k * stride + j],
  // k < kMarginColumns, when not null.
  void evaluate(const double* values, std::size_t stride, std::size_t n, double* outputs,
                uint8_t* status, uint32_t* failures, double* limit_state,
                double* margins = nullptr) const;

 private:
  ReliabilityBatch() = default;
  using Field = BatchField;
  std::vector<Field> fields_;
  std::array<double, kMissionLaneCount> fixed_{};  // the lanes' values when not sampled
  MissionBatchDesign design_{};
  // Criteria (criteria.cpp evaluate_criteria) that do not vary per sample.
  double cruise_out_m_ = 0.0, cruise_return_m_ = 0.0;
  double thrust_capacity_N_ = 0.0;  // rotor count x T_max (eq. 82)
  double min_thrust_to_weight_ = 0.0;
  double rotor_clearance_margin_ = 0.0, tank_volume_margin_ = 0.0;  // +inf: none
  double usable_kg_ = 0.0, landing_factor_ = 1.0;
  double available_power_W_ = 0.0;
  double battery_usable_Wh_ = 0.0;
  bool has_wing_ = true;
  double max_lift_coefficient_ = 1.0;
};

}  // namespace h2vtol
