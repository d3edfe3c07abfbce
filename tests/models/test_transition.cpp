// The hover-to-cruise transition (seed 6.2): the default aircraft reaches cruise within its
// limits; the schedules of eq. (39); disturbances; limits that fail say so.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include "h2vtol/models/error.hpp"
#include "h2vtol/models/transition.hpp"
#include "seed_transition_aircraft.hpp"

namespace h2vtol {
namespace {

constexpr double kPi = 3.14159265358979323846;

using testing_aircraft::seed_transition_aircraft;

struct Recorder : TransitionObserver {
  std::vector<double> t, tilt, power;
  void record(const TransitionSample& s) override {
    t.push_back(s.t_s);
    tilt.push_back(s.commands.tilt_rad[0]);
    power.push_back(s.power_W);
  }
};

TEST(Transition, DefaultReachesCruiseWithinTheLimits) {
  TransitionParams tp;
  Recorder rec;
  const TransitionResult r = simulate_transition(seed_transition_aircraft(), tp, &rec, 250);
  EXPECT_EQ(r.status, TransitionStatus::reached_cruise);
  EXPECT_TRUE(r.success());
  EXPECT_LT(r.altitude_loss_m, tp.max_altitude_loss_m);
  EXPECT_LT(r.max_pitch_rad, tp.max_pitch_rad);
  EXPECT_LE(r.saturation_time_s, tp.max_saturation_time_s);
  // Cruise is reached after the tilt completes, at the target airspeed, on the wing.
  EXPECT_GE(r.time_to_cruise_s, tp.duration_s);
  EXPECT_NEAR(r.final_airspeed_m_s, tp.target_airspeed_m_s, tp.speed_tolerance * tp.target_airspeed_m_s);
  EXPECT_GT(r.energy_J, 0.0);
  // The pitch reference ends at the full-tilt trim's alpha (eq. 40-42 with the elevator).
  EXPECT_NEAR(std::abs(r.final_state[state::theta]), r.cruise_pitch_reference_rad, 0.01);
  // The tilt followed eq. (39): 0 at the start, phi_max from t_trans on.
  EXPECT_DOUBLE_EQ(rec.tilt.front(), 0.0);
  EXPECT_NEAR(rec.tilt.back(), kPi / 2, 1e-12);
}

TEST(Transition, TiltSchedulesOfEq39AndLinear) {
  // eq. (39): phi = phi_max tau^2 (3 - 2 tau): 0, phi_max / 2 at tau = 1/2, phi_max, and a zero
  // slope at both ends (d phi / d tau = 6 phi_max tau (1 - tau)).
  const double T = 8.0, pm = kPi / 2;
  EXPECT_DOUBLE_EQ(scheduled_tilt_rad(TiltSchedule::smoothstep, pm, T, 0.0), 0.0);
  EXPECT_NEAR(scheduled_tilt_rad(TiltSchedule::smoothstep, pm, T, T / 2), pm / 2, 1e-15);
  EXPECT_NEAR(scheduled_tilt_rad(TiltSchedule::smoothstep, pm, T, T), pm, 1e-15);
  EXPECT_NEAR(scheduled_tilt_rad(TiltSchedule::smoothstep, pm, T, 0.25 * T), pm * 0.0625 * 2.5, 1e-15);
  const double h = 1e-6;
  EXPECT_LT(scheduled_tilt_rad(TiltSchedule::smoothstep, pm, T, h) / h, 1e-5);
  EXPECT_LT((pm - scheduled_tilt_rad(TiltSchedule::smoothstep, pm, T, T - h)) / h, 1e-5);
  EXPECT_DOUBLE_EQ(scheduled_tilt_rad(TiltSchedule::smoothstep, pm, T, 2 * T), pm);  // held
  EXPECT_NEAR(scheduled_tilt_rad(TiltSchedule::linear, pm, T, 0.25 * T), 0.25 * pm, 1e-15);
}

TEST(Transition, EnergyIsTheIntegralOfTheRecordedPower) {
  // Power is held over each step: E = sum P_k dt up to time_to_cruise.
  TransitionParams tp;
  tp.step_s = 5e-3;
  Recorder rec;
  const TransitionResult r = simulate_transition(seed_transition_aircraft(), tp, &rec, 1);
  double e = 0.0;
  for (size_t k = 0; k < rec.t.size(); ++k) {
    if (rec.t[k] < r.time_to_cruise_s - 1e-9) e += rec.power[k] * tp.step_s;
  }
  EXPECT_NEAR(r.energy_J, e, 1e-9 * e);
  // and the first power is the hover power of eq. (38) at the hover trim.
  EXPECT_GT(rec.power.front(), 900.0);
}

TEST(Transition, StepSizeConvergence) {
  // RK4 with the controller at 100 Hz: 1, 2 and 5 ms steps give the same transition to 0.1 % in
  // energy and time to cruise (README), and the same maximum pitch to 1 %.
  TransitionParams a;
  a.step_s = 1e-3;
  const TransitionResult ra = simulate_transition(seed_transition_aircraft(), a);
  for (double step : {2e-3, 5e-3}) {
    TransitionParams b;
    b.step_s = step;
    const TransitionResult rb = simulate_transition(seed_transition_aircraft(), b);
    EXPECT_NEAR(rb.energy_J, ra.energy_J, 1e-3 * ra.energy_J) << step;
    EXPECT_NEAR(rb.time_to_cruise_s, ra.time_to_cruise_s, 1e-3 * ra.time_to_cruise_s) << step;
    EXPECT_NEAR(rb.max_pitch_rad, ra.max_pitch_rad, 0.01 * ra.max_pitch_rad) << step;
  }
}

TEST(Transition, TooFastATiltOrTooHeavyAnAircraftFailsAndSaysSo) {
  TransitionParams fast;
  fast.step_s = 5e-3;
  fast.duration_s = 1.0;  // rotors horizontal before the wing can lift: the allocator saturates
  fast.saturation_criterion = SaturationCriterion::limit;  // a diagnostic by default (issue 16)
  const TransitionResult r = simulate_transition(seed_transition_aircraft(), fast);
  EXPECT_FALSE(r.success());
  EXPECT_TRUE(r.failures & kTransitionSaturation);
  EXPECT_GT(r.saturation_time_s, fast.max_saturation_time_s);
  TransitionParams tp;
  tp.step_s = 5e-3;
  // 14 kg: 137 N of weight against the 4 x 36 = 144 N the rotors give with the moments balanced
  // (thrust_capacity.hpp): the allocator saturates for seconds, yet the flight's consequences
  // stay within the limits, so it succeeds under the default (consequence) criteria and fails
  // only when the saturation is made a limit (issue 16).
  const TransitionResult heavy = simulate_transition(seed_transition_aircraft(14.0), tp);
  EXPECT_TRUE(heavy.success()) << transition_status_name(heavy.status);
  EXPECT_GT(heavy.saturation_time_s, tp.max_saturation_time_s);
  TransitionParams limit = tp;
  limit.saturation_criterion = SaturationCriterion::limit;
  const TransitionResult heavy_limit = simulate_transition(seed_transition_aircraft(14.0), limit);
  EXPECT_EQ(heavy_limit.failures, std::uint32_t{kTransitionSaturation});
  // 17.5 kg: 172 N of weight, far above the 144 N: it cannot hold its height while balanced.
  const TransitionResult heavier = simulate_transition(seed_transition_aircraft(17.5), tp);
  EXPECT_FALSE(heavier.success());
  EXPECT_TRUE(heavier.failures & kTransitionAltitude) << transition_status_name(heavier.status);
}

TEST(Transition, GustsAndWindActOnTheAircraft) {
  TransitionParams calm;
  calm.step_s = 5e-3;
  const TransitionResult c = simulate_transition(seed_transition_aircraft(), calm);
  // A 3 m/s downdraft at t = 4 s pushes the aircraft down: more altitude lost than in calm air.
  TransitionParams down = calm;
  down.gust.amplitude_m_s = -3.0;
  down.gust.start_s = 4.0;
  const TransitionResult d = simulate_transition(seed_transition_aircraft(), down);
  EXPECT_GT(d.altitude_loss_m, c.altitude_loss_m + 0.05);
  // An updraft carries part of the weight while it lasts (the altitude hold throttles back):
  // less energy than in calm air, and more in the downdraft.
  TransitionParams up = down;
  up.gust.amplitude_m_s = 3.0;
  EXPECT_LT(simulate_transition(seed_transition_aircraft(), up).energy_J, c.energy_J);
  EXPECT_GT(d.energy_J, c.energy_J);
  // A 5 m/s headwind gives airspeed before ground speed: cruise airspeed is reached sooner.
  TransitionParams head = calm;
  head.wind = steady_wind_from(5.0, 0.0);  // heading north, wind from the north
  EXPECT_LT(simulate_transition(seed_transition_aircraft(), head).time_to_cruise_s, c.time_to_cruise_s);
}

TEST(Transition, TurbulenceIsSeededAndChangesTheFlight) {
  TransitionParams tp;
  tp.step_s = 5e-3;
  tp.turbulence = true;
  tp.dryden = dryden_low_altitude(30.0, 7.7);
  tp.turbulence_seed = 7;
  const TransitionResult a = simulate_transition(seed_transition_aircraft(), tp);
  const TransitionResult b = simulate_transition(seed_transition_aircraft(), tp);
  EXPECT_EQ(a.energy_J, b.energy_J);  // bit for bit
  EXPECT_EQ(a.altitude_gain_m, b.altitude_gain_m);
  tp.turbulence_seed = 8;
  const TransitionResult c = simulate_transition(seed_transition_aircraft(), tp);
  EXPECT_NE(a.energy_J, c.energy_J);
}

TEST(Transition, BadParametersNameTheField) {
  TransitionParams tp;
  tp.duration_s = 0.0;
  try {
    simulate_transition(seed_transition_aircraft(), tp);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("transition.duration_s"), std::string::npos) << e.what();
  }
  TransitionParams slow;
  slow.gains.control_rate_Hz = 2000.0;  // faster than the 1 ms step
  EXPECT_THROW(simulate_transition(seed_transition_aircraft(), slow), InputError);
}

}  // namespace
}  // namespace h2vtol

namespace h2vtol {
namespace {

TEST(Transition, AnAircraftThatCannotHoldItsHeightStopsAtTheGround) {
  // 21 kg on rotors of 5 x 36 N = 180 N < 206 N: it sinks (about 20 m before the wing takes
  // over); started 10 m up, the flight ends at h = 0.
  TransitionParams tp;
  tp.step_s = 5e-3;
  tp.altitude_m = 10.0;
  const TransitionResult r = simulate_transition(seed_transition_aircraft(21.0), tp);
  EXPECT_TRUE(r.hit_ground) << transition_status_name(r.status);
  EXPECT_TRUE(r.failures & kTransitionAltitude);
  EXPECT_EQ(r.status, TransitionStatus::altitude_loss_exceeded);
  EXPECT_NEAR(r.altitude_loss_m, tp.altitude_m, 1.0);  // stopped within a step of the ground
  EXPECT_LT(r.simulated_s, tp.max_time_s);
}

}  // namespace
}  // namespace h2vtol
