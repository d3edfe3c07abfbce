#pragma once
// Rotor propulsion model, seed section 3 (momentum theory) and sections 6.1.2, 12.1.
#include "h2vtol/models/atmosphere.hpp"
#include "h2vtol/models/field_range.hpp"

namespace h2vtol {

// Where the rotors sit: the seed's five-motor VTOL (section 2.3: three tilt rotors, two on the
// wing), a flat multirotor of `count` arms (quad 4, hexa 6, octo 8, ...), or coaxial pairs on
// count / 2 arms (the lower rotor in the upper's slipstream: coaxial_interference).
enum class RotorLayout { seed_vtol, multirotor, coaxial };
// in_airframe: motors, ESCs and blades are in airframe.mass_kg and the thrust limit is
// rotor.max_thrust_N (the seed); scaled: sized by the sizing loop (components.hpp) for
// design_thrust_to_weight, masses from Budinger et al. (2020) scaling laws.
enum class PropulsionMassModel { in_airframe, scaled };
// Edgewise forward flight without a wing (eq. 12): figure_of_merit, the seed's hover losses
// (1/FM) on the induced power at every speed, so the profile share falls with the induced
// velocity; profile_power, the forward-flight power budget of Leishman (2006, Principles of
// Helicopter Aerodynamics, ch. 5): the induced power, a profile
// power that stays at its hover value (kappa T v_h (1/FM - 1)) and grows as (1 + 4.65 mu^2) with
// the advance ratio mu = V / tip_speed_m_s, and the parasite power.
enum class HoverThrustSplit { equal, trimmed };
enum class ForwardFlightModel { figure_of_merit, profile_power };

// Defaults: the seed's section 13 example.
struct RotorParams {
  int count = 5;                  // number of identical lifting rotors (seed: 5)
  double radius_m = 0.25;         // R_i (seed 13.2.2)
  double figure_of_merit = 0.75;  // FM, eq. (10) (seed 13.2.2)
  double motor_efficiency = 0.85;  // eta_motor (motor + ESC), eq. (11) (seed 13.2.2)
  // eta_prop, electrical to thrust power in cruise, eq. (43), (62) (seed 13.2.1)
  double propulsive_efficiency = 0.75;
  // T_i,max per rotor, for thrust-to-weight, eq. (82); the seed is silent: 36 N gives its printed
  // T/W of 1.8 at 10.2 kg.
  double max_thrust_N = 36.0;
  RotorLayout layout = RotorLayout::seed_vtol;
  // kappa_int on the induced power of a coaxial pair: Leishman, Principles of Helicopter
  // Aerodynamics (2nd ed., 2006), sec. 4.14: 1.281 for the lower rotor in the upper rotor's fully
  // developed slipstream at equal thrust (pairs only; 1 for the other layouts).
  double coaxial_interference = 1.281;
  PropulsionMassModel mass_model = PropulsionMassModel::in_airframe;
  // scaled: each motor delivers design_thrust_to_weight x m g / count at most.
  double design_thrust_to_weight = 2.0;
  double tip_speed_m_s = 140.0;  // blade tip speed at the maximum thrust (motor torque = P R / V_tip)
  ForwardFlightModel forward_flight_model = ForwardFlightModel::figure_of_merit;
  // How the hover thrust is shared for the hover power (eq. 38): equal shares (the seed's
  // T_i = W / n), or the trimmed thrusts of the 6-DOF hover trim (trim.hpp trim_hover: the
  // seed layout's 3-vs-2 spin needs unequal thrusts), beyond the seed (issue 16 item 5).
  HoverThrustSplit hover_thrust_split = HoverThrustSplit::equal;
  // The induced hover power of the shares over that of equal shares,
  // sqrt(n) sum_i s_i^(3/2) with s_i = T_i / sum T (>= 1; 1 for equal shares): set from the
  // trim by the engine (engine/evaluation/hover_split.hpp) when hover_thrust_split = trimmed,
  // not a study field. vertical_flight_power multiplies the ideal power by it.
  double hover_split_power_factor = 1.0;
};

// Allowed ranges (validate checks them; figure of merit and efficiencies: kEfficiencyRange).
inline constexpr FieldRange kRotorCountRange{1, false, 16, false};
inline constexpr FieldRange kCoaxialInterferenceRange{1.0, false, 2.0, false};
inline constexpr FieldRange kDesignThrustToWeightRange{1.0, true, 10.0, false};
inline constexpr FieldRange kTipSpeedRange_m_s{10.0, false, 340.0, true};
// From a 1 cm propeller up: 1e-300 m gave an infinite hover power.
inline constexpr FieldRange kRotorRadiusRange_m{0.005, false, 10.0, false};
inline constexpr FieldRange kRotorMaxThrustRange_N{0.0, true, 1e6, false};

void validate(const RotorParams& params);

struct ThrustComponents {
  double x_N;  // T_i^(x) = T_i sin(phi_i), eq. (5)
  double z_N;  // T_i^(z) = -T_i cos(phi_i), eq. (6) (negative is up)
};

// eq. (4)-(6): body-frame components of a rotor's thrust at tilt phi (0 = hover, pi/2 = cruise).
ThrustComponents thrust_components(double thrust_N, double tilt_rad);

// A_i = pi R_i^2 (section 3.3.1).
double disk_area_m2(double radius_m);

// eq. (7) (and eq. (8) at phi = 0): v_ind = sqrt(T cos(phi) / (2 rho A)).
double hover_induced_velocity_m_s(double thrust_N, double tilt_rad, double density_kg_m3,
                                  double disk_area_m2);

// eq. (9): P_ind = (T cos(phi))^(3/2) sqrt(1 / (2 rho A)).
double ideal_induced_power_W(double thrust_N, double tilt_rad, double density_kg_m3,
                             double disk_area_m2);

// eq. (12), Glauert: v(V) = v_h sqrt((-V^2 + sqrt(V^4 + 4 v_h^4)) / (2 v_h^2)), the exact root of
// v^4 + V^2 v^2 = v_h^4. Evaluated in the algebraically equal form
// v^2 = 2 v_h^4 / (V^2 + sqrt(V^4 + 4 v_h^4)), which has no cancellation at high speed.
double glauert_induced_velocity_m_s(double hover_induced_velocity_m_s, double airspeed_m_s);

// eq. (13): high-speed limit v ~ v_h^2 / V (V >> v_h). Requires V > 0.
double high_speed_induced_velocity_m_s(double hover_induced_velocity_m_s, double airspeed_m_s);

// eq. (79): DL = T / (pi R^2).
double disk_loading_N_m2(double thrust_N, double radius_m);

// Power of the rotor set in hover or vertical climb, thrust shared equally by the `count` rotors.
struct VerticalFlightPower {
  double thrust_per_rotor_N;
  double induced_velocity_m_s;  // eq. (8)
  double ideal_W;               // eq. (9) summed over rotors (eq. (38) without losses)
  double climb_W;               // m g V_climb, added to the ideal power
  double shaft_W;               // eq. (10): (ideal + climb) / FM
  double electrical_W;          // eq. (11): shaft / eta_motor (avionics not included)
};

// eq. (38) without P_avionics: sum_i T_i^(3/2) / (eta_motor FM) sqrt(1 / (2 rho A_i)), with
// T_i = total_thrust / count; plus the climb power m g V_climb (= total_thrust V_climb).
// A coaxial layout multiplies the ideal (induced) power by rotor.coaxial_interference.
VerticalFlightPower vertical_flight_power(const RotorParams& rotor, double total_thrust_N,
                                          double climb_rate_m_s, const Air& air);

// The induced-power factor of the layout: coaxial_interference for coaxial pairs, else 1.
double induced_power_factor(const RotorParams& rotor);

// Edgewise forward flight of a wingless rotorcraft at airspeed V (eq. 12): the rotors carry the
// weight and the body drag D = 1/2 rho V^2 f (f = body drag area), T = sqrt(W^2 + D^2); each
// rotor's induced velocity is Glauert's v(V) of eq. (12) from its hover value (eq. 8); shaft power
// = kappa T v / FM + D V (rotor.forward_flight_model = figure_of_merit), or kappa T v +
// kappa T v_h (1/FM - 1) (1 + 4.65 mu^2) + D V (profile_power); electrical = shaft / eta_motor
// (avionics not included). At V = 0 both are the hover power of eq. (38).
struct EdgewiseFlightPower {
  double thrust_N;
  double body_drag_N;
  double induced_velocity_m_s;
  double electrical_W;
};
EdgewiseFlightPower edgewise_flight_power(const RotorParams& rotor, double weight_N,
                                          double airspeed_m_s, double body_drag_area_m2,
                                          const Air& air);

}  // namespace h2vtol
