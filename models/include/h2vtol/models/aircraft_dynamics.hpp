#pragma once
// Forces and moments of the five-motor aircraft for the 6-DOF equations (seed section 5):
// rotor thrusts along their tilted axes with their moments (eq. 4, 20, 27-31), each rotor's
// thrust responding to its axial inflow (momentum theory at constant power), the wing's
// aerodynamic force in the wind frame rotated to body axes (eq. 21) with the linear moments of
// eq. (32)-(34), and gravity (eq. 22).
//
// Beyond the seed (each defaults to the seed's model where the seed has one):
// - pitch control in forward flight: C_m0 and an elevator C_m,de * de added to eq. (33). The
//   seed's aircraft has none (its horizontal rotors at z = 0 and wing rotors at x = 0 give no
//   pitch moment at phi = 90 deg, eq. 29), so with C_m,alpha < 0 it cannot trim in cruise; the
//   seed says eq. (32)-(34) "include wing and tail contributions", which is where these live.
// - rate damping C_l,p, C_m,q, C_n,r (zero in this struct, as the seed has none; a study
//   estimates them from the geometry by default, controls.hpp).
// - ailerons and rudder (issue 16): C_l,da da + C_l,dr dr added to eq. (32) and
//   C_n,dr dr + C_n,da da to eq. (34), each within its limit (zero here: the seed has none).
// - past the stall angle the lift coefficient and the moment's alpha are held at the stall
//   value and a flat-plate drag 1.2 (sin^2 alpha - sin^2 alpha_stall) is added, so that low
//   speeds at large alpha (early transition, gusts) stay bounded.
#include <array>

#include "h2vtol/models/aircraft.hpp"
#include "h2vtol/models/effectiveness.hpp"
#include "h2vtol/models/field_range.hpp"
#include "h2vtol/models/rigid_body.hpp"

namespace h2vtol {

// The wing's geometry and polar come from WingParams (S, b, C_L0, C_La of eq. 15, C_D0, K); the
// seed gives no moment derivatives: the defaults of eq. (32)-(34) are assumed (stable signs).
struct AeroParams {
  double area_m2;                   // S
  double span_m;                    // b
  double mean_chord_m;              // c-bar of eq. (33)
  double zero_lift_coefficient;     // C_L0 (eq. 15)
  double lift_slope_per_rad;        // C_La (eq. 15)
  double zero_lift_drag_coefficient;  // C_D0 (eq. 17)
  double induced_drag_factor;       // K (eq. 17)
  double roll_moment_beta = -0.05;  // C_l,beta (eq. 32); < 0 is dihedral-stable
  double pitch_moment_alpha = -0.5;  // C_m,alpha (eq. 33); < 0 is stable
  double yaw_moment_beta = 0.05;    // C_n,beta (eq. 34); > 0 is weathercock-stable
  double max_lift_coefficient = WingParams{}.max_lift_coefficient;  // C_L,max: the stall
  double pitch_moment_zero = 0.0;          // C_m0 (added to eq. 33)
  double elevator_pitch_moment_per_rad = 0.0;  // C_m,de (added to eq. 33); 0: no elevator
  double elevator_max_rad = 0.0;           // |de| limit
  double roll_damping = 0.0;               // C_l,p per p b / (2 V)
  double pitch_damping = 0.0;              // C_m,q per q c / (2 V)
  double yaw_damping = 0.0;                // C_n,r per r b / (2 V)
  double aileron_roll_moment_per_rad = 0.0;  // C_l,da (added to eq. 32); 0: no ailerons
  double aileron_yaw_moment_per_rad = 0.0;   // C_n,da (added to eq. 34): adverse/proverse yaw
  double aileron_max_rad = 0.0;              // |da| limit
  double rudder_yaw_moment_per_rad = 0.0;    // C_n,dr (added to eq. 34); 0: no rudder
  double rudder_roll_moment_per_rad = 0.0;   // C_l,dr (added to eq. 32)
  double rudder_max_rad = 0.0;               // |dr| limit
  // C_Y,beta: side force Y = q S C_Y,beta beta (added to eq. 21, which has none; beyond the
  // seed). < 0 opposes the sideslip. The study's default is the fin's (controls.hpp).
  double side_force_beta = 0.0;
};

// Allowed ranges of the moment coefficients (validate checks them).
inline constexpr FieldRange kRollMomentBetaRange_per_rad{-5.0, false, 5.0, false};
inline constexpr FieldRange kPitchMomentAlphaRange_per_rad{-10.0, false, 10.0, false};
inline constexpr FieldRange kYawMomentBetaRange_per_rad{-5.0, false, 5.0, false};
inline constexpr FieldRange kPitchMomentZeroRange{-1.0, false, 1.0, false};
inline constexpr FieldRange kElevatorPitchMomentRange_per_rad{-10.0, false, 0.0, false};
inline constexpr FieldRange kRollDampingRange{-10.0, false, 0.0, false};
inline constexpr FieldRange kPitchDampingRange{-100.0, false, 0.0, false};
inline constexpr FieldRange kYawDampingRange{-10.0, false, 0.0, false};
inline constexpr FieldRange kSideForceBetaRange_per_rad{-5.0, false, 0.0, false};
// Control-surface derivatives (per rad) and limits (degrees, as a study gives them).
inline constexpr FieldRange kAileronRollMomentRange_per_rad{0.0, false, 2.0, false};
inline constexpr FieldRange kRudderYawMomentRange_per_rad{-2.0, false, 2.0, false};
inline constexpr FieldRange kSurfaceCrossMomentRange_per_rad{-2.0, false, 2.0, false};
inline constexpr FieldRange kSurfaceMaxRange_deg{0.0, false, 45.0, false};
// Differential tilt of rotors 2-3 about the scheduled tilt (degrees, as a study gives it).
inline constexpr FieldRange kDifferentialTiltRange_deg{0.0, false, 30.0, false};

// The rotors' figure of merit, motor efficiency and maximum thrust, and the avionics power, are
// the sizing model's (RotorParams, AircraftParams), defaults included.
struct AircraftDynamicsParams {
  RigidBodyParams body;
  VehicleGeometry geometry;
  AeroParams aero;
  double density_kg_m3;
  double rotor_disk_area_m2;   // A_i of each rotor
  bool rotor_inflow = true;    // thrust responds to axial inflow (the hover damping)
  // per rotor, in still air (the command's upper bound)
  double max_thrust_N = RotorParams{}.max_thrust_N;
  double figure_of_merit = RotorParams{}.figure_of_merit;    // eq. (38)
  double motor_efficiency = RotorParams{}.motor_efficiency;  // eq. (38)
  double avionics_power_W = AircraftParams{}.avionics_power_W;  // eq. (38)
  // Rotors 2-3 may tilt by +-delta about the scheduled tilt, in opposite senses, for yaw
  // (issue 16; beyond the seed, whose tilt is common): |delta| <= this. 0: the seed's common tilt.
  double max_differential_tilt_rad = 0.0;
};

// Throws InputError naming the field (with its study path, "aero.roll_moment_beta", ...) when a
// moment coefficient, the rotors' torque coefficient or the rotor values above leave their range.
void validate(const AircraftDynamicsParams& params);

// The commands: each rotor's thrust setting, expressed as the thrust it gives in still air
// (a power setting, P = T^{3/2} / sqrt(2 rho A)); tilts of rotors 1-3 (eq. 4, each its own:
// rotors 2-3 differ by the differential tilt); the surfaces.
struct RotorControls {
  std::array<double, kRotorCount> thrust_N;  // commanded thrust in still air
  std::array<double, 3> tilt_rad;            // rotors 1-3 (eq. 4)
  double elevator_rad = 0.0;
  double aileron_rad = 0.0;  // > 0: C_l,da da (right wing down for C_l,da > 0)
  double rudder_rad = 0.0;
};

// The three surfaces' deflections.
struct SurfaceDeflections {
  double elevator_rad = 0.0;
  double aileron_rad = 0.0;
  double rudder_rad = 0.0;
};

struct BodyWrench {
  Eigen::Vector3d F_B;
  Eigen::Vector3d M_B;
};

// Thrust of a rotor commanded to T_cmd in still air when its hub moves at V_c along its thrust
// axis (climb positive), at the constant ideal power P = T_cmd v_h (eq. 8-9): momentum theory
// P = T (V_c + v_i), v_i = -V_c / 2 + sqrt(V_c^2 / 4 + T / (2 rho A)) (eq. 10-11), solved for T.
// At V_c = 0 it is T_cmd and dT/dV_c = -T / (3 v_h): the hover damping. T falls as P / V_c at
// large climb ratios (a propeller at constant power). The same expression is continued into
// slow descent (where momentum theory is an approximation: the vortex-ring state).
double inflow_corrected_thrust_N(double commanded_N, double axial_velocity_m_s,
                                 double density_kg_m3, double disk_area_m2);

// The inverse: the command (still-air thrust) that gives thrust T at axial inflow V_c.
double command_for_thrust_N(double thrust_N, double axial_velocity_m_s, double density_kg_m3,
                            double disk_area_m2);

// Electrical power of one rotor at command T_cmd, eq. (38) without avionics:
// T_cmd^{3/2} / (eta_motor FM) sqrt(1 / (2 rho A)); the power is the same at any inflow.
double rotor_electrical_power_W(const AircraftDynamicsParams& p, double commanded_N);

// Total electrical power of the commands, avionics included.
double aircraft_power_W(const AircraftDynamicsParams& p, const RotorControls& c);

// Axial inflow of rotor i (hub velocity relative to the air along its thrust axis).
double rotor_axial_velocity_m_s(const AircraftDynamicsParams& p, int rotor,
                                const Eigen::Vector3d& v_air_B, const Eigen::Vector3d& w_B,
                                double tilt_rad);

// Aerodynamic force and moment of the wing alone at air-relative body velocity v_air_B and
// rates w_B (eq. 21, 32-34 with the additions above). The surfaces add only moments (their
// lift and side force are neglected): q S b (C_l,da da + C_l,dr dr), q S c C_m,de de,
// q S b (C_n,dr dr + C_n,da da).
BodyWrench wing_wrench(const AeroParams& a, double density_kg_m3, const Eigen::Vector3d& v_air_B,
                       const Eigen::Vector3d& w_B, const SurfaceDeflections& surfaces);
inline BodyWrench wing_wrench(const AeroParams& a, double density_kg_m3,
                              const Eigen::Vector3d& v_air_B, const Eigen::Vector3d& w_B,
                              double elevator_rad) {
  return wing_wrench(a, density_kg_m3, v_air_B, w_B, SurfaceDeflections{elevator_rad, 0.0, 0.0});
}

// Everything on the body: rotors, wing, gravity. `wind_B` is the air's velocity in body axes
// (the aerodynamics and the rotor inflow see v_B - wind_B).
BodyWrench aircraft_wrench(const AircraftDynamicsParams& p, const State12& x,
                           const RotorControls& c,
                           const Eigen::Vector3d& wind_B = Eigen::Vector3d::Zero());

// dx/dt of eq. (18)-(26) with aircraft_wrench.
State12 aircraft_derivative(const AircraftDynamicsParams& p, const State12& x,
                            const RotorControls& c,
                            const Eigen::Vector3d& wind_B = Eigen::Vector3d::Zero());

}  // namespace h2vtol
