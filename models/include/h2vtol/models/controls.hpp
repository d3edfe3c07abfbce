#pragma once
// The controls issue 16 adds to the seed's five-rotor aircraft, and the estimates a study uses
// by default where the seed gives nothing (each beyond the seed; the formulas and their sources
// are here, once):
// - differential tilt of rotors 2-3 (at y = -+y_w) by +-delta about the scheduled tilt phi: a
//   yaw moment. From eq. (4) and (27)-(31) at equal thrust T, the two rotors together give,
//   relative to delta = 0,
//     dM_z = 2 y_w T cos(phi) sin(delta) - spin C_Q R T 2 cos(phi) (1 - cos(delta)),
//   (spin = -1 for rotors 2-3: +2 C_Q R T cos(phi)(1 - cos delta)), about 2 T y_w sin(delta) in
//   hover; no net F_x, F_z changes by 2 T cos(phi)(1 - cos delta). At full tilt (phi = 90 deg)
//   it gives no yaw: differential thrust of the then horizontal rotors does.
//   In the allocators the differential tilt is the variable d = T sin(delta) with rotor 2 at
//   +delta and rotor 3 at -delta: rotor i's thrust T_i n(phi +- delta_i) = T_i cos(delta_i)
//   n(phi) + T_i sin(delta_i) t(phi), t = dn/dphi = [cos phi, 0, sin phi], so the wrench is
//   linear in (T_i cos delta_i, d) exactly; |d| <= tan(delta_max) T_i cos(delta_i) bounds it.
// - rate damping estimated from the geometry:
//     C_l,p = -C_La / 6 (strip theory on a rectangular wing, lift slope C_La of eq. 15: the
//       roll rate p changes the local angle of attack by p y / V, so
//       L = -int q c C_La (p y / V) y dy over [-b/2, b/2] = -q c C_La p b^3 / (12 V) and
//       C_l = L / (q S b) = -(C_La / 6)(p b / 2V); the textbook form -(C_La / 12)(1 + 3 l)/(1 + l)
//       at taper ratio l = 1: Nelson, "Flight Stability and Automatic Control", 2nd ed. 1998,
//       ch. 5, table of lateral derivatives);
//     C_m,q = -2 |C_m,alpha| l_t / c (the tail's pitch damping -2 eta V_H a_t l_t / c, Nelson
//       ch. 3 / Etkin & Reid 1996, with the static derivative C_m,alpha = -eta V_H a_t taken as
//       the tail's alone and no downwash);
//     C_n,r = -2 |C_n,beta| l_v / b (the fin's yaw damping -2 eta_v V_v a_v l_v / b, Nelson
//       ch. 5, with C_n,beta = eta_v V_v a_v taken as the fin's alone),
//   l_t = l_v the tail arm (aero.tail_arm_m).
// - the side force from sideslip, C_Y,beta = -a_v S_v / S = -|C_n,beta| b / l_v: the fin's lift
//   a_v beta on its area S_v, with C_n,beta = a_v S_v l_v / (S b) taken as the fin's alone as
//   above (Nelson ch. 5; the fuselage's own side force is neglected: -0.1 for the seed's
//   aircraft with C_n,beta 0.05, b 2 m, l_v 1 m, where the Aerosonde's whole airframe has -0.98,
//   Beard & McLain 2012, table E.2); 0 without a tail arm. The wing-body's own (smaller) pitch and yaw
//   damping is neglected: the estimates are conservative.
// - the rotors' reaction-torque coefficient Q / (T R) of eq. (31) from momentum theory:
//   Q Omega = P = T v_h / FM (eq. 9-10), so Q / (T R) = v_h / (FM Omega R); with T ~ Omega^2
//   (fixed pitch) v_h / (Omega R) is the same at every thrust, and at the maximum thrust
//   (tip speed V_tip) C_Q = sqrt(T_max / (2 rho A)) / (FM V_tip): 0.082 for the seed's rotor
//   (T_max 36 N, R 0.25 m, FM 0.75, V_tip 140 m/s).
#include <array>

#include <Eigen/Core>

#include "h2vtol/models/aircraft_dynamics.hpp"
#include "h2vtol/models/effectiveness.hpp"

namespace h2vtol {

// Rate-damping estimates (see the header comment).
double estimated_roll_damping(double lift_slope_per_rad);
double estimated_pitch_damping(double pitch_moment_alpha_per_rad, double tail_arm_m,
                               double mean_chord_m);
double estimated_yaw_damping(double yaw_moment_beta_per_rad, double tail_arm_m, double span_m);
// C_Y,beta of the fin (see the header comment).
double estimated_side_force_beta(double yaw_moment_beta_per_rad, double tail_arm_m, double span_m);

// C_Q of eq. (31) from the rotor (see the header comment).
double derived_torque_coefficient(double max_thrust_N, double density_kg_m3, double disk_area_m2,
                                  double figure_of_merit, double tip_speed_m_s);

// The wrench column [F; M] of the differential-tilt variable d = T sin(delta) (rotor 2 at
// +delta, rotor 3 at -delta) about the common tilt phi: t_2 - t_3 terms of eq. (27), (30)-(31)
// with t = [cos phi, 0, sin phi].
Eigen::Matrix<double, 6, 1> differential_tilt_column(const VehicleGeometry& g, double tilt_rad);

// Hover (eq. 35-37 with the yaw balance) on [F_z, M_x, M_y, M_z] from the five thrusts and the
// differential tilt (column 5): bounded_allocate with |d| <= tan(delta_max) min(T_2, T_3)
// iterated to a consistent bound (the thrusts are only known after the allocation). `achieved`
// is the allocator's verdict on the consistent bound; thrust_N are the rotors' thrusts along
// their tilted axes (hypot(T cos delta, d)), tilt_delta_rad rotors 1-3's deltas (0, +d, -d).
struct HoverTiltAllocation {
  bool achieved = false;
  bool no_convergence = false;
  std::array<double, kRotorCount> thrust_N{};
  std::array<double, 3> tilt_delta_rad{};
  Eigen::Matrix<double, 4, 1> achieved_wrench = Eigen::Matrix<double, 4, 1>::Zero();
  double residual_norm = 0.0;
  std::array<bool, kRotorCount> at_lower{};
  std::array<bool, kRotorCount> at_upper{};
  bool tilt_at_limit = false;
};
HoverTiltAllocation allocate_hover_with_tilt(const VehicleGeometry& g,
                                             const Eigen::Matrix<double, 4, 1>& u,
                                             const std::array<double, kRotorCount>& min_thrust_N,
                                             const std::array<double, kRotorCount>& max_thrust_N,
                                             double max_differential_tilt_rad,
                                             double nominal_thrust_N);

}  // namespace h2vtol

namespace h2vtol {

// The transition allocator's actuators (issue 16): the five thrusts (along n(phi), i.e.
// T cos(delta) for rotors 2-3), the differential tilt d = T sin(delta) of rotors 2-3, and the
// elevator, ailerons and rudder, whose moment columns grow with the dynamic pressure
// q = rho V^2 / 2 (q S c C_m,de, q S b [C_l,da; C_n,da], q S b [C_l,dr; C_n,dr]). A surface's
// variable is scaled so that its full deflection counts like a rotor's full thrust in the
// allocator's least-change term: e = deflection T_max / deflection_max; d likewise, e = d /
// tan(delta_max) (otherwise the allocator, preferring the most effective actuator per unit,
// would run the differential tilt into its bound before it used the ailerons in cruise).
inline constexpr int kTransitionActuators = kRotorCount + 4;
inline constexpr int kActuatorDifferentialTilt = kRotorCount;
inline constexpr int kActuatorElevator = kRotorCount + 1;
inline constexpr int kActuatorAileron = kRotorCount + 2;
inline constexpr int kActuatorRudder = kRotorCount + 3;

struct TransitionActuators {
  Eigen::Matrix<double, 5, kTransitionActuators> B;  // rows [F_x, F_z, M_x, M_y, M_z]
  Eigen::Matrix<double, kTransitionActuators, 1> lo, hi;
  Eigen::Matrix<double, kTransitionActuators, 1> scale;  // variable = physical value * scale
  std::array<double, kRotorCount> axial_velocity_m_s;     // at the common tilt
};

// At common tilt phi, air-relative velocity v_air_B and rates w_B. Each thrust is bounded by
// what T_max gives at its axial inflow; |d| <= tan(delta_max) tilt_thrust_N, tilt_thrust_N the
// smaller of rotors 2-3's thrusts T cos(delta) at the previous update (the bound needs the
// thrust the allocation is about to set: one update's lag).
TransitionActuators transition_actuators(const AircraftDynamicsParams& p, double tilt_rad,
                                         const Eigen::Vector3d& v_air_B,
                                         const Eigen::Vector3d& w_B, double tilt_thrust_N);

// The commands of an allocated actuator vector: rotors 2-3 at phi +- delta, delta =
// atan2(d, T cos delta) (within +-delta_max), their thrust hypot(T cos delta, d); each command is
// the still-air thrust that gives the thrust at the rotor's axial inflow (at its own tilt).
struct TransitionCommands {
  RotorControls commands;
  std::array<double, kRotorCount> thrust_N;  // along each rotor's own axis
  std::array<double, 3> tilt_delta_rad;
};
TransitionCommands transition_commands(const AircraftDynamicsParams& p,
                                       const TransitionActuators& act, double tilt_rad,
                                       const Eigen::Matrix<double, kTransitionActuators, 1>& a,
                                       const Eigen::Vector3d& v_air_B, const Eigen::Vector3d& w_B);

}  // namespace h2vtol
