#pragma once
// A transition study's flight with a motor failure, and its outcome (issue 16 item 4;
// motor_failure.hpp defines the failure model, the outcome and the recovery envelope). The
// flight is simulate_transition_flight's (back_transition.hpp) with the failure in it: the
// forward flight fails the rotor at its time; the back flight of "both" starts with it out
// (back_flight_after); a failure in the back flight's phases (reference back_start) happens
// there. For phase forward, when the forward flight fails its criteria but stayed
// controllable, an emergency landing is flown from where it ended (back_flight_after: the tilt
// comes back from where it was, no cruise hold, then hover, descent and touchdown, the rotor
// out and known): that landing decides between landed and lost.
#include "h2vtol/models/back_transition.hpp"
#include "h2vtol/models/motor_failure.hpp"

namespace h2vtol {

// The exposed time of each phase that params.phase flies (motor_failure.hpp's FlightPhases):
// the landing's nominal time hold_s + (h_0 - h_f) / v_d + h_f / v_f (h_f = min(h_0,
// final_altitude_m)).
FlightPhases flight_phases(TransitionPhase phase, double hover_hold_s, double duration_s,
                           double cruise_hold_s, double hold_s, double altitude_m,
                           const LandingParams& landing);
FlightPhases flight_phases(const TransitionParams& params);

// A landing that set the aircraft down safely: touchdown after the descent (not before it),
// not diverged, sink rate and ground speed at contact within their limits, max |phi| and
// max |theta| of the landing flight within the recovery envelope.
bool landed_safely(const BackTransitionResult& landing, const RecoveryEnvelope& envelope);

// The outcome (motor_failure.hpp): continued when the flight met every criterion; else landed
// when a hover trim with the failed rotor out exists, the forward flight (where flown) stayed
// controllable and `landing` (the flown landing; nullptr: none was flown) landed safely; else
// lost.
FailureOutcome failure_outcome(const TransitionFlight& flight, const BackTransitionResult* landing,
                               bool hover_trim_exists, const RecoveryEnvelope& envelope);

struct FailureFlight {
  TransitionFlight flight;
  bool emergency_flown = false;   // phase forward: the forward flight failed, controllable
  BackTransitionResult emergency;  // that landing
  // The failure that happened (rotor 0: none, also when the flight ended before its time): its
  // time on the flight's clock and its phase.
  int failed_rotor = 0;
  double failure_time_s = 0.0;
  FailurePhase failure_phase = FailurePhase::none;
  bool hover_trim = true;  // hover_trim_with_rotor_out(aircraft, mass, failed_rotor)
  FailureOutcome outcome = FailureOutcome::continued;
};
// The flight of params.phase with params.failure, and its outcome. The observer sees the
// flight, then the emergency landing (phase forward) on the same clock.
FailureFlight simulate_failure_flight(const AircraftDynamicsParams& aircraft,
                                      const TransitionParams& params,
                                      const RecoveryEnvelope& envelope,
                                      TransitionObserver* observer = nullptr, int record_every = 10);

}  // namespace h2vtol
