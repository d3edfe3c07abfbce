// Linearisation by central differences (seed 11.2) against analytic Jacobians.
#include <gtest/gtest.h>

#include <cmath>
#include <complex>

#include "h2vtol/numerics/linearize.hpp"
#include "h2vtol/models/rigid_body.hpp"

namespace h2vtol {
namespace {

TEST(Linearize, LinearSystemIsReproduced) {
  Eigen::Matrix3d A;
  A << -1, 2, 0, 0, -3, 1, 4, 0, -0.5;
  Eigen::Matrix<double, 3, 2> B;
  B << 1, 0, 0, 2, -1, 1;
  auto f = [&](const Eigen::Vector3d& x, const Eigen::Vector2d& u) -> Eigen::Vector3d {
    return A * x + B * u;
  };
  const auto lin = linearize<3, 2>(f, Eigen::Vector3d(0.3, -2, 5), Eigen::Vector2d(1, -1));
  EXPECT_LT((lin.A - A).norm(), 1e-8);
  EXPECT_LT((lin.B - B).norm(), 1e-8);
}

TEST(Linearize, PendulumMatchesItsAnalyticJacobianAndModes) {
  // theta'' = -(g/l) sin(theta) - c theta' + u: Jacobian [[0, 1], [-(g/l) cos(theta), -c]].
  const double g_l = 9.81 / 0.5, c = 0.4;
  auto f = [&](const Eigen::Vector2d& x, const Eigen::Matrix<double, 1, 1>& u) -> Eigen::Vector2d {
    return Eigen::Vector2d(x[1], -g_l * std::sin(x[0]) - c * x[1] + u[0]);
  };
  const Eigen::Vector2d x0(0.7, 0.2);
  const auto lin = linearize<2, 1>(f, x0, Eigen::Matrix<double, 1, 1>(0.0));
  Eigen::Matrix2d A;
  A << 0, 1, -g_l * std::cos(0.7), -c;
  EXPECT_LT((lin.A - A).norm(), 1e-7);
  EXPECT_NEAR(lin.B(1, 0), 1.0, 1e-8);
  // Hanging equilibrium: lambda = -c/2 +- i sqrt(g/l - c^2/4), a damped oscillation.
  const auto down = linearize<2, 1>(f, Eigen::Vector2d::Zero(), Eigen::Matrix<double, 1, 1>(0.0));
  const auto ev = eigenvalues<2>(down.A);
  for (int k = 0; k < 2; ++k) {
    EXPECT_NEAR(ev[k].real(), -c / 2, 1e-7);
    EXPECT_NEAR(std::abs(ev[k].imag()), std::sqrt(g_l - c * c / 4), 1e-7);
  }
}

TEST(Linearize, RigidBodyHoverHasTheKinematicZeroModes) {
  // A free rigid body linearised at rest (forces and moments as inputs): dv/dt = F/m,
  // dw/dt = I^-1 M; the state matrix couples v -> position and w -> Euler angles only, so all
  // 12 eigenvalues are 0 and B holds 1/m and I^-1.
  RigidBodyParams b{10.0, Eigen::Vector3d(1.5, 1.2, 2.4).asDiagonal()};
  auto f = [&](const State12& x, const Eigen::Matrix<double, 6, 1>& u) -> State12 {
    return rigid_body_derivative(b, x, u.head<3>(), u.tail<3>());
  };
  const auto lin = linearize<12, 6>(f, State12::Zero(), Eigen::Matrix<double, 6, 1>::Zero());
  EXPECT_NEAR(lin.B(state::u, 0), 0.1, 1e-9);        // 1/m
  EXPECT_NEAR(lin.B(state::q, 4), 1.0 / 1.2, 1e-9);  // 1/I_yy
  EXPECT_NEAR(lin.A(state::x_E, state::u), 1.0, 1e-9);
  EXPECT_NEAR(lin.A(state::theta, state::q), 1.0, 1e-9);
  const auto ev = eigenvalues<12>(lin.A);
  for (int k = 0; k < 12; ++k) EXPECT_LT(std::abs(ev[k]), 1e-6);
}

}  // namespace
}  // namespace h2vtol
