#include "h2vtol/models/rigid_body.hpp"

#include <Eigen/Cholesky>
#include <cmath>

#include "check.hpp"
#include "h2vtol/models/constants.hpp"

namespace h2vtol {

void validate(const RigidBodyParams& b) {
  detail::require_positive("rigid_body.mass_kg", b.mass_kg);
  const Eigen::Matrix3d& I = b.inertia_kg_m2;
  if (!I.allFinite() || !I.isApprox(I.transpose(), 1e-12)) {
    throw InputError("rigid_body.inertia_kg_m2",
                     "rigid_body.inertia_kg_m2: must be a finite symmetric matrix");
  }
  Eigen::LLT<Eigen::Matrix3d> llt(I);
  if (llt.info() != Eigen::Success) {
    throw InputError("rigid_body.inertia_kg_m2",
                     "rigid_body.inertia_kg_m2: must be positive definite");
  }
}

Eigen::Matrix3d rotation_ned_from_body(double phi, double theta, double psi) {
  const double cf = std::cos(phi), sf = std::sin(phi);
  const double ct = std::cos(theta), st = std::sin(theta);
  const double cp = std::cos(psi), sp = std::sin(psi);
  Eigen::Matrix3d R;
  R << ct * cp, sf * st * cp - cf * sp, cf * st * cp + sf * sp,  //
      ct * sp, sf * st * sp + cf * cp, cf * st * sp - sf * cp,   //
      -st, sf * ct, cf * ct;
  return R;
}

Eigen::Vector3d gravity_body_N(double mass_kg, double phi, double theta) {
  // eq. (22)
  return mass_kg * kGravity_m_s2 *
         Eigen::Vector3d(-std::sin(theta), std::cos(theta) * std::sin(phi),
                         std::cos(theta) * std::cos(phi));
}

State12 rigid_body_derivative(const RigidBodyParams& body, const State12& x,
                              const Eigen::Vector3d& F_B, const Eigen::Vector3d& M_B) {
  const Eigen::Vector3d v_B = x.segment<3>(state::u);
  const Eigen::Vector3d w_B = x.segment<3>(state::p);
  const double phi = x[state::phi], theta = x[state::theta], psi = x[state::psi];
  State12 dx;
  // eq. (18): dv_B/dt = F_B / m - w_B x v_B
  dx.segment<3>(state::u) = F_B / body.mass_kg - w_B.cross(v_B);
  // eq. (23): I dw_B/dt = M_B - w_B x (I w_B)
  const Eigen::Matrix3d& I = body.inertia_kg_m2;
  dx.segment<3>(state::p) = I.ldlt().solve(M_B - w_B.cross(I * w_B));
  // Euler-angle kinematics
  const double sf = std::sin(phi), cf = std::cos(phi);
  const double ct = std::cos(theta), tt = std::tan(theta);
  const double p = w_B[0], q = w_B[1], r = w_B[2];
  dx[state::phi] = p + (q * sf + r * cf) * tt;
  dx[state::theta] = q * cf - r * sf;
  dx[state::psi] = (q * sf + r * cf) / ct;
  // NED position
  dx.segment<3>(state::x_E) = rotation_ned_from_body(phi, theta, psi) * v_B;
  return dx;
}

double kinetic_energy_J(const RigidBodyParams& body, const State12& x) {
  const Eigen::Vector3d v_B = x.segment<3>(state::u);
  const Eigen::Vector3d w_B = x.segment<3>(state::p);
  return 0.5 * body.mass_kg * v_B.squaredNorm() + 0.5 * w_B.dot(body.inertia_kg_m2 * w_B);
}

Eigen::Vector3d angular_momentum_ned(const RigidBodyParams& body, const State12& x) {
  const Eigen::Vector3d w_B = x.segment<3>(state::p);
  return rotation_ned_from_body(x[state::phi], x[state::theta], x[state::psi]) *
         (body.inertia_kg_m2 * w_B);
}

}  // namespace h2vtol
