#include "h2vtol/models/controls.hpp"

#include <algorithm>
#include <cmath>

#include "h2vtol/numerics/allocation.hpp"

namespace h2vtol {

double estimated_roll_damping(double cla) { return -cla / 6.0; }  // strip theory (header)

double estimated_pitch_damping(double cm_alpha, double tail_arm_m, double chord_m) {
  return -2.0 * std::abs(cm_alpha) * tail_arm_m / chord_m;  // -2 eta V_H a_t l_t / c (header)
}

double estimated_yaw_damping(double cn_beta, double tail_arm_m, double span_m) {
  return -2.0 * std::abs(cn_beta) * tail_arm_m / span_m;  // -2 eta_v V_v a_v l_v / b (header)
}

double estimated_side_force_beta(double cn_beta, double tail_arm_m, double span_m) {
  // -a_v S_v / S = -C_n,beta b / l_v (header); no fin arm: no fin to estimate from.
  return tail_arm_m > 0.0 ? -std::abs(cn_beta) * span_m / tail_arm_m : 0.0;
}

double derived_torque_coefficient(double t_max, double rho, double area, double fm, double v_tip) {
  // Q / (T R) = v_h / (FM Omega R) at T_max (eq. 9-10; header).
  return std::sqrt(t_max / (2.0 * rho * area)) / (fm * v_tip);
}

Eigen::Matrix<double, 6, 1> differential_tilt_column(const VehicleGeometry& g, double tilt) {
  const Eigen::Vector3d t(std::cos(tilt), 0.0, std::sin(tilt));  // dn/dphi of eq. (4)
  Eigen::Matrix<double, 6, 1> col = Eigen::Matrix<double, 6, 1>::Zero();
  for (int i = 1; i <= 2; ++i) {
    const RotorGeometry& r = g.rotors[static_cast<size_t>(i)];
    const double sign = i == 1 ? 1.0 : -1.0;  // rotor 2 at +delta, rotor 3 at -delta
    col.head<3>() += sign * t;                                                   // eq. (20)
    col.tail<3>() += sign * (r.position_m.cross(t)                               // eq. (27)
                             - r.spin * g.torque_coefficient * r.radius_m * t);  // eq. (30)-(31)
  }
  return col;
}

HoverTiltAllocation allocate_hover_with_tilt(const VehicleGeometry& g,
                                             const Eigen::Matrix<double, 4, 1>& u,
                                             const std::array<double, kRotorCount>& min_thrust_N,
                                             const std::array<double, kRotorCount>& max_thrust_N,
                                             double max_tilt, double nominal_thrust_N) {
  constexpr int N = kRotorCount + 1;
  Eigen::Matrix<double, 4, N> B;
  B.leftCols<kRotorCount>() = control_effectiveness(g, {0.0, 0.0, 0.0});
  B.col(kRotorCount) = differential_tilt_column(g, 0.0).tail<4>();
  Eigen::Matrix<double, N, 1> lo, hi, nominal = Eigen::Matrix<double, N, 1>::Zero();
  for (int i = 0; i < kRotorCount; ++i) {
    lo[i] = min_thrust_N[static_cast<size_t>(i)];
    hi[i] = max_thrust_N[static_cast<size_t>(i)];
    nominal[i] = nominal_thrust_N;
  }
  const double tan_max = std::tan(max_tilt);
  // The bound on d = T sin(delta) needs the thrusts T cos(delta) of rotors 2-3, and the rotors'
  // thrust limit applies to hypot(T cos delta, d): iterate from the nominal thrust.
  double t_min = nominal_thrust_N;
  std::array<double, 2> cos_delta{1.0, 1.0};
  AllocationResult<4, N> r{};
  bool consistent = false;
  for (int it = 0; it < 30; ++it) {
    const double bound = tan_max * std::max(0.0, t_min);
    lo[kRotorCount] = -bound;
    hi[kRotorCount] = bound;
    for (int k = 0; k < 2; ++k) hi[1 + k] = max_thrust_N[static_cast<size_t>(1 + k)] * cos_delta[static_cast<size_t>(k)];
    for (int k = 0; k < 2; ++k) lo[1 + k] = std::min(lo[1 + k], hi[1 + k]);
    r = bounded_allocate(B, u, lo, hi, nominal);
    const double t_new = std::min(r.a[1], r.a[2]);
    const double d = r.a[kRotorCount];
    bool same = std::abs(t_new - t_min) <= 1e-9 * (1.0 + std::abs(t_min));
    for (int k = 0; k < 2; ++k) {
      const double c = r.a[1 + k] > 0.0 ? r.a[1 + k] / std::hypot(r.a[1 + k], d) : 1.0;
      same = same && std::abs(c - cos_delta[static_cast<size_t>(k)]) <= 1e-12;
      cos_delta[static_cast<size_t>(k)] = c;
    }
    consistent = std::abs(d) <= tan_max * std::max(0.0, t_new) * (1.0 + 1e-9) + 1e-12;
    if (same && consistent) break;
    t_min = t_new;
  }
  HoverTiltAllocation out;
  out.no_convergence = r.status == AllocationStatus::no_convergence;
  out.achieved = r.status == AllocationStatus::achieved && consistent;
  const double d = r.a[kRotorCount];
  for (int i = 0; i < kRotorCount; ++i) {
    const auto si = static_cast<size_t>(i);
    out.thrust_N[si] = (i == 1 || i == 2) ? std::hypot(r.a[i], d) : r.a[i];
    out.at_lower[si] = r.at_lower[i];
    out.at_upper[si] = r.at_upper[i];
  }
  out.tilt_delta_rad = {0.0, std::atan2(d, std::max(r.a[1], 0.0)),
                        -std::atan2(d, std::max(r.a[2], 0.0))};
  out.tilt_at_limit = max_tilt > 0.0 && (r.at_lower[kRotorCount] || r.at_upper[kRotorCount]);
  out.achieved_wrench = r.achieved;
  out.residual_norm = r.residual_norm;
  return out;
}

}  // namespace h2vtol

namespace h2vtol {

TransitionActuators transition_actuators(const AircraftDynamicsParams& p, double tilt,
                                         const Eigen::Vector3d& v_air_B,
                                         const Eigen::Vector3d& w_B, double tilt_thrust_N) {
  TransitionActuators act;
  const AeroParams& aero = p.aero;
  const auto W6 = wrench_effectiveness(p.geometry, {tilt, tilt, tilt});
  act.B.setZero();
  act.B.block<1, kRotorCount>(0, 0) = W6.row(0);
  act.B.block<4, kRotorCount>(1, 0) = W6.bottomRows<4>();
  const Eigen::Matrix<double, 6, 1> d = differential_tilt_column(p.geometry, tilt);
  act.B(0, kActuatorDifferentialTilt) = d[0];
  act.B.block<4, 1>(1, kActuatorDifferentialTilt) = d.tail<4>();
  act.scale.setOnes();
  auto surface_scale = [&](double max_rad) { return max_rad > 0.0 ? p.max_thrust_N / max_rad : 1.0; };
  act.scale[kActuatorElevator] = surface_scale(aero.elevator_max_rad);
  act.scale[kActuatorAileron] = surface_scale(aero.aileron_max_rad);
  act.scale[kActuatorRudder] = surface_scale(aero.rudder_max_rad);
  const double V = v_air_B.norm();
  const double qs = 0.5 * p.density_kg_m3 * V * V * aero.area_m2;  // q S
  act.B(3, kActuatorElevator) = qs * aero.mean_chord_m * aero.elevator_pitch_moment_per_rad;
  act.B(2, kActuatorAileron) = qs * aero.span_m * aero.aileron_roll_moment_per_rad;
  act.B(4, kActuatorAileron) = qs * aero.span_m * aero.aileron_yaw_moment_per_rad;
  act.B(2, kActuatorRudder) = qs * aero.span_m * aero.rudder_roll_moment_per_rad;
  act.B(4, kActuatorRudder) = qs * aero.span_m * aero.rudder_yaw_moment_per_rad;
  // d is scaled likewise: its full range tan(delta_max) T counts like the thrust T.
  const double tan_max = std::tan(p.max_differential_tilt_rad);
  act.scale[kActuatorDifferentialTilt] = tan_max > 0.0 ? 1.0 / tan_max : 1.0;
  for (int j = kActuatorDifferentialTilt; j <= kActuatorRudder; ++j) act.B.col(j) /= act.scale[j];
  act.lo.setZero();
  for (int i = 0; i < kRotorCount; ++i) {
    const auto si = static_cast<size_t>(i);
    act.axial_velocity_m_s[si] = rotor_axial_velocity_m_s(p, i, v_air_B, w_B, tilt);
    act.hi[i] = p.rotor_inflow ? inflow_corrected_thrust_N(p.max_thrust_N, act.axial_velocity_m_s[si],
                                                           p.density_kg_m3, p.rotor_disk_area_m2)
                               : p.max_thrust_N;
  }
  const double d_max = tan_max * std::max(0.0, tilt_thrust_N);
  act.lo[kActuatorDifferentialTilt] = -d_max * act.scale[kActuatorDifferentialTilt];
  act.hi[kActuatorDifferentialTilt] = d_max * act.scale[kActuatorDifferentialTilt];
  const double limits[3] = {aero.elevator_max_rad, aero.aileron_max_rad, aero.rudder_max_rad};
  for (int k = 0; k < 3; ++k) {
    const int j = kActuatorElevator + k;
    act.lo[j] = -limits[k] * act.scale[j];
    act.hi[j] = limits[k] * act.scale[j];
  }
  return act;
}

TransitionCommands transition_commands(const AircraftDynamicsParams& p,
                                       const TransitionActuators& act, double tilt,
                                       const Eigen::Matrix<double, kTransitionActuators, 1>& a,
                                       const Eigen::Vector3d& v_air_B, const Eigen::Vector3d& w_B) {
  TransitionCommands out;
  const double d = a[kActuatorDifferentialTilt] / act.scale[kActuatorDifferentialTilt];
  const double max_delta = p.max_differential_tilt_rad;
  out.tilt_delta_rad = {0.0, 0.0, 0.0};
  for (int i = 0; i < kRotorCount; ++i) {
    const auto si = static_cast<size_t>(i);
    double thrust = a[i];
    double v_c = act.axial_velocity_m_s[si];
    if ((i == 1 || i == 2) && d != 0.0) {
      const double sign = i == 1 ? 1.0 : -1.0;  // rotor 2 at +delta, rotor 3 at -delta
      const double delta = std::clamp(std::atan2(sign * d, std::max(a[i], 0.0)), -max_delta, max_delta);
      out.tilt_delta_rad[si] = delta;
      thrust = std::hypot(a[i], d);
      v_c = rotor_axial_velocity_m_s(p, i, v_air_B, w_B, tilt + delta);
    }
    out.thrust_N[si] = thrust;
    out.commands.thrust_N[si] =
        p.rotor_inflow ? command_for_thrust_N(thrust, v_c, p.density_kg_m3, p.rotor_disk_area_m2) : thrust;
    // The allocated thrust is at most what T_max gives at this inflow (but for the tilted
    // rotors' hypot and round-off in command_for_thrust_N): the min removes that.
    out.commands.thrust_N[si] = std::min(out.commands.thrust_N[si], p.max_thrust_N);
  }
  out.commands.tilt_rad = {tilt, tilt + out.tilt_delta_rad[1], tilt + out.tilt_delta_rad[2]};
  out.commands.elevator_rad = a[kActuatorElevator] / act.scale[kActuatorElevator];
  out.commands.aileron_rad = a[kActuatorAileron] / act.scale[kActuatorAileron];
  out.commands.rudder_rad = a[kActuatorRudder] / act.scale[kActuatorRudder];
  return out;
}

}  // namespace h2vtol
