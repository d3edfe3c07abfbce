#include "h2vtol/engine/evaluation/audit.hpp"

#include <cmath>
#include <cstdio>

#include "h2vtol/engine/evaluation/design.hpp"
#include "h2vtol/models/constants.hpp"
#include "h2vtol/models/mission.hpp"
#include "h2vtol/models/rotor.hpp"
#include "h2vtol/models/sizing.hpp"
#include "h2vtol/models/wing.hpp"

namespace h2vtol {

Study seed_example_study() {
  Study s = default_study();
  s.name = "seed_example";
  AircraftParams& a = s.aircraft;
  // 13.2.1 Assumed parameters
  a.mass.airframe_kg = 5.0;
  a.fuel_cell.model = FuelCellModel::constant;
  a.fuel_cell.mass_kg = 1.5;
  a.fuel_cell.specific_power_W_kg = 0.0;
  a.fuel_cell.rated_power_W = 2000.0;  // "2 kW stack"
  a.battery.mass_kg = 0.5;
  a.mass.avionics_kg = 0.3;
  a.mass.payload_kg = 2.0;
  a.wing.area_m2 = 0.8;
  a.wing.span_m = 2.0;
  a.wing.lift_coefficient_mode = LiftCoefficientMode::fixed;
  a.wing.cruise_lift_coefficient = 0.6;
  a.wing.zero_lift_drag_coefficient = 0.025;
  a.wing.induced_drag_model = InducedDragModel::given;
  a.wing.induced_drag_factor = 0.05;
  a.fuel_cell.efficiency = 0.55;
  a.rotor.propulsive_efficiency = 0.75;
  a.storage.preset = StoragePreset::compressed_350bar;
  a.storage.gravimetric_density = 0.04;
  a.storage.usable_fraction = 1.0;
  // 13.2.2 (used there without being listed in 13.2.1)
  a.rotor.count = 5;
  a.rotor.radius_m = 0.25;
  a.rotor.motor_efficiency = 0.85;
  a.rotor.figure_of_merit = 0.75;
  a.avionics_power_W = 20.0;
  a.rotor.max_thrust_N = 36.0;  // not in the seed; 5 x 36 N / (10.2 kg g) = 1.8, its printed T/W
  // 13.1 Design requirements: 5 min hover, 50 km at 20 m/s, payload 2 kg
  s.mission.takeoff_hover_s = 300.0;
  s.mission.climb_transition_s = 0.0;
  s.mission.climb_rate_m_s = 0.0;
  s.mission.cruise_out_m = 25000.0;
  s.mission.cruise_return_m = 25000.0;
  s.mission.cruise_speed_m_s = 20.0;
  s.mission.loiter_s = 0.0;
  s.mission.transition_landing_s = 0.0;
  s.mission.reserve_fraction = 0.4;  // eq. (92): factor 1.4
  s.mission.wind = WindParams{};
  s.atmosphere = AtmosphereParams{};  // rho = 1.225
  s.sizing.initial_hydrogen_kg = 0.5;
  s.sizing.tolerance_kg = 0.01;
  s.sizing.relaxation = 1.0;
  return s;
}

std::vector<AuditRow> seed_audit() {
  const Study s = seed_example_study();
  const AircraftParams& a = s.aircraft;
  const Air air = study_air(s);
  const double g = kGravity_m_s2;
  const double lhv_kWh = kLhvH2_Wh_kg / 1000.0;
  const double eta = a.fuel_cell.efficiency;
  const double gd = a.storage.gravimetric_density;
  const double fixed = fixed_mass_kg(a);
  const double reserve = 1.0 + s.mission.reserve_fraction;
  const double t_hover_h = s.mission.takeoff_hover_s / kSecondsPerHour;
  const double t_cruise_h = (s.mission.cruise_out_m + s.mission.cruise_return_m) /
                            s.mission.cruise_speed_m_s / kSecondsPerHour;

  std::vector<AuditRow> rows;
  auto add = [&rows](std::string q, std::string eq, std::string unit, double seed, double recomputed,
                     double from_printed, std::string note = "") {
    AuditRow r{std::move(q), std::move(eq), std::move(unit), seed, recomputed, from_printed,
               (recomputed - seed) / seed, false, std::move(note)};
    r.flagged = std::abs(r.relative_difference) > kAuditFlagThreshold;
    rows.push_back(std::move(r));
  };

  // Iteration 1 (13.2.2), from the guess m_H2^(0) = 0.5 kg.
  const double tank0 = tank_system_mass_kg(s.sizing.initial_hydrogen_kg, gd);
  add("tank mass m_tank^(0)", "13.2.2, eq. 59", "kg", 12.5, tank0, 0.5 / 0.04);
  const double m0 = fixed + tank0;
  add("initial mass m_total^(0)", "eq. 84", "kg", 21.8, m0, 5.0 + 1.5 + 0.5 + 0.3 + 2.0 + 12.5);
  const double area_total = a.rotor.count * disk_area_m2(a.rotor.radius_m);
  add("total disk area A_total", "13.2.2", "m2", 0.98, area_total, 5 * kPi * 0.25 * 0.25);

  const MissionResult it1 = fly_mission(a, s.mission, m0, air);
  // eq. (85)-(86) on the printed inputs: m = 21.8 kg, A_total = 0.98 m^2.
  const double p_hover_printed =
      std::pow(21.8 * g, 1.5) / (0.85 * 0.75) * std::sqrt(1.0 / (2 * 1.225 * 0.98)) + 20.0;
  add("hover power P_hover at m_total^(0)", "eq. 85-86", "W", 1450.0, it1.hover_power_W,
      p_hover_printed, "the printed value is 0.46 x eq. 85 on its own inputs");
  const double drag_printed = 0.5 * 1.225 * 20.0 * 20.0 * 0.8 * (0.025 + 0.05 * 0.6 * 0.6);
  add("cruise drag D", "eq. 87", "N", 11.8, it1.cruise_wing.drag_N, drag_printed,
      "0.5 x 1.225 x 20^2 x 0.8 x 0.043 = 8.43 N");
  add("cruise power P_cruise", "eq. 88", "W", 335.0, it1.cruise_power_W, 11.8 * 20.0 / 0.75 + 20.0,
      "follows from the printed D = 11.8 N");
  const double e_hover_Wh = it1.hover_power_W * t_hover_h;
  const double e_cruise_Wh = it1.cruise_power_W * t_cruise_h;
  add("hover energy P_hover t_1", "eq. 89-90", "Wh", 121.0, e_hover_Wh, 1450.0 * 0.0833);
  add("cruise energy P_cruise d / V", "eq. 89-90", "Wh", 233.0, e_cruise_Wh, 335.0 * 0.694);
  const double e1_Wh = it1.energy_J / kJoulePerWh;
  add("mission energy E^(0)", "eq. 91", "Wh", 354.0, e1_Wh, 121.0 + 233.0);
  const double h2_1 = reserve * e1_Wh / 1000.0 / (eta * lhv_kWh);
  add("hydrogen m_H2^(1)", "eq. 92 (65)", "kg", 0.027, h2_1, 1.4 * 0.354 / (0.55 * 33.33));
  const double tank1 = tank_system_mass_kg(h2_1, gd);
  add("tank mass m_tank^(1)", "13.2.2, eq. 59", "kg", 0.675, tank1, 0.027 / 0.04);
  const double m1 = fixed + tank1;
  // The sizing loop's own first iterate differs from eq. (92)-(93) when the hover power at
  // m_total^(0) is above the stack rating: the battery supplies that part, not hydrogen.
  const SizingResult first_step = [&] {
    SizingParams one = s.sizing;
    one.max_iterations = 1;
    return size_aircraft(a, s.mission, one, air);
  }();
  char note[256];
  std::snprintf(note, sizeof note,
                "eq. 92 charges all of E^(0) to hydrogen; the sizing loop, whose battery supplies "
                "the %.0f W above the %.0f W stack rating, gives m_total^(1) = %.3f kg",
                it1.hover_power_W - a.fuel_cell.rated_power_W, a.fuel_cell.rated_power_W,
                first_step.mass_history_kg.x[1]);
  add("mass m_total^(1)", "eq. 93 (66)", "kg", 9.98, m1, 5.0 + 1.5 + 0.5 + 0.3 + 2.0 + 0.675,
      it1.hover_power_W > a.fuel_cell.rated_power_W ? note : "");

  // Converged solution (13.2.3): the sizing loop of section 10.
  const SizedDesign d = size_study(s);
  const SizingResult& r = d.result;
  add("iterations to converge", "13.2.3", "-", 4.0, r.iterations, 4.0,
      "epsilon = 0.01 kg on |m^(k+1) - m^(k)| (eq. 67)");
  add("takeoff mass m_total", "13.2.3", "kg", 10.2, r.masses.total_kg, 10.2);
  add("hydrogen m_H2", "13.2.3", "kg", 0.029, r.masses.hydrogen_kg, 0.029);
  add("tank mass m_tank", "13.2.3, eq. 59", "kg", 0.73, r.masses.tank_system_kg, 0.029 / 0.04,
      "0.029 / 0.04 = 0.725");
  const double p_hover_10_2 =
      std::pow(10.2 * g, 1.5) / (0.85 * 0.75) * std::sqrt(1.0 / (2 * 1.225 * 0.98)) + 20.0;
  add("hover power P_hover", "13.2.3, eq. 85", "W", 850.0, r.mission.hover_power_W, p_hover_10_2,
      "eq. 85 at the printed 10.2 kg gives 1034 W");
  add("cruise power P_cruise", "13.2.3, eq. 88", "W", 195.0, r.mission.cruise_power_W,
      11.8 * 20.0 / 0.75 + 20.0,
      "with C_L fixed at 0.6 eq. 87-88 do not depend on mass: 195 W follows from no stated input");
  const double e_conv_printed_Wh = 850.0 * 5.0 / 60.0 + 195.0 * 50000.0 / 20.0 / kJoulePerWh;
  add("mission energy E_mission", "13.2.3, eq. 89", "Wh", 206.0, r.mission.energy_J / kJoulePerWh,
      e_conv_printed_Wh, "eq. 89 on the printed 850 W and 195 W gives 206.2 Wh");

  // Performance summary (13.3), on the hydrogen carried.
  const double hover_h_printed = 0.55 * 33.33 * 0.029 / 0.850;
  add("hover time", "13.3", "h", 0.64, r.metrics.hover_endurance_s / kSecondsPerHour,
      hover_h_printed, "0.55 x 33.33 x 0.029 / 0.850 = 0.625 h");
  add("hover time", "13.3", "min", 38.0, r.metrics.hover_endurance_s / 60.0, hover_h_printed * 60.0);
  const double range_printed_km = 0.55 * 33.33 * 0.029 * 20.0 / 0.195 * 3.6;
  add("cruise range", "13.3", "km", 109.0, r.metrics.cruise_range_m / 1000.0, range_printed_km,
      "0.5316 kWh / 0.195 kW x 20 m/s = 2.73 h x 72 km/h = 196 km");
  add("thrust-to-weight", "13.3, eq. 82", "-", 1.8, r.metrics.thrust_to_weight,
      5 * 36.0 / (10.2 * g),
      "the seed gives no T_max; rotor.max_thrust_N = 36 N reproduces 1.8 at 10.2 kg");
  add("wing loading", "13.3, eq. 81", "N/m2", 125.0, r.metrics.wing_loading_N_m2, 10.2 * g / 0.8);
  return rows;
}

}  // namespace h2vtol
