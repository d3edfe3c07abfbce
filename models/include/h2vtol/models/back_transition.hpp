#pragma once
// The back-transition and landing (issue 16 item 3; beyond the seed, which flies hover-to-cruise
// only), flown by the forward transition's controller (transition.hpp: the same dynamic
// inversion, allocator and actuators), and the flight of a transition study's phase
// (transition.phase: forward, back, both). Parameters, defaults and their sources: landing.hpp.
//
// The flight, from its start t_0 (local time tau = t - t_0):
// 1. cruise hold, tau < t_c (LandingParams::cruise_hold_s): full tilt, V_ref = V_target;
// 2. back-transition, t_c <= tau < t_c + t_b - s_0: rotors 1-3 at
//    phi(tau) = phi_max - phi_39(tau - t_c + s_0) (eq. 39 reversed; t_b = back_duration_s, or
//    duration_s when 0; s_0 = 0 from full tilt, else where the reversed schedule gives the
//    start's tilt: BackFlightStart), pitch reference
//    theta_cruise phi / phi_max, ground speed reference 0 (the aircraft stops over the ground,
//    not in the moving air; the controller's clamp a_max bounds the deceleration), pitch for speed as the tilt comes back (transition_control.hpp); the wing's
//    share of the altitude (pitch for altitude) goes away by itself as the airspeed drops below
//    wing_borne_full V_s;
// 3. hover: once the tilt is back (tau >= t_c + t_b - s_0) and the horizontal ground speed is within
//    speed_tolerance x V_target, held for hold_s: hover reached (time_to_hover_s from t_c);
// 4. descent: h_ref falls at descent_rate_m_s, below final_altitude_m at final_descent_rate_m_s
//    (and on below 0), the controller given dh_ref/dt as well, to touchdown at h = 0.
// The altitude reference is transition.altitude_m (h_0) until the descent. The consequence
// criteria (transition_criteria.hpp) apply to the whole flight with the altitude loss taken
// relative to the commanded profile, max(h_ref - h), and the wing-borne airspeed minimum while
// the tilt is full (the cruise hold); the new ones: hover reached within max_time_to_hover_s,
// touchdown (within LandingParams::landing_max_time_s), the sink rate -dh/dt and the ground speed
// |v_E,xy| at contact within their limits. Reaching the ground before the descent is an
// altitude failure.
#include <cstdint>

#include "h2vtol/models/landing.hpp"
#include "h2vtol/models/transition.hpp"

namespace h2vtol {

// Throws InputError naming the field (transition.descent_rate_m_s > 0, ...).
void validate(const LandingParams& params);

struct BackTransitionResult {
  std::uint32_t failures = 0;  // TransitionFailure bits (transition.hpp)
  bool success() const { return failures == 0; }
  bool reached_hover = false;
  double time_to_hover_s = 0.0;      // from the start of the back-transition (landing_max_time_s if never)
  bool touched_down = false;
  double touchdown_time_s = 0.0;     // from the start of this flight (landing_max_time_s if never)
  double touchdown_sink_rate_m_s = 0.0;     // -dh/dt at contact (0 without a touchdown)
  double touchdown_ground_speed_m_s = 0.0;  // |v_E,xy| at contact (0 without a touchdown)
  double touchdown_attitude_rad = 0.0;      // max(|phi|, |theta|) at contact
  double energy_J = 0.0;             // electrical energy of the whole flight
  double altitude_loss_m = 0.0;      // max(h_ref - h) over the flight, >= 0
  double altitude_gain_m = 0.0;      // max(h - h_ref), >= 0
  double max_pitch_rad = 0.0;
  double max_bank_rad = 0.0;
  double max_heading_deviation_rad = 0.0;
  double max_track_deviation_m = 0.0;
  double max_airspeed_m_s = 0.0;
  double saturation_time_s = 0.0;
  double stall_speed_m_s = 0.0;
  bool hit_ground_early = false;     // h = 0 before the descent
  // A motor failure that happened in this flight (rotor 0: none; one carried from the forward
  // flight is the forward's): its time on the flight's clock (t0 + tau) and phase.
  int failed_rotor = 0;
  double failure_time_s = 0.0;
  FailurePhase failure_phase = FailurePhase::none;
  double simulated_s = 0.0;          // of this flight
  long steps = 0;
  State12 final_state = State12::Zero();
};

// Where a back flight starts: the state at time t0_s (the gust's clock), the common tilt of
// rotors 1-3 there (the reversed schedule is entered where it gives this tilt: phi_max after
// cruise, less after a forward flight that gave up mid-tilt, 0 from a hover), the cruise hold
// before the tilt comes back (0: none), and a motor failure (rotor 0: none) with its times from
// this flight's start: failure_s (-infinity: failed before it, in the forward flight) and
// known_s (the controller knows from then: the rotor's bounds [0, 0]). tilt_thrust_N: the
// controller's last min T cos(delta) of rotors 2-3, the differential tilt's first bound
// (transition_control.hpp; < 0: the full-tilt cruise trim's min(T_2, T_3)).
struct BackFlightStart {
  State12 state = State12::Zero();
  double t0_s = 0.0;
  double tilt_rad = 0.0;
  double tilt_thrust_N = -1.0;
  double cruise_hold_s = 0.0;
  int failed_rotor = 0;
  double failure_s = 0.0;
  double known_s = 0.0;
};
// Phase back: from the cruise trim (cruise_trim_state) at full tilt, landing.cruise_hold_s held,
// params.failure's time from this flight's start (whatever its reference).
BackFlightStart back_flight_from_cruise(const AircraftDynamicsParams& aircraft,
                                        const TransitionParams& params);
// Phase both, and the emergency landing of failure_flight.hpp: from the forward flight's last
// state, time and tilt; the cruise hold only when the forward flight reached cruise; its failure
// carried (already failed), or params.failure's when its reference is back_start.
BackFlightStart back_flight_after(const TransitionParams& params, const TransitionResult& forward);

// The back-transition and landing from `start` (the Dryden stream is seeded with
// params.turbulence_seed + 1 so that "both" does not replay the forward flight's). The observer
// gets t0 + tau.
BackTransitionResult simulate_back_transition(const AircraftDynamicsParams& aircraft,
                                              const TransitionParams& params,
                                              const BackFlightStart& start,
                                              TransitionObserver* observer = nullptr,
                                              int record_every = 10);
// The same from the state x0 at time t0 at full tilt with landing.cruise_hold_s, no failure.
BackTransitionResult simulate_back_transition(const AircraftDynamicsParams& aircraft,
                                              const TransitionParams& params, const State12& x0,
                                              double t0, TransitionObserver* observer = nullptr,
                                              int record_every = 10);
// The full-tilt cruise trim at the target airspeed as a state at altitude_m, heading north
// (level flight: theta = alpha), in the steady wind.
State12 cruise_trim_state(const AircraftDynamicsParams& aircraft, const TransitionParams& params);

// The flight of params.phase: forward (simulate_transition alone), back (from the cruise trim:
// back_flight_from_cruise) or both (forward, then back_flight_after it: the cruise hold, the
// back-transition and landing). failures: the union of the flown parts' bits.
struct TransitionFlight {
  TransitionPhase phase = TransitionPhase::forward;
  TransitionResult forward;      // when phase != back
  BackTransitionResult back;     // when phase != forward
  // Whether `back` was flown: phase back, or both unless the forward flight diverged or met the
  // ground (then no back-transition is flown).
  bool back_flown = false;
  std::uint32_t failures = 0;
  bool success() const { return failures == 0; }
};
TransitionFlight simulate_transition_flight(const AircraftDynamicsParams& aircraft,
                                            const TransitionParams& params,
                                            TransitionObserver* observer = nullptr,
                                            int record_every = 10);

}  // namespace h2vtol
