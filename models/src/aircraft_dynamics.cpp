#include "h2vtol/models/aircraft_dynamics.hpp"
#include "h2vtol/models/units.hpp"
#include "h2vtol/models/wing.hpp"

#include <algorithm>
#include <cmath>

#include "check.hpp"

namespace h2vtol {

void validate(const AircraftDynamicsParams& p) {
  using detail::require_range;
  const AeroParams& a = p.aero;
  require_range("aero.roll_moment_beta", a.roll_moment_beta, kRollMomentBetaRange_per_rad);
  require_range("aero.pitch_moment_alpha", a.pitch_moment_alpha, kPitchMomentAlphaRange_per_rad);
  require_range("aero.yaw_moment_beta", a.yaw_moment_beta, kYawMomentBetaRange_per_rad);
  require_range("aero.pitch_moment_zero", a.pitch_moment_zero, kPitchMomentZeroRange);
  require_range("aero.elevator_pitch_moment_per_rad", a.elevator_pitch_moment_per_rad,
                kElevatorPitchMomentRange_per_rad);
  require_range("aero.roll_damping", a.roll_damping, kRollDampingRange);
  require_range("aero.pitch_damping", a.pitch_damping, kPitchDampingRange);
  require_range("aero.yaw_damping", a.yaw_damping, kYawDampingRange);
  require_range("aero.side_force_beta", a.side_force_beta, kSideForceBetaRange_per_rad);
  require_range("aero.aileron_roll_moment_per_rad", a.aileron_roll_moment_per_rad,
                kAileronRollMomentRange_per_rad);
  require_range("aero.aileron_yaw_moment_per_rad", a.aileron_yaw_moment_per_rad,
                kSurfaceCrossMomentRange_per_rad);
  require_range("aero.aileron_max_deg", a.aileron_max_rad * kRadToDeg, kSurfaceMaxRange_deg);
  require_range("aero.rudder_yaw_moment_per_rad", a.rudder_yaw_moment_per_rad,
                kRudderYawMomentRange_per_rad);
  require_range("aero.rudder_roll_moment_per_rad", a.rudder_roll_moment_per_rad,
                kSurfaceCrossMomentRange_per_rad);
  require_range("aero.rudder_max_deg", a.rudder_max_rad * kRadToDeg, kSurfaceMaxRange_deg);
  require_range("rotor.max_differential_tilt_deg", p.max_differential_tilt_rad * kRadToDeg,
                kDifferentialTiltRange_deg);
  require_range("rotor.torque_coefficient", p.geometry.torque_coefficient,
                kTorqueCoefficientRange);
  require_range("rotor.max_thrust_N", p.max_thrust_N, kRotorMaxThrustRange_N);
  detail::require_efficiency("rotor.figure_of_merit", p.figure_of_merit);
  detail::require_efficiency("rotor.motor_efficiency", p.motor_efficiency);
  require_range("avionics.power_W", p.avionics_power_W, kAvionicsPowerRange_W);
}

double inflow_corrected_thrust_N(double commanded_N, double v_c, double rho, double area) {
  if (commanded_N <= 0.0) return 0.0;
  // With a = V_c / 2 and s = sqrt(a^2 + T / (2 rho A)) (so v_i = s - a, T = 2 rho A (s^2 - a^2)),
  // P = T (V_c + v_i) = 2 rho A (s - a)(s + a)^2. Solve g(s) = (s - a)(s + a)^2 - c = 0,
  // c = P / (2 rho A), P = T_cmd^{3/2} / sqrt(2 rho A) (eq. 9). g is increasing and convex for
  // s > |a| and g(|a| + c^{1/3}) >= 0: from there Halley's method (g' = (s + a)(3 s - a),
  // g'' = 6 s + 2 a) converges in 3-5 steps to 1e-13 (Newton took 5-7).
  const double k = 2.0 * rho * area;
  const double a = 0.5 * v_c;
  const double c = commanded_N * std::sqrt(commanded_N / k) / k;  // P / k = T^{3/2} / k^{3/2}
  double s = std::abs(a) + std::cbrt(c);
  for (int it = 0; it < 40; ++it) {
    const double sp = s + a, sm = s - a;
    const double g = sm * sp * sp - c;
    const double dg = sp * (3.0 * s - a);
    const double d2g = 6.0 * s + 2.0 * a;
    const double step = 2.0 * g * dg / (2.0 * dg * dg - g * d2g);
    s = std::max(s - step, std::abs(a));
    if (std::abs(step) <= 1e-13 * s) break;
  }
  return std::max(0.0, k * (s - a) * (s + a));
}

double command_for_thrust_N(double thrust_N, double v_c, double rho, double area) {
  if (thrust_N <= 0.0) return 0.0;
  const double k = 2.0 * rho * area;
  const double power = thrust_N * (0.5 * v_c + std::sqrt(0.25 * v_c * v_c + thrust_N / k));
  if (power <= 0.0) return 0.0;
  return std::cbrt(power * power * k);  // P = T_cmd^{3/2} / sqrt(k)
}

double rotor_electrical_power_W(const AircraftDynamicsParams& p, double t) {
  if (t <= 0.0) return 0.0;
  return t * std::sqrt(t / (2.0 * p.density_kg_m3 * p.rotor_disk_area_m2)) /
         (p.motor_efficiency * p.figure_of_merit);  // eq. (38)
}

double aircraft_power_W(const AircraftDynamicsParams& p, const RotorControls& c) {
  double power = p.avionics_power_W;
  for (double t : c.thrust_N) power += rotor_electrical_power_W(p, t);
  return power;
}

double rotor_axial_velocity_m_s(const AircraftDynamicsParams& p, int i, const Eigen::Vector3d& v_air_B,
                                const Eigen::Vector3d& w_B, double tilt_rad) {
  const RotorGeometry& r = p.geometry.rotors[static_cast<size_t>(i)];
  const double phi = r.tilts && i < 3 ? tilt_rad : 0.0;
  return (v_air_B + w_B.cross(r.position_m)).dot(thrust_direction(phi));
}

BodyWrench wing_wrench(const AeroParams& a, double rho, const Eigen::Vector3d& v_air_B,
                       const Eigen::Vector3d& w_B, const SurfaceDeflections& d) {
  BodyWrench w{Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()};
  const double V = v_air_B.norm();
  if (V <= 1e-9) return w;
  // eq. (21) with alpha = atan2(w, u), beta = asin(v / V).
  const double alpha = std::atan2(v_air_B.z(), v_air_B.x());
  const double beta = std::asin(std::clamp(v_air_B.y() / V, -1.0, 1.0));
  const double qbar = 0.5 * rho * V * V;
  const double qs = qbar * a.area_m2;
  // Linear lift up to the stall, held there beyond (see the header).
  const double alpha_hi = (a.max_lift_coefficient - a.zero_lift_coefficient) / a.lift_slope_per_rad;
  const double alpha_lo = (-a.max_lift_coefficient - a.zero_lift_coefficient) / a.lift_slope_per_rad;
  const double alpha_eff = std::clamp(alpha, alpha_lo, alpha_hi);
  const double cl = a.zero_lift_coefficient + a.lift_slope_per_rad * alpha_eff;  // eq. (15)
  double cd = drag_coefficient(a.zero_lift_drag_coefficient, a.induced_drag_factor, cl);  // eq. (17)
  if (alpha != alpha_eff) {
    const double sa = std::sin(alpha), se = std::sin(alpha_eff);
    cd += 1.2 * std::max(0.0, sa * sa - se * se);
  }
  const double lift = qs * cl;  // eq. (14)
  const double drag = qs * cd;  // eq. (16)
  const double ca = std::cos(alpha), sa = std::sin(alpha);
  // eq. (21), with the side force q S C_Y,beta beta it lacks.
  w.F_B = Eigen::Vector3d(-drag * ca + lift * sa, qs * a.side_force_beta * beta,
                          -drag * sa - lift * ca);
  // eq. (32)-(34), with C_m0, the surfaces and the rate damping.
  const double half_rho_v_s = 0.5 * rho * V * a.area_m2;
  w.M_B = Eigen::Vector3d(
      qs * a.span_m *
              (a.roll_moment_beta * beta + a.aileron_roll_moment_per_rad * d.aileron_rad +
               a.rudder_roll_moment_per_rad * d.rudder_rad) +
          half_rho_v_s * a.span_m * a.span_m * 0.5 * a.roll_damping * w_B.x(),
      qs * a.mean_chord_m *
              (a.pitch_moment_zero + a.pitch_moment_alpha * alpha_eff +
               a.elevator_pitch_moment_per_rad * d.elevator_rad) +
          half_rho_v_s * a.mean_chord_m * a.mean_chord_m * 0.5 * a.pitch_damping * w_B.y(),
      qs * a.span_m *
              (a.yaw_moment_beta * beta + a.rudder_yaw_moment_per_rad * d.rudder_rad +
               a.aileron_yaw_moment_per_rad * d.aileron_rad) +
          half_rho_v_s * a.span_m * a.span_m * 0.5 * a.yaw_damping * w_B.z());
  return w;
}

BodyWrench aircraft_wrench(const AircraftDynamicsParams& p, const State12& x,
                           const RotorControls& c, const Eigen::Vector3d& wind_B) {
  const Eigen::Vector3d v_air = x.segment<3>(state::u) - wind_B;
  const Eigen::Vector3d w_B = x.segment<3>(state::p);
  BodyWrench w = wing_wrench(p.aero, p.density_kg_m3, v_air, w_B,
                             SurfaceDeflections{c.elevator_rad, c.aileron_rad, c.rudder_rad});
  // Rotors: thrust along n_i (eq. 4), moment r_i x T_i (eq. 27) and reaction torque (eq. 30-31).
  double last_phi = 0.0;
  Eigen::Vector3d last_n = thrust_direction(0.0);
  for (int i = 0; i < kRotorCount; ++i) {
    const RotorGeometry& r = p.geometry.rotors[static_cast<size_t>(i)];
    const double phi = r.tilts && i < 3 ? c.tilt_rad[static_cast<size_t>(i)] : 0.0;
    if (phi != last_phi) {  // the tilts are usually equal: one sincos for the three
      last_phi = phi;
      last_n = thrust_direction(phi);
    }
    const Eigen::Vector3d n = last_n;
    double T = c.thrust_N[static_cast<size_t>(i)];
    if (p.rotor_inflow) {
      const double v_c = (v_air + w_B.cross(r.position_m)).dot(n);
      T = inflow_corrected_thrust_N(T, v_c, p.density_kg_m3, p.rotor_disk_area_m2);
    }
    w.F_B += T * n;
    w.M_B += r.position_m.cross(T * n) - r.spin * p.geometry.torque_coefficient * r.radius_m * T * n;
  }
  w.F_B += gravity_body_N(p.body.mass_kg, x[state::phi], x[state::theta]);  // eq. (22)
  return w;
}

State12 aircraft_derivative(const AircraftDynamicsParams& p, const State12& x,
                            const RotorControls& c, const Eigen::Vector3d& wind_B) {
  const BodyWrench w = aircraft_wrench(p, x, c, wind_B);
  return rigid_body_derivative(p.body, x, w.F_B, w.M_B);
}

}  // namespace h2vtol
