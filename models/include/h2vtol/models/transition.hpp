#pragma once
// The hover-to-cruise transition (seed section 6.2): the 6-DOF equations (eq. 18-34) integrated
// with fixed-step RK4 while rotors 1-3 tilt from 0 to phi_max on the schedule of eq. (39) (or a
// linear one), under a simple controller whose force and moment commands go through the bounded
// allocator (eq. 50) to the five thrusts and the elevator; optional steady wind, a 1-cosine gust
// and Dryden turbulence (wind.hpp). Limits (seed 6.2.2): altitude loss, |theta| < theta_max;
// beyond the seed the consequence limits of transition_criteria.hpp (bank, heading, track,
// airspeed, time to cruise); the time saturated is a diagnostic unless a study makes it a limit.
//
// The controller (everything it uses is measured or known: state, air data, the model):
// - altitude hold: upward acceleration k_h (h_0 - h) - c_h dh/dt;
// - speed build-up: forward acceleration clamp(k_V (V_target - V_air,x), +-a_max);
// - lateral hold by roll: phi_ref = clamp((k_y (-y) - c_y dy/dt) / g, +-phi_ref_max);
// - attitude hold: theta_ref = theta_cruise s(t) with s = phi(t) / phi_max the schedule's
//   progress and theta_cruise the alpha of the full-tilt trim at V_target (trim_transition);
//   psi_ref = 0; angular acceleration k_a (ref - angle) - c_a rate, per axis.
// - pitch for altitude once wing-borne (issue 16): with w = clamp((V / V_stall - wing_borne_start)
//   / (wing_borne_full - wing_borne_start), 0, 1), V_stall = sqrt(2 m g / (rho S C_L,max)), the
//   share w of the body-z force is asked of the wing: theta_ref = (1 - w) theta_sched + w
//   theta_wing, theta_wing = gamma + alpha_need (gamma = theta - alpha, alpha_need the alpha of
//   C_L = m (g + a_up) / (q S cos phi), eq. 14-15, below 0.9 C_L,max), within
//   +-max_pitch_correction_rad of theta_sched; the rotors are asked (1 - w) of the body-z force.
//   Only for an aircraft with ailerons (w = 0 without): otherwise its roll in cruise needs the
//   wing rotors' differential thrust, which that would forbid.
// The actuators (controls.hpp, transition_actuators): the five thrusts, the differential tilt
// of rotors 2-3 (AircraftDynamicsParams::max_differential_tilt_rad), elevator, ailerons and
// rudder with their q-dependent moments.
// The accelerations become a body force F = R^T m a_ref - F_gravity - F_wing and a moment
// M = I dw_ref + w x I w - M_wing (dynamic inversion with the model's wing), allocated on the
// rows [F_x, F_z, M_x, M_y, M_z] with weights (moments first, then F_z, then F_x: speed is
// given up first when the actuators cannot do everything). Each rotor's thrust is bounded by
// what its maximum command gives at its current axial inflow; the commands are the still-air
// thrusts that give the allocated thrusts at that inflow (command_for_thrust_N). The controller
// runs at control_rate_Hz, its commands held between updates (zero-order hold).
#include <array>
#include <cstdint>

#include "h2vtol/models/aircraft_dynamics.hpp"
#include "h2vtol/models/field_range.hpp"
#include "h2vtol/models/motor_failure.hpp"
#include "h2vtol/models/landing.hpp"
#include "h2vtol/models/transition_criteria.hpp"
#include "h2vtol/models/units.hpp"
#include "h2vtol/models/wind.hpp"

namespace h2vtol {

enum class TiltSchedule { smoothstep, linear };  // eq. (39); phi_max t / t_trans

// phi(t) of the schedule, clamped to [0, phi_max] outside [0, t_trans].
double scheduled_tilt_rad(TiltSchedule schedule, double max_tilt_rad, double duration_s, double t_s);

struct TransitionGains {
  double altitude_stiffness_per_s2 = 4.0;   // k_h
  double altitude_damping_per_s = 4.0;      // c_h (critical at k_h = 4)
  double speed_gain_per_s = 0.8;            // k_V
  double max_acceleration_m_s2 = 3.0;       // a_max
  double lateral_stiffness_per_s2 = 0.5;    // k_y
  double lateral_damping_per_s = 1.4;       // c_y
  double max_roll_reference_rad = 0.26;     // phi_ref_max
  double attitude_stiffness_per_s2 = 36.0;  // k_a
  double attitude_damping_per_s = 12.0;     // c_a
  double control_rate_Hz = 100.0;
  // Row weights of the allocation [F_x, F_z, M_x, M_y, M_z] (per N and per N m).
  double weight_force_x = 0.3;
  double weight_force_z = 1.0;
  double weight_moment = 3.0;
  // Pitch for altitude (issue 16): the wing takes over the altitude from wing_borne_start to
  // wing_borne_full times the stall speed (1.2: the usual minimum-speed margin, e.g. the
  // 1.2-1.3 V_S of CS-23 / FAR 23 approach speeds), within +-max_pitch_correction_rad of the
  // scheduled pitch.
  double wing_borne_start = 1.2;
  double wing_borne_full = 1.5;
  double max_pitch_correction_rad = 0.1;
};

// A study gives the two angles in degrees (transition.max_tilt_deg, transition.max_pitch_deg):
// their defaults are declared here in degrees, once.
inline constexpr double kDefaultMaxTilt_deg = 90.0;
inline constexpr double kDefaultMaxPitch_deg = 20.0;

struct TransitionParams {
  TiltSchedule schedule = TiltSchedule::smoothstep;
  double duration_s = 8.0;            // t_trans of eq. (39)
  double max_tilt_rad = kDefaultMaxTilt_deg * kDegToRad;  // phi_max
  double target_airspeed_m_s = 20.0;  // cruise speed to reach
  double step_s = 1e-3;               // RK4 step
  double max_time_s = 30.0;           // simulated time at most
  double altitude_m = 30.0;           // start height above ground (the Dryden scales)
  // Cruise is reached once t >= t_trans, |V_air - V_target| <= tolerance V_target and the wing
  // rotors carry less than wing_rotor_fraction of the weight, held for hold_s.
  double speed_tolerance = 0.05;
  double wing_rotor_fraction = 0.1;
  double hold_s = 1.0;
  // Limits (seed 6.2.2).
  double max_altitude_loss_m = 5.0;
  double max_pitch_rad = kDefaultMaxPitch_deg * kDegToRad;
  double max_saturation_time_s = 2.0;  // applies with saturation_criterion = limit
  // Consequence limits (transition_criteria.hpp: the defaults and their sources).
  double max_bank_rad = kDefaultMaxBank_deg * kDegToRad;
  double max_heading_deviation_rad = kDefaultMaxHeadingDeviation_deg * kDegToRad;
  double max_track_deviation_m = kDefaultMaxTrackDeviation_m;
  double min_airspeed_stall_ratio = kDefaultMinAirspeedStallRatio;
  double max_airspeed_ratio = kDefaultMaxAirspeedRatio;
  double max_time_to_cruise_s = kDefaultMaxTimeToCruise_s;
  SaturationCriterion saturation_criterion = SaturationCriterion::diagnostic;
  // Disturbances.
  SteadyWind wind;
  OneCosineGust gust;           // amplitude 0: none
  bool turbulence = false;
  DrydenParams dryden{0, 0, 0, 1, 1, 1, 1.0};
  std::uint64_t turbulence_seed = 1;
  TransitionGains gains;
  // Motor failures (issue 16, motor_failure.hpp): a hover hold at the start (the tilt begins at
  // hover_hold_s: every time of the tilt, the criteria's duration_s and time to cruise count
  // from there), a cruise hold after cruise is reached (the flight goes on that long; the
  // criteria keep watching), and the failure. 0, 0, none: the transition as without them.
  double hover_hold_s = 0.0;
  double cruise_hold_s = 0.0;
  MotorFailure failure;
  // The back-transition and landing (issue 16 item 3, back_transition.hpp).
  TransitionPhase phase = TransitionPhase::forward;
  LandingParams landing;
};
inline constexpr FieldRange kPhaseHoldRange_s{0.0, false, 600.0, false};

// Allowed ranges of the single fields (validate checks them, and the relations between fields:
// max_time_s >= duration_s, at most 1e8 steps, hold_s < max_time_s, control_rate_Hz <= 1 /
// step_s). The two angles are in degrees, as a study gives them.
inline constexpr FieldRange kTransitionDurationRange_s{0.0, true, 120.0, false};
inline constexpr FieldRange kMaxTiltRange_deg{0.0, true, 90.0, false};
inline constexpr FieldRange kTargetAirspeedRange_m_s{0.0, true, 100.0, false};
inline constexpr FieldRange kTransitionStepRange_s{0.0, true, 0.05, false};
// A flight controller updates at least once a second (below, the hold would outlast the
// transition; 1e-300 Hz overflowed the step count).
inline constexpr FieldRange kControlRateRange_Hz{1.0, false, 10000.0, false};
inline constexpr FieldRange kTransitionMaxTimeRange_s{0.0, true, 600.0, false};
// 10 to 1000 ft: the low-altitude Dryden model's range (MIL-F-8785C), which sets its scales.
inline constexpr FieldRange kTransitionAltitudeRange_m{3.048, false, 304.8, false};
inline constexpr FieldRange kSpeedToleranceRange{0.0, true, 1.0, true};
inline constexpr FieldRange kHoldTimeRange_s{0.0, false, 60.0, false};
inline constexpr FieldRange kMaxAltitudeLossRange_m{0.0, true, 1000.0, false};
inline constexpr FieldRange kMaxPitchRange_deg{0.0, true, 80.0, true};
inline constexpr FieldRange kMaxSaturationTimeRange_s{0.0, false, 600.0, false};

// Throws InputError naming the field (transition.duration_s > 0, step_s in (0, 0.05], ...).
void validate(const TransitionParams& params);

enum class TransitionStatus {
  reached_cruise,
  altitude_loss_exceeded,  // reached or not, the altitude loss passed the limit (or the ground)
  pitch_exceeded,
  saturation_exceeded,
  not_reached,             // cruise not reached within max_time_to_cruise_s (or max_time_s)
  diverged,                // the state left the envelope (|theta| > 80 deg, |V| > 100 m/s, NaN)
  // The consequence limits of transition_criteria.hpp:
  bank_exceeded,
  heading_exceeded,
  track_exceeded,
  airspeed_low,            // wing-borne below min_airspeed_stall_ratio x V_s
  airspeed_high,           // above max_airspeed_ratio x V_target
};
const char* transition_status_name(TransitionStatus status);

// Failure bits (several may hold at once).
enum TransitionFailure : std::uint32_t {
  kTransitionAltitude = 1u << 0,
  kTransitionPitch = 1u << 1,
  kTransitionSaturation = 1u << 2,
  kTransitionNotReached = 1u << 3,
  kTransitionDiverged = 1u << 4,
  kTransitionBank = 1u << 5,
  kTransitionHeading = 1u << 6,
  kTransitionTrack = 1u << 7,
  kTransitionAirspeedLow = 1u << 8,
  kTransitionAirspeedHigh = 1u << 9,
  // The back-transition and landing (back_transition.hpp):
  kTransitionHoverNotReached = 1u << 10,  // hover not reached within max_time_to_hover_s
  kTransitionNoTouchdown = 1u << 11,      // no touchdown within the landing's max_time_s
  kTransitionTouchdownSink = 1u << 12,    // sink rate at contact > max_touchdown_sink_rate_m_s
  kTransitionTouchdownSpeed = 1u << 13,   // ground speed at contact > max_touchdown_ground_speed_m_s
};

struct TransitionResult {
  TransitionStatus status = TransitionStatus::not_reached;
  std::uint32_t failures = 0;
  bool success() const { return failures == 0; }
  double time_to_cruise_s = 0.0;   // when the cruise condition began to hold (max_time_s if never)
  double energy_J = 0.0;           // electrical energy to time_to_cruise (all of it if not reached)
  double altitude_loss_m = 0.0;    // max(h_0 - h), >= 0
  double altitude_gain_m = 0.0;    // max(h - h_0), >= 0
  double max_pitch_rad = 0.0;      // max |theta|
  double saturation_time_s = 0.0;  // time with an actuator at a limit or a command not met
  double max_bank_rad = 0.0;               // max |phi|
  double max_heading_deviation_rad = 0.0;  // max |psi| (wrapped)
  double max_track_deviation_m = 0.0;      // max |y_E|
  double min_wingborne_airspeed_m_s = 0.0; // min airspeed once t >= t_trans (0: never there)
  double max_airspeed_m_s = 0.0;
  double stall_speed_m_s = 0.0;            // V_s of the wing at the flight's mass and air
  double final_airspeed_m_s = 0.0;
  bool hit_ground = false;         // the altitude reached 0 (the start is altitude_m above it)
  double cruise_pitch_reference_rad = 0.0;  // theta_cruise
  double simulated_s = 0.0;
  long steps = 0;
  State12 final_state = State12::Zero();
  // The motor failure that happened (rotor 0: none, also when the flight ended before it):
  // its time after the flight's start and the phase it happened in.
  int failed_rotor = 0;
  double failure_time_s = 0.0;
  FailurePhase failure_phase = FailurePhase::none;
  bool reached_cruise = false;  // the cruise condition held for hold_s (in time or not)
  double final_tilt_rad = 0.0;  // the scheduled common tilt of rotors 1-3 at the last step
  double final_tilt_thrust_N = 0.0;  // the controller's last min T cos(delta) of rotors 2-3
};

// One row of a recorded time history (every `record_every` steps, and the first and last).
struct TransitionSample {
  double t_s;
  const State12& x;
  const RotorControls& commands;                     // still-air thrust commands, tilts, elevator
  const std::array<double, kRotorCount>& thrust_N;   // allocated (actual) thrusts
  double power_W;
  double airspeed_m_s;
  bool saturated;
};
class TransitionObserver {
 public:
  virtual ~TransitionObserver() = default;
  virtual void record(const TransitionSample& sample) = 0;
};

// Starts in hover trim at rest, altitude params.altitude_m, heading north.
TransitionResult simulate_transition(const AircraftDynamicsParams& aircraft,
                                     const TransitionParams& params,
                                     TransitionObserver* observer = nullptr, int record_every = 10);

}  // namespace h2vtol
