// Trim (seed 11.1): hover by eq. (35)-(37) with the yaw balance, cruise by eq. (40)-(42).
#include <gtest/gtest.h>

#include <cmath>

#include "h2vtol/models/authority.hpp"
#include "h2vtol/models/trim.hpp"
#include "test_support.hpp"

namespace h2vtol {
namespace {

constexpr double kG = 9.81;
constexpr double kXf = 0.6, kXr = -0.4, kYw = 0.8, kR = 0.25, kCq = 0.01;

TEST(HoverTrim, SatisfiesEq35To37AndTheYawBalance) {
  const VehicleGeometry g = seed_layout(kXf, kXr, kYw, kR, kCq);
  const double m = 9.78;
  const HoverTrim t = trim_hover(g, m, {0, 0, 0, 0, 0}, {36, 36, 36, 36, 36});
  ASSERT_EQ(t.status, TrimStatus::trimmed);
  double sum = 0, sum_x = 0, sum_y = 0, yaw = 0;
  for (int i = 0; i < kRotorCount; ++i) {
    const auto& r = g.rotors[static_cast<size_t>(i)];
    const double T = t.thrust_N[static_cast<size_t>(i)];
    sum += T;
    sum_x += r.position_m.x() * T;
    sum_y += r.position_m.y() * T;
    yaw += r.spin * kCq * kR * T;  // eq. (30)-(31) at phi = 0
    EXPECT_GE(T, 0.0);
    EXPECT_LE(T, 36.0);
  }
  EXPECT_NEAR(sum, m * kG, 1e-9);  // eq. (35)
  EXPECT_NEAR(sum_x, 0.0, 1e-9);   // eq. (36)
  EXPECT_NEAR(sum_y, 0.0, 1e-9);   // eq. (37)
  EXPECT_NEAR(yaw, 0.0, 1e-9);
}

TEST(HoverTrim, TooHeavyAircraftHasNoHoverTrimAndSaysSo) {
  const VehicleGeometry g = seed_layout(kXf, kXr, kYw, kR, kCq);
  // 5 x 36 N = 180 N < m g = 196 N at 20 kg.
  const HoverTrim t = trim_hover(g, 20.0, {0, 0, 0, 0, 0}, {36, 36, 36, 36, 36});
  EXPECT_EQ(t.status, TrimStatus::infeasible);
  EXPECT_GT(t.residual_norm, 10.0);
  for (bool s : t.saturated) EXPECT_TRUE(s);
}

WingParams seed_wing() {
  WingParams w = test::seed_wing();
  w.lift_coefficient_mode = LiftCoefficientMode::required;  // trim solves for C_L
  return w;
}

TEST(CruiseTrim, SatisfiesTheBodyForceBalanceAndEq40To42) {
  const WingParams w = seed_wing();
  const Air air{288.15, 101325.0, 1.225};
  const double m = 9.78, v = 20.0;
  const CruiseTrim t = trim_cruise(w, m, v, air);
  ASSERT_EQ(t.status, TrimStatus::trimmed);
  // Recompute the forces from the formulas at the returned alpha and T.
  const double qs = 0.5 * 1.225 * v * v * 0.8;
  const double cla = 2 * 3.14159265358979323846 / (1 + 2 / (2.0 * 2.0 / 0.8));  // eq. (15), AR 5
  const double a = t.angle_of_attack_rad;
  const double cl = cla * a;
  const double lift = qs * cl, drag = qs * (0.025 + 0.05 * cl * cl);
  const double weight = m * kG;
  EXPECT_NEAR(t.thrust_N - drag * std::cos(a) + lift * std::sin(a) - weight * std::sin(a), 0.0,
              1e-9 * weight);
  EXPECT_NEAR(-drag * std::sin(a) - lift * std::cos(a) + weight * std::cos(a), 0.0, 1e-9 * weight);
  // Eliminating between the two: L = W - D tan(alpha) and T = D / cos(alpha), which become
  // eq. (41)-(42) L = m g and eq. (40) T = D as alpha -> 0.
  EXPECT_NEAR(lift, weight - drag * std::tan(a), 1e-9 * weight);
  EXPECT_NEAR(t.thrust_N, drag / std::cos(a), 1e-9 * weight);
  EXPECT_GT(a, 0.0);
  EXPECT_NEAR(t.lift_N, lift, 1e-9 * weight);
  EXPECT_NEAR(t.drag_N, drag, 1e-9 * weight);
}

TEST(CruiseTrim, TooSlowStallsAndSaysSo) {
  const WingParams w = seed_wing();
  const Air air{288.15, 101325.0, 1.225};
  // C_L needed ~ m g / (q S) > 1.4 below ~11.8 m/s (the stall speed of the report).
  const CruiseTrim t = trim_cruise(w, 9.78, 9.0, air);
  EXPECT_EQ(t.status, TrimStatus::infeasible);
  EXPECT_GT(t.lift_coefficient, 1.4);
}

}  // namespace
}  // namespace h2vtol

namespace h2vtol {
namespace {

TEST(ControlAuthority, SeedFormulasAndTheAllocatorsLimits) {
  const VehicleGeometry g = seed_layout(kXf, kXr, kYw, kR, 0.0);  // no reaction torques
  const double m = 9.78;
  const Eigen::Vector3d inertia(1.5, 1.2, 2.4);
  const std::array<double, kRotorCount> lo{0, 0, 0, 0, 0}, hi{36, 36, 36, 36, 36};
  const ControlAuthority a = hover_control_authority(g, m, inertia, lo, hi);
  // eq. (76)-(77): 2 y_w T_max = 2 x 0.8 x 36 = 57.6 N m; / I_xx = 38.4 rad/s^2.
  EXPECT_NEAR(a.seed_roll_moment_Nm, 57.6, 1e-12);
  EXPECT_NEAR(a.seed_roll_acceleration_rad_s2, 38.4, 1e-12);
  // eq. (78) at T_1 = T_max, T_2 = T_3 = 0: 36 x 0.6 = 21.6 N m.
  EXPECT_NEAR(a.seed_pitch_moment_Nm, 21.6, 1e-12);
  // Holding the weight (95.9 N) costs authority: the allocator's roll limit is below eq. (76)'s,
  // and it is attainable (a hover trim with that moment exists) while 1 % more is not.
  EXPECT_GT(a.max_moment_Nm.x(), 0.0);
  EXPECT_LT(a.max_moment_Nm.x(), a.seed_roll_moment_Nm);
  // The defining property of the limit: the allocator meets that roll moment while holding the
  // weight with pitch and yaw balanced, and does not meet 1 % more.
  const Eigen::Matrix<double, 4, kRotorCount> B = control_effectiveness(g, {0, 0, 0});
  Eigen::Matrix<double, kRotorCount, 1> lov = Eigen::Matrix<double, kRotorCount, 1>::Zero(),
                                        hiv = Eigen::Matrix<double, kRotorCount, 1>::Constant(36),
                                        nom = Eigen::Matrix<double, kRotorCount, 1>::Constant(m * kG / 5);
  Eigen::Matrix<double, 4, 1> u(-m * kG, a.max_moment_Nm.x(), 0, 0);
  EXPECT_EQ(bounded_allocate(B, u, lov, hiv, nom).status, AllocationStatus::achieved);
  u[1] *= 1.01;
  EXPECT_NE(bounded_allocate(B, u, lov, hiv, nom).status, AllocationStatus::achieved);
  EXPECT_NEAR(a.max_angular_acceleration_rad_s2.x(), a.max_moment_Nm.x() / 1.5, 1e-12);
}

}  // namespace
}  // namespace h2vtol

namespace h2vtol {
namespace {

AircraftDynamicsParams corridor_aircraft(double cm_alpha = 0.0, double elevator = 0.0) {
  // Seed 13.2.1 wing, AR 5 lift slope 2 pi / 1.4 (eq. 15); the seed gives no C_m,alpha and no
  // elevator: an elevator of C_m,de = -1 per rad, +-25 deg when `elevator` is set.
  AircraftDynamicsParams p;
  p.body.mass_kg = 9.78;
  p.body.inertia_kg_m2 = Eigen::Vector3d(1.56, 1.20, 2.44).asDiagonal();
  p.geometry = seed_layout(kXf, kXr, kYw, kR, kCq);
  p.aero = {0.8, 2.0, 0.4, 0.0, 2 * 3.14159265358979323846 / 1.4, 0.025, 0.05, 0.0, cm_alpha, 0.0};
  p.aero.max_lift_coefficient = 1.4;
  p.aero.elevator_pitch_moment_per_rad = elevator;
  p.aero.elevator_max_rad = elevator != 0.0 ? 25.0 * 3.14159265358979323846 / 180.0 : 0.0;
  p.density_kg_m3 = 1.225;
  p.rotor_disk_area_m2 = 3.14159265358979323846 * kR * kR;
  p.max_thrust_N = 36.0;
  return p;
}

TEST(TransitionTrim, AtZeroSpeedAndTiltItIsTheHoverTrim) {
  const AircraftDynamicsParams p = corridor_aircraft();
  const TransitionTrim t = trim_transition(p, 0.0, 0.0, 0.0, 0.0, 1);
  ASSERT_EQ(t.status, TrimStatus::trimmed);
  // eq. (35): the thrusts carry the weight; the moments balance as in the hover trim.
  EXPECT_NEAR(t.total_thrust_N, 9.78 * kG, 1e-6);
  double sum_x = 0;
  for (int i = 0; i < kRotorCount; ++i) sum_x += p.geometry.rotors[static_cast<size_t>(i)].position_m.x() * t.thrust_N[static_cast<size_t>(i)];
  EXPECT_NEAR(sum_x, 0.0, 1e-6);  // eq. (36)
  // In still air the commands are the thrusts, and the power is eq. (38) (avionics included).
  double power = p.avionics_power_W;
  for (int i = 0; i < kRotorCount; ++i) {
    const double T = t.thrust_N[static_cast<size_t>(i)];
    EXPECT_NEAR(t.command_N[static_cast<size_t>(i)], T, 1e-9);
    power += std::pow(T, 1.5) / (p.motor_efficiency * p.figure_of_merit) /
             std::sqrt(2 * 1.225 * p.rotor_disk_area_m2);
  }
  EXPECT_NEAR(t.power_W, power, 1e-9);
}

TEST(TransitionTrim, FastAndTiltedFliesOnTheWing) {
  // At 20 m/s with the rotors horizontal, the wing carries the weight: the wing rotors carry
  // little, and the forward thrust is of the order of the drag (eq. 40-42).
  const double pi = 3.14159265358979323846;
  const TransitionTrim t = trim_transition(corridor_aircraft(), 20.0, pi / 2);
  ASSERT_EQ(t.status, TrimStatus::trimmed);
  EXPECT_LT(t.thrust_N[3] + t.thrust_N[4], 0.5 * 9.78 * kG);
  EXPECT_GT(t.angle_of_attack_rad, 0.0);
  // The horizontal rotors see the flight speed as axial inflow: their commands (still-air
  // thrust at the same power) exceed their thrusts.
  EXPECT_GT(t.command_N[0] + t.command_N[1] + t.command_N[2],
            t.thrust_N[0] + t.thrust_N[1] + t.thrust_N[2]);
  // With a pitch-stable wing (C_m,alpha < 0) and no elevator nothing can balance its nose-down
  // moment at phi = 90 deg: horizontal rotors at z = 0 and the wing rotors at x = 0 give no M_y
  // (eq. 29), so trim needs alpha = 0, where the wing lifts nothing. The seed's model lacks the
  // tail; the corridor says so.
  const TransitionTrim stable = trim_transition(corridor_aircraft(-0.5), 20.0, pi / 2);
  EXPECT_EQ(stable.status, TrimStatus::infeasible);
  // With an elevator it trims: C_m,alpha alpha + C_m,de de = 0 (eq. 33 with the elevator), so
  // de = -C_m,alpha alpha / C_m,de = -0.5 alpha.
  const TransitionTrim tail = trim_transition(corridor_aircraft(-0.5, -1.0), 20.0, pi / 2);
  ASSERT_EQ(tail.status, TrimStatus::trimmed);
  EXPECT_GT(tail.angle_of_attack_rad, 0.0);
  EXPECT_NEAR(tail.elevator_rad, -0.5 * tail.angle_of_attack_rad, 1e-6);
}

TEST(TransitionTrim, SlowWithRotorsTiltedHasNoTrim) {
  // At 5 m/s the wing lifts ~1/16 of what it does at 20 m/s; with rotors 1-3 horizontal the
  // wing rotors (2 x 36 N = 72 N) cannot carry 96 N: no trim, and it says so.
  const double pi = 3.14159265358979323846;
  const TransitionTrim t = trim_transition(corridor_aircraft(), 5.0, pi / 2);
  EXPECT_EQ(t.status, TrimStatus::infeasible);
  EXPECT_GT(t.residual_norm, 1.0);
}

TEST(TransitionTrim, CorridorGridIsAirspeedMajor) {
  const double pi = 3.14159265358979323846;
  const auto grid = transition_corridor(corridor_aircraft(-0.5, -1.0), {0.0, 5.0, 20.0}, {0.0, pi / 2});
  ASSERT_EQ(grid.size(), 6u);
  EXPECT_EQ(grid[0].status, TrimStatus::trimmed);     // hover
  EXPECT_EQ(grid[3].status, TrimStatus::infeasible);  // 5 m/s, rotors horizontal
  EXPECT_EQ(grid[5].status, TrimStatus::trimmed);     // 20 m/s, rotors horizontal
  EXPECT_DOUBLE_EQ(grid[5].airspeed_m_s, 20.0);
  EXPECT_DOUBLE_EQ(grid[5].tilt_rad, pi / 2);
}

}  // namespace
}  // namespace h2vtol
