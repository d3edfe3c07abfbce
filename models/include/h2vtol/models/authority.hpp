#pragma once
// Control authority at hover (seed section 11.4, eq. 76-78).
#include <Eigen/Core>
#include <array>

#include "h2vtol/models/effectiveness.hpp"

namespace h2vtol {

struct ControlAuthority {
  // The seed's formulas: eq. (76) M_x,max = 2 y_w T_max from the wing rotors; eq. (77)
  // p_dot_max = M_x,max / I_xx; eq. (78) M_y = T_1 x_1 - (T_2 + T_3)/2 x_r at the thrust limits.
  double seed_roll_moment_Nm;
  double seed_roll_acceleration_rad_s2;
  double seed_pitch_moment_Nm;
  // With the allocator: the largest moment about each axis that the five rotors can give while
  // still holding the weight (F_z = -m g, other moments zero), and the angular accelerations
  // M / I. Found by bisection on the commanded moment with bounded_allocate; with
  // max_differential_tilt_rad > 0 rotors 2-3's differential tilt is an actuator too
  // (controls.hpp, allocate_hover_with_tilt).
  Eigen::Vector3d max_moment_Nm;
  Eigen::Vector3d max_angular_acceleration_rad_s2;
};

ControlAuthority hover_control_authority(const VehicleGeometry& geometry, double mass_kg,
                                         const Eigen::Vector3d& principal_inertia_kg_m2,
                                         const std::array<double, kRotorCount>& min_thrust_N,
                                         const std::array<double, kRotorCount>& max_thrust_N,
                                         double max_differential_tilt_rad = 0.0);

}  // namespace h2vtol
