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
  d.induced_factor = ac.rotor.layout == RotorLayout::coaxial ? ac.rotor.coaxial_interference : 1.0;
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

// One segment's share of mission.cpp's account_mission (fill_power and the battery loop).
struct SegmentSums {
  double energy = 0.0, hydrogen = 0.0, battery = 0.0, duration = 0.0, peak = 0.0,
         depletion = 0.0, max_depletion = 0.0;
};

// Segment of `duration` at electrical `power` with the stack's hydrogen flow `flow` (its share at
// the gross power, eq. 55). `recharge`: a cruise or loiter segment, where the stack may put
// battery.recharge_power_W back (mission.cpp); `flow_at` gives the flow at another power.
template <bool kRecharge, class FlowAt>
inline void segment(const MissionBatchDesign& d, double duration, double power, double flow,
                    bool recharge, const FlowAt& flow_at, SegmentSums& s) {
  const double energy = power * duration;  // a term of eq. (60)
  const double fc = min_of(power, d.net_rating_W);
  const double battery = power - fc;
  double hydrogen = flow * duration;  // eq. (55)-(56)
  s.depletion += battery * duration;
  if constexpr (kRecharge) {
    if (recharge) {
      const double charge_W = min_of(d.recharge_power_W, d.net_rating_W - power);
      const bool on = d.recharge_power_W > 0.0 && s.depletion > 0.0 && duration > 0.0 && charge_W > 0.0;
      const double stored_W = d.charge_efficiency * charge_W;
      const double t = min_of(duration, s.depletion / stored_W);
      const double charged = (duration - t) * flow + t * flow_at(power + charge_W);
      const double left = t < duration ? 0.0 : max_of(0.0, s.depletion - stored_W * t);
      hydrogen = pick(on, charged, hydrogen);
      s.depletion = pick(on, left, s.depletion);
    }
  }
  s.max_depletion = max_of(s.max_depletion, s.depletion);
  s.energy += energy;
  s.hydrogen += hydrogen;
  s.battery += battery * duration;
  s.duration += duration;
  s.peak = pick(duration > 0.0, max_of(s.peak, power), s.peak);
}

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
    // Ground speeds (mission_powers): a leg of non-zero length needs a positive one.
    const double v = speed[j];
    const double gs_out = v - head_out[j];
    const double gs_ret = v - head_ret[j];
    // (A leg of zero length has the floor -inf: any finite ground speed flies it.)
    const bool flown = gs_out > gs_out_floor && gs_ret > gs_ret_floor;
    // Hover, eq. (35) with the download and (38), (10), (11) (rotor.cpp vertical_flight_power).
    const double weight = mass * kGravity_m_s2;
    // weight / (1 - 0) is the weight itself: no download needs no branch.
    const double thrust = weight / (1.0 - d.download_fraction);
    const double per_rotor = thrust / d.rotor_count;
    const double v_ind = std::sqrt(per_rotor / d.two_rho_area);  // eq. (8)
    const double ideal = d.rotor_count * per_rotor * v_ind * d.induced_factor;
    const double hover_W = (ideal + thrust * 0.0) / fm[j] / eta_m[j] + avionics_W[j];
    const double climb_W = (ideal + thrust * d.climb_rate_m_s) / fm[j] / eta_m[j] + avionics_W[j];
    // A climb rate of 0 gives climb_W = hover_W exactly (thrust x 0 adds +0).
    const double transition_W = pick(d.transition_power_W > 0.0, d.transition_power_W, climb_W);
    // Cruise on the wing, eq. (40)-(43) (wing.cpp wing_level_flight).
    const double q_s = d.half_rho * v * v * d.wing_area_m2;
    const double cl_req = weight / q_s;
    const double cl = pick(d.required_lift, cl_req, d.cruise_lift_coefficient);
    const double cd = cd0[j] + k_ind[j] * cl * cl;
    const double cruise_W = q_s * cd * v / eta_p[j] + avionics_W[j];
    // The stack's hydrogen flow at a power: its share up to the net rating, at the gross power
    // (fuel_cell.cpp supply_operating_point), eq. (53), (55).
    const double efficiency = fc_eff[j] * d.degradation;
    auto flow_at = [&](double power_W) {
      return min_of(power_W, d.net_rating_W) / d.one_minus_parasitic /
             (efficiency * d.heating_value_J_kg);
    };
    const double t_out = pick(d.cruise_out_m > 0.0, d.cruise_out_m / gs_out, 0.0);
    const double t_ret = pick(d.cruise_return_m > 0.0, d.cruise_return_m / gs_ret, 0.0);
    const double hover_flow = flow_at(hover_W);
    const double cruise_flow = flow_at(cruise_W);
    SegmentSums s;
    segment<kRecharge>(d, d.takeoff_hover_s, hover_W, hover_flow, false, flow_at, s);
    segment<kRecharge>(d, d.climb_transition_s, transition_W, flow_at(transition_W), false, flow_at, s);
    segment<kRecharge>(d, t_out, cruise_W, cruise_flow, true, flow_at, s);
    segment<kRecharge>(d, d.loiter_s, hover_W, hover_flow, true, flow_at, s);
    segment<kRecharge>(d, t_ret, cruise_W, cruise_flow, true, flow_at, s);
    segment<kRecharge>(d, d.transition_landing_s, hover_W, hover_flow, false, flow_at, s);
    o_flown[j] = flown ? 1.0 : 0.0;
    o_h2[j] = flown ? s.hydrogen : 0.0;
    o_energy[j] = flown ? s.energy : 0.0;
    o_hover[j] = flown ? hover_W : 0.0;
    o_cruise[j] = flown ? cruise_W : 0.0;
    o_peak[j] = flown ? s.peak : 0.0;
    o_batt[j] = flown ? s.battery : 0.0;
    o_time[j] = flown ? s.duration : 0.0;
    o_depl[j] = flown ? s.max_depletion : 0.0;
    o_cl[j] = flown ? cl : 0.0;
    o_cl_req[j] = flown ? cl_req : 0.0;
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
