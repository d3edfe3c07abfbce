// Issue 16, item 1: the controls added to the seed's aircraft (models/controls.hpp) against
// closed forms: differential tilt of rotors 2-3 (eq. 4, 27-31), ailerons and rudder (eq. 32, 34
// with their derivatives), the rate-damping and torque-coefficient estimates, the hover trim
// and authority with differential tilt, and the transition allocator's actuators.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "h2vtol/models/authority.hpp"
#include "h2vtol/models/controls.hpp"
#include "h2vtol/models/transition.hpp"
#include "h2vtol/models/trim.hpp"

namespace h2vtol {
namespace {

constexpr double kPiT = 3.14159265358979323846;
constexpr double kDeg = kPiT / 180.0;

AircraftDynamicsParams aircraft(double c_q = 0.08) {
  AircraftDynamicsParams p;
  p.body.mass_kg = 9.78;
  p.body.inertia_kg_m2 = Eigen::Vector3d(1.56, 1.20, 2.44).asDiagonal();
  p.geometry = seed_layout(0.6, -0.6, 0.8, 0.25, c_q);
  p.aero = {0.8, 2.0, 0.4, 0.0, 2 * kPiT / 1.4, 0.025, 0.05, -0.05, -0.5, 0.05};
  p.density_kg_m3 = 1.225;
  p.rotor_disk_area_m2 = kPiT * 0.25 * 0.25;
  p.rotor_inflow = false;
  return p;
}

// Differential tilt at equal thrust T on rotors 2-3 (y = -+y_w, spin -1), common tilt phi:
// rotor i's moment r_i x T n(phi_i) - spin C_Q R T n(phi_i) (eq. 4, 27, 30-31) has
//   M_z = -y_i T sin(phi_i) + spin C_Q R T cos(phi_i),
// so rotor 2 at phi + delta and rotor 3 at phi - delta give together
//   M_z = y_w T [sin(phi + d) - sin(phi - d)] - C_Q R T [cos(phi + d) + cos(phi - d)]
//       = 2 y_w T cos(phi) sin(d) - 2 C_Q R T cos(phi) cos(d),
// i.e. dM_z = 2 y_w T cos(phi) sin(d) + 2 C_Q R T cos(phi) (1 - cos d) relative to d = 0;
// F_x = T [sin(phi + d) + sin(phi - d)] = 2 T sin(phi) cos(d).
TEST(Controls, DifferentialTiltYawMomentMatchesItsClosedForm) {
  const AircraftDynamicsParams p = aircraft();
  const double T = 20.0, y_w = 0.8, R = 0.25, cq = 0.08;
  for (double phi : {0.0, 30 * kDeg, 60 * kDeg}) {
    for (double d : {2 * kDeg, 5 * kDeg, -10 * kDeg}) {
      const RotorControls c0{{0, T, T, 0, 0}, {phi, phi, phi}};
      const RotorControls c1{{0, T, T, 0, 0}, {phi, phi + d, phi - d}};
      const State12 x = State12::Zero();
      // gravity is the same in both: the difference is the rotors'
      const BodyWrench w0 = aircraft_wrench(p, x, c0), w1 = aircraft_wrench(p, x, c1);
      const double dmz = w1.M_B.z() - w0.M_B.z();
      const double expected = 2 * y_w * T * std::cos(phi) * std::sin(d) +
                              2 * cq * R * T * std::cos(phi) * (1 - std::cos(d));
      EXPECT_NEAR(dmz, expected, 1e-12) << phi << " " << d;
      EXPECT_NEAR(w1.F_B.x(), 2 * T * std::sin(phi) * std::cos(d), 1e-12);
      if (phi == 0.0) {
        // the estimate 2 T y_w sin(delta): within the C_Q term, 2 C_Q R T (1 - cos d)
        EXPECT_NEAR(dmz, 2 * T * y_w * std::sin(d), 2 * cq * R * T * (1 - std::cos(d)) + 1e-12);
      }
    }
  }
  // +-5 deg at the hover share of a 9.78 kg aircraft (T = m g / 5 = 19.19 N): 2 T y_w sin(5 deg)
  // = 2.68 N m (the issue: "about 2 N m").
  EXPECT_NEAR(2 * 9.78 * 9.81 / 5 * 0.8 * std::sin(5 * kDeg), 2.675, 1e-3);
}

// The allocator's variable d = T sin(delta) (rotor 2 +delta, rotor 3 -delta) is exact: the
// wrench of thrust a (along n(phi)) and d equals that of T = hypot(a, d) at phi +- delta.
TEST(Controls, DifferentialTiltColumnIsExact) {
  const AircraftDynamicsParams p = aircraft();
  const double phi = 40 * kDeg, a = 18.0, d = 1.5;
  const auto W = wrench_effectiveness(p.geometry, {phi, phi, phi});
  const Eigen::Matrix<double, 6, 1> lin = a * (W.col(1) + W.col(2)) + d * differential_tilt_column(p.geometry, phi);
  const double delta = std::atan2(d, a), T = std::hypot(a, d);
  const RotorControls c{{0, T, T, 0, 0}, {phi, phi + delta, phi - delta}};
  const State12 x = State12::Zero();
  const BodyWrench w = aircraft_wrench(p, x, c);
  const BodyWrench g = aircraft_wrench(p, x, RotorControls{{0, 0, 0, 0, 0}, {phi, phi, phi}});
  EXPECT_NEAR((w.F_B - g.F_B - lin.head<3>()).norm(), 0.0, 1e-12);
  EXPECT_NEAR((w.M_B - g.M_B - lin.tail<3>()).norm(), 0.0, 1e-12);
  // At full tilt the column is a pure roll moment -2 y_w d (r_2 - r_3 = (0, -2 y_w, 0), t = z).
  const auto full = differential_tilt_column(p.geometry, kPiT / 2);
  EXPECT_NEAR(full[3], -2 * 0.8, 1e-12);
  EXPECT_NEAR(full.head<3>().norm() + std::abs(full[4]) + std::abs(full[5]), 0.0, 1e-12);
}

// Ailerons and rudder: M_x = q S b (C_l,da da + C_l,dr dr), M_z = q S b (C_n,dr dr + C_n,da da),
// q = rho V^2 / 2, at zero sideslip and rates (the other terms vanish there).
TEST(Controls, AileronAndRudderMomentsFollowTheirDerivatives) {
  AeroParams a = aircraft().aero;
  a.aileron_roll_moment_per_rad = 0.08;
  a.aileron_yaw_moment_per_rad = 0.06;
  a.rudder_yaw_moment_per_rad = -0.032;
  a.rudder_roll_moment_per_rad = 0.105;
  const double rho = 1.225, V = 20.0, alpha = 0.04, da = 0.2, dr = -0.15;
  const Eigen::Vector3d v(V * std::cos(alpha), 0.0, V * std::sin(alpha));
  const double qsb = 0.5 * rho * V * V * 0.8 * 2.0;
  const BodyWrench w0 = wing_wrench(a, rho, v, Eigen::Vector3d::Zero(), SurfaceDeflections{});
  const BodyWrench w = wing_wrench(a, rho, v, Eigen::Vector3d::Zero(), SurfaceDeflections{0.0, da, dr});
  EXPECT_NEAR(w.M_B.x() - w0.M_B.x(), qsb * (0.08 * da + 0.105 * dr), 1e-12);
  EXPECT_NEAR(w.M_B.z() - w0.M_B.z(), qsb * (-0.032 * dr + 0.06 * da), 1e-12);
  EXPECT_NEAR(w.M_B.y(), w0.M_B.y(), 1e-12);        // no pitch
  EXPECT_NEAR((w.F_B - w0.F_B).norm(), 0.0, 1e-12);  // no force modelled
  // Through aircraft_wrench (RotorControls' fields) the same.
  AircraftDynamicsParams p = aircraft();
  p.aero = a;
  State12 x = State12::Zero();
  x[state::u] = v.x();
  x[state::w] = v.z();
  RotorControls c{{0, 0, 0, 0, 0}, {0, 0, 0}};
  const BodyWrench b0 = aircraft_wrench(p, x, c);
  c.aileron_rad = da;
  c.rudder_rad = dr;
  const BodyWrench b1 = aircraft_wrench(p, x, c);
  EXPECT_NEAR(b1.M_B.x() - b0.M_B.x(), qsb * (0.08 * da + 0.105 * dr), 1e-12);
  EXPECT_NEAR(b1.M_B.z() - b0.M_B.z(), qsb * (-0.032 * dr + 0.06 * da), 1e-12);
}

// Hand calculations of the estimates for the study defaults (S 0.8 m2, b 2 m: AR 5, c = S / b =
// 0.4 m; C_La = 2 pi / (1 + 2 / AR) = 2 pi / 1.4 = 4.488 (eq. 15); C_m,alpha -0.5, C_n,beta 0.05,
// l_t = l_v = 1 m):
//   C_l,p = -4.488 / 6 = -0.748; C_m,q = -2 (0.5)(1 / 0.4) = -2.5; C_n,r = -2 (0.05)(1 / 2) = -0.05.
// And strip theory integrated numerically: L = -sum q c C_La (p y / V) y dy over the span.
TEST(Controls, RateDampingEstimatesMatchAHandCalculation) {
  const double cla = 2 * kPiT / 1.4;
  EXPECT_NEAR(estimated_roll_damping(cla), -0.74800, 1e-5);
  EXPECT_NEAR(estimated_pitch_damping(-0.5, 1.0, 0.4), -2.5, 1e-15);
  EXPECT_NEAR(estimated_yaw_damping(0.05, 1.0, 2.0), -0.05, 1e-15);
  // C_Y,beta of the fin: -|C_n,beta| b / l_v = -0.05 (2 / 1) = -0.1; no tail arm: none.
  EXPECT_NEAR(estimated_side_force_beta(0.05, 1.0, 2.0), -0.1, 1e-15);
  EXPECT_EQ(estimated_side_force_beta(0.05, 0.0, 2.0), 0.0);
  // Strip theory by the midpoint rule, q = 1, V = 1, p = 0.1, c = 0.4, b = 2.
  const double b = 2.0, c = 0.4, V = 1.0, p_rate = 0.1;
  double L = 0.0;
  const int n = 20000;
  for (int k = 0; k < n; ++k) {
    const double y = -b / 2 + (k + 0.5) * b / n;
    L -= c * cla * (p_rate * y / V) * y * (b / n);
  }
  const double cl = L / (c * b * b);          // C_l = L / (q S b)
  EXPECT_NEAR(cl / (p_rate * b / (2 * V)), estimated_roll_damping(cla), 1e-6);
  // Through wing_wrench: M_x = q S b C_l,p p b / (2 V).
  AeroParams a = aircraft().aero;
  a.roll_damping = estimated_roll_damping(cla);
  const double rho = 1.225, v = 20.0;
  const BodyWrench w = wing_wrench(a, rho, Eigen::Vector3d(v, 0, 0), Eigen::Vector3d(p_rate, 0, 0), 0.0);
  EXPECT_NEAR(w.M_B.x(), 0.5 * rho * v * v * 0.8 * 2.0 * a.roll_damping * p_rate * 2.0 / (2 * v), 1e-12);
}

// C_Q = sqrt(T_max / (2 rho A)) / (FM V_tip): the seed's rotor (36 N, R 0.25 m, FM 0.75,
// V_tip 140 m/s, sea level): sqrt(36 / (2 1.225 0.19635)) = 8.6505 m/s, / 105 = 0.08239.
// Q / (T R) = v_h / (FM Omega R) is then the same at the hover share T_h with Omega R =
// V_tip sqrt(T_h / T_max).
TEST(Controls, TorqueCoefficientFromTheRotor) {
  const double A = kPiT * 0.25 * 0.25;
  const double cq = derived_torque_coefficient(36.0, 1.225, A, 0.75, 140.0);
  EXPECT_NEAR(cq, 0.08239, 1e-5);
  const double th = 19.19, vh = std::sqrt(th / (2 * 1.225 * A)), tip = 140.0 * std::sqrt(th / 36.0);
  EXPECT_NEAR(vh / (0.75 * tip), cq, 1e-12);
}

// Hover yaw authority: without differential tilt it is the reaction torque alone; with it, the
// differential tilt adds 2 y_w d with d = tan(delta_max) T cos(delta) (controls.hpp) at rotors
// 2-3's thrust T: at their hover-trim thrust T_23 (x_r = -x_f: the front rotor carries as much
// as rotors 2-3 together, so T_23 is below m g / 5) that is at least 2 y_w T_23 sin(delta_max).
// Upper bound: T_max on both rotors at the full delta plus the reaction torques of all five rotors
// at T_max (each C_Q R T_max).
TEST(Controls, HoverYawAuthorityWithDifferentialTilt) {
  const AircraftDynamicsParams p = aircraft();
  const std::array<double, 5> lo{0, 0, 0, 0, 0}, hi{36, 36, 36, 36, 36};
  const Eigen::Vector3d I(1.56, 1.20, 2.44);
  const double m = 9.78, dmax = 10 * kDeg;
  const HoverTrim trim = trim_hover(p.geometry, m, lo, hi);
  const double t23 = std::min(trim.thrust_N[1], trim.thrust_N[2]);
  const ControlAuthority a0 = hover_control_authority(p.geometry, m, I, lo, hi);
  const ControlAuthority a1 = hover_control_authority(p.geometry, m, I, lo, hi, dmax);
  EXPECT_GT(a1.max_moment_Nm.z(), 2 * 0.8 * t23 * std::sin(dmax) * (1 - 0.05)) << t23;
  EXPECT_GT(a1.max_moment_Nm.z(), 3 * a0.max_moment_Nm.z());
  EXPECT_LT(a1.max_moment_Nm.z(), 2 * 0.8 * 36 * std::sin(dmax) + 5 * 0.08 * 0.25 * 36);
  // Roll and pitch authority do not shrink.
  EXPECT_GE(a1.max_moment_Nm.x(), a0.max_moment_Nm.x() - 1e-6);
  EXPECT_GE(a1.max_moment_Nm.y(), a0.max_moment_Nm.y() - 1e-6);
}

// The hover trim with differential tilt balances the wrench (checked through aircraft_wrench at
// the trimmed thrusts and tilts), keeps |delta| <= delta_max, and a failed motor (bounds [0, 0])
// is trimmed or reported infeasible exactly as the allocator finds: a motor-out trim is
// reported trimmed only when its wrench balances.
TEST(Controls, HoverTrimWithDifferentialTiltBalancesAndHandlesAFailedMotor) {
  const AircraftDynamicsParams p = aircraft();
  const double m = 9.78, dmax = 10 * kDeg;
  AircraftDynamicsParams pm = p;
  pm.body.mass_kg = m;
  for (int failed = -1; failed < kRotorCount; ++failed) {
    std::array<double, 5> hi{36, 36, 36, 36, 36};
    if (failed >= 0) hi[static_cast<size_t>(failed)] = 0.0;
    const HoverTrim t = trim_hover(p.geometry, m, {0, 0, 0, 0, 0}, hi, dmax);
    if (failed >= 0) {
      EXPECT_EQ(t.thrust_N[static_cast<size_t>(failed)], 0.0);
    }
    for (double d : t.tilt_delta_rad) EXPECT_LE(std::abs(d), dmax + 1e-9);
    if (t.status != TrimStatus::trimmed) {
      EXPECT_GT(t.residual_norm, 1e-6) << failed;
      continue;
    }
    const RotorControls c{t.thrust_N, t.tilt_delta_rad};
    const BodyWrench w = aircraft_wrench(pm, State12::Zero(), c);
    EXPECT_NEAR(w.F_B.norm(), 0.0, 1e-6 * m * 9.81) << failed;
    EXPECT_NEAR(w.M_B.norm(), 0.0, 1e-6 * m * 9.81) << failed;
  }
  // All motors: trimmed with and without differential tilt.
  const HoverTrim t0 = trim_hover(p.geometry, m, {0, 0, 0, 0, 0}, {36, 36, 36, 36, 36});
  const HoverTrim t1 = trim_hover(p.geometry, m, {0, 0, 0, 0, 0}, {36, 36, 36, 36, 36}, dmax);
  EXPECT_EQ(t0.status, TrimStatus::trimmed);
  EXPECT_EQ(t1.status, TrimStatus::trimmed);
}

// The transition's actuators: a surface's column is q S b C (or q S c C_m,de) per unit of its
// scaled variable (deflection T_max / deflection_max), zero at zero airspeed; the differential
// tilt is bounded by tan(delta_max) times the previous thrust.
TEST(Controls, TransitionActuatorsScaleWithDynamicPressure) {
  AircraftDynamicsParams p = aircraft();
  p.aero.elevator_pitch_moment_per_rad = -1.0;
  p.aero.elevator_max_rad = 25 * kDeg;
  p.aero.aileron_roll_moment_per_rad = 0.08;
  p.aero.aileron_max_rad = 20 * kDeg;
  p.aero.rudder_yaw_moment_per_rad = -0.032;
  p.aero.rudder_max_rad = 30 * kDeg;
  p.max_differential_tilt_rad = 10 * kDeg;
  const double V = 15.0, qs = 0.5 * 1.225 * V * V * 0.8;
  const TransitionActuators act =
      transition_actuators(p, 30 * kDeg, Eigen::Vector3d(V, 0, 0), Eigen::Vector3d::Zero(), 18.0);
  EXPECT_NEAR(act.B(3, kActuatorElevator) * act.scale[kActuatorElevator], qs * 0.4 * -1.0, 1e-12);
  EXPECT_NEAR(act.B(2, kActuatorAileron) * act.scale[kActuatorAileron], qs * 2.0 * 0.08, 1e-12);
  EXPECT_NEAR(act.B(4, kActuatorRudder) * act.scale[kActuatorRudder], qs * 2.0 * -0.032, 1e-12);
  EXPECT_NEAR(act.hi[kActuatorAileron] / act.scale[kActuatorAileron], 20 * kDeg, 1e-15);
  const double sd = act.scale[kActuatorDifferentialTilt];  // 1 / tan(delta_max)
  EXPECT_NEAR(sd, 1 / std::tan(10 * kDeg), 1e-12);
  EXPECT_NEAR(act.hi[kActuatorDifferentialTilt] / sd, std::tan(10 * kDeg) * 18.0, 1e-12);
  EXPECT_NEAR(act.B(4, kActuatorDifferentialTilt) * sd, 2 * 0.8 * std::cos(30 * kDeg), 1e-12);
  const TransitionActuators still =
      transition_actuators(p, 0.0, Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(), 18.0);
  for (int j = kActuatorElevator; j <= kActuatorRudder; ++j) EXPECT_EQ(still.B.col(j).norm(), 0.0);
  // Commands: d = 1 N at a = 18 N gives delta = atan(1 / 18) on rotor 2, -delta on rotor 3.
  Eigen::Matrix<double, kTransitionActuators, 1> a = Eigen::Matrix<double, kTransitionActuators, 1>::Zero();
  a[1] = a[2] = 18.0;
  a[kActuatorDifferentialTilt] = 1.0 * sd;
  a[kActuatorAileron] = 0.5 * act.hi[kActuatorAileron];
  const TransitionCommands c = transition_commands(p, act, 30 * kDeg, a, Eigen::Vector3d(V, 0, 0),
                                                   Eigen::Vector3d::Zero());
  EXPECT_NEAR(c.tilt_delta_rad[1], std::atan(1.0 / 18.0), 1e-15);
  EXPECT_NEAR(c.tilt_delta_rad[2], -std::atan(1.0 / 18.0), 1e-15);
  EXPECT_NEAR(c.thrust_N[1], std::hypot(18.0, 1.0), 1e-12);
  EXPECT_NEAR(c.commands.tilt_rad[1], 30 * kDeg + std::atan(1.0 / 18.0), 1e-15);
  EXPECT_NEAR(c.commands.aileron_rad, 10 * kDeg, 1e-15);
}

}  // namespace
}  // namespace h2vtol

namespace h2vtol {
namespace {

struct LastCommands : TransitionObserver {
  RotorControls last{};
  double max_delta = 0.0, max_aileron = 0.0, max_rudder = 0.0;
  void record(const TransitionSample& s) override {
    last = s.commands;
    max_delta = std::max({max_delta, std::abs(s.commands.tilt_rad[1] - s.commands.tilt_rad[0]),
                          std::abs(s.commands.tilt_rad[2] - s.commands.tilt_rad[0])});
    max_aileron = std::max(max_aileron, std::abs(s.commands.aileron_rad));
    max_rudder = std::max(max_rudder, std::abs(s.commands.rudder_rad));
  }
};

// The transition with the controls (differential tilt, ailerons and rudder, damping,
// C_Q 0.08) in a 3 m/s crosswind from the right: it reaches cruise, uses the surfaces and the
// differential tilt within their limits, and ends wing-borne (the cruise condition: wing rotors
// under 10 % of the weight, pitch for altitude).
TEST(Controls, TransitionInACrosswindUsesTheNewControlsWithinTheirLimits) {
  AircraftDynamicsParams p = aircraft();
  p.rotor_inflow = true;
  p.aero.max_lift_coefficient = 1.4;
  p.aero.elevator_pitch_moment_per_rad = -1.0;
  p.aero.elevator_max_rad = 25 * kDeg;
  p.aero.aileron_roll_moment_per_rad = 0.08;
  p.aero.aileron_max_rad = 25 * kDeg;
  p.aero.rudder_yaw_moment_per_rad = -0.032;
  p.aero.rudder_max_rad = 25 * kDeg;
  p.aero.roll_damping = estimated_roll_damping(p.aero.lift_slope_per_rad);
  p.aero.pitch_damping = estimated_pitch_damping(-0.5, 1.0, 0.4);
  p.aero.yaw_damping = estimated_yaw_damping(0.05, 1.0, 2.0);
  p.max_differential_tilt_rad = 10 * kDeg;
  p.max_thrust_N = 36.0;
  p.figure_of_merit = 0.75;
  p.motor_efficiency = 0.85;
  p.avionics_power_W = 20.0;
  TransitionParams tp;
  tp.step_s = 5e-3;
  tp.wind = steady_wind_from(3.0, 90 * kDeg);
  LastCommands rec;
  const TransitionResult r = simulate_transition(p, tp, &rec, 1);
  EXPECT_EQ(r.status, TransitionStatus::reached_cruise) << transition_status_name(r.status);
  EXPECT_LT(r.altitude_loss_m, 1.0);
  EXPECT_GT(rec.max_delta, 0.0);
  EXPECT_LE(rec.max_delta, 10 * kDeg + 1e-12);
  EXPECT_GT(rec.max_aileron, 0.0);
  EXPECT_LE(rec.max_aileron, 25 * kDeg + 1e-12);
  EXPECT_GT(rec.max_rudder, 0.0);
  EXPECT_LE(rec.max_rudder, 25 * kDeg + 1e-12);
}

// The side force from sideslip (added to eq. 21): Y = q S C_Y,beta beta with beta = asin(v / V).
// At V = 20 m/s, v = 2 m/s: beta = asin(0.1) = 0.100167 rad; q = 0.5 (1.225)(400) = 245 Pa,
// S = 0.8 m2, C_Y,beta = -0.1: Y = -245 (0.8)(0.1)(0.100167) = -1.96328 N; without it, Y = 0.
TEST(Controls, SideForceFromSideslipMatchesItsDerivative) {
  AeroParams a{0.8, 2.0, 0.4, 0.2, 2 * kPiT / 1.4, 0.025, 0.05};
  const double u = std::sqrt(20.0 * 20.0 - 2.0 * 2.0);
  const Eigen::Vector3d v_air(u, 2.0, 0.0);
  EXPECT_EQ(wing_wrench(a, 1.225, v_air, Eigen::Vector3d::Zero(), 0.0).F_B.y(), 0.0);
  a.side_force_beta = -0.1;
  const double beta = std::asin(0.1);
  EXPECT_NEAR(wing_wrench(a, 1.225, v_air, Eigen::Vector3d::Zero(), 0.0).F_B.y(),
              0.5 * 1.225 * 400.0 * 0.8 * -0.1 * beta, 1e-12);
  EXPECT_NEAR(0.5 * 1.225 * 400.0 * 0.8 * -0.1 * beta, -1.96328, 1e-5);
}

}  // namespace
}  // namespace h2vtol
