#pragma once
// Trim (seed section 11.1, eq. 69-70): hover (eq. 35-37 with the yaw balance) through the
// bounded allocator, and steady level cruise (eq. 40-42 with angle of attack and pitch).
#include <array>

#include <vector>

#include "h2vtol/models/aircraft_dynamics.hpp"
#include "h2vtol/numerics/allocation.hpp"
#include "h2vtol/models/atmosphere.hpp"
#include "h2vtol/models/effectiveness.hpp"
#include "h2vtol/models/wing.hpp"

namespace h2vtol {

enum class TrimStatus { trimmed, infeasible, no_convergence };

struct HoverTrim {
  TrimStatus status;
  std::array<double, kRotorCount> thrust_N;
  Eigen::Matrix<double, 4, 1> residual;  // [F_z + m g, M_x, M_y, M_z] left over
  double residual_norm;
  std::array<bool, kRotorCount> saturated;
  std::array<double, 3> tilt_delta_rad{};  // rotors 1-3 about phi = 0 (differential tilt)
  bool tilt_saturated = false;             // the differential tilt at its limit
};

// Hover at zero tilt: thrusts with sum T_i = m g (eq. 35), sum x_i T_i = 0 (eq. 36),
// sum y_i T_i = 0 (eq. 37) and the reaction torques balanced, within [min, max] per rotor
// (a failed rotor: min = max = 0), closest to equal shares. Infeasible when no such thrusts
// exist; the residual says by how much. With max_differential_tilt_rad > 0 rotors 2-3 may also
// tilt by +-delta (controls.hpp, allocate_hover_with_tilt): thrust_N are then the thrusts along
// the tilted axes and tilt_delta_rad the deltas. 0 (the default): the seed's common tilt.
HoverTrim trim_hover(const VehicleGeometry& geometry, double mass_kg,
                     const std::array<double, kRotorCount>& min_thrust_N,
                     const std::array<double, kRotorCount>& max_thrust_N,
                     double max_differential_tilt_rad = 0.0);

struct CruiseTrim {
  TrimStatus status;
  double angle_of_attack_rad;  // = pitch theta in level flight
  double thrust_N;             // total of rotors 1-3 at phi = 90 deg, along x_B
  double lift_N;
  double drag_N;
  double lift_coefficient;
  double residual_x_N;         // sum of body-x forces at the solution
  double residual_z_N;         // sum of body-z forces
  int iterations;
};

// Level flight at airspeed V with the tilt rotors horizontal and the wing rotors off
// (eq. 40-42): unknowns alpha and the thrust T; body-axis balance with the aerodynamic force of
// eq. (21), the lift of eq. (14)-(15) with C_L = C_L0 + C_La alpha, the drag polar of eq. (17)
// and gravity of eq. (22) at theta = alpha:
//   T - D cos(a) + L sin(a) - m g sin(a) = 0,   -D sin(a) - L cos(a) + m g cos(a) = 0.
// Newton's method; infeasible when the required C_L exceeds C_L,max (stall) or T < 0.
CruiseTrim trim_cruise(const WingParams& wing, double mass_kg, double airspeed_m_s,
                       const Air& air);

// Trim at an intermediate tilt (the transition corridor, seed 6.2 and 11.1): level flight at
// airspeed V with rotors 1-3 at tilt phi and the body pitched to theta = alpha; for each alpha
// on a grid in [alpha_min, alpha_max] the five thrusts and the elevator are allocated
// (bounded_allocate) to cancel the wing's force and moment (eq. 21, 32-34) and gravity
// (eq. 22) in the rows [F_x, F_z, M_x, M_y, M_z]. Each rotor's thrust is bounded by what its
// maximum command gives at its axial inflow V sin(phi_i - alpha) (aircraft_dynamics.hpp). The
// trim is the attainable alpha with the least electrical power; when none is attainable, the
// alpha with the least residual, status infeasible.
struct TransitionTrim {
  TrimStatus status;
  double airspeed_m_s;
  double tilt_rad;
  double angle_of_attack_rad;
  std::array<double, kRotorCount> thrust_N;   // actual thrusts at the inflow
  std::array<double, kRotorCount> command_N;  // the still-air commands that give them
  double elevator_rad;
  double total_thrust_N;
  double power_W;        // electrical, eq. (38) at the commands, avionics included
  double residual_norm;  // of the best alpha when infeasible
};

TransitionTrim trim_transition(const AircraftDynamicsParams& params, double airspeed_m_s,
                               double tilt_rad, double alpha_min_rad = -0.1,
                               double alpha_max_rad = 0.25, int alpha_steps = 71);

// The corridor: trim_transition on every (airspeed, tilt) of the grid, airspeed-major.
std::vector<TransitionTrim> transition_corridor(const AircraftDynamicsParams& params,
                                                const std::vector<double>& airspeeds_m_s,
                                                const std::vector<double>& tilts_rad);

}  // namespace h2vtol
