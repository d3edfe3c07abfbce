// Consequence criteria of the transition on constructed trajectories (issue 16 item 2,
// models/transition_criteria.hpp): the metrics accumulated from hand-made states, and each
// limit judged at its value (passes) and just past it (fails), with the defaults' values.
#include <gtest/gtest.h>

#include <cmath>
#include <initializer_list>
#include <string>

#include "h2vtol/models/error.hpp"
#include "h2vtol/models/transition.hpp"
#include "h2vtol/models/transition_criteria.hpp"
#include "h2vtol/models/units.hpp"

namespace h2vtol {
namespace {

constexpr double kH0 = 30.0;   // start altitude, m
constexpr double kVs = 11.8;   // a stall speed, m/s (the seed aircraft's, `h2vtol size`)
constexpr double kEps = 1e-9;  // "just past" a limit

// A level state at altitude h with the given attitude and lateral position.
State12 at(double h, double phi = 0.0, double theta = 0.0, double psi = 0.0, double y = 0.0) {
  State12 x = State12::Zero();
  x[state::z_E] = -h;
  x[state::phi] = phi;
  x[state::theta] = theta;
  x[state::psi] = psi;
  x[state::y_E] = y;
  return x;
}

// A flight that reached cruise at 9 s (within the 15 s default), at the target airspeed.
TransitionEnd reached(double time_to_cruise_s = 9.0) { return {true, false, false, time_to_cruise_s}; }

// The bits of a trajectory of states (all at airspeed v, wing-borne from the second on).
std::uint32_t judge(const TransitionParams& p, std::initializer_list<State12> states, double v = 20.0,
                    const TransitionEnd& end = reached()) {
  TransitionMetrics m(kH0);
  bool first = true;
  for (const State12& x : states) {
    m.observe(x, v, !first);
    first = false;
  }
  return transition_failures(p, kVs, m, end);
}

TEST(TransitionCriteria, DefaultsAreTheDocumentedOnes) {
  const TransitionParams p;
  EXPECT_DOUBLE_EQ(p.max_bank_rad, 30.0 * kDegToRad);               // ArduPilot lean angle
  EXPECT_DOUBLE_EQ(p.max_heading_deviation_rad, 10.0 * kDegToRad);  // FAA ACS
  EXPECT_EQ(p.max_track_deviation_m, 5.0);
  EXPECT_EQ(p.min_airspeed_stall_ratio, 1.2);  // V_2 >= 1.2 V_s
  EXPECT_EQ(p.max_airspeed_ratio, 1.25);       // V_D >= 1.25 V_C
  EXPECT_EQ(p.max_time_to_cruise_s, 15.0);     // PX4 VT_TRANS_TIMEOUT
  EXPECT_EQ(p.saturation_criterion, SaturationCriterion::diagnostic);
  EXPECT_EQ(p.max_altitude_loss_m, 5.0);  // seed 6.2.2
}

TEST(TransitionCriteria, MetricsAccumulateTheExtremes) {
  TransitionMetrics m(kH0);
  m.observe(at(kH0 - 1.0, 0.1, -0.2, 0.05, 2.0), 5.0, false);
  m.observe(at(kH0 + 0.5, -0.3, 0.1, -0.15, -3.0), 25.0, false);
  m.observe(at(kH0 - 0.2, 0.0, 0.0, 0.0, 1.0), 18.0, true);
  m.observe(at(kH0, 0.0, 0.0, 0.0, 0.0), 21.0, true);
  EXPECT_DOUBLE_EQ(m.altitude_loss_m, 1.0);  // 30 - 29
  EXPECT_DOUBLE_EQ(m.altitude_gain_m, 0.5);  // 30.5 - 30
  EXPECT_DOUBLE_EQ(m.max_pitch_rad, 0.2);
  EXPECT_DOUBLE_EQ(m.max_bank_rad, 0.3);
  EXPECT_DOUBLE_EQ(m.max_heading_deviation_rad, 0.15);
  EXPECT_DOUBLE_EQ(m.max_track_deviation_m, 3.0);
  EXPECT_DOUBLE_EQ(m.max_airspeed_m_s, 25.0);
  EXPECT_DOUBLE_EQ(m.min_wingborne_airspeed_m_s, 18.0);  // 5 m/s was before the tilt completed
  // The heading is wrapped: psi = 2 pi - 0.1 is 0.1 rad off north; 3 pi is pi off.
  TransitionMetrics w(kH0);
  w.observe(at(kH0, 0, 0, 2.0 * 3.14159265358979323846 - 0.1), 0.0, false);
  EXPECT_NEAR(w.max_heading_deviation_rad, 0.1, 1e-12);
  w.observe(at(kH0, 0, 0, 3.0 * 3.14159265358979323846), 0.0, false);
  EXPECT_NEAR(w.max_heading_deviation_rad, 3.14159265358979323846, 1e-12);
  // No wing-borne step: no minimum (+inf), so the stall margin cannot fail.
  EXPECT_TRUE(std::isinf(TransitionMetrics(kH0).min_wingborne_airspeed_m_s));
}

TEST(TransitionCriteria, CalmTrajectoryPassesEveryLimit) {
  const TransitionParams p;
  EXPECT_EQ(judge(p, {at(kH0), at(kH0 - 0.1, 0.05, 0.1, 0.01, 0.2)}), 0u);
}

TEST(TransitionCriteria, AltitudeLossAtAndPastTheLimit) {
  const TransitionParams p;  // 5 m
  EXPECT_EQ(judge(p, {at(kH0), at(kH0 - 5.0)}), 0u);  // loss 30 - 25 = 5: at the limit
  EXPECT_EQ(judge(p, {at(kH0), at(kH0 - 5.0 - 1e-6)}), std::uint32_t{kTransitionAltitude});
  // The ground fails whatever the loss limit.
  EXPECT_EQ(judge(p, {at(kH0)}, 20.0, {true, false, true, 9.0}), std::uint32_t{kTransitionAltitude});
}

TEST(TransitionCriteria, PitchAtAndPastTheLimit) {
  const TransitionParams p;  // 20 deg
  EXPECT_EQ(judge(p, {at(kH0, 0, p.max_pitch_rad)}), 0u);
  EXPECT_EQ(judge(p, {at(kH0, 0, -p.max_pitch_rad * (1 + kEps))}), std::uint32_t{kTransitionPitch});
}

TEST(TransitionCriteria, BankAtAndPastTheLimit) {
  const TransitionParams p;  // 30 deg = 0.5236 rad
  EXPECT_EQ(judge(p, {at(kH0, -p.max_bank_rad)}), 0u);
  EXPECT_EQ(judge(p, {at(kH0, p.max_bank_rad * (1 + kEps))}), std::uint32_t{kTransitionBank});
}

TEST(TransitionCriteria, HeadingAtAndPastTheLimit) {
  const TransitionParams p;  // 10 deg
  const double lim = p.max_heading_deviation_rad;
  EXPECT_EQ(judge(p, {at(kH0, 0, 0, lim)}), 0u);
  EXPECT_EQ(judge(p, {at(kH0, 0, 0, -lim * (1 + kEps))}), std::uint32_t{kTransitionHeading});
  // 360 deg - 9 deg is 9 deg off: passes (the heading is wrapped).
  EXPECT_EQ(judge(p, {at(kH0, 0, 0, 2.0 * 3.14159265358979323846 - 0.9 * lim)}), 0u);
}

TEST(TransitionCriteria, TrackAtAndPastTheLimit) {
  const TransitionParams p;  // 5 m
  EXPECT_EQ(judge(p, {at(kH0, 0, 0, 0, -5.0)}), 0u);
  EXPECT_EQ(judge(p, {at(kH0, 0, 0, 0, 5.0 + 1e-6)}), std::uint32_t{kTransitionTrack});
}

TEST(TransitionCriteria, AirspeedBelowTheStallMarginOnceWingBorne) {
  const TransitionParams p;  // 1.2 V_s = 1.2 x 11.8 = 14.16 m/s
  const double v_min = 1.2 * kVs;
  EXPECT_EQ(judge(p, {at(kH0), at(kH0)}, v_min), 0u);
  EXPECT_EQ(judge(p, {at(kH0), at(kH0)}, v_min * (1 - kEps)), std::uint32_t{kTransitionAirspeedLow});
  // Slow before the tilt completes (hover, the start) is no failure: only the first state here.
  EXPECT_EQ(judge(p, {at(kH0)}, 0.0), 0u);
  // Ratio 0: off.
  TransitionParams off = p;
  off.min_airspeed_stall_ratio = 0.0;
  EXPECT_EQ(judge(off, {at(kH0), at(kH0)}, 1.0), 0u);
}

TEST(TransitionCriteria, AirspeedAboveTheDiveSpeed) {
  const TransitionParams p;  // 1.25 x 20 m/s = 25 m/s
  EXPECT_EQ(judge(p, {at(kH0)}, 25.0), 0u);
  EXPECT_EQ(judge(p, {at(kH0)}, 25.0 * (1 + kEps)), std::uint32_t{kTransitionAirspeedHigh});
  TransitionParams off = p;
  off.max_airspeed_ratio = 0.0;
  EXPECT_EQ(judge(off, {at(kH0)}, 99.0), 0u);
}

TEST(TransitionCriteria, TargetStateWithinTheTime) {
  const TransitionParams p;  // 15 s
  EXPECT_EQ(judge(p, {at(kH0)}, 20.0, reached(15.0)), 0u);
  EXPECT_EQ(judge(p, {at(kH0)}, 20.0, reached(15.0 + 1e-6)), std::uint32_t{kTransitionNotReached});
  EXPECT_EQ(judge(p, {at(kH0)}, 20.0, {false, false, false, 30.0}),
            std::uint32_t{kTransitionNotReached});
}

TEST(TransitionCriteria, SaturationIsADiagnosticUnlessAsked) {
  TransitionParams p;  // 2 s, diagnostic
  TransitionMetrics m(kH0);
  m.observe(at(kH0), 20.0, false);
  m.saturation_time_s = 29.0;  // saturated almost throughout: no failure by default
  EXPECT_EQ(transition_failures(p, kVs, m, reached()), 0u);
  p.saturation_criterion = SaturationCriterion::limit;
  m.saturation_time_s = 2.0;  // at the limit
  EXPECT_EQ(transition_failures(p, kVs, m, reached()), 0u);
  m.saturation_time_s = 2.0 + 1e-9;
  EXPECT_EQ(transition_failures(p, kVs, m, reached()), std::uint32_t{kTransitionSaturation});
}

TEST(TransitionCriteria, DivergenceAndSeveralBitsAtOnce) {
  const TransitionParams p;
  EXPECT_EQ(judge(p, {at(kH0)}, 20.0, {false, true, false, 30.0}),
            std::uint32_t{kTransitionDiverged | kTransitionNotReached});
  // Bank 40 deg and 6 m off track in one flight: both bits.
  EXPECT_EQ(judge(p, {at(kH0, 40.0 * kDegToRad, 0, 0, 6.0)}),
            std::uint32_t{kTransitionBank | kTransitionTrack});
}

TEST(TransitionCriteria, ValidateNamesTheNewFields) {
  TransitionParams p;
  p.max_bank_rad = 0.0;
  try {
    validate(p);
    FAIL() << "a bank limit of 0 must be refused";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("transition.max_bank_deg"), std::string::npos) << e.what();
  }
  p = TransitionParams{};
  p.max_time_to_cruise_s = 0.0;
  EXPECT_THROW(validate(p), InputError);
  p = TransitionParams{};
  p.min_airspeed_stall_ratio = -1.0;
  EXPECT_THROW(validate(p), InputError);
}

}  // namespace
}  // namespace h2vtol
