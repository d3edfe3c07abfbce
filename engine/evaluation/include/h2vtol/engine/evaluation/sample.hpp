#pragma once
// One sample of a study: a design sized (design_space), or the nominal design flown with
// as-built and as-flown values (reliability). Pure functions of the parameters: no I/O, no
// exceptions for physics failures -- a failure is a status and a bit mask.
#include <array>
#include <cmath>
#include <cstdint>
#include <string_view>

#include "h2vtol/engine/evaluation/criteria.hpp"
#include "h2vtol/engine/evaluation/design.hpp"
#include "h2vtol/engine/study/outputs.hpp"
#include "h2vtol/engine/study/study.hpp"
#include "h2vtol/models/sizing.hpp"

namespace h2vtol {

// Margin columns a sample stores: one per criterion of the kind with the most (criteria.hpp).
inline constexpr int kMarginColumns = kCriterionCount;
static_assert(kMarginColumns >= kTransitionCriterionCount);

// A criterion's margin as a sample stores it (a results file holds no NaN or inf): the margin
// itself when finite, 0 where the criterion does not apply (+inf), -1 where it is not a number
// or -inf (as CriteriaResult::limit_state counts them). Still < 0 exactly when the criterion
// fails.
inline double stored_margin(double margin) {
  return std::isfinite(margin) ? margin : (margin > 0.0 ? 0.0 : -1.0);
}

// Output slots a sample holds: the outputs of the kind with the most (outputs.hpp).
inline constexpr int kSampleOutputSlots =
    kOutputCount > kTransitionAllOutputCount ? kOutputCount : kTransitionAllOutputCount;

struct SampleResult {
  std::array<double, kSampleOutputSlots> outputs{};  // by Output, or by TransitionOutput
  SampleStatus status = SampleStatus::success;
  uint32_t failures = 0;
  // The smallest margin of the success criteria (criteria.hpp), < 0 exactly when the sample
  // fails: -1 for inputs out of range; reliability and design-space samples only.
  double limit_state = 1.0;
  // The signed relative margin of each success criterion (criteria.hpp; margins[k] < 0 exactly
  // when criterion k fails) as stored (stored_margin): by Criterion for the mission kinds, by
  // TransitionCriterion for the transition kind (the rest 0). 0 where a criterion does not apply
  // or the sample was not evaluated (inputs out of range).
  std::array<double, kMarginColumns> margins{};
  // The transition kind's back-transition and landing (transition.phase "back", "both"): by
  // LandingCriterion, as stored.
  std::array<double, kLandingCriterionCount> landing_margins{};
};

// reliability: `flown` is the design's parameters with the as-built/as-flown values applied.
// The hydrogen loaded is the design's; the tank's mass follows the flown gravimetric density.
// `air` is study_air(flown), passed in so that a run whose atmosphere is not sampled computes
// it once.
SampleResult fly_design(const ModelParams& flown, const NominalDesign& design, const Air& air);
inline SampleResult fly_design(const ModelParams& flown, const NominalDesign& design) {
  return fly_design(flown, design, study_air(flown));
}

// A flight's takeoff mass (eq. 66 with the as-built values): the parts of `aircraft` (the
// nominal design's sized components with a sample's values), the nominal design's tank as built
// with the sample's storage values (gravimetric: eq. 59 for the loaded hydrogen; per_litre: the
// nominal vessel's volume), plus the design's mass offset (a weighed aircraft).
double flight_mass_kg(const AircraftParams& aircraft, const NominalDesign& design);

// design_space: the sample's parameters are sized by the loop of section 10 (the sizing itself
// into *sizing when not null: a nested design's inner flights fly its sized components).
SampleResult size_design(const ModelParams& params, const Air& air, SizingResult* sizing = nullptr);
// The same, bit for bit, with the storage's gas density given (gas_kg_per_L(params.aircraft.
// storage), storage.hpp): a study whose storage pressure, temperature and preset are not sampled
// computes it once.
SampleResult size_design(const ModelParams& params, const Air& air, double gas_kg_per_L,
                         SizingResult* sizing = nullptr);
inline SampleResult size_design(const ModelParams& params) {
  return size_design(params, study_air(params));
}

// transition: the nominal design with the as-built / as-flown values of `flown` (mass as in
// fly_design, CG, inertia, wind, gust, turbulence) flies the 6-DOF transition; turbulence is
// seeded with `turbulence_seed` (from the study seed and the sample index).
// With `failure` (issue 16, motor_failure.hpp): the flight's motor failure is drawn from
// failure->uniforms by the study's [failure] model, and failure->outputs receives
// failed_rotor, failure_time_s, failure_phase, failure_outcome (codes of motor_failure.hpp).
struct FailureSample {
  std::array<double, 3> uniforms;
  double outputs[4];
};
SampleResult fly_transition(const ModelParams& flown, const NominalDesign& design,
                            uint64_t turbulence_seed, FailureSample* failure = nullptr);

// A sample whose inputs fell outside their range.
SampleResult out_of_range_sample();

}  // namespace h2vtol
