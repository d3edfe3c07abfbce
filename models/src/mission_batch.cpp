#include "h2vtol/models/mission_batch.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "h2vtol/models/components.hpp"
#include "h2vtol/models/constants.hpp"
#include "h2vtol/models/fuel_cell.hpp"
#include "h2vtol/models/rotor.hpp"
#include "h2vtol/models/sizing.hpp"
#include "h2vtol/models/storage.hpp"
#include "h2vtol/models/wing.hpp"
#include "h2vtol/numerics/select.hpp"
#include "mission_batch_sample.hpp"

namespace h2vtol {

std::array<double, kMissionLaneCount> mission_lane_values(const AircraftParams& ac,
                                                          const MissionParams& m) {
  std::array<double, kMissionLaneCount> v{};
  auto set = [&v](MissionLane lane, double x) { v[static_cast<int>(lane)] = x; };
  set(MissionLane::airframe_kg, ac.mass.airframe_kg);
  set(MissionLane::payload_kg, ac.mass.payload_kg);
  set(MissionLane::avionics_kg, ac.mass.avionics_kg);
  set(MissionLane::avionics_W, ac.avionics_power_W);
  set(MissionLane::fuel_cell_efficiency, ac.fuel_cell.efficiency);
  set(MissionLane::gravimetric_density, ac.storage.gravimetric_density);
  set(MissionLane::figure_of_merit, ac.rotor.figure_of_merit);
  set(MissionLane::motor_efficiency, ac.rotor.motor_efficiency);
  set(MissionLane::propulsive_efficiency, ac.rotor.propulsive_efficiency);
  set(MissionLane::zero_lift_drag_coefficient, ac.wing.zero_lift_drag_coefficient);
  set(MissionLane::induced_drag_factor, induced_drag_factor(ac.wing));
  set(MissionLane::cruise_speed_m_s, m.cruise_speed_m_s);
  const bool per_leg = m.wind.mode == WindMode::per_leg;
  set(MissionLane::headwind_out_m_s, per_leg ? m.wind.headwind_out_m_s : m.wind.speed_m_s);
  set(MissionLane::headwind_return_m_s, per_leg ? m.wind.headwind_return_m_s : -m.wind.speed_m_s);
  return v;
}

const char* mission_batch_unsupported(const AircraftParams& ac, const MissionParams& m) {
  if (ac.fuel_cell.model != FuelCellModel::constant) {
    return "fuel_cell.model = \"polarization\" (solved per power)";
  }
  if (ac.wing.type == WingType::none) return "no wing (edgewise cruise)";
  if (m.loiter_mode != LoiterMode::hover) return "mission.loiter_mode = \"cruise_min_power\"";
  if (ac.rotor.hover_thrust_split != HoverThrustSplit::equal) {
    return "rotor.hover_thrust_split = \"trimmed\" (the shares follow each sample's layout)";
  }
  return nullptr;
}

MissionBatchDesign mission_batch_design(const AircraftParams& ac, const MissionParams& m,
                                        const Air& air, double hydrogen_loaded_kg,
                                        double tank_volume_L, double mass_offset_kg) {
  MissionBatchDesign d{};
  d.stack_kg = stack_mass_kg(ac.fuel_cell);
  d.battery_kg = ac.battery.mass_kg;
  d.components_kg = component_breakdown(ac).total_kg;
  d.mass_offset_kg = mass_offset_kg;
  d.hydrogen_loaded_kg = hydrogen_loaded_kg;
  d.gravimetric_tank = ac.storage.tank_model == TankModel::gravimetric;
  StorageParams s = ac.storage;
  if (s.tank_model == TankModel::per_litre && s.tank_volume_L == 0.0) s.tank_volume_L = tank_volume_L;
  d.tank_system_kg = size_tank(s, hydrogen_loaded_kg).system_kg;
  d.download_fraction = hover_download_fraction(ac);
  d.rotor_count = ac.rotor.count;
  d.two_rho_area = 2.0 * air.density_kg_m3 * disk_area_m2(ac.rotor.radius_m);
  // As vertical_flight_power: the coaxial factor, then the thrust split's (trimmed shares are
  // refused for coaxial layouts, so at most one of the two differs from 1 and the product is
  // exact).
  d.induced_factor = ac.rotor.layout == RotorLayout::coaxial ? ac.rotor.coaxial_interference : 1.0;
  if (ac.rotor.hover_split_power_factor != 1.0) d.induced_factor *= ac.rotor.hover_split_power_factor;
  d.climb_rate_m_s = m.climb_rate_m_s;
  d.transition_power_W = m.transition_power_W;
  d.half_rho = 0.5 * air.density_kg_m3;
  d.wing_area_m2 = ac.wing.area_m2;
  d.cruise_lift_coefficient = ac.wing.cruise_lift_coefficient;
  d.required_lift = ac.wing.lift_coefficient_mode == LiftCoefficientMode::required;
  d.takeoff_hover_s = m.takeoff_hover_s;
  d.climb_transition_s = m.climb_transition_s;
  d.cruise_out_m = m.cruise_out_m;
  d.loiter_s = m.loiter_s;
  d.cruise_return_m = m.cruise_return_m;
  d.transition_landing_s = m.transition_landing_s;
  d.net_rating_W = net_rated_power_W(ac.fuel_cell);
  d.one_minus_parasitic = 1.0 - ac.fuel_cell.parasitic_fraction;
  d.degradation = ac.fuel_cell.degradation_factor;
  d.heating_value_J_kg = heating_value_J_kg(ac.fuel_cell.basis);
  d.recharge_power_W = ac.battery.recharge_power_W;
  d.charge_efficiency = ac.battery.charge_efficiency;
  return d;
}

namespace {

template <bool kRecharge>
void fly(const MissionBatchDesign d, const std::array<const double*, kMissionLaneCount>& lanes,
         std::size_t n, const MissionBatchColumns& out) {
  auto lane = [&lanes](MissionLane l) { return lanes[static_cast<int>(l)]; };
  const double* __restrict airframe = lane(MissionLane::airframe_kg);
  const double* __restrict payload = lane(MissionLane::payload_kg);
  const double* __restrict avionics = lane(MissionLane::avionics_kg);
  const double* __restrict avionics_W = lane(MissionLane::avionics_W);
  const double* __restrict fc_eff = lane(MissionLane::fuel_cell_efficiency);
  const double* __restrict gd = lane(MissionLane::gravimetric_density);
  const double* __restrict fm = lane(MissionLane::figure_of_merit);
  const double* __restrict eta_m = lane(MissionLane::motor_efficiency);
  const double* __restrict eta_p = lane(MissionLane::propulsive_efficiency);
  const double* __restrict cd0 = lane(MissionLane::zero_lift_drag_coefficient);
  const double* __restrict k_ind = lane(MissionLane::induced_drag_factor);
  const double* __restrict speed = lane(MissionLane::cruise_speed_m_s);
  const double* __restrict head_out = lane(MissionLane::headwind_out_m_s);
  const double* __restrict head_ret = lane(MissionLane::headwind_return_m_s);
  double* __restrict o_mass = out.mass_kg;
  double* __restrict o_tank = out.tank_system_kg;
  double* __restrict o_flown = out.flown;
  double* __restrict o_h2 = out.hydrogen_kg;
  double* __restrict o_energy = out.energy_J;
  double* __restrict o_hover = out.hover_power_W;
  double* __restrict o_cruise = out.cruise_power_W;
  double* __restrict o_peak = out.peak_power_W;
  double* __restrict o_batt = out.battery_energy_J;
  double* __restrict o_time = out.duration_s;
  double* __restrict o_depl = out.max_battery_depletion_J;
  double* __restrict o_cl = out.cruise_lift_coefficient;
  double* __restrict o_cl_req = out.cruise_required_lift_coefficient;
  const double h = d.hydrogen_loaded_kg;
  constexpr double kInf = std::numeric_limits<double>::infinity();
  const double gs_out_floor = d.cruise_out_m > 0.0 ? 0.0 : -kInf;
  const double gs_ret_floor = d.cruise_return_m > 0.0 ? 0.0 : -kInf;
  // The columns never overlap (the caller's contract): no dependence between iterations.
#pragma GCC ivdep
  for (std::size_t j = 0; j < n; ++j) {
    // eq. (66), sizing.cpp fixed_mass_kg + sample.cpp flight_mass_kg, in their order.
    const double gd_j = gd[j];  // every lane is read unconditionally (the loop vectorises)
    const double tank = pick(d.gravimetric_tank, h / gd_j, d.tank_system_kg);  // eq. (59)
    const double mass =
        airframe[j] + d.stack_kg + d.battery_kg + avionics[j] + payload[j] + d.components_kg +
        tank + d.mass_offset_kg;
    o_mass[j] = mass;
    o_tank[j] = tank;
    const detail::MissionSample r = detail::fly_sample<kRecharge>(
        d, mass, d.two_rho_area, d.wing_area_m2,
        {avionics_W[j], fc_eff[j], fm[j], eta_m[j], eta_p[j], cd0[j], k_ind[j], speed[j],
         head_out[j], head_ret[j]},
        gs_out_floor, gs_ret_floor);
    const bool flown = r.flown;
    o_flown[j] = flown ? 1.0 : 0.0;
    o_h2[j] = flown ? r.hydrogen_kg : 0.0;
    o_energy[j] = flown ? r.energy_J : 0.0;
    o_hover[j] = flown ? r.hover_power_W : 0.0;
    o_cruise[j] = flown ? r.cruise_power_W : 0.0;
    o_peak[j] = flown ? r.peak_power_W : 0.0;
    o_batt[j] = flown ? r.battery_energy_J : 0.0;
    o_time[j] = flown ? r.duration_s : 0.0;
    o_depl[j] = flown ? r.max_battery_depletion_J : 0.0;
    o_cl[j] = flown ? r.cruise_lift_coefficient : 0.0;
    o_cl_req[j] = flown ? r.cruise_required_lift_coefficient : 0.0;
  }
}

}  // namespace

void fly_mission_batch(const MissionBatchDesign& design,
                       const std::array<const double*, kMissionLaneCount>& lanes, std::size_t n,
                       const MissionBatchColumns& out) {
  if (design.recharge_power_W > 0.0) {
    fly<true>(design, lanes, n, out);
  } else {
    fly<false>(design, lanes, n, out);
  }
}

}  // namespace h2vtol
