// Sizing consistent with the trim (issue 16 item 5, engine/evaluation/hover_split.hpp), and the
// transition's consequence margins (issue 16 item 2, criteria.hpp) against its failure bits.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "h2vtol/engine/evaluation/criteria.hpp"
#include "h2vtol/engine/evaluation/design.hpp"
#include "h2vtol/engine/evaluation/hover_split.hpp"
#include "h2vtol/models/constants.hpp"
#include "h2vtol/models/error.hpp"
#include "h2vtol/models/trim.hpp"

namespace h2vtol {
namespace {

const std::string kTransition = std::string(H2VTOL_SOURCE_DIR) + "/studies/transition.toml";

TEST(HoverSplit, TrimmedHoverPowerIsTheSumOfTheRotorsPowers) {
  const Study s = load_study(kTransition, {{"rotor.hover_thrust_split", "trimmed"}});
  const SizedDesign d = size_study(s);
  ASSERT_EQ(d.result.status, SizingStatus::converged);
  const double m = d.result.masses.total_kg;
  // The hover trim at the sized mass and T_max (no wing download in this study: thrust = m g).
  const AircraftDynamicsParams model = flight_model(s, m);
  std::array<double, kRotorCount> lo{}, hi{};
  hi.fill(d.result.aircraft.rotor.max_thrust_N);
  const HoverTrim t = trim_hover(model.geometry, m, lo, hi);
  ASSERT_EQ(t.status, TrimStatus::trimmed);
  // eq. (38): P = sum_i T_i^(3/2) / (eta_m FM) sqrt(1 / (2 rho A)) + P_av.
  const RotorParams& r = s.aircraft.rotor;
  const double rho = model.density_kg_m3, area = kPi * r.radius_m * r.radius_m;
  double p38 = 0.0;
  for (double T : t.thrust_N) p38 += std::pow(T, 1.5) * std::sqrt(1.0 / (2.0 * rho * area));
  p38 = p38 / (r.motor_efficiency * r.figure_of_merit) + s.aircraft.avionics_power_W;
  EXPECT_NEAR(d.result.mission.hover_power_W, p38, 1e-9 * p38);
  // The trim is unequal (3-vs-2 spin): more power than the equal split at the same mass.
  const SizedDesign equal = size_study(load_study(kTransition));
  EXPECT_GT(d.result.mission.hover_power_W / std::pow(m, 1.5),
            equal.result.mission.hover_power_W / std::pow(equal.result.masses.total_kg, 1.5));
  // The shares sum to 1 and the factor sqrt(5) sum s_i^(3/2) is > 1 (convexity).
  const HoverThrustShares sh = trimmed_hover_shares(s);
  double sum = 0.0;
  for (double x : sh.share) sum += x;
  EXPECT_NEAR(sum, 1.0, 1e-12);
  EXPECT_GT(sh.power_factor, 1.0);
}

TEST(HoverSplit, EqualSplitIsTheDefaultAndTrimmedNeedsTheSeedLayout) {
  const Study s = load_study(kTransition);
  EXPECT_EQ(s.aircraft.rotor.hover_thrust_split, HoverThrustSplit::equal);
  AircraftParams storage;
  EXPECT_EQ(&hover_split_aircraft(s, storage), &s.aircraft);  // no copy, factor 1
  EXPECT_EQ(s.aircraft.rotor.hover_split_power_factor, 1.0);
  Study multi = load_study(kTransition, {{"rotor.hover_thrust_split", "trimmed"}});
  multi.aircraft.rotor.layout = RotorLayout::multirotor;
  EXPECT_THROW(trimmed_hover_shares(multi), InputError);
}

TEST(HoverSplit, UsableThrustToWeightIsFourRotorsOverTheWeight) {
  // The seed layout with x_f = -x_r (studies/transition.toml): the yaw balance caps the
  // collective thrust at 4 T_max (tests/models/test_thrust_capacity.cpp), so the usable T/W is
  // 4 T_max / (m g), 4/5 of eq. (82)'s.
  const Study s = load_study(kTransition);
  const SizedDesign d = size_study(s);
  const double m = d.result.masses.total_kg, t_max = d.result.aircraft.rotor.max_thrust_N;
  const double usable = usable_thrust_to_weight(s, d.result.aircraft, m);
  EXPECT_NEAR(usable, 4.0 * t_max / (m * kGravity_m_s2), 1e-9);
  EXPECT_NEAR(usable / d.result.metrics.thrust_to_weight, 0.8, 1e-9);
  Study multi = s;
  multi.aircraft.rotor.layout = RotorLayout::multirotor;
  EXPECT_EQ(usable_thrust_to_weight(multi, d.result.aircraft, m), -1.0);
}

// A transition result with the given extremes, judged by the model's bits (transition_failures)
// and by the engine's margins: each margin < 0 exactly when its bit is set.
struct Judged {
  CriteriaResult c;
  std::uint32_t bits;
};
Judged judge(const TransitionParams& p, const TransitionMetrics& m, const TransitionEnd& end) {
  TransitionResult r;
  r.altitude_loss_m = m.altitude_loss_m;
  r.max_pitch_rad = m.max_pitch_rad;
  r.saturation_time_s = m.saturation_time_s;
  r.max_bank_rad = m.max_bank_rad;
  r.max_heading_deviation_rad = m.max_heading_deviation_rad;
  r.max_track_deviation_m = m.max_track_deviation_m;
  r.min_wingborne_airspeed_m_s = m.min_wingborne_airspeed_m_s;
  r.max_airspeed_m_s = m.max_airspeed_m_s;
  r.stall_speed_m_s = 11.8;
  r.hit_ground = end.hit_ground;
  r.time_to_cruise_s = end.time_to_cruise_s;
  r.simulated_s = 20.0;  // past duration_s (8 s): wing-borne steps were flown
  r.failures = transition_failures(p, r.stall_speed_m_s, m, end);
  return {evaluate_transition_criteria(p, r), r.failures};
}

double margin(const Judged& j, TransitionCriterion c) { return j.c.margin[static_cast<int>(c)]; }

TEST(TransitionMargins, EachMarginAtAndPastItsLimit) {
  const TransitionParams p;
  TransitionMetrics m(30.0);
  m.min_wingborne_airspeed_m_s = 20.0;
  m.max_airspeed_m_s = 20.0;
  const TransitionEnd ok{true, false, false, 9.0};
  // Calm: every margin >= 0; saturation a diagnostic (+inf), limit state the smallest.
  Judged j = judge(p, m, ok);
  EXPECT_EQ(j.bits, 0u);
  EXPECT_EQ(j.c.failures, 0u);
  EXPECT_TRUE(std::isinf(margin(j, TransitionCriterion::saturation_time)));
  // Reached at 9 s of 15: (15 - 9) / 15 = 0.4; airspeed 20 of 25: 0.2; wing-borne 20 against
  // 1.2 x 11.8 = 14.16: (20 - 14.16) / 14.16.
  EXPECT_NEAR(margin(j, TransitionCriterion::reached), 0.4, 1e-12);
  EXPECT_NEAR(margin(j, TransitionCriterion::airspeed_high), 0.2, 1e-12);
  EXPECT_NEAR(margin(j, TransitionCriterion::airspeed_low), (20.0 - 14.16) / 14.16, 1e-12);
  EXPECT_NEAR(j.c.limit_state(), 0.2, 1e-12);  // bank, heading, track, altitude, pitch: 1
  struct Case {
    TransitionCriterion c;
    std::uint32_t file_bit;
    void (*at)(TransitionMetrics&, const TransitionParams&, double);
  };
  const Case cases[] = {
      {TransitionCriterion::altitude_loss, kFailTransitionAltitude,
       [](TransitionMetrics& x, const TransitionParams& q, double f) { x.altitude_loss_m = q.max_altitude_loss_m * f; }},
      {TransitionCriterion::pitch, kFailTransitionPitch,
       [](TransitionMetrics& x, const TransitionParams& q, double f) { x.max_pitch_rad = q.max_pitch_rad * f; }},
      {TransitionCriterion::bank, kFailTransitionBank,
       [](TransitionMetrics& x, const TransitionParams& q, double f) { x.max_bank_rad = q.max_bank_rad * f; }},
      {TransitionCriterion::heading, kFailTransitionHeading,
       [](TransitionMetrics& x, const TransitionParams& q, double f) {
         x.max_heading_deviation_rad = q.max_heading_deviation_rad * f;
       }},
      {TransitionCriterion::track, kFailTransitionTrack,
       [](TransitionMetrics& x, const TransitionParams& q, double f) { x.max_track_deviation_m = q.max_track_deviation_m * f; }},
      {TransitionCriterion::airspeed_high, kFailTransitionAirspeedHigh,
       [](TransitionMetrics& x, const TransitionParams& q, double f) {
         x.max_airspeed_m_s = q.max_airspeed_ratio * q.target_airspeed_m_s * f;
       }},
      // A lower limit: "past" is below it (f = 1 + eps gives 1 - eps of the limit).
      {TransitionCriterion::airspeed_low, kFailTransitionAirspeedLow,
       [](TransitionMetrics& x, const TransitionParams& q, double f) {
         x.min_wingborne_airspeed_m_s = q.min_airspeed_stall_ratio * 11.8 * (2.0 - f);
       }},
  };
  for (const Case& k : cases) {
    TransitionMetrics at = m, past = m;
    k.at(at, p, 1.0);
    k.at(past, p, 1.0 + 1e-9);
    const Judged a = judge(p, at, ok), b = judge(p, past, ok);
    const int i = static_cast<int>(k.c);
    EXPECT_NEAR(margin(a, k.c), 0.0, 1e-12) << transition_criterion_name(i);
    EXPECT_EQ(a.c.failures, 0u) << transition_criterion_name(i);
    EXPECT_LT(margin(b, k.c), 0.0) << transition_criterion_name(i);
    EXPECT_EQ(b.c.failures, k.file_bit) << transition_criterion_name(i);
    EXPECT_LT(b.c.limit_state(), 0.0) << transition_criterion_name(i);
  }
  // Time: at 15 s margin 0, later < 0; never reached -kMarginlessFailure.
  EXPECT_NEAR(margin(judge(p, m, {true, false, false, 15.0}), TransitionCriterion::reached), 0.0, 1e-15);
  const Judged late = judge(p, m, {true, false, false, 15.0 + 1e-6});
  EXPECT_LT(margin(late, TransitionCriterion::reached), 0.0);
  EXPECT_EQ(late.c.failures, std::uint32_t{kFailTransitionNotReached});
  EXPECT_EQ(margin(judge(p, m, {false, false, false, 30.0}), TransitionCriterion::reached),
            -kMarginlessFailure);
  // Saturation as a limit: (2 - 3) / 2 = -0.5 and its bit.
  TransitionParams lim = p;
  lim.saturation_criterion = SaturationCriterion::limit;
  TransitionMetrics sat = m;
  sat.saturation_time_s = 3.0;
  const Judged s = judge(lim, sat, ok);
  EXPECT_NEAR(margin(s, TransitionCriterion::saturation_time), -0.5, 1e-15);
  EXPECT_EQ(s.c.failures, std::uint32_t{kFailTransitionSaturation});
  EXPECT_EQ(judge(p, sat, ok).c.failures, 0u);  // the default: a diagnostic
}

TEST(TransitionMargins, NamesOfTheNewCriteriaAndBits) {
  EXPECT_EQ(transition_criterion_name(static_cast<int>(TransitionCriterion::bank)), "transition_bank");
  EXPECT_EQ(transition_criterion_name(static_cast<int>(TransitionCriterion::airspeed_high)),
            "transition_airspeed_high");
  EXPECT_EQ(failure_bit_name(17), "transition_bank");
  EXPECT_EQ(failure_bit_name(21), "transition_airspeed_high");
  EXPECT_EQ(listed_failure_bits(false), 17);  // the other kinds' files keep their 17 bits
  EXPECT_EQ(listed_failure_bits(true), kFailureBitCount);
}

}  // namespace
}  // namespace h2vtol
