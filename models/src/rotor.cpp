#include "h2vtol/models/rotor.hpp"

#include <cmath>

#include "check.hpp"
#include "h2vtol/models/constants.hpp"

namespace h2vtol {

void validate(const RotorParams& p) {
  detail::require_range("rotor.count", p.count, kRotorCountRange);
  detail::require_range("rotor.radius_m", p.radius_m, kRotorRadiusRange_m);
  detail::require_efficiency("rotor.figure_of_merit", p.figure_of_merit);
  detail::require_efficiency("rotor.motor_efficiency", p.motor_efficiency);
  detail::require_efficiency("rotor.propulsive_efficiency", p.propulsive_efficiency);
  detail::require_range("rotor.max_thrust_N", p.max_thrust_N, kRotorMaxThrustRange_N);
  detail::require_range("rotor.coaxial_interference", p.coaxial_interference,
                        kCoaxialInterferenceRange);
  detail::require_range("rotor.design_thrust_to_weight", p.design_thrust_to_weight,
                        kDesignThrustToWeightRange);
  detail::require_range("rotor.tip_speed_m_s", p.tip_speed_m_s, kTipSpeedRange_m_s);
  if (p.layout == RotorLayout::coaxial && p.count % 2 != 0) {
    throw InputError("rotor.count", "rotor.count = " + std::to_string(p.count) +
                                        ": rotor.layout = \"coaxial\" needs an even count "
                                        "(pairs), 2 to 16");
  }
}

double induced_power_factor(const RotorParams& rotor) {
  return rotor.layout == RotorLayout::coaxial ? rotor.coaxial_interference : 1.0;
}

ThrustComponents thrust_components(double thrust_N, double tilt_rad) {
  return {thrust_N * std::sin(tilt_rad), -thrust_N * std::cos(tilt_rad)};  // eq. (5), (6)
}

double disk_area_m2(double radius_m) { return kPi * radius_m * radius_m; }

double hover_induced_velocity_m_s(double thrust_N, double tilt_rad, double density_kg_m3,
                                  double disk_area) {
  // eq. (7): v_ind = sqrt(T cos(phi) / (2 rho A))
  return std::sqrt(thrust_N * std::cos(tilt_rad) / (2.0 * density_kg_m3 * disk_area));
}

double ideal_induced_power_W(double thrust_N, double tilt_rad, double density_kg_m3,
                             double disk_area) {
  // eq. (9): P = (T cos(phi))^(3/2) sqrt(1 / (2 rho A))
  const double t_axial = thrust_N * std::cos(tilt_rad);
  return t_axial * std::sqrt(t_axial / (2.0 * density_kg_m3 * disk_area));
}

double glauert_induced_velocity_m_s(double v_h, double airspeed_m_s) {
  // eq. (12) in the cancellation-free form v^2 = 2 v_h^4 / (V^2 + sqrt(V^4 + 4 v_h^4)).
  if (v_h == 0.0) return 0.0;
  const double v2 = airspeed_m_s * airspeed_m_s;
  const double vh2 = v_h * v_h;
  const double root = std::sqrt(v2 * v2 + 4.0 * vh2 * vh2);
  return std::sqrt(2.0 * vh2 * vh2 / (v2 + root));
}

double high_speed_induced_velocity_m_s(double v_h, double airspeed_m_s) {
  return v_h * v_h / airspeed_m_s;  // eq. (13)
}

double disk_loading_N_m2(double thrust_N, double radius_m) {
  return thrust_N / disk_area_m2(radius_m);  // eq. (79)
}

VerticalFlightPower vertical_flight_power(const RotorParams& rotor, double total_thrust_N,
                                          double climb_rate_m_s, const Air& air) {
  VerticalFlightPower out{};
  const double area = disk_area_m2(rotor.radius_m);
  out.thrust_per_rotor_N = total_thrust_N / rotor.count;
  out.induced_velocity_m_s =
      hover_induced_velocity_m_s(out.thrust_per_rotor_N, 0.0, air.density_kg_m3, area);  // (8)
  // eq. (38): sum over the rotors of eq. (9) at phi = 0.
  out.ideal_W = rotor.count * out.thrust_per_rotor_N * out.induced_velocity_m_s;
  if (rotor.layout == RotorLayout::coaxial) out.ideal_W *= rotor.coaxial_interference;
  // Unequal (trimmed) shares s_i: sum_i (s_i T)^(3/2) over n (T / n)^(3/2) (rotor.hpp).
  if (rotor.hover_split_power_factor != 1.0) out.ideal_W *= rotor.hover_split_power_factor;
  out.climb_W = total_thrust_N * climb_rate_m_s;  // m g V_climb
  out.shaft_W = (out.ideal_W + out.climb_W) / rotor.figure_of_merit;  // eq. (10)
  out.electrical_W = out.shaft_W / rotor.motor_efficiency;            // eq. (11)
  return out;
}

}  // namespace h2vtol

namespace h2vtol {

EdgewiseFlightPower edgewise_flight_power(const RotorParams& rotor, double weight_N, double v,
                                          double drag_area_m2, const Air& air) {
  EdgewiseFlightPower out{};
  out.body_drag_N = 0.5 * air.density_kg_m3 * v * v * drag_area_m2;
  out.thrust_N = std::hypot(weight_N, out.body_drag_N);
  const double per_rotor = out.thrust_N / rotor.count;
  const double v_h = hover_induced_velocity_m_s(per_rotor, 0.0, air.density_kg_m3,
                                                disk_area_m2(rotor.radius_m));  // eq. (8)
  out.induced_velocity_m_s = glauert_induced_velocity_m_s(v_h, v);            // eq. (12)
  const double kappa = induced_power_factor(rotor);
  double shaft = 0.0;
  if (rotor.forward_flight_model == ForwardFlightModel::figure_of_merit) {
    shaft = kappa * out.thrust_N * out.induced_velocity_m_s / rotor.figure_of_merit +
            out.body_drag_N * v;
  } else {
    // Leishman (2006, ch. 5): induced + profile P_0 (1 + 4.65 mu^2) + parasite, with P_0
    // the hover profile power at this thrust (what FM < 1 adds to the ideal power, eq. 10).
    const double profile_hover = kappa * out.thrust_N * v_h * (1.0 / rotor.figure_of_merit - 1.0);
    const double mu = v / rotor.tip_speed_m_s;
    shaft = kappa * out.thrust_N * out.induced_velocity_m_s +
            profile_hover * (1.0 + 4.65 * mu * mu) + out.body_drag_N * v;
  }
  out.electrical_W = shaft / rotor.motor_efficiency;  // eq. (11)
  return out;
}

}  // namespace h2vtol
