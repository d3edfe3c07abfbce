#include "h2vtol/models/trim.hpp"

#include <algorithm>
#include <cmath>

#include "h2vtol/models/constants.hpp"
#include "h2vtol/models/controls.hpp"
#include "h2vtol/models/wing.hpp"

namespace h2vtol {

HoverTrim trim_hover(const VehicleGeometry& g, double mass_kg,
                     const std::array<double, kRotorCount>& min_thrust_N,
                     const std::array<double, kRotorCount>& max_thrust_N,
                     double max_differential_tilt_rad) {
  const Eigen::Matrix<double, 4, kRotorCount> B = control_effectiveness(g, {0.0, 0.0, 0.0});
  const double weight = mass_kg * kGravity_m_s2;
  const Eigen::Matrix<double, 4, 1> u(-weight, 0.0, 0.0, 0.0);  // F_z = -m g (up), no moments
  if (max_differential_tilt_rad > 0.0) {
    const HoverTiltAllocation r = allocate_hover_with_tilt(g, u, min_thrust_N, max_thrust_N,
                                                           max_differential_tilt_rad,
                                                           weight / kRotorCount);
    HoverTrim t;
    t.status = r.achieved ? TrimStatus::trimmed
               : r.no_convergence ? TrimStatus::no_convergence
                                  : TrimStatus::infeasible;
    t.thrust_N = r.thrust_N;
    for (int i = 0; i < kRotorCount; ++i) {
      const auto si = static_cast<size_t>(i);
      const double lo = min_thrust_N[si], hi = max_thrust_N[si];
      t.saturated[si] = r.at_upper[si] || (r.at_lower[si] && lo < hi && lo > 0.0);
    }
    t.tilt_delta_rad = r.tilt_delta_rad;
    t.tilt_saturated = r.tilt_at_limit;
    t.residual = r.achieved_wrench - u;
    t.residual_norm = t.residual.norm();
    return t;
  }
  Eigen::Matrix<double, kRotorCount, 1> lo, hi, nominal;
  for (int i = 0; i < kRotorCount; ++i) {
    lo[i] = min_thrust_N[static_cast<size_t>(i)];
    hi[i] = max_thrust_N[static_cast<size_t>(i)];
    nominal[i] = weight / kRotorCount;
  }
  const auto r = bounded_allocate(B, u, lo, hi, nominal);
  HoverTrim t;
  t.status = r.status == AllocationStatus::achieved ? TrimStatus::trimmed
             : r.status == AllocationStatus::no_convergence ? TrimStatus::no_convergence
                                                             : TrimStatus::infeasible;
  for (int i = 0; i < kRotorCount; ++i) {
    t.thrust_N[static_cast<size_t>(i)] = r.a[i];
    t.saturated[static_cast<size_t>(i)] = r.at_upper[i] || (r.at_lower[i] && lo[i] < hi[i] && lo[i] > 0.0);
  }
  t.residual = r.achieved - u;
  t.residual_norm = r.residual_norm;
  return t;
}

CruiseTrim trim_cruise(const WingParams& wing, double mass_kg, double v, const Air& air) {
  const double weight = mass_kg * kGravity_m_s2;
  const double qs = 0.5 * air.density_kg_m3 * v * v * wing.area_m2;
  const double cla = lift_curve_slope_per_rad(aspect_ratio(wing.span_m, wing.area_m2));  // (15)
  const double k = induced_drag_factor(wing);
  auto residual = [&](double alpha, double thrust, double* rx, double* rz) {
    const double cl = wing.zero_lift_coefficient + cla * alpha;               // eq. (15)
    const double lift = qs * cl;                                              // eq. (14)
    const double drag = qs * drag_coefficient(wing.zero_lift_drag_coefficient, k, cl);  // eq. (16)-(17)
    const double ca = std::cos(alpha), sa = std::sin(alpha);
    *rx = thrust - drag * ca + lift * sa - weight * sa;  // eq. (20)-(22), x
    *rz = -drag * sa - lift * ca + weight * ca;          // z
  };
  // Start from eq. (41)-(42) and (40): L = m g, T = D.
  CruiseTrim t{};
  double alpha = (weight / qs - wing.zero_lift_coefficient) / cla;
  double thrust = qs * drag_coefficient(wing.zero_lift_drag_coefficient, k, weight / qs);
  t.status = TrimStatus::no_convergence;
  for (int it = 0; it < 50; ++it) {
    double rx, rz;
    residual(alpha, thrust, &rx, &rz);
    t.iterations = it;
    if (std::abs(rx) + std::abs(rz) < 1e-12 * weight) {
      t.status = TrimStatus::trimmed;
      break;
    }
    // Jacobian by central differences in alpha; d/dT is exact (rx: 1, rz: 0).
    const double h = 1e-7;
    double rx_p, rz_p, rx_m, rz_m;
    residual(alpha + h, thrust, &rx_p, &rz_p);
    residual(alpha - h, thrust, &rx_m, &rz_m);
    const double dx_da = (rx_p - rx_m) / (2 * h), dz_da = (rz_p - rz_m) / (2 * h);
    if (dz_da == 0.0) break;
    // [dx_da 1; dz_da 0] [da; dT] = -[rx; rz]
    const double da = -rz / dz_da;
    const double dT = -rx - dx_da * da;
    alpha += da;
    thrust += dT;
  }
  const double cl = wing.zero_lift_coefficient + cla * alpha;
  t.angle_of_attack_rad = alpha;
  t.thrust_N = thrust;
  t.lift_coefficient = cl;
  t.lift_N = qs * cl;
  t.drag_N = qs * drag_coefficient(wing.zero_lift_drag_coefficient, k, cl);  // eq. (16)-(17)
  residual(alpha, thrust, &t.residual_x_N, &t.residual_z_N);
  if (t.status == TrimStatus::trimmed && (cl > wing.max_lift_coefficient || thrust < 0.0)) {
    t.status = TrimStatus::infeasible;  // stalled, or a glide (no thrust needed)
  }
  return t;
}

TransitionTrim trim_transition(const AircraftDynamicsParams& p, double v, double tilt,
                               double alpha_min, double alpha_max, int steps) {
  constexpr int N = kRotorCount + 1;  // five thrusts and the elevator
  const auto W = wrench_effectiveness(p.geometry, {tilt, tilt, tilt});
  const AeroParams& a = p.aero;
  const double rho = p.density_kg_m3;
  const double weight = p.body.mass_kg * kGravity_m_s2;
  const double qs = 0.5 * rho * v * v * a.area_m2;
  // Rows [F_x, F_z, M_x, M_y, M_z] of the wrench (F_y is zero for every actuator).
  Eigen::Matrix<double, 5, N> B = Eigen::Matrix<double, 5, N>::Zero();
  B.block<1, kRotorCount>(0, 0) = W.row(0);
  B.block<4, kRotorCount>(1, 0) = W.bottomRows<4>();
  B(3, kRotorCount) = qs * a.mean_chord_m * a.elevator_pitch_moment_per_rad;  // M_y of the elevator
  Eigen::Matrix<double, N, 1> lo = Eigen::Matrix<double, N, 1>::Zero(), hi;
  lo[kRotorCount] = -a.elevator_max_rad;
  hi[kRotorCount] = a.elevator_max_rad;
  TransitionTrim best{TrimStatus::infeasible, v, tilt, 0.0, {}, {}, 0.0, 0.0, 0.0, INFINITY};
  for (int k = 0; k < steps; ++k) {
    const double alpha = alpha_min + (alpha_max - alpha_min) * k / std::max(1, steps - 1);
    const double ca = std::cos(alpha), sa = std::sin(alpha);
    const Eigen::Vector3d v_air(v * ca, 0.0, v * sa);
    const double cl = a.zero_lift_coefficient + a.lift_slope_per_rad * alpha;  // eq. (15)
    const bool stalled = v > 0.0 && cl > a.max_lift_coefficient;  // never a trim, but a residual
    const BodyWrench wing = wing_wrench(a, rho, v_air, Eigen::Vector3d::Zero(), 0.0);
    // Wing (eq. 21, 33) and gravity at theta = alpha (eq. 22), in [F_x, F_z, M_x, M_y, M_z].
    Eigen::Matrix<double, 5, 1> external;
    external << wing.F_B.x() - weight * sa, wing.F_B.z() + weight * ca, wing.M_B.x(),
        wing.M_B.y(), wing.M_B.z();
    std::array<double, kRotorCount> v_c{};
    for (int i = 0; i < kRotorCount; ++i) {
      v_c[static_cast<size_t>(i)] = rotor_axial_velocity_m_s(p, i, v_air, Eigen::Vector3d::Zero(), tilt);
      hi[i] = p.rotor_inflow ? inflow_corrected_thrust_N(p.max_thrust_N, v_c[static_cast<size_t>(i)],
                                                         rho, p.rotor_disk_area_m2)
                             : p.max_thrust_N;
    }
    const Eigen::Matrix<double, N, 1> nominal = Eigen::Matrix<double, N, 1>::Zero();
    const auto r = bounded_allocate(B, (-external).eval(), lo, hi, nominal);
    const bool attained = r.status == AllocationStatus::achieved && !stalled;
    RotorControls c{{}, {tilt, tilt, tilt}, r.a[kRotorCount]};
    for (int i = 0; i < kRotorCount; ++i) {
      c.thrust_N[static_cast<size_t>(i)] =
          p.rotor_inflow ? command_for_thrust_N(r.a[i], v_c[static_cast<size_t>(i)], rho, p.rotor_disk_area_m2)
                         : r.a[i];
    }
    const double power = aircraft_power_W(p, c);
    const bool better = attained ? (best.status != TrimStatus::trimmed || power < best.power_W)
                                 : (best.status != TrimStatus::trimmed && r.residual_norm < best.residual_norm);
    if (better) {
      best.status = attained ? TrimStatus::trimmed : TrimStatus::infeasible;
      best.angle_of_attack_rad = alpha;
      for (int i = 0; i < kRotorCount; ++i) best.thrust_N[static_cast<size_t>(i)] = r.a[i];
      best.command_N = c.thrust_N;
      best.elevator_rad = r.a[kRotorCount];
      best.total_thrust_N = r.a.head<kRotorCount>().sum();
      best.power_W = power;
      best.residual_norm = r.residual_norm;
    }
  }
  return best;
}

std::vector<TransitionTrim> transition_corridor(const AircraftDynamicsParams& p,
                                                const std::vector<double>& airspeeds,
                                                const std::vector<double>& tilts) {
  std::vector<TransitionTrim> out;
  out.reserve(airspeeds.size() * tilts.size());
  for (double v : airspeeds) {
    for (double phi : tilts) out.push_back(trim_transition(p, v, phi));
  }
  return out;
}

}  // namespace h2vtol
