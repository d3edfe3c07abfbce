#pragma once
// Consequence-based success of a transition (issue 16 item 2): what the flight did to the
// aircraft (altitude lost, bank, heading and track deviation, airspeed below a stall margin or
// above the design dive speed, the target state reached within a time), not how hard the
// actuators worked. The seed (6.2.2) gives altitude loss and |theta| < theta_max; the other
// limits go beyond the seed, each with a default and its source below. The time saturated
// stays an output and a diagnostic; it fails a flight only when a study asks for it
// (transition.saturation_criterion = "limit", then transition.max_saturation_time_s applies).
//
// Two pure pieces, separately testable on constructed trajectories:
// - TransitionMetrics: fed each step's state (observe), it accumulates the extremes;
// - transition_failures: judges the accumulated metrics against the limits (TransitionParams),
//   giving the TransitionFailure bits of transition.hpp.
// simulate_transition uses both; the engine's margins (engine/evaluation/criteria.hpp) are
// computed from the same metrics and limits and are < 0 exactly where these bits are set.
#include <cstdint>
#include <limits>

#include "h2vtol/models/field_range.hpp"
#include "h2vtol/models/rigid_body.hpp"

namespace h2vtol {

// Defaults of the consequence limits (a study gives the angles in degrees), with their sources:
// - bank 30 deg: the default maximum lean angle of ArduPilot's attitude controller
//   (AC_ATTITUDE_CONTROL_ANGLE_MAX_DEFAULT = 30 deg, which QuadPlane's Q_ANGLE_MAX takes);
inline constexpr double kDefaultMaxBank_deg = 30.0;
// - heading 10 deg: the FAA Airman Certification Standards' heading tolerance (+-10 deg for
//   straight-and-level flight and hover manoeuvres);
inline constexpr double kDefaultMaxHeadingDeviation_deg = 10.0;
// - lateral track 5 m: the seed's altitude-loss limit (6.2.2) applied sideways, a +-5 m tube
//   about the intended path in both planes (beyond the seed: our choice);
inline constexpr double kDefaultMaxTrackDeviation_m = 5.0;
// - airspeed at least 1.2 V_s once the tilt is complete (t >= t_trans, the wing carries the
//   weight): the classic takeoff-safety-speed margin V_2 >= 1.2 V_s (14 CFR 25.107 before
//   amendment 25-108); V_s = sqrt(2 m g / (rho S C_L,max)) (wing.hpp stall_speed_m_s). 0: off;
inline constexpr double kDefaultMinAirspeedStallRatio = 1.2;
// - airspeed at most 1.25 V_target: the design dive speed V_D >= 1.25 V_C (14 CFR 23.335(b)(1)),
//   taking the target airspeed as the design cruise speed V_C. 0: off;
inline constexpr double kDefaultMaxAirspeedRatio = 1.25;
// - cruise reached within 15 s of the start: PX4's front-transition timeout (VT_TRANS_TIMEOUT,
//   default 15 s, after which the autopilot aborts the transition).
inline constexpr double kDefaultMaxTimeToCruise_s = 15.0;

inline constexpr FieldRange kMaxBankRange_deg{0.0, true, 80.0, true};  // diverged beyond 80 deg
inline constexpr FieldRange kMaxHeadingDeviationRange_deg{0.0, true, 180.0, false};
inline constexpr FieldRange kMaxTrackDeviationRange_m{0.0, true, 1000.0, false};
inline constexpr FieldRange kMinAirspeedStallRatioRange{0.0, false, 10.0, false};
inline constexpr FieldRange kMaxAirspeedRatioRange{0.0, false, 10.0, false};
inline constexpr FieldRange kMaxTimeToCruiseRange_s{0.0, true, 600.0, false};

// Whether the time saturated fails a flight (transition.saturation_criterion).
enum class SaturationCriterion { diagnostic, limit };

// The extremes of a flight, accumulated step by step. The heading and track are deviations
// from the intended path: heading north (psi = 0) along x_E through the start (y_E = 0).
struct TransitionMetrics {
  double start_altitude_m = 0.0;            // h_0
  double altitude_loss_m = 0.0;             // max(h_0 - h), >= 0
  double altitude_gain_m = 0.0;             // max(h - h_0), >= 0
  double max_pitch_rad = 0.0;               // max |theta|
  double max_bank_rad = 0.0;                // max |phi|
  double max_heading_deviation_rad = 0.0;   // max |psi| wrapped to [0, pi]
  double max_track_deviation_m = 0.0;       // max |y_E|
  // min airspeed over the steps with the tilt complete (+inf when there was none)
  double min_wingborne_airspeed_m_s = std::numeric_limits<double>::infinity();
  double max_airspeed_m_s = 0.0;            // over the whole flight
  double saturation_time_s = 0.0;           // added by the caller per saturated step

  explicit TransitionMetrics(double start_altitude = 0.0) : start_altitude_m(start_altitude) {}
  // One step's state: h = -z_E; `tilt_complete` when t >= t_trans.
  void observe(const State12& x, double airspeed_m_s, bool tilt_complete);
};

// How the flight ended (simulate_transition's loop).
struct TransitionEnd {
  bool reached = false;          // the cruise condition held for hold_s
  bool diverged = false;         // the state left the envelope
  bool hit_ground = false;
  double time_to_cruise_s = 0.0; // when the cruise condition began to hold
};

struct TransitionParams;
// The TransitionFailure bits (transition.hpp) of a flight: altitude loss > max (or the ground),
// |theta| > max, |phi| > max_bank, heading deviation > max, |y_E| > max_track, the wing-borne
// airspeed < min_airspeed_stall_ratio V_s (`stall_speed_m_s`), airspeed > max_airspeed_ratio
// V_target, not reached or reached after max_time_to_cruise_s, diverged, and (with
// saturation_criterion = limit) saturated longer than max_saturation_time_s. Each limit fails
// strictly beyond it: a value equal to its limit passes.
std::uint32_t transition_failures(const TransitionParams& params, double stall_speed_m_s,
                                  const TransitionMetrics& metrics, const TransitionEnd& end);

}  // namespace h2vtol
