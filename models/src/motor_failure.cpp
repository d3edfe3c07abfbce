#include "h2vtol/models/motor_failure.hpp"

#include <algorithm>
#include <cmath>

#include "h2vtol/models/aircraft_dynamics.hpp"
#include "h2vtol/models/error.hpp"
#include "h2vtol/models/transition.hpp"
#include "h2vtol/models/trim.hpp"
#include "check.hpp"

namespace h2vtol {

void validate(const MotorFailure& f) {
  using detail::require_range;
  require_range("failure.rotor", f.rotor, 0.0, false, kRotorCount, false);
  require_range("failure.fixed_time_s", f.time_s, kFailureTimeRange_s);
  require_range("failure.detection_delay_s", f.detection_delay_s, kFailureDetectionDelayRange_s);
}

const char* failure_phase_name(FailurePhase phase) {
  switch (phase) {
    case FailurePhase::none: return "none";
    case FailurePhase::hover: return "hover";
    case FailurePhase::transition: return "transition";
    case FailurePhase::cruise: return "cruise";
    case FailurePhase::back_transition: return "back_transition";
    case FailurePhase::landing: return "landing";
  }
  return "unknown";
}

const char* failure_outcome_name(FailureOutcome outcome) {
  switch (outcome) {
    case FailureOutcome::continued: return "continued";
    case FailureOutcome::landed: return "landed";
    case FailureOutcome::lost: return "lost";
  }
  return "unknown";
}

bool hover_trim_with_rotor_out(const AircraftDynamicsParams& p, double mass_kg, int rotor) {
  std::array<double, kRotorCount> lo{}, hi{};
  hi.fill(p.max_thrust_N);
  if (rotor >= 1 && rotor <= kRotorCount) hi[static_cast<size_t>(rotor - 1)] = 0.0;
  return trim_hover(p.geometry, mass_kg, lo, hi, p.max_differential_tilt_rad).status ==
         TrimStatus::trimmed;
}

bool controllable(const TransitionResult& r, const RecoveryEnvelope& env) {
  return r.status != TransitionStatus::diverged && !r.hit_ground && r.max_bank_rad <= env.max_bank_rad &&
         r.max_pitch_rad <= env.max_pitch_rad;
}

namespace {

double phase_time(const FlightPhases& ph, FailurePhaseChoice c) {
  switch (c) {
    case FailurePhaseChoice::hover: return ph.hover_s;
    case FailurePhaseChoice::transition: return ph.transition_s;
    case FailurePhaseChoice::cruise: return ph.cruise_s + ph.back_cruise_s;
    case FailurePhaseChoice::back_transition: return ph.back_transition_s;
    case FailurePhaseChoice::landing: return ph.landing_s;
    case FailurePhaseChoice::any: break;
  }
  return ph.hover_s + ph.transition_s + ph.cruise_s + ph.back_cruise_s + ph.back_transition_s +
         ph.landing_s;
}

// The failure at time tau of the exposed time (the phases in the order flown): in the hover
// hold or the tilt from the flight's start, in the forward cruise hold from cruise reached,
// after it from the back flight's start.
MotorFailure at_exposed_time(const FlightPhases& ph, double tau) {
  MotorFailure f;
  const double forward_tilt = ph.hover_s + ph.transition_s;
  if (tau < forward_tilt) {
    f.time_s = tau;
  } else if (tau < forward_tilt + ph.cruise_s) {
    f.reference = FailureReference::cruise_reached;
    f.time_s = tau - forward_tilt;
  } else {
    f.reference = FailureReference::back_start;
    f.time_s = tau - forward_tilt - ph.cruise_s;
  }
  return f;
}

}  // namespace

void validate(const FailureStudyParams& p, const FlightPhases& ph) {
  using detail::require_range;
  require_range("failure.rate_per_hour", p.rate_per_hour, kFailureRateRange_per_hour);
  require_range("failure.probability", p.probability, kFailureProbabilityRange);
  require_range("failure.fixed_time_s", p.fixed_time_s, kFailureTimeRange_s);
  require_range("failure.detection_delay_s", p.detection_delay_s, kFailureDetectionDelayRange_s);
  require_range("failure.recovery_bank_deg", p.recovery_bank_deg, kRecoveryAngleRange_deg);
  require_range("failure.recovery_pitch_deg", p.recovery_pitch_deg, kRecoveryAngleRange_deg);
  if (p.model != FailureModel::probability) return;
  const double span = phase_time(ph, p.phase);
  if (!(span > 0.0)) {
    const char* need = "...\" needs a phase with time";
    switch (p.phase) {
      case FailurePhaseChoice::hover: need = "hover\" needs transition.hover_hold_s > 0 and phase forward or both"; break;
      case FailurePhaseChoice::transition: need = "transition\" needs transition.phase forward or both"; break;
      case FailurePhaseChoice::cruise:
        need = "cruise\" needs a cruise hold: transition.cruise_hold_s > 0 (forward, both) or transition.back_cruise_hold_s > 0 (back, both)";
        break;
      case FailurePhaseChoice::back_transition: need = "back_transition\" needs transition.phase back or both"; break;
      case FailurePhaseChoice::landing: need = "landing\" needs transition.phase back or both"; break;
      case FailurePhaseChoice::any: break;
    }
    throw InputError("failure.phase", std::string("failure.phase = \"") + need);
  }
  if (p.timing == FailureTiming::fixed) {
    require_range("failure.fixed_time_s", p.fixed_time_s, 0.0, false, span, true);
  }
}

MotorFailure draw_motor_failure(const FailureStudyParams& p, const FlightPhases& ph,
                                const std::array<double, 3>& u) {
  MotorFailure none;
  const bool any_rotor = p.rotor == FailureRotorChoice::any;
  const int rotor = any_rotor ? 1 + std::min(kRotorCount - 1, static_cast<int>(std::floor(u[1] * kRotorCount)))
                              : static_cast<int>(p.rotor);
  MotorFailure f;
  switch (p.model) {
    case FailureModel::none: return none;
    case FailureModel::rate: {
      const double at_risk = any_rotor ? kRotorCount : 1.0;
      const double rate_per_s = at_risk * p.rate_per_hour / 3600.0;
      if (!(rate_per_s > 0.0)) return none;
      const double t = -std::log1p(-u[0]) / rate_per_s;
      if (!(t < ph.hover_s + ph.transition_s + ph.cruise_s)) return none;
      f = at_exposed_time(ph, t);
      break;
    }
    case FailureModel::probability: {
      if (!(u[0] < p.probability)) return none;
      const double span = phase_time(ph, p.phase);
      const double tau = p.timing == FailureTiming::fixed ? p.fixed_time_s : u[2] * span;
      switch (p.phase) {
        case FailurePhaseChoice::hover: f.time_s = tau; break;
        case FailurePhaseChoice::transition: f.time_s = ph.hover_s + tau; break;
        case FailurePhaseChoice::cruise:  // the forward hold, then the back flight's
          f.reference = tau < ph.cruise_s ? FailureReference::cruise_reached : FailureReference::back_start;
          f.time_s = tau < ph.cruise_s ? tau : tau - ph.cruise_s;
          break;
        case FailurePhaseChoice::back_transition:
          f.reference = FailureReference::back_start;
          f.time_s = ph.back_cruise_s + tau;
          break;
        case FailurePhaseChoice::landing:
          f.reference = FailureReference::back_start;
          f.time_s = ph.back_cruise_s + ph.back_transition_s + tau;
          break;
        case FailurePhaseChoice::any: f = at_exposed_time(ph, tau); break;
      }
      break;
    }
  }
  f.rotor = rotor;
  f.detection_delay_s = p.detection_delay_s;
  return f;
}

}  // namespace h2vtol
