// Control allocation (seed section 7, appendix B; issue 4 item 3): the effectiveness matrix from
// geometry, the pseudo-inverse (eq. 49) and the bounded allocator (eq. 50) against a brute-force
// reference.
#include <gtest/gtest.h>

#include <random>

#include "h2vtol/numerics/allocation.hpp"
#include "h2vtol/models/effectiveness.hpp"

namespace h2vtol {
namespace {

using B4 = Eigen::Matrix<double, 4, 5>;
using V4 = Eigen::Matrix<double, 4, 1>;
using V5 = Eigen::Matrix<double, 5, 1>;

constexpr double kXf = 0.6, kXr = -0.4, kYw = 0.8, kR = 0.25, kCq = 0.01;
constexpr double kPi = 3.14159265358979323846;

TEST(Effectiveness, HoverMatrixMatchesEq48) {
  const VehicleGeometry g = seed_layout(kXf, kXr, kYw, kR, kCq);
  const B4 B = control_effectiveness(g, {0.0, 0.0, 0.0});
  const double x[5] = {kXf, kXr, kXr, 0.0, 0.0};
  const double y[5] = {0.0, -kYw, kYw, -kYw, kYw};
  const int spin[5] = {-1, -1, -1, +1, +1};
  for (int i = 0; i < 5; ++i) {
    EXPECT_DOUBLE_EQ(B(0, i), -1.0);            // F_z = -sum T_i cos(phi) (eq. 6, 20)
    EXPECT_DOUBLE_EQ(B(1, i), -y[i]);           // M_x = -sum y_i T_i (eq. 28, 48)
    EXPECT_DOUBLE_EQ(B(2, i), x[i]);            // M_y = +sum x_i T_i (eq. 29, 48)
    EXPECT_DOUBLE_EQ(B(3, i), spin[i] * kCq * kR);  // M_z = sum Q_i, Q_i = C_Q T_i R_i (eq. 30-31)
  }
  // Appendix B's yaw row (-C_Q, -C_Q, -C_Q, +C_Q, +C_Q) up to the radius it leaves out.
  EXPECT_LT(B(3, 0), 0.0);
  EXPECT_GT(B(3, 4), 0.0);
}

TEST(Effectiveness, CruiseTiltTurnsThrustForwardAndYawIsMinusYThrust) {
  const VehicleGeometry g = seed_layout(kXf, kXr, kYw, kR, kCq);
  const auto W = wrench_effectiveness(g, {kPi / 2, kPi / 2, kPi / 2});
  const double y[5] = {0.0, -kYw, kYw, -kYw, kYw};
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(W(0, i), 1.0, 1e-15);   // eq. (5): T sin(90) forward
    EXPECT_NEAR(W(2, i), 0.0, 1e-15);   // no vertical component
    EXPECT_NEAR(W(5, i), -y[i], 1e-15); // eq. (30): M_z = -y_i T_i sin(phi)
    // The reaction torque now acts about x: -spin C_Q R n = +C_Q R for spin -1.
    EXPECT_NEAR(W(3, i), kCq * kR, 1e-15);
  }
  for (int i = 3; i < 5; ++i) EXPECT_DOUBLE_EQ(W(2, i), -1.0);  // wing rotors stay vertical
}

TEST(PseudoInverse, ReproducesTheCommandForFullRankB) {
  const B4 B = control_effectiveness(seed_layout(kXf, kXr, kYw, kR, kCq), {0.1, -0.2, 0.3});
  std::mt19937_64 rng(3);
  std::normal_distribution<double> n(0.0, 10.0);
  for (int k = 0; k < 20; ++k) {
    const V4 u(n(rng), n(rng), n(rng), n(rng));
    const V5 a = pseudo_inverse_allocate(B, u);
    EXPECT_LT((B * a - u).norm(), 1e-10 * (1 + u.norm()));
    // Minimum norm: a lies in the row space of B, a = B^T (B B^T)^-1 u.
    const V5 ref = B.transpose() * (B * B.transpose()).ldlt().solve(u);
    EXPECT_LT((a - ref).norm(), 1e-9 * (1 + ref.norm()));
  }
}

// Brute force for eq. (50) with its least-squares fallback: every assignment of the 5 actuators
// to {free, lower, upper}; the free ones take the least |B a - u| and, among those, the least
// |a - a_nom| (a = a + B_F^+ d + (I - B_F^+ B_F)(a_nom - a)_F); the best feasible assignment
// (least residual, then least change) is the optimum.
struct Candidate {
  V5 a;
  double residual;
  double change;
};

Candidate brute_force(const B4& B, const V4& u, const V5& lo, const V5& hi, const V5& a_nom) {
  Candidate best{V5::Zero(), INFINITY, INFINITY};
  for (int code = 0; code < 243; ++code) {
    int c = code;
    int state[5];
    for (int i = 0; i < 5; ++i) {
      state[i] = c % 3;  // 0 free, 1 lower, 2 upper
      c /= 3;
    }
    V5 a;
    std::vector<int> free_idx;
    for (int i = 0; i < 5; ++i) {
      if (state[i] == 1) a[i] = lo[i];
      else if (state[i] == 2) a[i] = hi[i];
      else { a[i] = 0.5 * (lo[i] + hi[i]); free_idx.push_back(i); }
    }
    bool ok = true;
    if (!free_idx.empty()) {
      const auto nf = static_cast<Eigen::Index>(free_idx.size());
      Eigen::MatrixXd Bf(4, nf);
      Eigen::VectorXd dn(nf);
      for (Eigen::Index k = 0; k < nf; ++k) {
        Bf.col(k) = B.col(free_idx[static_cast<size_t>(k)]);
        dn[k] = a_nom[free_idx[static_cast<size_t>(k)]] - a[free_idx[static_cast<size_t>(k)]];
      }
      const Eigen::CompleteOrthogonalDecomposition<Eigen::MatrixXd> cod(Bf);
      const Eigen::VectorXd p = cod.solve(Eigen::VectorXd(u - B * a)) + dn - cod.solve(Eigen::VectorXd(Bf * dn));
      for (Eigen::Index k = 0; k < nf; ++k) {
        const int i = free_idx[static_cast<size_t>(k)];
        a[i] += p[k];
        ok = ok && a[i] >= lo[i] - 1e-9 && a[i] <= hi[i] + 1e-9;
      }
    }
    if (!ok) continue;
    const double residual = (B * a - u).norm(), change = (a - a_nom).norm();
    const double tol = 1e-9 * (1 + u.norm());
    if (residual < best.residual - tol ||
        (residual <= best.residual + tol && change < best.change)) {
      best = {a, residual, change};
    }
  }
  return best;
}

TEST(BoundedAllocation, EqualsBruteForceOnRandomCases) {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  int attainable = 0, saturated = 0;
  for (int k = 0; k < 60; ++k) {
    const std::array<double, 3> tilt = {0.8 * unit(rng), 0.8 * unit(rng), 0.8 * unit(rng)};
    const B4 B = control_effectiveness(seed_layout(kXf, kXr, kYw, kR, kCq), tilt);
    V5 lo, hi, nom;
    for (int i = 0; i < 5; ++i) {
      lo[i] = 2.0 + 2.0 * unit(rng);
      hi[i] = lo[i] + 10.0 + 20.0 * std::abs(unit(rng));
      nom[i] = 0.5 * (lo[i] + hi[i]) + 5.0 * unit(rng);
    }
    // Commands from inside and outside the attainable set.
    const V4 u(-40.0 - 60.0 * std::abs(unit(rng)), 8.0 * unit(rng), 8.0 * unit(rng), 0.5 * unit(rng));
    const auto r = bounded_allocate(B, u, lo, hi, nom);
    ASSERT_NE(r.status, AllocationStatus::no_convergence);
    for (int i = 0; i < 5; ++i) {
      EXPECT_GE(r.a[i], lo[i]);
      EXPECT_LE(r.a[i], hi[i]);
    }
    const Candidate ref = brute_force(B, u, lo, hi, nom);
    // The primary objective exactly; the tie-break to the WLS accuracy (the active set comes
    // from the gamma = 1e6 problem).
    EXPECT_NEAR(r.residual_norm, ref.residual, 1e-5 * (1 + u.norm())) << "case " << k;
    EXPECT_LT((r.a - ref.a).norm(), 1e-4 * (1 + ref.a.norm())) << "case " << k;
    (ref.residual < 1e-6 ? attainable : saturated) += 1;
  }
  EXPECT_GT(attainable, 5);  // both kinds of case were drawn
  EXPECT_GT(saturated, 5);
}

TEST(BoundedAllocation, AttainableCommandIsMetExactlyWithTheLeastChange) {
  // Hover at 10 kg: u = [-m g, 0, 0, 0]; limits [0, 36] N (seed-like rotors).
  const B4 B = control_effectiveness(seed_layout(kXf, kXr, kYw, kR, kCq), {0, 0, 0});
  const V4 u(-10.0 * 9.81, 0.0, 0.0, 0.0);
  const V5 lo = V5::Zero(), hi = V5::Constant(36.0), nom = V5::Constant(9.81 * 2.0);
  const auto r = bounded_allocate(B, u, lo, hi, nom);
  EXPECT_EQ(r.status, AllocationStatus::achieved);
  EXPECT_LT(r.residual_norm, 1e-6);
  // Equality-constrained least change (eq. 50 without active bounds):
  // a = a_nom + B^T (B B^T)^-1 (u - B a_nom).
  const V5 ref = nom + B.transpose() * (B * B.transpose()).ldlt().solve(u - B * nom);
  EXPECT_LT((r.a - ref).norm(), 1e-6);
}

TEST(BoundedAllocation, UnattainableCommandGivesTheLeastSquaresAnswer) {
  const B4 B = control_effectiveness(seed_layout(kXf, kXr, kYw, kR, kCq), {0, 0, 0});
  const V4 u(-5 * 36.0 * 1.3, 0.0, 0.0, 0.0);  // 30 % more thrust than all rotors at T_max
  const V5 lo = V5::Zero(), hi = V5::Constant(36.0), nom = V5::Constant(20.0);
  const auto r = bounded_allocate(B, u, lo, hi, nom);
  EXPECT_EQ(r.status, AllocationStatus::saturated_least_squares);
  for (int i = 0; i < 5; ++i) EXPECT_TRUE(r.at_upper[i]) << i;  // all saturate
  // All at 36 N: F_z short by 0.3 x 180 N = 54 N, M_y = 36 (x_f + 2 x_r) = -7.2 N m, M_z =
  // 36 C_Q R (-3 + 2) = -0.09 N m. Easing rotors 2-3 to cut M_y costs more F_z than it saves:
  // d/d(delta) [(54 + 2 delta)^2 + (-7.2 + 0.8 delta)^2] = 216 - 11.52 > 0 at delta = 0.
  const double my = 36.0 * (kXf + 2 * kXr), mz = 36.0 * kCq * kR * (-3 + 2);
  EXPECT_NEAR(r.residual_norm, std::sqrt(54.0 * 54.0 + my * my + mz * mz), 1e-6);
}

TEST(BoundedAllocation, MotorOutTrimsHoverWhereTheGeometryAllowsAndSaysSoWhereNot) {
  const double weight = 8.0 * 9.81;  // 78.5 N
  const V4 u(-weight, 0.0, 0.0, 0.0);
  const V5 lo = V5::Zero(), nom = V5::Constant(weight / 5);
  V5 hi = V5::Constant(60.0);
  hi[0] = 0.0;  // rotor 1 (front) failed
  // Without reaction torques (C_Q = 0): pitch balance x_f T_1 + x_r (T_2 + T_3) = 0 with T_1 = 0
  // needs T_2 = T_3 = 0, so the wing rotors carry m g / 2 each: attainable with 60 N rotors.
  const B4 no_torque = control_effectiveness(seed_layout(kXf, kXr, kYw, kR, 0.0), {0, 0, 0});
  const auto ok = bounded_allocate(no_torque, u, lo, hi, nom);
  EXPECT_EQ(ok.status, AllocationStatus::achieved);
  EXPECT_DOUBLE_EQ(ok.a[0], 0.0);
  EXPECT_NEAR(ok.a[1], 0.0, 1e-9);
  EXPECT_NEAR(ok.a[2], 0.0, 1e-9);
  EXPECT_NEAR(ok.a[3], weight / 2, 1e-9);
  EXPECT_NEAR(ok.a[4], weight / 2, 1e-9);
  // With 36 N rotors the wing pair gives at most 72 N < 78.5 N: no hover trim, and it says so.
  V5 hi36 = V5::Constant(36.0);
  hi36[0] = 0.0;
  EXPECT_EQ(bounded_allocate(no_torque, u, lo, hi36, nom).status,
            AllocationStatus::saturated_least_squares);
  // With the seed's C_Q = 0.01 the yaw balance -T_2 - T_3 + T_4 + T_5 = 0 contradicts
  // T_2 = T_3 = 0 and T_4 + T_5 = m g: untilted, the geometry cannot trim hover with rotor 1 out.
  const B4 seed = control_effectiveness(seed_layout(kXf, kXr, kYw, kR, kCq), {0, 0, 0});
  const auto yaw = bounded_allocate(seed, u, lo, hi, nom);
  EXPECT_EQ(yaw.status, AllocationStatus::saturated_least_squares);
  EXPECT_GT(yaw.residual_norm, 1e-3);
  EXPECT_LT(yaw.residual_norm, 0.5);  // a small yaw error is the least-squares answer
}

}  // namespace
}  // namespace h2vtol
