// Motor failures in the 6-DOF transition (issue 16 item 4, models/motor_failure.hpp): the draw
// against its closed forms, the validation, the holds, a failed motor in hover against the
// allocator's feasibility (trim_hover with that rotor's bound 0), the landing flown after a
// failure (models/failure_flight.hpp), failures in the back flight, and the outcome.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>

#include "h2vtol/models/error.hpp"
#include "h2vtol/models/failure_flight.hpp"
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
// its bound 0: the allocator's feasibility) the aircraft holds the hover and the emergency
// landing flown from there sets it down (outcome landed); without one the outcome is lost:
// exactly as the feasibility says.
TEST(MotorFailure, HoverFailureFollowsTheAllocatorsFeasibility) {
  // At 9 kg (the seed example's 9.78 kg leaves no motor-out hover trim in this layout) the rear
  // tilt rotors 2-3 can be replaced, the front rotor 1 and the wing rotors 4-5 cannot.
  const AircraftDynamicsParams p = seed_transition_aircraft(9.0);
  const RecoveryEnvelope env{kDefaultRecoveryBank_deg * kPi / 180.0, kDefaultRecoveryPitch_deg * kPi / 180.0};
  int trimmed = 0, not_trimmed = 0;
  for (int rotor = 1; rotor <= kRotorCount; ++rotor) {
    TransitionParams tp;
    tp.step_s = 2e-3;
    tp.hover_hold_s = 4.0;
    tp.max_time_s = 8.0;  // the tilt's own time ends the flight: the hover is what is judged
    tp.duration_s = 8.0;
    tp.altitude_m = 10.0;  // a short descent: 4 m at 1 m/s, 6 m at 0.5 m/s
    tp.failure.rotor = rotor;
    tp.failure.time_s = 1.0;
    // Observe the hover hold only.
    struct HoverWatch : TransitionObserver {
      double max_angle = 0.0, max_drop = 0.0;
      void record(const TransitionSample& s) override {
        if (s.t_s >= 4.0) return;
        max_angle = std::max({max_angle, std::abs(s.x[state::phi]), std::abs(s.x[state::theta])});
        max_drop = std::max(max_drop, s.x[state::z_E] + 10.0);
      }
    } watch;
    const FailureFlight f = simulate_failure_flight(p, tp, env, &watch, 5);
    const TransitionResult& r = f.flight.forward;
    EXPECT_EQ(r.failed_rotor, rotor);
    EXPECT_EQ(f.failed_rotor, rotor);
    EXPECT_EQ(r.failure_phase, FailurePhase::hover);
    EXPECT_NEAR(r.failure_time_s, 1.0, tp.step_s);
    const bool trim = hover_trim_with_rotor_out(p, p.body.mass_kg, rotor);
    EXPECT_EQ(f.hover_trim, trim);
    if (trim) {
      ++trimmed;
      // Trimmable: the hover holds (a few degrees, well under a metre).
      EXPECT_LT(watch.max_angle, 10.0 * kPi / 180.0) << "rotor " << rotor;
      EXPECT_LT(watch.max_drop, 1.0) << "rotor " << rotor;
      // The failure known in the hover hold aborts the tilt: the aircraft hovers to the end of
      // the flight and never reaches cruise; the emergency landing is flown from that hover
      // (tilt 0) with the rotor out and sets the aircraft down within the touchdown limits.
      EXPECT_FALSE(r.reached_cruise) << "rotor " << rotor;
      EXPECT_EQ(r.final_tilt_rad, 0.0) << "rotor " << rotor;
      ASSERT_TRUE(f.emergency_flown) << "rotor " << rotor;
      EXPECT_TRUE(f.emergency.touched_down) << "rotor " << rotor;
      EXPECT_LE(f.emergency.touchdown_sink_rate_m_s, tp.landing.max_touchdown_sink_rate_m_s);
      EXPECT_LE(f.emergency.touchdown_ground_speed_m_s, tp.landing.max_touchdown_ground_speed_m_s);
      EXPECT_EQ(f.outcome, FailureOutcome::landed) << "rotor " << rotor;
    } else {
      ++not_trimmed;
      EXPECT_FALSE(f.emergency_flown) << "rotor " << rotor;
      EXPECT_EQ(f.outcome, FailureOutcome::lost) << "rotor " << rotor;
    }
  }
  // The seed's layout: rotor 1 alone ahead of the CG cannot be replaced (no pitch balance).
  EXPECT_FALSE(hover_trim_with_rotor_out(p, p.body.mass_kg, 1));
  EXPECT_TRUE(hover_trim_with_rotor_out(p, p.body.mass_kg, 0));
  EXPECT_GE(not_trimmed, 1);
  EXPECT_GE(trimmed, 1);
  EXPECT_EQ(trimmed + not_trimmed, kRotorCount);
}

// The landing flown from a hover at tilt 0 (the reversed schedule entered at its end): hover
// holds from the start (time to hover 0), then the descent; touchdown after hold_s plus the
// descent's time, (h_0 - h_f) / v_d + h_f / v_f = 4 / 1 + 6 / 0.5 = 16 s, to within the
// altitude loop's lag.
TEST(MotorFailure, LandingFromAHoverEntersTheScheduleAtItsEnd) {
  const AircraftDynamicsParams p = seed_transition_aircraft();
  TransitionParams tp;
  tp.step_s = 2e-3;
  tp.altitude_m = 10.0;
  TransitionResult hover;  // a forward flight that ended in a hover, cruise not reached
  hover.final_state[state::z_E] = -tp.altitude_m;
  hover.final_tilt_rad = 0.0;
  hover.simulated_s = 3.0;
  const BackFlightStart start = back_flight_after(tp, hover);
  EXPECT_EQ(start.cruise_hold_s, 0.0);
  EXPECT_EQ(start.t0_s, 3.0);
  EXPECT_EQ(start.failed_rotor, 0);
  const BackTransitionResult b = simulate_back_transition(p, tp, start);
  EXPECT_TRUE(b.reached_hover);
  EXPECT_NEAR(b.time_to_hover_s, 0.0, tp.step_s);
  ASSERT_TRUE(b.touched_down);
  const FlightPhases ph = flight_phases(TransitionPhase::back, 0.0, 8.0, 0.0, tp.hold_s, tp.altitude_m, tp.landing);
  EXPECT_DOUBLE_EQ(ph.landing_s, tp.hold_s + 4.0 / 1.0 + 6.0 / 0.5);
  EXPECT_NEAR(b.touchdown_time_s, ph.landing_s, 1.5);
  EXPECT_TRUE(b.success()) << b.failures;
  // From mid-tilt (a forward flight that gave up at phi = phi_max / 2: 4 s into the 8 s
  // smoothstep of eq. 39, which is symmetric): the reversed schedule is entered there, so the
  // first row's tilt is phi_max / 2 and the tilt is back 4 s later.
  struct TiltWatch : TransitionObserver {
    double first = -1.0, back_at = -1.0;
    void record(const TransitionSample& s) override {
      if (first < 0.0) first = s.commands.tilt_rad[0];
      if (back_at < 0.0 && s.commands.tilt_rad[0] <= 1e-12) back_at = s.t_s;
    }
  } watch;
  TransitionResult mid = hover;
  mid.final_tilt_rad = 0.5 * tp.max_tilt_rad;
  mid.final_state[state::u] = 10.0;  // part way to cruise speed
  simulate_back_transition(p, tp, back_flight_after(tp, mid), &watch, 1);
  EXPECT_NEAR(watch.first, 0.5 * tp.max_tilt_rad, 1e-9);
  EXPECT_NEAR(watch.back_at - mid.simulated_s, 4.0, 2.0 * tp.step_s);
  // From full tilt after cruise (phase both): the cruise hold, and the schedule from its start.
  TransitionResult cruise = hover;
  cruise.final_tilt_rad = tp.max_tilt_rad;
  cruise.reached_cruise = true;
  EXPECT_EQ(back_flight_after(tp, cruise).cruise_hold_s, tp.landing.cruise_hold_s);
  // A failure in the forward flight is carried: out from the start, known after the delay.
  cruise.failed_rotor = 4;
  cruise.failure_time_s = 2.5;
  tp.failure.detection_delay_s = 0.2;
  const BackFlightStart carried = back_flight_after(tp, cruise);
  EXPECT_EQ(carried.failed_rotor, 4);
  EXPECT_LT(carried.failure_s, -1e300);
  EXPECT_NEAR(carried.known_s, 2.5 + 0.2 - 3.0, 1e-12);
}

// Failures in the back flight's phases: the draw (phase back_transition, landing, and cruise
// over both holds), then the flight (at 9 kg, where a hover trim exists without rotor 2 or 3): a
// rear tilt rotor (2) failing in the back-transition is recorded there and the aircraft, which
// hovers with it out, sets down; rotor 1 failing in the descent, which the hover trim cannot
// replace, is a loss.
TEST(MotorFailure, BackFlightFailures) {
  constexpr FlightPhases both{5.0, 8.0, 10.0, 2.0, 8.0, 30.0};
  FailureStudyParams fp;
  fp.model = FailureModel::probability;
  fp.phase = FailurePhaseChoice::back_transition;
  MotorFailure f = draw_motor_failure(fp, both, {0.0, 0.0, 0.5});
  EXPECT_EQ(f.reference, FailureReference::back_start);
  EXPECT_DOUBLE_EQ(f.time_s, 2.0 + 0.5 * 8.0);  // the back cruise hold, then half the tilt
  fp.phase = FailurePhaseChoice::landing;
  f = draw_motor_failure(fp, both, {0.0, 0.0, 0.5});
  EXPECT_DOUBLE_EQ(f.time_s, 2.0 + 8.0 + 15.0);
  fp.phase = FailurePhaseChoice::cruise;  // 12 s of cruise: 10 forward, then 2 back
  f = draw_motor_failure(fp, both, {0.0, 0.0, 0.25});
  EXPECT_EQ(f.reference, FailureReference::cruise_reached);
  EXPECT_DOUBLE_EQ(f.time_s, 3.0);
  f = draw_motor_failure(fp, both, {0.0, 0.0, 0.875});
  EXPECT_EQ(f.reference, FailureReference::back_start);
  EXPECT_DOUBLE_EQ(f.time_s, 10.5 - 10.0);
  fp.phase = FailurePhaseChoice::any;  // 63 s: 40 s is past 23 s forward, 17 s into the back
  fp.timing = FailureTiming::fixed;
  fp.fixed_time_s = 40.0;
  f = draw_motor_failure(fp, both, {0.0, 0.0, 0.0});
  EXPECT_EQ(f.reference, FailureReference::back_start);
  EXPECT_DOUBLE_EQ(f.time_s, 17.0);
  // The back phases need a back flight.
  fp.phase = FailurePhaseChoice::landing;
  fp.timing = FailureTiming::uniform;
  EXPECT_THROW(validate(fp, FlightPhases{5.0, 8.0, 10.0}), InputError);

  const AircraftDynamicsParams p = seed_transition_aircraft(9.0);
  const RecoveryEnvelope env{kDefaultRecoveryBank_deg * kPi / 180.0, kDefaultRecoveryPitch_deg * kPi / 180.0};
  TransitionParams tp;
  tp.step_s = 2e-3;
  tp.altitude_m = 10.0;
  tp.phase = TransitionPhase::back;
  tp.failure.rotor = 2;
  tp.failure.reference = FailureReference::back_start;
  tp.failure.time_s = tp.landing.cruise_hold_s + 3.0;  // 3 s into the back-transition
  const FailureFlight wing = simulate_failure_flight(p, tp, env);
  EXPECT_EQ(wing.failed_rotor, 2);
  EXPECT_EQ(wing.failure_phase, FailurePhase::back_transition);
  EXPECT_NEAR(wing.failure_time_s, tp.failure.time_s, tp.step_s);
  EXPECT_TRUE(wing.hover_trim);
  EXPECT_TRUE(wing.flight.back.touched_down);
  EXPECT_NE(wing.outcome, FailureOutcome::lost);
  EXPECT_EQ(wing.outcome == FailureOutcome::continued, wing.flight.success());
  tp.failure.rotor = 1;
  tp.failure.time_s = tp.landing.cruise_hold_s + 8.0 + 5.0;  // in the descent
  const FailureFlight front = simulate_failure_flight(p, tp, env);
  EXPECT_EQ(front.failed_rotor, 1);
  EXPECT_EQ(front.failure_phase, FailurePhase::landing);
  EXPECT_FALSE(front.hover_trim);
  EXPECT_EQ(front.outcome, FailureOutcome::lost);
}

TEST(MotorFailure, OutcomeDefinition) {
  TransitionFlight flight;  // phase forward
  BackTransitionResult landing;
  const RecoveryEnvelope env{0.8, 0.4};
  EXPECT_EQ(failure_outcome(flight, nullptr, false, env), FailureOutcome::continued);  // no failure bits
  flight.failures = flight.forward.failures = kTransitionNotReached;
  flight.forward.status = TransitionStatus::not_reached;
  EXPECT_EQ(failure_outcome(flight, nullptr, true, env), FailureOutcome::lost);  // no landing flown
  landing.touched_down = true;
  EXPECT_EQ(failure_outcome(flight, &landing, true, env), FailureOutcome::landed);
  EXPECT_EQ(failure_outcome(flight, &landing, false, env), FailureOutcome::lost);  // no hover trim
  for (const std::uint32_t bit : {kTransitionTouchdownSink, kTransitionTouchdownSpeed, kTransitionDiverged}) {
    landing.failures = bit;
    EXPECT_EQ(failure_outcome(flight, &landing, true, env), FailureOutcome::lost) << bit;
  }
  landing.failures = kTransitionTrack | kTransitionHoverNotReached;  // not about the touchdown
  EXPECT_EQ(failure_outcome(flight, &landing, true, env), FailureOutcome::landed);
  landing.max_bank_rad = 0.81;  // the landing outside the envelope
  EXPECT_EQ(failure_outcome(flight, &landing, true, env), FailureOutcome::lost);
  landing.max_bank_rad = 0.0;
  landing.hit_ground_early = true;
  EXPECT_EQ(failure_outcome(flight, &landing, true, env), FailureOutcome::lost);
  landing.hit_ground_early = false;
  landing.touched_down = false;
  EXPECT_EQ(failure_outcome(flight, &landing, true, env), FailureOutcome::lost);
  landing.touched_down = true;
  // The forward flight out of control: lost whatever the landing.
  flight.forward.max_bank_rad = 0.81;
  EXPECT_EQ(failure_outcome(flight, &landing, true, env), FailureOutcome::lost);
  flight.forward.max_bank_rad = 0.0;
  flight.forward.hit_ground = true;
  EXPECT_EQ(failure_outcome(flight, &landing, true, env), FailureOutcome::lost);
  flight.forward.hit_ground = false;
  flight.forward.status = TransitionStatus::diverged;
  EXPECT_EQ(failure_outcome(flight, &landing, true, env), FailureOutcome::lost);
  // Phase back: no forward flight to judge.
  flight.phase = TransitionPhase::back;
  EXPECT_EQ(failure_outcome(flight, &landing, true, env), FailureOutcome::landed);
}

}  // namespace
}  // namespace h2vtol
