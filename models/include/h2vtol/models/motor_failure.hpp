#pragma once
// Motor failure in the 6-DOF transition (issue 16 item 4; beyond the seed, whose future
// extensions name fault detection and redundancy). From the failure time the rotor gives no
// thrust (its command is 0, so inflow_corrected_thrust_N gives 0 and it draws no power); once
// the controller knows (after detection_delay_s) the allocator's bounds of that rotor are [0, 0]
// and the bounded allocator (eq. 50) reconfigures over the remaining thrusts, the differential
// tilt and the surfaces. Until then the controller allocates as if the rotor worked (its
// command is asked for and not delivered).
//
// A failure may happen in any flown phase: the hover hold, the tilt, cruise (the holds after
// cruise is reached and before the back-transition), the back-transition, and the landing (the
// hover after the tilt is back and the descent); failure_flight.hpp flies it.
//
// Outcome of a flight (failure_outcome):
// - continued: it met every consequence criterion of its phase (transition_criteria.hpp: the
//   forward transition's, and the back-transition's and touchdown's where flown);
// - landed: it did not, but a hover trim with the failed rotor's bound 0 exists (trim_hover:
//   the allocator's feasibility), the forward flight (where flown) stayed controllable (not
//   diverged, no ground contact, max |phi| and max |theta| within the recovery envelope), and
//   the landing that was flown with the rotor out set the aircraft down safely
//   (landed_safely: touchdown after the descent, sink rate and ground speed at contact within
//   their limits, not diverged, attitude within the recovery envelope). The landing flown: the
//   back flight of phase back or both; for phase forward, an emergency landing from where the
//   forward flight ended (failure_flight.hpp);
// - lost: otherwise.
// The recovery envelope's defaults are the upset thresholds of the Airplane Upset Recovery
// Training Aid (FAA/industry, rev. 2, 2008): bank beyond 45 deg or pitch beyond 25 deg nose up
// is an upset (its 10 deg nose-down threshold is not used: |theta| is what the flight records).
#include <array>
#include <cstdint>

#include "h2vtol/models/field_range.hpp"

namespace h2vtol {

struct AircraftDynamicsParams;
struct TransitionResult;

// When a failure's time counts from: the start of the flight, or the moment cruise is reached
// (TransitionParams::cruise_hold_s: the flight goes on in cruise that long).
// back_start: from the start of the back flight (its cruise hold; back_transition.hpp).
enum class FailureReference { flight_start, cruise_reached, back_start };

struct MotorFailure {
  int rotor = 0;         // 0: none; 1-5 (the seed's numbering, section 2.3)
  double time_s = 0.0;   // after the reference
  FailureReference reference = FailureReference::flight_start;
  double detection_delay_s = 0.0;  // the controller believes the rotor works this long
};
inline constexpr FieldRange kFailureTimeRange_s{0.0, false, 600.0, false};
inline constexpr FieldRange kFailureDetectionDelayRange_s{0.0, false, 10.0, false};
// Throws InputError naming the field (transition.failed_rotor 0-5, ...).
void validate(const MotorFailure& failure);

// Integer codes (HDF5 /outputs/failure_phase, failure_outcome; results/README.md).
// back_transition: the tilt coming back; landing: the hover after it and the descent.
enum class FailurePhase : int { none = 0, hover = 1, transition = 2, cruise = 3, back_transition = 4, landing = 5 };
inline constexpr int kFailurePhaseCount = 6;
enum class FailureOutcome : int { continued = 0, landed = 1, lost = 2 };
inline constexpr int kFailureOutcomeCount = 3;
const char* failure_phase_name(FailurePhase phase);
const char* failure_outcome_name(FailureOutcome outcome);

inline constexpr double kDefaultRecoveryBank_deg = 45.0;   // AURTA upset threshold
inline constexpr double kDefaultRecoveryPitch_deg = 25.0;  // AURTA upset threshold (nose up)
inline constexpr FieldRange kRecoveryAngleRange_deg{0.0, true, 80.0, true};
struct RecoveryEnvelope {
  double max_bank_rad;
  double max_pitch_rad;
};

// Whether the aircraft hovers with rotor `rotor` (1-5; 0: none) out: trim_hover with that
// rotor's bounds [0, 0] and the others' [0, max_thrust_N], with the differential tilt, is
// `trimmed`.
bool hover_trim_with_rotor_out(const AircraftDynamicsParams& aircraft, double mass_kg, int rotor);

// The forward flight stayed controllable: not diverged, no ground contact, max |phi| and
// max |theta| within the envelope.
bool controllable(const TransitionResult& forward, const RecoveryEnvelope& envelope);

// The study's failure model (section [failure]): which motor, and when.
enum class FailureModel { none, rate, probability };
enum class FailureRotorChoice { any, rotor1, rotor2, rotor3, rotor4, rotor5 };
enum class FailurePhaseChoice { hover, transition, cruise, back_transition, landing, any };
enum class FailureTiming { uniform, fixed };
// Default rate: assumed, 1e-4 per motor flight hour (the order of magnitude quoted for small
// brushless motors with their ESCs; no source in the seed). Most samples then fail nothing.
inline constexpr double kDefaultFailureRate_per_hour = 1e-4;
inline constexpr FieldRange kFailureRateRange_per_hour{0.0, false, 1e6, false};
inline constexpr FieldRange kFailureProbabilityRange{0.0, false, 1.0, false};
struct FailureStudyParams {
  FailureModel model = FailureModel::none;
  FailureRotorChoice rotor = FailureRotorChoice::any;  // any: uniform over 1-5
  double rate_per_hour = kDefaultFailureRate_per_hour;  // model rate: per motor
  double probability = 1.0;                             // model probability: per flight
  FailurePhaseChoice phase = FailurePhaseChoice::any;   // model probability: where
  FailureTiming timing = FailureTiming::uniform;        // uniform in the phase, or fixed_time_s
  double fixed_time_s = 0.0;                            // after the phase's start
  double detection_delay_s = 0.0;
  double recovery_bank_deg = kDefaultRecoveryBank_deg;
  double recovery_pitch_deg = kDefaultRecoveryPitch_deg;
};

// The exposed time of each phase, in the order flown: hover (the hover hold before the tilt),
// transition (the tilt, duration_s), cruise (the cruise hold after cruise is reached), back
// cruise (the cruise hold before the back-transition), back-transition (its tilt, t_b), landing
// (the nominal hover and descent: hold_s + (h_0 - h_f) / v_d + h_f / v_f, landing.hpp). A phase
// not flown has 0 (forward: no back phases; back: no forward phases). The time between the
// tilt's end and cruise reached, and a landing longer than the nominal, are not exposed (a
// failure there is not drawn). Phase choice cruise covers both cruise holds.
struct FlightPhases {
  double hover_s = 0.0;
  double transition_s = 0.0;
  double cruise_s = 0.0;
  double back_cruise_s = 0.0;
  double back_transition_s = 0.0;
  double landing_s = 0.0;
};

// Throws InputError naming the field: the chosen phase must have time (failure.phase = "hover"
// needs transition.hover_hold_s > 0, "cruise" a cruise hold, "back_transition" and "landing" a
// back flight), a fixed time within it.
void validate(const FailureStudyParams& params, const FlightPhases& phases);

// The failure of one flight from three uniforms on [0, 1) (u[0]: whether / when, u[1]: which
// motor, u[2]: when within the phase):
// - rate: the first failure of the n motors at risk (n = 5 for any, else 1) is exponential with
//   rate n lambda: T = -ln(1 - u[0]) 3600 / (n lambda); it happens when T is within the exposed
//   time (the phases in the order flown); the motor is 1 + floor(5 u[1]) for any;
// - probability: it happens when u[0] < probability, at u[2] x the phase's time (or
//   fixed_time_s) after the phase's start; phase any: over the three phases' exposed time.
// None: rotor 0.
MotorFailure draw_motor_failure(const FailureStudyParams& params, const FlightPhases& phases,
                                const std::array<double, 3>& u);

}  // namespace h2vtol
