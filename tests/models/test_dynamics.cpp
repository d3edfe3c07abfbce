// 6-DOF rigid body (seed eq. 18-26, 71) and the integrators against closed-form motion and
// invariants (issue 4, items 1-2).
#include <gtest/gtest.h>

#include <cmath>

#include "h2vtol/models/constants.hpp"
#include "h2vtol/models/error.hpp"
#include "h2vtol/numerics/integrators.hpp"
#include "h2vtol/models/rigid_body.hpp"

namespace h2vtol {
namespace {

constexpr double kG = 9.81;  // seed 1.1.1

RigidBodyParams asymmetric_body() {
  RigidBodyParams b;
  b.mass_kg = 10.0;
  b.inertia_kg_m2 << 1.5, 0.0, -0.1,  //
      0.0, 1.2, 0.0,                  //
      -0.1, 0.0, 2.4;                 // an I_xz term, as eq. (2) allows
  return b;
}

TEST(RigidBody, FreeFallMatchesHalfGTSquared) {
  // Level, at rest, only gravity (eq. 22): w(t) = g t, z_E(t) = g t^2 / 2 (NED, z down).
  RigidBodyParams b{5.0, Eigen::Matrix3d::Identity()};
  auto f = [&](double, const State12& x) {
    return rigid_body_derivative(b, x, gravity_body_N(b.mass_kg, x[state::phi], x[state::theta]),
                                 Eigen::Vector3d::Zero());
  };
  const State12 x0 = State12::Zero();
  const double t = 3.0;
  const State12 x = rk4_integrate(f, 0.0, x0, t, 300);
  EXPECT_NEAR(x[state::w], kG * t, 1e-10);
  EXPECT_NEAR(x[state::z_E], 0.5 * kG * t * t, 1e-9);
  EXPECT_NEAR(x[state::u], 0.0, 1e-12);
  EXPECT_NEAR(x[state::x_E], 0.0, 1e-12);
}

TEST(RigidBody, FreeFallWhenPitchedFallsStraightDownInNed) {
  // Pitched 30 deg, at rest: the body-axis velocity turns with theta, but NED motion is pure
  // free fall (x_E stays 0, z_E = g t^2 / 2).
  RigidBodyParams b{5.0, Eigen::Matrix3d::Identity()};
  State12 x0 = State12::Zero();
  x0[state::theta] = 30.0 * kPi / 180.0;
  auto f = [&](double, const State12& x) {
    return rigid_body_derivative(b, x, gravity_body_N(b.mass_kg, x[state::phi], x[state::theta]),
                                 Eigen::Vector3d::Zero());
  };
  const State12 x = rk4_integrate(f, 0.0, x0, 2.0, 200);
  EXPECT_NEAR(x[state::x_E], 0.0, 1e-9);
  EXPECT_NEAR(x[state::z_E], 0.5 * kG * 4.0, 1e-9);
  // v_B = R_EB^T [0, 0, g t]
  EXPECT_NEAR(x[state::u], -std::sin(x0[state::theta]) * kG * 2.0, 1e-9);
}

TEST(RigidBody, TorqueFreeBodyConservesEnergyAndAngularMomentum) {
  const RigidBodyParams b = asymmetric_body();
  State12 x0 = State12::Zero();
  x0.segment<3>(state::p) << 0.3, 1.1, -0.2;  // tumbling near the intermediate axis
  x0.segment<3>(state::u) << 2.0, 0.0, 0.0;
  auto f = [&](double, const State12& x) {
    return rigid_body_derivative(b, x, Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero());
  };
  AdaptiveOptions o;
  o.relative_tolerance = 1e-11;
  o.absolute_tolerance = 1e-12;
  const auto r = dormand_prince_integrate(f, 0.0, x0, 10.0, o);
  ASSERT_EQ(r.status, IntegrationStatus::reached_end);
  const double e0 = kinetic_energy_J(b, x0), e1 = kinetic_energy_J(b, r.x);
  EXPECT_NEAR(e1, e0, 1e-8 * e0);
  const Eigen::Vector3d h0 = angular_momentum_ned(b, x0), h1 = angular_momentum_ned(b, r.x);
  EXPECT_LT((h1 - h0).norm(), 1e-8 * h0.norm());
}

TEST(RigidBody, SteadySpinAboutAPrincipalAxis) {
  // Principal inertia, spin about z only: w x (I w) = 0, so w stays constant and psi = r t.
  RigidBodyParams b{3.0, Eigen::Vector3d(1.0, 2.0, 3.0).asDiagonal()};
  State12 x0 = State12::Zero();
  x0[state::r] = 0.7;
  auto f = [&](double, const State12& x) {
    return rigid_body_derivative(b, x, Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero());
  };
  const State12 x = rk4_integrate(f, 0.0, x0, 5.0, 500);
  EXPECT_NEAR(x[state::r], 0.7, 1e-14);
  EXPECT_NEAR(x[state::p], 0.0, 1e-14);
  EXPECT_NEAR(x[state::q], 0.0, 1e-14);
  EXPECT_NEAR(x[state::psi], 0.7 * 5.0, 1e-12);
}

TEST(RigidBody, EulerEquationsForPrincipalAxesMatchEq24To26) {
  // I dw/dt + w x (I w) = M with diagonal I gives eq. (24)-(26) component by component.
  const double Ixx = 1.0, Iyy = 2.0, Izz = 3.5;
  RigidBodyParams b{1.0, Eigen::Vector3d(Ixx, Iyy, Izz).asDiagonal()};
  State12 x = State12::Zero();
  x.segment<3>(state::p) << 0.4, -0.3, 0.9;
  const Eigen::Vector3d M(0.2, -0.1, 0.05);
  const State12 dx = rigid_body_derivative(b, x, Eigen::Vector3d::Zero(), M);
  const double p = 0.4, q = -0.3, r = 0.9;
  EXPECT_NEAR(dx[state::p], (M[0] - (Izz - Iyy) * q * r) / Ixx, 1e-15);  // eq. (24)
  EXPECT_NEAR(dx[state::q], (M[1] - (Ixx - Izz) * p * r) / Iyy, 1e-15);  // eq. (25)
  EXPECT_NEAR(dx[state::r], (M[2] - (Iyy - Ixx) * p * q) / Izz, 1e-15);  // eq. (26)
}

TEST(RigidBody, RotationIsOrthonormalAndMatchesGravityEq22) {
  const double phi = 0.3, theta = -0.4, psi = 1.2;
  const Eigen::Matrix3d R = rotation_ned_from_body(phi, theta, psi);
  EXPECT_LT((R * R.transpose() - Eigen::Matrix3d::Identity()).norm(), 1e-14);
  EXPECT_NEAR(R.determinant(), 1.0, 1e-14);
  // Gravity in body axes is R_EB^T m g [0, 0, 1] (eq. 22).
  const Eigen::Vector3d g_B = R.transpose() * Eigen::Vector3d(0, 0, 2.0 * kG);
  EXPECT_LT((g_B - gravity_body_N(2.0, phi, theta)).norm(), 1e-12);
}

TEST(RigidBody, ValidateNamesTheField) {
  RigidBodyParams b{0.0, Eigen::Matrix3d::Identity()};
  EXPECT_THROW(validate(b), InputError);
  b.mass_kg = 1.0;
  b.inertia_kg_m2(0, 0) = -1.0;
  try {
    validate(b);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("rigid_body.inertia_kg_m2"), std::string::npos);
  }
}

// Harmonic oscillator x'' = -x: x = cos t, v = -sin t.
using V2 = Eigen::Matrix<double, 2, 1>;
V2 oscillator(double, const V2& y) { return V2(y[1], -y[0]); }

TEST(Integrators, Rk4ErrorFallsAsHToTheFourth) {
  const V2 y0(1.0, 0.0);
  const double t = 2.0;
  auto error = [&](int steps) {
    const V2 y = rk4_integrate(oscillator, 0.0, y0, t, steps);
    return std::hypot(y[0] - std::cos(t), y[1] + std::sin(t));
  };
  // Halving h divides the error by 2^4 = 16 (global order 4).
  for (int n : {10, 20, 40}) {
    const double ratio = error(n) / error(2 * n);
    EXPECT_NEAR(ratio, 16.0, 1.0) << "n = " << n;
  }
}

TEST(Integrators, AdaptiveStepMeetsItsTolerance) {
  const V2 y0(1.0, 0.0);
  for (double tol : {1e-6, 1e-9}) {
    AdaptiveOptions o;
    o.relative_tolerance = tol;
    o.absolute_tolerance = tol;
    const auto r = dormand_prince_integrate(oscillator, 0.0, y0, 10.0, o);
    ASSERT_EQ(r.status, IntegrationStatus::reached_end);
    EXPECT_DOUBLE_EQ(r.t, 10.0);
    const double err = std::hypot(r.x[0] - std::cos(10.0), r.x[1] + std::sin(10.0));
    // Local control per step; the global error over ~1.6 periods stays within 10 x tol.
    EXPECT_LT(err, 10.0 * tol) << "tol " << tol;
    EXPECT_GT(r.accepted_steps, 5);
  }
  // Tighter tolerance, more steps.
  AdaptiveOptions loose, tight;
  loose.relative_tolerance = loose.absolute_tolerance = 1e-5;
  tight.relative_tolerance = tight.absolute_tolerance = 1e-10;
  EXPECT_LT(dormand_prince_integrate(oscillator, 0.0, y0, 10.0, loose).accepted_steps,
            dormand_prince_integrate(oscillator, 0.0, y0, 10.0, tight).accepted_steps);
}

TEST(Integrators, AdaptiveStopsOnNonFiniteAndTinySteps) {
  // y' = y^2 blows up at t = 1 from y(0) = 1.
  using V1 = Eigen::Matrix<double, 1, 1>;
  auto blowup = [](double, const V1& y) { return V1(y[0] * y[0]); };
  AdaptiveOptions o;
  o.min_step = 1e-9;
  const auto r = dormand_prince_integrate(blowup, 0.0, V1(1.0), 2.0, o);
  EXPECT_NE(r.status, IntegrationStatus::reached_end);
  EXPECT_LT(r.t, 1.0 + 1e-6);
  EXPECT_TRUE(std::isfinite(r.x[0]));
}

}  // namespace
}  // namespace h2vtol
