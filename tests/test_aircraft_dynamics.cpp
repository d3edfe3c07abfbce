// The aircraft's 6-DOF forces (seed section 5) at hover trim and the hover stability
// derivatives of eq. (73)-(75), which the rotors' inflow response makes negative.
#include <gtest/gtest.h>

#include <cmath>

#include "h2vtol/models/aircraft_dynamics.hpp"
#include "h2vtol/models/linearize.hpp"
#include "h2vtol/models/trim.hpp"

namespace h2vtol {
namespace {

constexpr double kG = 9.81;

AircraftDynamicsParams seed_aircraft() {
  AircraftDynamicsParams p;
  p.body.mass_kg = 9.78;
  p.body.inertia_kg_m2 = Eigen::Vector3d(1.56, 1.20, 2.44).asDiagonal();
  p.geometry = seed_layout(0.6, -0.4, 0.8, 0.25, 0.01);
  p.aero = {0.8, 2.0, 0.4, 0.0, 2 * 3.14159265358979323846 / 1.4, 0.025, 0.05, -0.05, -0.5, 0.05};
  p.density_kg_m3 = 1.225;
  p.rotor_disk_area_m2 = 3.14159265358979323846 * 0.25 * 0.25;
  return p;
}

RotorControls hover_controls(const AircraftDynamicsParams& p) {
  const HoverTrim t = trim_hover(p.geometry, p.body.mass_kg, {0, 0, 0, 0, 0}, {36, 36, 36, 36, 36});
  EXPECT_EQ(t.status, TrimStatus::trimmed);
  return RotorControls{t.thrust_N, {0.0, 0.0, 0.0}};
}

TEST(AircraftDynamics, InflowThrustFollowsMomentumTheory) {
  // v_h = sqrt(T / (2 rho A)); T(V_c) = T (1 - V_c / (3 v_h)); zero below 0.
  const double A = 0.19635, T = 20.0, vh = std::sqrt(T / (2 * 1.225 * A));
  EXPECT_DOUBLE_EQ(inflow_corrected_thrust_N(T, 0.0, 1.225, A), T);
  EXPECT_NEAR(inflow_corrected_thrust_N(T, 0.3, 1.225, A), T * (1 - 0.3 / (3 * vh)), 1e-12);
  EXPECT_DOUBLE_EQ(inflow_corrected_thrust_N(T, 100.0, 1.225, A), 0.0);
  EXPECT_DOUBLE_EQ(inflow_corrected_thrust_N(0.0, 1.0, 1.225, A), 0.0);
}

TEST(AircraftDynamics, HoverTrimIsAnEquilibrium) {
  const AircraftDynamicsParams p = seed_aircraft();
  const State12 dx = aircraft_derivative(p, State12::Zero(), hover_controls(p));
  EXPECT_LT(dx.norm(), 1e-9);  // eq. (69)-(70): all accelerations zero
}

TEST(AircraftDynamics, HoverDampingDerivativesAreNegative) {
  const AircraftDynamicsParams p = seed_aircraft();
  const RotorControls c = hover_controls(p);
  auto f = [&](const State12& x, const Eigen::Matrix<double, 5, 1>& t) -> State12 {
    RotorControls cc = c;
    for (int i = 0; i < 5; ++i) cc.thrust_N[static_cast<size_t>(i)] = t[i];
    return aircraft_derivative(p, x, cc);
  };
  Eigen::Matrix<double, 5, 1> t0;
  for (int i = 0; i < 5; ++i) t0[i] = c.thrust_N[static_cast<size_t>(i)];
  const auto lin = linearize<12, 5>(f, State12::Zero(), t0);
  const double Z_w = p.body.mass_kg * lin.A(state::w, state::w);             // eq. (73)
  const double M_q = p.body.inertia_kg_m2(1, 1) * lin.A(state::q, state::q);  // eq. (74)
  const double L_p = p.body.inertia_kg_m2(0, 0) * lin.A(state::p, state::p);  // eq. (75)
  EXPECT_LT(Z_w, 0.0);
  EXPECT_LT(M_q, 0.0);
  EXPECT_LT(L_p, 0.0);
  // Analytic: F_z = -sum T_i, V_c,i = -w, dT_i/dw = T_i / (3 v_h,i): Z_w = -sum T_i / (3 v_h,i).
  // M_q: the hub of rotor i climbs at q x_i, M_y = sum x_i T_i: M_q = -sum x_i^2 T_i / (3 v_h,i).
  double z_w = 0.0, m_q = 0.0, l_p = 0.0;
  for (int i = 0; i < 5; ++i) {
    const double T = c.thrust_N[static_cast<size_t>(i)];
    const double vh = std::sqrt(T / (2 * p.density_kg_m3 * p.rotor_disk_area_m2));
    const Eigen::Vector3d r = p.geometry.rotors[static_cast<size_t>(i)].position_m;
    z_w -= T / (3 * vh);
    m_q -= r.x() * r.x() * T / (3 * vh);
    l_p -= r.y() * r.y() * T / (3 * vh);
  }
  EXPECT_NEAR(Z_w, z_w, 1e-5 * std::abs(z_w));
  EXPECT_NEAR(M_q, m_q, 1e-5 * std::abs(m_q));
  EXPECT_NEAR(L_p, l_p, 1e-5 * std::abs(l_p));
  // Without the inflow response the damping vanishes.
  AircraftDynamicsParams rigid = p;
  rigid.rotor_inflow = false;
  auto g = [&](const State12& x, const Eigen::Matrix<double, 5, 1>& t) -> State12 {
    RotorControls cc = c;
    for (int i = 0; i < 5; ++i) cc.thrust_N[static_cast<size_t>(i)] = t[i];
    return aircraft_derivative(rigid, x, cc);
  };
  const auto rigid_lin = linearize<12, 5>(g, State12::Zero(), t0);
  // (What is left is the wing's drag at the 1e-6 m/s finite-difference speeds: O(h).)
  EXPECT_LT(std::abs(rigid_lin.A(state::w, state::w)), 1e-5 * std::abs(lin.A(state::w, state::w)));
}

TEST(AircraftDynamics, WingForceIsEq21InBodyAxes) {
  AircraftDynamicsParams p = seed_aircraft();
  const RotorControls off{{0, 0, 0, 0, 0}, {0, 0, 0}};
  State12 x = State12::Zero();
  x[state::u] = 20.0;
  x[state::w] = 20.0 * std::tan(0.05);  // alpha = 0.05 rad
  const BodyWrench wr = aircraft_wrench(p, x, off);
  const double V = std::hypot(x[state::u], x[state::w]), a = 0.05;
  const double qs = 0.5 * 1.225 * V * V * 0.8;
  const double cl = p.aero.lift_slope_per_rad * a, L = qs * cl, D = qs * (0.025 + 0.05 * cl * cl);
  const Eigen::Vector3d g = gravity_body_N(p.body.mass_kg, 0.0, 0.0);
  EXPECT_NEAR(wr.F_B.x() - g.x(), -D * std::cos(a) + L * std::sin(a), 1e-9);
  EXPECT_NEAR(wr.F_B.z() - g.z(), -D * std::sin(a) - L * std::cos(a), 1e-9);
  EXPECT_NEAR(wr.M_B.y(), qs * 0.4 * p.aero.pitch_moment_alpha * a, 1e-9);  // eq. (33)
}

}  // namespace
}  // namespace h2vtol
