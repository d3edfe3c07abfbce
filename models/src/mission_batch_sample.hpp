#pragma once
// One sample of the batch mission (mission_batch.cpp, sizing_batch.cpp): fly_mission's
// operations for one column entry, in mission.cpp's order, written without branches so that the
// loops that inline it vectorise. Private to the models library.
#include <cmath>

#include "h2vtol/models/constants.hpp"
#include "h2vtol/models/mission_batch.hpp"
#include "h2vtol/numerics/select.hpp"

namespace h2vtol::detail {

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

// The values of one sample's mission lanes that the flight reads (not the masses).
struct MissionSampleLanes {
  double avionics_W, fuel_cell_efficiency, figure_of_merit, motor_efficiency,
      propulsive_efficiency, zero_lift_drag_coefficient, induced_drag_factor, cruise_speed_m_s,
      headwind_out_m_s, headwind_return_m_s;
};

// What fly_mission gives for one sample (before the zeroing of a mission not flown).
struct MissionSample {
  bool flown;
  double hydrogen_kg, energy_J, hover_power_W, cruise_power_W, peak_power_W, battery_energy_J,
      duration_s, max_battery_depletion_J, cruise_lift_coefficient,
      cruise_required_lift_coefficient;
};

// The mission of `d` flown at takeoff mass `mass` with the sample's lanes `l`, rotors of
// 2 rho A = `two_rho_area` and a wing of `wing_area_m2`. gs_*_floor: 0 for a leg of non-zero
// length (its ground speed must be positive), -inf for a leg of zero length.
template <bool kRecharge>
[[gnu::always_inline]] inline MissionSample fly_sample(const MissionBatchDesign& d, double mass,
                                                       double two_rho_area, double wing_area_m2,
                                                       const MissionSampleLanes& l,
                                                       double gs_out_floor, double gs_ret_floor) {
  // Ground speeds (mission_powers): a leg of non-zero length needs a positive one.
  const double v = l.cruise_speed_m_s;
  const double gs_out = v - l.headwind_out_m_s;
  const double gs_ret = v - l.headwind_return_m_s;
  // (A leg of zero length has the floor -inf: any finite ground speed flies it.)
  const bool flown = gs_out > gs_out_floor && gs_ret > gs_ret_floor;
  // Hover, eq. (35) with the download and (38), (10), (11) (rotor.cpp vertical_flight_power).
  const double weight = mass * kGravity_m_s2;
  // weight / (1 - 0) is the weight itself: no download needs no branch.
  const double thrust = weight / (1.0 - d.download_fraction);
  const double per_rotor = thrust / d.rotor_count;
  const double v_ind = std::sqrt(per_rotor / two_rho_area);  // eq. (8)
  const double ideal = d.rotor_count * per_rotor * v_ind * d.induced_factor;
  const double fm = l.figure_of_merit, eta_m = l.motor_efficiency, avionics_W = l.avionics_W;
  const double hover_W = (ideal + thrust * 0.0) / fm / eta_m + avionics_W;
  const double climb_W = (ideal + thrust * d.climb_rate_m_s) / fm / eta_m + avionics_W;
  // A climb rate of 0 gives climb_W = hover_W exactly (thrust x 0 adds +0).
  const double transition_W = pick(d.transition_power_W > 0.0, d.transition_power_W, climb_W);
  // Cruise on the wing, eq. (40)-(43) (wing.cpp wing_level_flight).
  const double q_s = d.half_rho * v * v * wing_area_m2;
  const double cl_req = weight / q_s;
  const double cl = pick(d.required_lift, cl_req, d.cruise_lift_coefficient);
  const double cd = l.zero_lift_drag_coefficient + l.induced_drag_factor * cl * cl;
  const double cruise_W = q_s * cd * v / l.propulsive_efficiency + avionics_W;
  // The stack's hydrogen flow at a power: its share up to the net rating, at the gross power
  // (fuel_cell.cpp supply_operating_point), eq. (53), (55).
  const double efficiency = l.fuel_cell_efficiency * d.degradation;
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
  return {flown,    s.hydrogen, s.energy,          hover_W, cruise_W, s.peak, s.battery,
          s.duration, s.max_depletion, cl,        cl_req};
}

}  // namespace h2vtol::detail
