// The back-transition and landing (issue 16 item 3, back_transition.hpp): in calm air the
// aircraft reaches hover within the limits and lands below the sink-rate limit; the landing's
// criteria on their bits; step-size convergence; the phases; bad fields named.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <string>
#include <vector>

#include "h2vtol/models/back_transition.hpp"
#include "h2vtol/models/controls.hpp"
#include "h2vtol/models/error.hpp"

namespace h2vtol {
namespace {

constexpr double kPiB = 3.14159265358979323846;
constexpr double kDegB = kPiB / 180.0;

// The seed's layout and wing (13.2.1) with the issue-16 controls at the study's defaults
// (engine/study/study.hpp): elevator -1 /rad, ailerons and rudder of the Aerosonde (+-25 deg),
// differential tilt +-5 deg, rate damping estimated from the geometry (controls.hpp), C_Q from
// the rotor (controls.hpp: 0.082 for this rotor).
AircraftDynamicsParams landing_aircraft() {
  AircraftDynamicsParams p;
  p.body.mass_kg = 9.78;
  p.body.inertia_kg_m2 = Eigen::Vector3d(1.56, 1.20, 2.44).asDiagonal();
  p.density_kg_m3 = 1.225;
  p.rotor_disk_area_m2 = kPiB * 0.25 * 0.25;
  p.max_thrust_N = 36.0;
  p.figure_of_merit = 0.75;
  p.motor_efficiency = 0.85;
  p.avionics_power_W = 20.0;
  const double c_q = derived_torque_coefficient(36.0, 1.225, p.rotor_disk_area_m2, 0.75, 140.0);
  p.geometry = seed_layout(0.6, -0.4, 0.8, 0.25, c_q);
  p.aero = {0.8, 2.0, 0.4, 0.0, 2 * kPiB / 1.4, 0.025, 0.05, -0.05, -0.5, 0.05};
  p.aero.max_lift_coefficient = 1.4;
  p.aero.elevator_pitch_moment_per_rad = -1.0;
  p.aero.elevator_max_rad = 25.0 * kDegB;
  p.aero.aileron_roll_moment_per_rad = 0.08;
  p.aero.aileron_yaw_moment_per_rad = 0.06;
  p.aero.aileron_max_rad = 25.0 * kDegB;
  p.aero.rudder_yaw_moment_per_rad = -0.032;
  p.aero.rudder_roll_moment_per_rad = 0.105;
  p.aero.rudder_max_rad = 25.0 * kDegB;
  p.aero.roll_damping = estimated_roll_damping(p.aero.lift_slope_per_rad);
  p.aero.pitch_damping = estimated_pitch_damping(p.aero.pitch_moment_alpha, 1.0, 0.4);
  p.aero.yaw_damping = estimated_yaw_damping(p.aero.yaw_moment_beta, 1.0, 2.0);
  p.max_differential_tilt_rad = 5.0 * kDegB;
  return p;
}

struct Recorder : TransitionObserver {
  std::vector<double> t, tilt, h;
  void record(const TransitionSample& s) override {
    t.push_back(s.t_s);
    tilt.push_back(s.commands.tilt_rad[0]);
    h.push_back(-s.x[state::z_E]);
  }
};

TransitionParams back_params(double altitude_m = 30.0) {
  TransitionParams tp;
  tp.phase = TransitionPhase::back;
  tp.altitude_m = altitude_m;
  return tp;
}

// Calm air from the full-tilt cruise trim at 20 m/s, 30 m: hover within max_time_to_hover_s and
// a touchdown below the sink-rate limit, within every consequence limit.
TEST(BackTransition, CalmAirReachesHoverAndLandsWithinTheLimits) {
  const TransitionParams tp = back_params();
  Recorder rec;
  const TransitionFlight f = simulate_transition_flight(landing_aircraft(), tp, &rec, 100);
  const BackTransitionResult& r = f.back;
  EXPECT_EQ(f.failures, 0u) << r.failures;
  EXPECT_TRUE(r.reached_hover);
  EXPECT_TRUE(r.touched_down);
  EXPECT_FALSE(r.hit_ground_early);
  // Hover needs the tilt back: not before t_b = duration_s (8 s) after the cruise hold.
  EXPECT_GE(r.time_to_hover_s, tp.duration_s);
  EXPECT_LE(r.time_to_hover_s, tp.landing.max_time_to_hover_s);
  EXPECT_LT(r.touchdown_sink_rate_m_s, tp.landing.max_touchdown_sink_rate_m_s);
  EXPECT_LT(r.touchdown_ground_speed_m_s, tp.landing.max_touchdown_ground_speed_m_s);
  // The descent tracks the ramp h_ref with its rate fed forward: the error of a critically damped
  // loop (k_h = 4 / s^2, c_h = 4 / s: both poles at -2 / s) decays as (1 + 2t) e^(-2t), and the
  // final descent lasts final_altitude_m / final_descent_rate_m_s = 12 s: at contact the sink
  // rate is the commanded 0.5 m/s (to (1 + 24) e^-24 ~ 1e-9 of the 0.5 m/s rate step, plus the
  // 100 Hz hold).
  EXPECT_NEAR(r.touchdown_sink_rate_m_s, tp.landing.final_descent_rate_m_s, 1e-3);
  // The time of the descent: (h_0 - h_f) / v_d + h_f / v_f = 24 + 12 s after hover (+ hold_s,
  // the hover hold before the descent), to the loop's lag (2 / omega = 1 s for the ramp's start).
  const double descent = (tp.altitude_m - tp.landing.final_altitude_m) / tp.landing.descent_rate_m_s +
                         tp.landing.final_altitude_m / tp.landing.final_descent_rate_m_s;
  EXPECT_NEAR(r.touchdown_time_s - (tp.landing.cruise_hold_s + r.time_to_hover_s + tp.hold_s), descent, 1.0);
  EXPECT_LT(r.altitude_loss_m, tp.max_altitude_loss_m);
  EXPECT_LT(r.max_pitch_rad, tp.max_pitch_rad);
  EXPECT_LT(r.max_bank_rad, tp.max_bank_rad);
  EXPECT_GT(r.energy_J, 0.0);
  // The tilt: phi_max through the cruise hold, back to 0 by t_c + t_b (eq. 39 reversed).
  EXPECT_NEAR(rec.tilt.front(), kPiB / 2, 1e-12);
  for (size_t k = 0; k < rec.t.size(); ++k) {
    if (rec.t[k] >= tp.landing.cruise_hold_s + tp.duration_s) {
      EXPECT_DOUBLE_EQ(rec.tilt[k], 0.0);
    }
    if (rec.t[k] <= tp.landing.cruise_hold_s) {
      EXPECT_DOUBLE_EQ(rec.tilt[k], kPiB / 2);
    }
  }
}

// The tilt back at mid-schedule: phi_max - phi_39(t_b / 2) = phi_max / 2.
TEST(BackTransition, TheTiltFollowsEq39Reversed) {
  TransitionParams tp = back_params(10.0);
  tp.landing.back_duration_s = 6.0;
  Recorder rec;
  simulate_transition_flight(landing_aircraft(), tp, &rec, 1);
  const double t_mid = tp.landing.cruise_hold_s + 3.0;
  int found = 0;
  for (size_t k = 0; k < rec.t.size(); ++k) {
    if (std::abs(rec.t[k] - t_mid) < 1e-9) {
      EXPECT_NEAR(rec.tilt[k], kPiB / 4, 1e-12);
      ++found;
    }
  }
  EXPECT_EQ(found, 1);
}

// Step-size convergence, 4, 2 and 1 ms (controller at 100 Hz in each): the hover and the contact
// are found at the steps, so each time is late by at most one step, and two runs differ by at
// most the sum of their steps plus the integration error (RK4: O(dt^4), far below). The sink
// rate at contact is the settled descent's in each (the test above), so it agrees to 1e-4 m/s.
// The differences shrink with the step: |4 - 2| <= 6 ms, |2 - 1| <= 3 ms.
TEST(BackTransition, StepSizeConvergence) {
  std::vector<BackTransitionResult> r;
  for (double step : {4e-3, 2e-3, 1e-3}) {
    TransitionParams tp = back_params(10.0);
    tp.step_s = step;
    r.push_back(simulate_transition_flight(landing_aircraft(), tp).back);
    EXPECT_EQ(r.back().failures, 0u) << step;
  }
  EXPECT_LE(std::abs(r[0].time_to_hover_s - r[1].time_to_hover_s), 6e-3 + 1e-9);
  EXPECT_LE(std::abs(r[1].time_to_hover_s - r[2].time_to_hover_s), 3e-3 + 1e-9);
  EXPECT_LE(std::abs(r[0].touchdown_time_s - r[1].touchdown_time_s), 6e-3 + 1e-9);
  EXPECT_LE(std::abs(r[1].touchdown_time_s - r[2].touchdown_time_s), 3e-3 + 1e-9);
  EXPECT_LE(std::abs(r[1].touchdown_sink_rate_m_s - r[2].touchdown_sink_rate_m_s), 1e-4);
  EXPECT_LE(std::abs(r[1].touchdown_ground_speed_m_s - r[2].touchdown_ground_speed_m_s), 1e-3);
  // The altitude loss (a maximum over the flight): to 1 cm between 2 and 1 ms, no worse than 4-2.
  const double d42 = std::abs(r[0].altitude_loss_m - r[1].altitude_loss_m);
  const double d21 = std::abs(r[1].altitude_loss_m - r[2].altitude_loss_m);
  EXPECT_LE(d21, 0.01);
  EXPECT_LE(d21, d42 + 1e-6);
}

// The landing's limits set their bits: a sink-rate limit below the commanded 0.5 m/s, a
// ground-speed limit of 1 mm/s (the contact drifts by a few cm/s), a hover time below t_b.
TEST(BackTransition, LandingLimitsSetTheirBits) {
  TransitionParams tp = back_params(10.0);
  tp.landing.max_touchdown_sink_rate_m_s = 0.4;
  tp.landing.max_touchdown_ground_speed_m_s = 1e-3;
  tp.landing.max_time_to_hover_s = tp.duration_s - 1.0;
  const BackTransitionResult r = simulate_transition_flight(landing_aircraft(), tp).back;
  EXPECT_TRUE(r.touched_down);
  EXPECT_EQ(r.failures, static_cast<std::uint32_t>(kTransitionTouchdownSink | kTransitionTouchdownSpeed |
                                                   kTransitionHoverNotReached));
  // Too short a flight: no touchdown.
  TransitionParams shortf = back_params(10.0);
  shortf.landing.landing_max_time_s = 15.0;
  const BackTransitionResult s = simulate_transition_flight(landing_aircraft(), shortf).back;
  EXPECT_FALSE(s.touched_down);
  EXPECT_TRUE(s.failures & kTransitionNoTouchdown);
  EXPECT_DOUBLE_EQ(s.touchdown_time_s, 15.0);
}

// Both: the forward transition as simulate_transition flies it (bit for bit), then the back-
// transition from its last state, at its last time.
TEST(BackTransition, BothFliesTheForwardTransitionThenLands) {
  TransitionParams tp = back_params(10.0);
  tp.phase = TransitionPhase::both;
  Recorder rec;
  const TransitionFlight f = simulate_transition_flight(landing_aircraft(), tp, &rec, 50);
  TransitionParams fwd = tp;
  fwd.phase = TransitionPhase::forward;
  const TransitionResult alone = simulate_transition(landing_aircraft(), fwd);
  EXPECT_EQ(f.forward.time_to_cruise_s, alone.time_to_cruise_s);
  EXPECT_EQ(f.forward.energy_J, alone.energy_J);
  EXPECT_EQ(f.forward.failures, 0u);
  EXPECT_EQ(f.back.failures, 0u);
  EXPECT_EQ(f.failures, 0u);
  EXPECT_TRUE(f.back.touched_down);
  // The recorded time runs on through both flights: the tilt goes 0 -> phi_max -> 0.
  EXPECT_NEAR(rec.tilt.front(), 0.0, 1e-12);
  EXPECT_NEAR(rec.tilt.back(), 0.0, 1e-12);
  EXPECT_GT(rec.t.back(), alone.simulated_s + f.back.touchdown_time_s - 0.1);
  // The forward phase alone: no back-transition flown.
  const TransitionFlight only = simulate_transition_flight(landing_aircraft(), fwd);
  EXPECT_EQ(only.back.steps, 0);
  EXPECT_EQ(only.failures, alone.failures);
}

TEST(BackTransition, BadFieldsAreNamed) {
  auto field_of = [](LandingParams lp) {
    try {
      validate(lp);
    } catch (const InputError& e) {
      return std::string(e.field());
    }
    return std::string("none");
  };
  LandingParams lp;
  EXPECT_EQ(field_of(lp), "none");
  lp.descent_rate_m_s = 0.0;
  EXPECT_EQ(field_of(lp), "transition.descent_rate_m_s");
  lp = LandingParams{};
  lp.final_descent_rate_m_s = -1.0;
  EXPECT_EQ(field_of(lp), "transition.final_descent_rate_m_s");
  lp = LandingParams{};
  lp.max_touchdown_sink_rate_m_s = NAN;
  EXPECT_EQ(field_of(lp), "transition.max_touchdown_sink_rate_m_s");
  lp = LandingParams{};
  lp.back_duration_s = -2.0;
  EXPECT_EQ(field_of(lp), "transition.back_duration_s");
  lp = LandingParams{};
  lp.landing_max_time_s = 0.0;
  EXPECT_EQ(field_of(lp), "transition.landing_max_time_s");
}

}  // namespace
}  // namespace h2vtol
