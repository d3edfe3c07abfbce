#pragma once
// Performance metrics, seed sections 9.3 (eq. 61-63), 12 (eq. 79-83) and 13.3.
#include "h2vtol/models/aircraft.hpp"
#include "h2vtol/models/atmosphere.hpp"

namespace h2vtol {

struct MissionResult;

struct Metrics {
  double disk_loading_N_m2;        // eq. (79), hover thrust per rotor over its disk area
  double power_loading_N_W;        // eq. (80), m g / P_hover
  double power_loading_g_W;        // the same in g/W
  double wing_loading_N_m2;        // eq. (81)
  double thrust_to_weight;         // eq. (82), sum T_i,max / (m g)
  double energy_density_Wh_kg;     // eq. (83), on the hydrogen loaded
  double max_lift_to_drag;         // eq. (61)
  double max_range_m;              // eq. (62), burning the usable hydrogen at (L/D)max
  double min_power_speed_m_s;      // V_Pmin, C_L = sqrt(3 C_D0 / K) (see wing.hpp)
  double min_drag_speed_m_s;       // (L/D)max speed, C_L = sqrt(C_D0 / K)
  double seed_eq44_speed_m_s;      // eq. (44) as printed (C_L = C_D0 / K)
  double min_power_W;              // D V at V_Pmin (aerodynamic power)
  double max_endurance_s;          // eq. (63)
  double stall_speed_m_s;          // sqrt(2 m g / (rho S C_L,max))
  double hover_endurance_s;        // section 13.3: eta_FC LHV m_H2 / P_hover
  double cruise_range_m;           // section 13.3: eta_FC LHV m_H2 V / P_cruise
};

// Metrics of a design of takeoff mass `mass_kg` carrying `hydrogen_kg` loaded, whose mission
// gave `mission` (hover and cruise power, fuel cell efficiency of those segments).
Metrics compute_metrics(const AircraftParams& aircraft, double mass_kg, double hydrogen_kg,
                        const MissionResult& mission, const Air& air);

}  // namespace h2vtol
