#pragma once
// The design-space kind's samples in blocks, as columns (structure of arrays): the sampled values
// applied as per-design lanes of the batch sizing loop (models/sizing_batch.hpp), then the
// outputs, the success criteria (criteria.hpp) and the finite-value guard of sample.cpp over the
// block. Each entry is bit-identical to size_design for the same sample (the scalar path stays
// the reference; tests/engine/test_design_space_batch.cpp compares them sample by sample). A
// sample whose fixed point does not converge (size_aircraft then falls back to its root solve)
// is handed back to the caller, which sizes it with size_design. For a study it does not cover
// (`make` says why) the kernel evaluates sample by sample.
#include <array>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "h2vtol/engine/evaluation/batch_lanes.hpp"
#include "h2vtol/engine/study/study.hpp"
#include "h2vtol/models/mission_batch.hpp"
#include "h2vtol/models/sizing_batch.hpp"

namespace h2vtol {

class DesignSpaceBatch {
 public:
  // The batch form of `study`'s designs with the sampled fields `fields` (indices into
  // study.sampled, in column order) and the storage's gas density `gas_kg_per_L`
  // (gas_kg_per_L(study.aircraft.storage)); null when it does not cover them, with the reason in
  // *why.
  static std::unique_ptr<DesignSpaceBatch> make(const Study& study, const std::vector<int>& fields,
                                                double gas_kg_per_L, std::string* why);

  // Samples j < n with the value of field k at values[k * stride + j]: outputs[k * stride + j]
  // for the kOutputCount mission outputs, status[j], failures[j], limit_state[j] when not
  // null, and the criteria's margins (SampleResult::margins) at margins[k * stride + j],
  // k < kMarginColumns, when not null. The samples it does not size (their fixed point did not converge) are appended to
  // *scalar (their j, ascending) with their entries unset: the caller sizes them
  // (StudySampler::apply and size_design).
  void evaluate(const double* values, std::size_t stride, std::size_t n, double* outputs,
                uint8_t* status, uint32_t* failures, double* limit_state, double* margins,
                std::vector<uint32_t>* scalar) const;

 private:
  DesignSpaceBatch() = default;
  using Field = BatchField;
  static constexpr int kLaneCount = kMissionLaneCount + kSizingLaneCount;
  std::vector<Field> fields_;
  std::array<double, kLaneCount> fixed_{};  // the lanes' values when not sampled
  SizingBatchDesign design_{};
  // Criteria (criteria.cpp evaluate_criteria) that do not vary per sample.
  double cruise_out_m_ = 0.0, cruise_return_m_ = 0.0;
  double thrust_capacity_N_ = 0.0;  // rotor count x T_max (eq. 82)
  double min_thrust_to_weight_ = 0.0;
  double hub_spacing_m_ = 0.0;  // the layout's closest hubs (+inf: no clearance criterion)
  double max_volume_L_ = 0.0;   // 0: no tank volume criterion
  double usable_fraction_ = 1.0, landing_factor_ = 1.0;
  double available_power_W_ = 0.0;
  double battery_usable_Wh_ = 0.0;
  bool has_wing_ = true;
  double max_lift_coefficient_ = 1.0;
};

}  // namespace h2vtol
