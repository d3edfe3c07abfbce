#pragma once
// The back-transition and landing (issue 16 item 3), its parameters, defaults and limits; the
// flight itself is back_transition.hpp. Beyond the seed (which flies hover-to-cruise only):
// from the full-tilt cruise trim at the target airspeed (trim_transition) rotors 1-3 tilt back
// from phi_max to 0 on the reverse of the schedule of eq. (39), phi(t) = phi_max - phi_39(t);
// the speed reference goes to 0 (the forward controller's acceleration clamp a_max bounds the
// deceleration); hover is reached once the tilt is back, the horizontal airspeed is within
// transition.speed_tolerance x V_target, held for transition.hold_s; then the aircraft descends at descent_rate_m_s, below
// final_altitude_m at final_descent_rate_m_s, to touchdown at h = 0.
#include "h2vtol/models/field_range.hpp"

namespace h2vtol {

// Which flight a transition study flies (transition.phase).
enum class TransitionPhase { forward, back, both };

// Defaults, with their sources:
// - descent 1 m/s: PX4's maximum commanded descent speed in multicopter mode
//   (MPC_Z_VEL_MAX_DN, default 1 m/s);
inline constexpr double kDefaultDescentRate_m_s = 1.0;
// - the final descent at 0.5 m/s below 6 m: ArduPilot QuadPlane's landing (Q_LAND_SPEED
//   50 cm/s below Q_LAND_FINAL_ALT 6 m);
inline constexpr double kDefaultFinalDescentRate_m_s = 0.5;
inline constexpr double kDefaultFinalAltitude_m = 6.0;
// - sink rate at contact at most 7 ft/s = 2.1336 m/s: the smallest design limit descent
//   velocity of the landing gear, CS 23.473(d) / 14 CFR 23.473(d) (V = 4.4 (W/S)^(1/4) ft/s,
//   at least 7 and at most 10 ft/s: a small UAV's W/S of about 5 lb/ft^2 gives the 7 ft/s floor);
inline constexpr double kDefaultMaxTouchdownSinkRate_m_s = 7.0 * 0.3048;
// - ground speed at contact at most 1.5 m/s: PX4's land detector (LNDMC_XY_VEL_MAX, default
//   1.5 m/s: faster, the vehicle is not considered landed);
inline constexpr double kDefaultMaxTouchdownGroundSpeed_m_s = 1.5;
// - hover reached within 20 s of the start of the back-transition: the tilt-back (the forward
//   schedule's 8 s, transition.duration_s) plus the stop from the 20 m/s default cruise speed at
//   PX4's back-transition deceleration (VT_B_DEC_MSS, default 2 m/s^2: 10 s), 18 s, rounded up
//   (beyond the seed: our choice, from those two figures);
inline constexpr double kDefaultMaxTimeToHover_s = 20.0;
// - the back-transition takes the forward one's duration (transition.duration_s) when
//   back_duration_s is 0;
// - with a failed motor the controller knows of, the final descent keeps descent_rate_m_s
//   (motor_out_final_descent_rate_m_s 0): slowing the descent needs thrust above the hover's,
//   and a motor-out hover trim may have none (the seed's aircraft without a wing rotor hovers
//   with rotor 1 at its limit: slowing to 0.5 m/s at 6 m saturates it, the allocator gives up
//   yaw and the aircraft spins in; at a steady 1 m/s it lands). Our choice, beyond the seed.

struct LandingParams {
  double back_duration_s = 0.0;  // t_trans of the reversed eq. (39); 0: TransitionParams::duration_s
  double cruise_hold_s = 2.0;    // cruise held this long before the back-transition (back: from the
                                 // cruise trim; both: after the forward hold)
  double descent_rate_m_s = kDefaultDescentRate_m_s;
  double final_descent_rate_m_s = kDefaultFinalDescentRate_m_s;
  double final_altitude_m = kDefaultFinalAltitude_m;
  double max_touchdown_sink_rate_m_s = kDefaultMaxTouchdownSinkRate_m_s;
  double max_touchdown_ground_speed_m_s = kDefaultMaxTouchdownGroundSpeed_m_s;
  double max_time_to_hover_s = kDefaultMaxTimeToHover_s;
  double landing_max_time_s = 120.0;  // the back-transition and landing simulated at most this long
  double motor_out_final_descent_rate_m_s = 0.0;  // a known failed motor: below final_altitude_m; 0: descent_rate_m_s
};

// The back-transition's duration, t_trans of the reversed eq. (39): back_duration_s, or the
// forward one's (duration_s) when 0.
double back_duration_s(const LandingParams& landing, double duration_s);

inline constexpr FieldRange kBackDurationRange_s{0.0, false, 120.0, false};  // 0: duration_s
inline constexpr FieldRange kCruiseHoldRange_s{0.0, false, 600.0, false};
inline constexpr FieldRange kDescentRateRange_m_s{0.0, true, 10.0, false};
inline constexpr FieldRange kFinalAltitudeRange_m{0.0, false, 304.8, false};
inline constexpr FieldRange kMaxTouchdownSinkRateRange_m_s{0.0, true, 20.0, false};
inline constexpr FieldRange kMaxTouchdownGroundSpeedRange_m_s{0.0, true, 50.0, false};
inline constexpr FieldRange kMaxTimeToHoverRange_s{0.0, true, 600.0, false};
inline constexpr FieldRange kLandingMaxTimeRange_s{0.0, true, 3600.0, false};
inline constexpr FieldRange kMotorOutFinalDescentRateRange_m_s{0.0, false, 10.0, false};  // 0: descent_rate

}  // namespace h2vtol
