#pragma once
// Names in the 6-DOF code (Drake's monogram style): a frame is a capital letter after the
// quantity -- B body axes, E the earth-fixed NED frame (north, east, down): v_B, w_B, F_B, M_B,
// p_E, wind_E; a rotation R_EB takes B components to E. Units are suffixes too, and a frame
// never takes a unit's letter: _N newtons (thrust_N, gravity_body_N), _W watts, _A amperes, _V,
// _J, _K, _m, _s, _rad, _kg. So the wind (aerodynamic) axes of eq. (21) have no letter (W is the
// watt) and are named in words; "ned" spelt out in a name (rotation_ned_from_body,
// velocity_ned_m_s) is the E frame. The HDF5 datasets of `h2vtol simulate` keep their published
// names (/state/x_N, ...).
//
// Rigid-body equations of motion, seed section 5 (eq. 18-26) with the state of eq. (71):
// x = [u v w p q r phi theta psi x_E y_E z_E]: body-axis velocity v_B, body rates w_B, Euler
// angles (roll phi, pitch theta, yaw psi; Z-Y-X sequence) and NED position p_E (z down).
#include <Eigen/Dense>  // cross products (Geometry), solves (Cholesky, LU)

namespace h2vtol {

using State12 = Eigen::Matrix<double, 12, 1>;

namespace state {
inline constexpr int u = 0, v = 1, w = 2, p = 3, q = 4, r = 5, phi = 6, theta = 7, psi = 8,
                     x_E = 9, y_E = 10, z_E = 11;
}  // namespace state

struct RigidBodyParams {
  double mass_kg;
  Eigen::Matrix3d inertia_kg_m2;  // eq. (2); any symmetric positive definite tensor
};

// Throws InputError naming the field (mass > 0, inertia symmetric positive definite).
void validate(const RigidBodyParams& params);

// R_EB: body-to-NED rotation of the Euler angles (Z-Y-X: psi, then theta, then phi).
Eigen::Matrix3d rotation_ned_from_body(double phi, double theta, double psi);

// eq. (22): gravity in body axes, m g [-sin(theta), cos(theta) sin(phi), cos(theta) cos(phi)].
Eigen::Vector3d gravity_body_N(double mass_kg, double phi, double theta);

// dx/dt for body-axis force F_B (gravity included by the caller) and moment M_B about the CG:
// eq. (18): m dv_B/dt = F_B - w_B x (m v_B);
// eq. (23): I dw_B/dt = M_B - w_B x (I w_B) (eq. 24-26 for principal axes);
// Euler-angle kinematics: dphi = p + (q sin(phi) + r cos(phi)) tan(theta),
//   dtheta = q cos(phi) - r sin(phi), dpsi = (q sin(phi) + r cos(phi)) / cos(theta);
// position: dp_E/dt = R_EB v_B. Singular at theta = +-90 deg (Euler angles).
State12 rigid_body_derivative(const RigidBodyParams& body, const State12& x,
                              const Eigen::Vector3d& F_B, const Eigen::Vector3d& M_B);

// Kinetic energy 1/2 m |v_B|^2 + 1/2 w_B^T I w_B, and the angular momentum about the CG in NED
// axes, R_EB I w_B: both conserved by a torque-free body (the invariants the tests check).
double kinetic_energy_J(const RigidBodyParams& body, const State12& x);
Eigen::Vector3d angular_momentum_ned(const RigidBodyParams& body, const State12& x);

}  // namespace h2vtol
