#include "h2vtol/models/failure_flight.hpp"

#include <algorithm>

namespace h2vtol {

FlightPhases flight_phases(TransitionPhase phase, double hover_hold_s, double duration_s,
                           double cruise_hold_s, double hold_s, double altitude_m,
                           const LandingParams& lp) {
  FlightPhases ph;
  if (phase != TransitionPhase::back) {
    ph.hover_s = hover_hold_s;
    ph.transition_s = duration_s;
    ph.cruise_s = cruise_hold_s;
  }
  if (phase != TransitionPhase::forward) {
    const double h_f = std::min(altitude_m, lp.final_altitude_m);
    ph.back_cruise_s = lp.cruise_hold_s;
    ph.back_transition_s = back_duration_s(lp, duration_s);
    ph.landing_s = hold_s + (altitude_m - h_f) / lp.descent_rate_m_s + h_f / lp.final_descent_rate_m_s;
  }
  return ph;
}

FlightPhases flight_phases(const TransitionParams& tp) {
  return flight_phases(tp.phase, tp.hover_hold_s, tp.duration_s, tp.cruise_hold_s, tp.hold_s,
                       tp.altitude_m, tp.landing);
}

bool landed_safely(const BackTransitionResult& b, const RecoveryEnvelope& env) {
  constexpr std::uint32_t kUnsafe = kTransitionDiverged | kTransitionTouchdownSink | kTransitionTouchdownSpeed;
  return b.touched_down && !b.hit_ground_early && (b.failures & kUnsafe) == 0 &&
         b.max_bank_rad <= env.max_bank_rad && b.max_pitch_rad <= env.max_pitch_rad;
}

FailureOutcome failure_outcome(const TransitionFlight& flight, const BackTransitionResult* landing,
                               bool hover_trim_exists, const RecoveryEnvelope& env) {
  if (flight.success()) return FailureOutcome::continued;
  if (!hover_trim_exists) return FailureOutcome::lost;
  if (flight.phase != TransitionPhase::back && !controllable(flight.forward, env)) {
    return FailureOutcome::lost;
  }
  return landing && landed_safely(*landing, env) ? FailureOutcome::landed : FailureOutcome::lost;
}

FailureFlight simulate_failure_flight(const AircraftDynamicsParams& p, const TransitionParams& tp,
                                      const RecoveryEnvelope& env, TransitionObserver* observer,
                                      int record_every) {
  FailureFlight out;
  out.flight = simulate_transition_flight(p, tp, observer, record_every);
  const TransitionFlight& f = out.flight;
  // The failure that happened: the forward flight's, else the back flight's.
  if (f.phase != TransitionPhase::back && f.forward.failed_rotor != 0) {
    out.failed_rotor = f.forward.failed_rotor;
    out.failure_time_s = f.forward.failure_time_s;
    out.failure_phase = f.forward.failure_phase;
  } else if (f.phase != TransitionPhase::forward && f.back.failed_rotor != 0) {
    out.failed_rotor = f.back.failed_rotor;
    out.failure_time_s = f.back.failure_time_s;
    out.failure_phase = f.back.failure_phase;
  }
  out.hover_trim = hover_trim_with_rotor_out(p, p.body.mass_kg, out.failed_rotor);
  const BackTransitionResult* landing = nullptr;
  if (f.phase == TransitionPhase::forward) {
    // The emergency landing, when it can decide anything (the header).
    if (!f.success() && out.hover_trim && controllable(f.forward, env)) {
      out.emergency = simulate_back_transition(p, tp, back_flight_after(tp, f.forward), observer,
                                               record_every);
      out.emergency_flown = true;
      landing = &out.emergency;
    }
  } else if (f.back_flown) {
    landing = &f.back;
  }
  out.outcome = failure_outcome(f, landing, out.hover_trim, env);
  return out;
}

}  // namespace h2vtol
