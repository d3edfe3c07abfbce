#pragma once
// Forces and moments of the five-motor aircraft for the 6-DOF equations (seed section 5):
// rotor thrusts along their tilted axes with their moments (eq. 4, 20, 27-31), each rotor's
// thrust responding to its axial inflow (momentum theory), the wing's aerodynamic force in the
// wind frame rotated to body axes (eq. 21) with the linear moments of eq. (32)-(34), and
// gravity (eq. 22).
#include <array>

#include "h2vtol/models/effectiveness.hpp"
#include "h2vtol/models/rigid_body.hpp"

namespace h2vtol {

struct AeroParams {
  double area_m2;                   // S
  double span_m;                    // b
  double mean_chord_m;              // c-bar of eq. (33)
  double zero_lift_coefficient;     // C_L0 (eq. 15)
  double lift_slope_per_rad;        // C_La (eq. 15)
  double zero_lift_drag_coefficient;  // C_D0 (eq. 17)
  double induced_drag_factor;       // K (eq. 17)
  double roll_moment_beta;          // C_l,beta (eq. 32)
  double pitch_moment_alpha;        // C_m,alpha (eq. 33)
  double yaw_moment_beta;           // C_n,beta (eq. 34)
};

struct AircraftDynamicsParams {
  RigidBodyParams body;
  VehicleGeometry geometry;
  AeroParams aero;
  double density_kg_m3;
  double rotor_disk_area_m2;  // A_i of each rotor
  bool rotor_inflow = true;   // thrust responds to axial inflow (the hover damping)
};

struct RotorControls {
  std::array<double, kRotorCount> thrust_N;  // commanded thrust in still air
  std::array<double, 3> tilt_rad;            // rotors 1-3 (eq. 4)
};

struct BodyWrench {
  Eigen::Vector3d F_B;
  Eigen::Vector3d M_B;
};

// Thrust of a rotor commanded to T_cmd in still air when its hub moves at V_c along its thrust
// axis (climb positive): at constant power, momentum theory P = T (V_c + v) with
// v = v_h - V_c / 2 gives dT/dV_c = -T / (3 v_h), v_h = sqrt(T / (2 rho A)) (eq. 8):
// T = T_cmd (1 - V_c / (3 v_h)), never below zero.
double inflow_corrected_thrust_N(double commanded_N, double axial_velocity_m_s,
                                 double density_kg_m3, double disk_area_m2);

BodyWrench aircraft_wrench(const AircraftDynamicsParams& p, const State12& x,
                           const RotorControls& c);

// dx/dt of eq. (18)-(26) with aircraft_wrench.
State12 aircraft_derivative(const AircraftDynamicsParams& p, const State12& x,
                            const RotorControls& c);

}  // namespace h2vtol
