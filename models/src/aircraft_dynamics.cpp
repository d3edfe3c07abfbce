#include "h2vtol/models/aircraft_dynamics.hpp"

#include <algorithm>
#include <cmath>

namespace h2vtol {

double inflow_corrected_thrust_N(double commanded_N, double v_c, double rho, double area) {
  if (commanded_N <= 0.0) return 0.0;
  const double v_h = std::sqrt(commanded_N / (2.0 * rho * area));  // eq. (8)
  return std::max(0.0, commanded_N * (1.0 - v_c / (3.0 * v_h)));
}

BodyWrench aircraft_wrench(const AircraftDynamicsParams& p, const State12& x,
                           const RotorControls& c) {
  BodyWrench w{Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()};
  const Eigen::Vector3d v_B = x.segment<3>(state::u);
  const Eigen::Vector3d w_B = x.segment<3>(state::p);
  // Rotors: thrust along n_i (eq. 4), moment r_i x T_i (eq. 27) and reaction torque (eq. 30-31).
  for (int i = 0; i < kRotorCount; ++i) {
    const RotorGeometry& r = p.geometry.rotors[static_cast<size_t>(i)];
    const double phi = r.tilts && i < 3 ? c.tilt_rad[static_cast<size_t>(i)] : 0.0;
    const Eigen::Vector3d n = thrust_direction(phi);
    double T = c.thrust_N[static_cast<size_t>(i)];
    if (p.rotor_inflow) {
      const Eigen::Vector3d v_hub = v_B + w_B.cross(r.position_m);
      T = inflow_corrected_thrust_N(T, v_hub.dot(n), p.density_kg_m3, p.rotor_disk_area_m2);
    }
    w.F_B += T * n;
    w.M_B += r.position_m.cross(T * n) - r.spin * p.geometry.torque_coefficient * r.radius_m * T * n;
  }
  // Wing: eq. (21) with alpha = atan2(w, u), beta = asin(v / V); moments eq. (32)-(34).
  const double V = v_B.norm();
  if (V > 1e-9) {
    const AeroParams& a = p.aero;
    const double alpha = std::atan2(v_B.z(), v_B.x());
    const double beta = std::asin(std::clamp(v_B.y() / V, -1.0, 1.0));
    const double qbar = 0.5 * p.density_kg_m3 * V * V;
    const double cl = a.zero_lift_coefficient + a.lift_slope_per_rad * alpha;  // eq. (15)
    const double lift = qbar * a.area_m2 * cl;                                  // eq. (14)
    const double drag = qbar * a.area_m2 *
                        (a.zero_lift_drag_coefficient + a.induced_drag_factor * cl * cl);  // (16)
    const double ca = std::cos(alpha), sa = std::sin(alpha);
    w.F_B += Eigen::Vector3d(-drag * ca + lift * sa, 0.0, -drag * sa - lift * ca);  // eq. (21)
    w.M_B += Eigen::Vector3d(qbar * a.area_m2 * a.span_m * a.roll_moment_beta * beta,      // (32)
                             qbar * a.area_m2 * a.mean_chord_m * a.pitch_moment_alpha * alpha,  // (33)
                             qbar * a.area_m2 * a.span_m * a.yaw_moment_beta * beta);     // (34)
  }
  w.F_B += gravity_body_N(p.body.mass_kg, x[state::phi], x[state::theta]);  // eq. (22)
  return w;
}

State12 aircraft_derivative(const AircraftDynamicsParams& p, const State12& x,
                            const RotorControls& c) {
  const BodyWrench w = aircraft_wrench(p, x, c);
  return rigid_body_derivative(p.body, x, w.F_B, w.M_B);
}

}  // namespace h2vtol
