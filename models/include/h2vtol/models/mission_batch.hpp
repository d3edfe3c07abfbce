#pragma once
// The mission of seed section 9 (eq. 38, 40-43, 53, 55-60, 66) flown by one built aircraft for a
// block of samples at once, in columns (structure of arrays): for every sample what fly_mission
// (mission.cpp) and the mass of eq. (66) give, from the values that vary from sample to sample.
// The scalar functions stay the reference: the same operations in the same order, so each column
// entry is bit-identical to the scalar result (tests/engine/test_reliability_batch.cpp holds it),
// written as one loop over the samples without branches that the compiler vectorises.
//
// Covered: the fuel cell of constant efficiency (eq. 53), a wing (eq. 40-43), a hover loiter,
// either wind mode, a battery with or without recharging, any rotor layout, a gravimetric or
// per-litre tank. `mission_batch_unsupported` names what is not (a polarization curve, which is
// solved by Newton per power; a loiter on the wing; no wing): those samples take the scalar path.
#include <array>
#include <cstddef>

#include "h2vtol/models/aircraft.hpp"
#include "h2vtol/models/atmosphere.hpp"
#include "h2vtol/models/mission.hpp"

namespace h2vtol {

// The per-sample values (one column of n doubles each).
enum class MissionLane : int {
  airframe_kg,
  payload_kg,
  avionics_kg,
  avionics_W,
  fuel_cell_efficiency,
  gravimetric_density,
  figure_of_merit,
  motor_efficiency,
  propulsive_efficiency,
  zero_lift_drag_coefficient,
  induced_drag_factor,  // K of eq. (17): the given one, or the Oswald form's value
  cruise_speed_m_s,
  headwind_out_m_s,     // head_out_tail_back: wind.speed_m_s
  headwind_return_m_s,  // head_out_tail_back: -wind.speed_m_s
};
inline constexpr int kMissionLaneCount = 14;

// The lanes' values of an aircraft and mission (what a column holds when the value is fixed).
std::array<double, kMissionLaneCount> mission_lane_values(const AircraftParams& aircraft,
                                                          const MissionParams& mission);

// Null when the batch form covers `aircraft` flying `mission`, else the reason it does not.
const char* mission_batch_unsupported(const AircraftParams& aircraft, const MissionParams& mission);

// Everything that is the same for every sample: the aircraft as built (its sized components
// applied) and the mission, less the lanes.
struct MissionBatchDesign {
  // eq. (66): ((((airframe + stack) + battery) + avionics) + payload) + components, + tank
  // system, + the weighed offset, in this order (sizing.cpp fixed_mass_kg, sample.cpp).
  double stack_kg, battery_kg, components_kg, mass_offset_kg;
  double hydrogen_loaded_kg;
  bool gravimetric_tank;   // tank system = hydrogen / GD (eq. 59), else fixed
  double tank_system_kg;   // per litre: the vessel plus the hydrogen
  // Hover (eq. 35, 38): thrust = weight / (1 - download), power of the rotors.
  double download_fraction;
  double rotor_count, two_rho_area, induced_factor;  // n, 2 rho A, coaxial interference or 1
  double climb_rate_m_s, transition_power_W;
  // Cruise on the wing (eq. 40-43).
  double half_rho, wing_area_m2, cruise_lift_coefficient;
  bool required_lift;
  // Segments (seed 9.1).
  double takeoff_hover_s, climb_transition_s, cruise_out_m, loiter_s, cruise_return_m,
      transition_landing_s;
  // Fuel cell (eq. 53, 55) and battery.
  double net_rating_W, one_minus_parasitic, degradation, heating_value_J_kg;
  double recharge_power_W, charge_efficiency;
};

// The design of `aircraft` (as built, sized components applied) carrying `hydrogen_loaded_kg`
// in a tank of `tank_volume_L` (per litre: the nominal vessel's) plus `mass_offset_kg`.
MissionBatchDesign mission_batch_design(const AircraftParams& aircraft, const MissionParams& mission,
                                        const Air& air, double hydrogen_loaded_kg,
                                        double tank_volume_L, double mass_offset_kg);

// Per sample results, columns of n doubles. A mission not flown (a leg's ground speed not
// positive) has flown = 0 and every mission column 0, as fly_mission's infeasible result.
struct MissionBatchColumns {
  double* mass_kg;          // eq. (66)
  double* tank_system_kg;   // eq. (59)
  double* flown;            // 1 or 0
  double* hydrogen_kg;      // eq. (56), no reserve
  double* energy_J;         // eq. (60)
  double* hover_power_W;
  double* cruise_power_W;
  double* peak_power_W;
  double* battery_energy_J;
  double* duration_s;
  double* max_battery_depletion_J;
  double* cruise_lift_coefficient;           // flown
  double* cruise_required_lift_coefficient;  // to carry the weight
};

// lanes[k]: the column of MissionLane k.
void fly_mission_batch(const MissionBatchDesign& design,
                       const std::array<const double*, kMissionLaneCount>& lanes, std::size_t n,
                       const MissionBatchColumns& out);

}  // namespace h2vtol
