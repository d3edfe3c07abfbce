// Motor failures in the 6-DOF transition (issue 16 item 4, models/motor_failure.hpp): the draw
// against its closed forms, the validation, the holds, and a failed motor in hover against the
// allocator's feasibility (trim_hover with that rotor's bound 0).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>

#include "h2vtol/models/error.hpp"
#include "h2vtol/models/motor_failure.hpp"
#include "h2vtol/models/transition.hpp"
#include "seed_transition_aircraft.hpp"

namespace h2vtol {
namespace {

constexpr double kPi = 3.14159265358979323846;

using testing_aircraft::seed_transition_aircraft;

constexpr FlightPhases kPhases{5.0, 8.0, 10.0};  // hover hold, tilt, cruise hold: 23 s exposed

TEST(MotorFailure, RateDrawIsTheExponentialFirstFailure) {
  FailureStudyParams fp;
  fp.model = FailureModel::rate;
  // Any of 5 motors at lambda = 72 / h each: the first failure at rate 5 x 72 / 3600 = 0.1 / s,
  // T = -ln(1 - u) / 0.1. u = 1 - exp(-0.7): T = 7 s, in the tilt (5 s hover + 2 s).
  fp.rate_per_hour = 72.0;
  const MotorFailure f = draw_motor_failure(fp, kPhases, {1.0 - std::exp(-0.7), 0.45, 0.0});
  EXPECT_EQ(f.rotor, 3);  // 1 + floor(5 x 0.45)
  EXPECT_EQ(f.reference, FailureReference::flight_start);
  EXPECT_NEAR(f.time_s, 7.0, 1e-12);
  // T = 15 s: past the 13 s of hover and tilt, 2 s into the cruise hold.
  const MotorFailure c = draw_motor_failure(fp, kPhases, {1.0 - std::exp(-1.5), 0.0, 0.0});
  EXPECT_EQ(c.rotor, 1);
  EXPECT_EQ(c.reference, FailureReference::cruise_reached);
  EXPECT_NEAR(c.time_s, 2.0, 1e-12);
  // T = 30 s > 23 s exposed: no failure.
  EXPECT_EQ(draw_motor_failure(fp, kPhases, {1.0 - std::exp(-3.0), 0.0, 0.0}).rotor, 0);
  // One given motor: rate lambda alone, 72 / 3600 = 0.02 / s: u = 1 - exp(-0.1) gives 5 s.
  fp.rotor = FailureRotorChoice::rotor4;
  const MotorFailure one = draw_motor_failure(fp, kPhases, {1.0 - std::exp(-0.1), 0.99, 0.0});
  EXPECT_EQ(one.rotor, 4);
  EXPECT_NEAR(one.time_s, 5.0, 1e-9);
}

TEST(MotorFailure, ProbabilityDrawInItsPhase) {
  FailureStudyParams fp;
  fp.model = FailureModel::probability;
  fp.probability = 0.25;
  fp.rotor = FailureRotorChoice::rotor2;
  fp.detection_delay_s = 0.3;
  fp.phase = FailurePhaseChoice::transition;
  EXPECT_EQ(draw_motor_failure(fp, kPhases, {0.25, 0.0, 0.5}).rotor, 0);  // u >= p: none
  const MotorFailure t = draw_motor_failure(fp, kPhases, {0.1, 0.9, 0.5});
  EXPECT_EQ(t.rotor, 2);
  EXPECT_DOUBLE_EQ(t.time_s, 5.0 + 0.5 * 8.0);  // the hover hold, then half the tilt
  EXPECT_DOUBLE_EQ(t.detection_delay_s, 0.3);
  fp.phase = FailurePhaseChoice::cruise;
  fp.timing = FailureTiming::fixed;
  fp.fixed_time_s = 3.0;
  const MotorFailure c = draw_motor_failure(fp, kPhases, {0.0, 0.0, 0.9});
  EXPECT_EQ(c.reference, FailureReference::cruise_reached);
  EXPECT_DOUBLE_EQ(c.time_s, 3.0);
  fp.phase = FailurePhaseChoice::hover;
  EXPECT_DOUBLE_EQ(draw_motor_failure(fp, kPhases, {0.0, 0.0, 0.9}).time_s, 3.0);
  fp.phase = FailurePhaseChoice::any;  // 20 s of the 23: 7 s into the cruise hold
  fp.fixed_time_s = 20.0;
  const MotorFailure a = draw_motor_failure(fp, kPhases, {0.0, 0.0, 0.0});
  EXPECT_EQ(a.reference, FailureReference::cruise_reached);
  EXPECT_DOUBLE_EQ(a.time_s, 7.0);
}

TEST(MotorFailure, ValidationNamesTheField) {
  FailureStudyParams fp;
  fp.model = FailureModel::probability;
  fp.phase = FailurePhaseChoice::hover;
  auto field_of = [](const FailureStudyParams& p, const FlightPhases& ph) -> std::string {
    try {
      validate(p, ph);
    } catch (const InputError& e) {
      return e.field();
    }
    return "";
  };
  EXPECT_EQ(field_of(fp, {0.0, 8.0, 0.0}), "failure.phase");  // no hover hold
  EXPECT_EQ(field_of(fp, kPhases), "");
  fp.timing = FailureTiming::fixed;
  fp.fixed_time_s = 5.0;  // the hover hold is [0, 5)
  EXPECT_EQ(field_of(fp, kPhases), "failure.fixed_time_s");
  fp.fixed_time_s = 1.0;
  fp.probability = 1.5;
  EXPECT_EQ(field_of(fp, kPhases), "failure.probability");
  fp.probability = 1.0;
  fp.detection_delay_s = -1.0;
  EXPECT_EQ(field_of(fp, kPhases), "failure.detection_delay_s");
  TransitionParams tp;
  tp.failure.rotor = 6;
  EXPECT_THROW(simulate_transition(seed_transition_aircraft(), tp), InputError);
  tp.failure.rotor = 0;
  tp.hover_hold_s = -1.0;
  EXPECT_THROW(simulate_transition(seed_transition_aircraft(), tp), InputError);
}

// The hover hold, the cruise hold and their times: the tilt starts at hover_hold_s, the time to
// cruise counts from there, and the flight goes on cruise_hold_s after cruise is reached.
TEST(MotorFailure, HoldsShiftTheTiltAndExtendTheFlight) {
  const AircraftDynamicsParams p = seed_transition_aircraft();
  TransitionParams tp;
  tp.step_s = 2e-3;
  const TransitionResult base = simulate_transition(p, tp);
  ASSERT_TRUE(base.success());
  tp.hover_hold_s = 2.0;
  tp.cruise_hold_s = 3.0;
  const TransitionResult held = simulate_transition(p, tp);
  EXPECT_TRUE(held.success());
  // In calm air the hover hold is a trimmed hover: the tilt then flies as without it (the same
  // steps shifted by 1000; the state at the start differs only by the round-off of the hover).
  EXPECT_NEAR(held.time_to_cruise_s, base.time_to_cruise_s, 0.05);
  // The flight ends cruise_hold_s after cruise was reached (hold_s after it began to hold).
  EXPECT_NEAR(held.simulated_s, 2.0 + held.time_to_cruise_s + tp.hold_s + 3.0, 2.5 * tp.step_s);
  EXPECT_EQ(held.failed_rotor, 0);
}

// A motor that fails in the hover hold: with a hover trim for that rotor out (trim_hover with
// its bound 0: the allocator's feasibility) the aircraft holds the hover and lands (outcome
// landed); without one it cannot and the outcome is lost: exactly as the feasibility says.
TEST(MotorFailure, HoverFailureFollowsTheAllocatorsFeasibility) {
  const AircraftDynamicsParams p = seed_transition_aircraft();
  const RecoveryEnvelope env{kDefaultRecoveryBank_deg * kPi / 180.0, kDefaultRecoveryPitch_deg * kPi / 180.0};
  int trimmed = 0, not_trimmed = 0;
  for (int rotor = 1; rotor <= kRotorCount; ++rotor) {
    TransitionParams tp;
    tp.step_s = 2e-3;
    tp.hover_hold_s = 4.0;
    tp.max_time_s = 8.0;  // the tilt's own time ends the flight: the hover is what is judged
    tp.duration_s = 8.0;
    tp.failure.rotor = rotor;
    tp.failure.time_s = 1.0;
    // Observe the hover hold only.
    struct HoverWatch : TransitionObserver {
      double max_angle = 0.0, max_drop = 0.0;
      void record(const TransitionSample& s) override {
        if (s.t_s >= 4.0) return;
        max_angle = std::max({max_angle, std::abs(s.x[state::phi]), std::abs(s.x[state::theta])});
        max_drop = std::max(max_drop, s.x[state::z_E] + 30.0);
      }
    } watch;
    const TransitionResult r = simulate_transition(p, tp, &watch, 5);
    EXPECT_EQ(r.failed_rotor, rotor);
    EXPECT_EQ(r.failure_phase, FailurePhase::hover);
    EXPECT_NEAR(r.failure_time_s, 1.0, tp.step_s);
    const bool trim = hover_trim_with_rotor_out(p, p.body.mass_kg, rotor);
    const FailureOutcome outcome = failure_outcome(r, trim, env);
    if (trim) {
      ++trimmed;
      // Trimmable: the hover holds (a few degrees, well under a metre).
      EXPECT_LT(watch.max_angle, 10.0 * kPi / 180.0) << "rotor " << rotor;
      EXPECT_LT(watch.max_drop, 1.0) << "rotor " << rotor;
      // The failure known in the hover hold aborts the tilt: the aircraft hovers to the end of
      // the flight, never reaches cruise, and lands (controllable, a hover trim).
      EXPECT_EQ(outcome, FailureOutcome::landed) << "rotor " << rotor;
    } else {
      ++not_trimmed;
      EXPECT_EQ(outcome, FailureOutcome::lost) << "rotor " << rotor;
    }
  }
  // The seed's layout: rotor 1 alone ahead of the CG cannot be replaced (no pitch balance).
  EXPECT_FALSE(hover_trim_with_rotor_out(p, p.body.mass_kg, 1));
  EXPECT_TRUE(hover_trim_with_rotor_out(p, p.body.mass_kg, 0));
  EXPECT_GE(not_trimmed, 1);
  EXPECT_EQ(trimmed + not_trimmed, kRotorCount);
}

TEST(MotorFailure, OutcomeDefinition) {
  TransitionResult r;
  const RecoveryEnvelope env{0.8, 0.4};
  EXPECT_EQ(failure_outcome(r, false, env), FailureOutcome::continued);  // no failure bits
  r.failures = kTransitionNotReached;
  r.status = TransitionStatus::not_reached;
  EXPECT_EQ(failure_outcome(r, true, env), FailureOutcome::landed);
  EXPECT_EQ(failure_outcome(r, false, env), FailureOutcome::lost);  // no hover trim
  r.max_bank_rad = 0.81;
  EXPECT_EQ(failure_outcome(r, true, env), FailureOutcome::lost);  // outside the envelope
  r.max_bank_rad = 0.0;
  r.hit_ground = true;
  EXPECT_EQ(failure_outcome(r, true, env), FailureOutcome::lost);
  r.hit_ground = false;
  r.status = TransitionStatus::diverged;
  EXPECT_EQ(failure_outcome(r, true, env), FailureOutcome::lost);
}

}  // namespace
}  // namespace h2vtol
