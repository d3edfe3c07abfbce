#pragma once
// The transition controller's one update (transition.hpp describes it), shared by the forward
// transition (transition.cpp) and the back-transition and landing (back_transition.cpp).
#include <array>

#include <Eigen/Core>

#include "h2vtol/models/aircraft_dynamics.hpp"
#include "h2vtol/models/transition.hpp"

namespace h2vtol::detail {

struct Allocated {
  RotorControls commands;
  std::array<double, kRotorCount> thrust_N;
  std::array<double, 3> tilt_delta_rad;  // rotors 1-3 about the scheduled tilt
  double tilt_thrust_N;                  // min T cos(delta) of rotors 2-3: the next d bound
  bool saturated;
};

// What the controller tracks at one update. The forward transition: tilt and pitch on the
// schedule, altitude h_0 at zero climb rate, the target airspeed, no pitch for speed.
struct ControlReference {
  double tilt_rad;            // the scheduled common tilt of rotors 1-3
  double progress;            // s = tilt / phi_max: the pitch reference theta_cruise s
  double altitude_m;          // h_ref
  double climb_rate_m_s;      // dh_ref/dt (the damping term acts on dh/dt - dh_ref/dt)
  double airspeed_m_s;        // V_ref along the heading
  // Pitch for speed (back-transition): with the rotors tilted back they make no F_x, so the
  // speed error pitches the aircraft as a multicopter does, theta += (1 - s) clamp(-a_fwd / g,
  // +-theta_lim) (tan theta = a / g for small angles). Pitching up a wing that still lifts
  // raises the lift and the rotors' share falls: the backward rotor force (W - L) sin theta,
  // L = q S (C_L0 + C_La theta) (eq. 14-15), is greatest at theta* = (W - q S C_L0) /
  // (2 q S C_La); theta_lim = clamp(theta*, 0, max_roll_reference_rad) (the lateral hold's lean
  // limit; beyond the seed: our choice). false: off (the forward transition).
  bool pitch_for_speed;
  // The speed error from the ground speed instead of the airspeed along the heading: the
  // back-transition stops over the ground (in a steady wind, holding zero airspeed would drift
  // downwind at the wind's speed and never hover over a point). false: the forward transition.
  bool ground_speed = false;
};

Allocated control(const AircraftDynamicsParams& p, const TransitionParams& tp, double theta_cruise,
                  const ControlReference& ref, const State12& x, const Eigen::Vector3d& wind_E,
                  const Eigen::Vector3d& wind_B, const Eigen::Matrix3d& R, double tilt_thrust_N,
                  int failed_known = -1);  // a failed rotor the controller knows of (-1: none)

// One RK4 step of eq. (18)-(34) from (t, x) over dt with the commands c held: the steady wind
// wind_E (NED, at the step's start) and the turbulence turb_B (body axes, per step).
State12 flight_step(const AircraftDynamicsParams& p, const State12& x, const RotorControls& c,
                    const Eigen::Vector3d& wind_E, const Eigen::Vector3d& turb_B, double t,
                    double dt);

}  // namespace h2vtol::detail
