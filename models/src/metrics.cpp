#include "h2vtol/models/metrics.hpp"

#include <cmath>

#include "h2vtol/models/constants.hpp"
#include "h2vtol/models/mission.hpp"
#include "h2vtol/models/rotor.hpp"
#include "h2vtol/models/wing.hpp"

namespace h2vtol {

Metrics compute_metrics(const AircraftParams& ac, double mass_kg, double hydrogen_kg,
                        const MissionResult& mission, const Air& air) {
  Metrics out{};
  const double weight = mass_kg * kGravity_m_s2;
  const double hv = heating_value_J_kg(ac.fuel_cell.basis);
  const double usable_h2 = hydrogen_kg * ac.storage.usable_fraction;
  const auto& seg = mission.segments;
  const double eta_hover = seg[static_cast<int>(Segment::takeoff_hover)].fuel_cell_efficiency;
  const double eta_cruise = seg[static_cast<int>(Segment::cruise_out)].fuel_cell_efficiency;

  out.disk_loading_N_m2 = disk_loading_N_m2(weight / ac.rotor.count, ac.rotor.radius_m);  // (79)
  out.power_loading_N_W = mission.hover_power_W > 0.0 ? weight / mission.hover_power_W : 0.0;
  out.power_loading_g_W = out.power_loading_N_W / kGravity_m_s2 * 1000.0;            // eq. (80)
  out.wing_loading_N_m2 = weight / ac.wing.area_m2;                                    // eq. (81)
  out.thrust_to_weight = ac.rotor.count * ac.rotor.max_thrust_N / weight;              // eq. (82)
  out.energy_density_Wh_kg = eta_cruise * hv * hydrogen_kg / kJoulePerWh / mass_kg;    // eq. (83)

  const double k = induced_drag_factor(ac.wing);
  const double cd0 = ac.wing.zero_lift_drag_coefficient;
  out.max_lift_to_drag = max_lift_to_drag(cd0, k);  // eq. (61)
  const double m_final = mass_kg - usable_h2;
  // eq. (62): R = eta_prop eta_FC LHV / g (L/D)max ln(m_i / m_f)
  out.max_range_m = ac.rotor.propulsive_efficiency * eta_cruise * hv / kGravity_m_s2 *
                    out.max_lift_to_drag * std::log(mass_kg / m_final);
  out.min_drag_speed_m_s = min_drag_speed_m_s(mass_kg, air.density_kg_m3, ac.wing.area_m2, cd0, k);
  out.seed_eq44_speed_m_s =
      seed_eq44_speed_m_s(mass_kg, air.density_kg_m3, ac.wing.area_m2, cd0, k);
  out.min_power_speed_m_s =
      min_power_speed_m_s(mass_kg, air.density_kg_m3, ac.wing.area_m2, cd0, k);
  const WingFlight at_min_power =
      wing_level_flight(ac.wing, mass_kg, out.min_power_speed_m_s, air, true);
  out.min_power_W = at_min_power.drag_N * out.min_power_speed_m_s;
  // eq. (63): t = eta_prop eta_FC LHV m_H2 / P_min (P_min the aerodynamic power D V).
  out.max_endurance_s =
      ac.rotor.propulsive_efficiency * eta_cruise * hv * usable_h2 / out.min_power_W;
  out.stall_speed_m_s =
      stall_speed_m_s(mass_kg, air.density_kg_m3, ac.wing.area_m2, ac.wing.max_lift_coefficient);
  // Section 13.3: hover time = eta_FC LHV m_H2 / P_hover, cruise range = eta_FC LHV m_H2 V / P.
  out.hover_endurance_s =
      mission.hover_power_W > 0.0 ? eta_hover * hv * usable_h2 / mission.hover_power_W : 0.0;
  const double v = seg[static_cast<int>(Segment::cruise_out)].airspeed_m_s;
  out.cruise_range_m =
      mission.cruise_power_W > 0.0 ? eta_cruise * hv * usable_h2 * v / mission.cruise_power_W : 0.0;
  return out;
}

}  // namespace h2vtol
