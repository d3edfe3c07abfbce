// The aircraft's 6-DOF forces (seed section 5) at hover trim and the hover stability
// derivatives of eq. (73)-(75), which the rotors' inflow response makes negative.
#include <gtest/gtest.h>

#include <cmath>

#include "h2vtol/models/aircraft_dynamics.hpp"
#include "h2vtol/numerics/linearize.hpp"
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
  // Constant ideal power P = T_cmd v_h, v_h = sqrt(T_cmd / (2 rho A)) (eq. 8-9); at inflow V_c
  // the thrust T satisfies P = T (V_c + v_i), v_i = -V_c/2 + sqrt(V_c^2/4 + T/(2 rho A)).
  const double rho = 1.225, A = 0.19635, T = 20.0, vh = std::sqrt(T / (2 * rho * A));
  const double P = T * vh;
  EXPECT_NEAR(inflow_corrected_thrust_N(T, 0.0, rho, A), T, 1e-12);
  for (double vc : {-1.0, 0.3, 2.0, 10.0, 25.0}) {
    const double t = inflow_corrected_thrust_N(T, vc, rho, A);
    const double vi = -vc / 2 + std::sqrt(vc * vc / 4 + t / (2 * rho * A));
    EXPECT_NEAR(t * (vc + vi), P, 1e-9 * P) << vc;
    EXPECT_NEAR(command_for_thrust_N(t, vc, rho, A), T, 1e-9 * T) << vc;  // the inverse
  }
  // Small climb rates: dT/dV_c = -T / (3 v_h) (differentiate P = T (V_c + v_i) at V_c = 0).
  const double h = 1e-4;
  const double slope = (inflow_corrected_thrust_N(T, h, rho, A) - inflow_corrected_thrust_N(T, -h, rho, A)) / (2 * h);
  EXPECT_NEAR(slope, -T / (3 * vh), 1e-6);
  // Fast climb: T -> P / V_c (a propeller at constant power).
  EXPECT_NEAR(inflow_corrected_thrust_N(T, 1000.0, rho, A), P / 1000.0, 1e-3 * P / 1000.0);
  EXPECT_DOUBLE_EQ(inflow_corrected_thrust_N(0.0, 1.0, rho, A), 0.0);
}

TEST(AircraftDynamics, ElevatorAndDampingAddToEq33) {
  // M_y = qbar S c (C_m0 + C_m,a alpha + C_m,de de) + qbar S c C_m,q q c / (2 V).
  AeroParams a{0.8, 2.0, 0.4, 0.0, 4.0, 0.025, 0.05, 0.0, -0.5, 0.0};
  a.pitch_moment_zero = 0.02;
  a.elevator_pitch_moment_per_rad = -1.0;
  a.pitch_damping = -8.0;
  const double V = 20.0, alpha = 0.05, de = 0.1, q = 0.3;
  const Eigen::Vector3d v(V * std::cos(alpha), 0.0, V * std::sin(alpha));
  const BodyWrench w = wing_wrench(a, 1.225, v, Eigen::Vector3d(0, q, 0), de);
  const double qsc = 0.5 * 1.225 * V * V * 0.8 * 0.4;
  EXPECT_NEAR(w.M_B.y(), qsc * (0.02 - 0.5 * alpha - de) + qsc * (-8.0) * q * 0.4 / (2 * V), 1e-9);
  // Past the stall the lift is held: C_L = C_L,max, and drag rises.
  const double a_stall = 1.4 / 4.0;
  const Eigen::Vector3d vs(V * std::cos(a_stall + 0.3), 0.0, V * std::sin(a_stall + 0.3));
  const BodyWrench ws = wing_wrench(a, 1.225, vs, Eigen::Vector3d::Zero(), 0.0);
  const double al = a_stall + 0.3, qs = 0.5 * 1.225 * V * V * 0.8;
  const double lift = -ws.F_B.z() * std::cos(al) + ws.F_B.x() * std::sin(al);
  EXPECT_NEAR(lift, qs * 1.4, 1e-9);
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
