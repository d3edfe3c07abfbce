#include "h2vtol/models/mission.hpp"

#include <algorithm>
#include <cmath>

#include "check.hpp"
#include "h2vtol/models/constants.hpp"
#include "h2vtol/models/rotor.hpp"

namespace h2vtol {

void validate(const MissionParams& m) {
  detail::require_range("mission.takeoff_hover_s", m.takeoff_hover_s, kSegmentTimeRange_s);
  detail::require_range("mission.climb_transition_s", m.climb_transition_s, kSegmentTimeRange_s);
  detail::require_range("mission.climb_rate_m_s", m.climb_rate_m_s, kClimbRateRange_m_s);
  // Set by the engine from a simulated transition (no study field): any power >= 0.
  detail::require_non_negative("mission.transition_power_W", m.transition_power_W);
  detail::require_range("mission.cruise_out_m", m.cruise_out_m, kCruiseDistanceRange_m);
  detail::require_range("mission.cruise_speed_m_s", m.cruise_speed_m_s, kCruiseSpeedRange_m_s);
  detail::require_range("mission.loiter_s", m.loiter_s, kSegmentTimeRange_s);
  detail::require_range("mission.cruise_return_m", m.cruise_return_m, kCruiseDistanceRange_m);
  detail::require_range("mission.transition_landing_s", m.transition_landing_s,
                        kSegmentTimeRange_s);
  detail::require_range("mission.reserve_fraction", m.reserve_fraction, kReserveFractionRange);
  if (!std::isfinite(m.wind.speed_m_s) || !std::isfinite(m.wind.headwind_out_m_s) ||
      !std::isfinite(m.wind.headwind_return_m_s)) {
    throw InputError("wind: speeds must be finite");
  }
  detail::require_range("wind.speed_m_s", m.wind.speed_m_s, kWindSpeedRange_m_s);
  detail::require_range("wind.headwind_out_m_s", m.wind.headwind_out_m_s, kHeadwindRange_m_s);
  detail::require_range("wind.headwind_return_m_s", m.wind.headwind_return_m_s,
                        kHeadwindRange_m_s);
}

std::string_view segment_name(Segment s) {
  switch (s) {
    case Segment::takeoff_hover: return "takeoff_hover";
    case Segment::climb_transition: return "climb_transition";
    case Segment::cruise_out: return "cruise_out";
    case Segment::loiter: return "loiter";
    case Segment::cruise_return: return "cruise_return";
    case Segment::transition_landing: return "transition_landing";
  }
  return "unknown";
}

std::string_view infeasibility_name(MissionInfeasibility r) {
  switch (r) {
    case MissionInfeasibility::none: return "none";
    case MissionInfeasibility::headwind_out_at_or_above_airspeed:
      return "headwind_out_at_or_above_airspeed";
    case MissionInfeasibility::headwind_return_at_or_above_airspeed:
      return "headwind_return_at_or_above_airspeed";
  }
  return "unknown";
}

namespace {

// Splits a segment's electrical power between fuel cell (up to its rating) and battery, and
// integrates eq. (55) over the segment.
// `op` is the fuel cell's operating point at min(power_W, rating).
void fill_power(SegmentResult& seg, double power_W, const FuelCellParams& fc,
                const FuelCellOperatingPoint& op) {
  seg.power_W = power_W;
  seg.energy_J = power_W * seg.duration_s;  // a term of eq. (60)
  seg.fuel_cell_power_W = std::min(power_W, fc.rated_power_W);
  seg.battery_power_W = power_W - seg.fuel_cell_power_W;
  seg.fuel_cell_efficiency = op.efficiency;
  seg.within_fuel_cell_curve = op.within_curve;
  seg.hydrogen_kg = op.hydrogen_flow_kg_s * seg.duration_s;  // eq. (55)-(56)
}

}  // namespace

MissionResult fly_mission(const AircraftParams& ac, const MissionParams& m, double mass_kg,
                          const Air& air) {
  MissionResult r{};
  r.status = MissionStatus::ok;
  r.reason = MissionInfeasibility::none;

  double head_out = m.wind.speed_m_s;
  double head_ret = -m.wind.speed_m_s;
  if (m.wind.mode == WindMode::per_leg) {
    head_out = m.wind.headwind_out_m_s;
    head_ret = m.wind.headwind_return_m_s;
  }
  const double v = m.cruise_speed_m_s;
  const double ground_out = v - head_out;
  const double ground_ret = v - head_ret;
  // A leg of zero length needs no ground speed; any other needs a positive one.
  if (m.cruise_out_m > 0.0 && !(ground_out > 0.0)) {
    r.status = MissionStatus::infeasible;
    r.reason = MissionInfeasibility::headwind_out_at_or_above_airspeed;
    return r;
  }
  if (m.cruise_return_m > 0.0 && !(ground_ret > 0.0)) {
    r.status = MissionStatus::infeasible;
    r.reason = MissionInfeasibility::headwind_return_at_or_above_airspeed;
    return r;
  }

  const double weight_N = mass_kg * kGravity_m_s2;
  const FuelCellParams& fc = ac.fuel_cell;
  const MaxPowerPoint top = fc.model == FuelCellModel::polarization
                                ? polarization_max_power(fc)
                                : MaxPowerPoint{0.0, fc.rated_power_W};

  // Hover: eq. (38) with thrust = weight (eq. 35) shared equally.
  const VerticalFlightPower hover = vertical_flight_power(ac.rotor, weight_N, 0.0, air);
  r.hover_power_W = hover.electrical_W + ac.avionics_power_W;
  r.transition_power_W =
      m.transition_power_W > 0.0 ? m.transition_power_W
      : m.climb_rate_m_s == 0.0
          ? r.hover_power_W
          : vertical_flight_power(ac.rotor, weight_N, m.climb_rate_m_s, air).electrical_W +
                ac.avionics_power_W;

  // Cruise: eq. (40)-(43).
  r.cruise_wing = wing_level_flight(ac.wing, mass_kg, v, air);
  r.cruise_power_W =
      r.cruise_wing.drag_N * v / ac.rotor.propulsive_efficiency + ac.avionics_power_W;

  if (m.loiter_mode == LoiterMode::hover) {
    r.loiter_power_W = r.hover_power_W;
    r.loiter_speed_m_s = 0.0;
  } else {
    const double k = induced_drag_factor(ac.wing);
    r.loiter_speed_m_s = min_power_speed_m_s(mass_kg, air.density_kg_m3, ac.wing.area_m2,
                                             ac.wing.zero_lift_drag_coefficient, k);
    r.loiter_wing = wing_level_flight(ac.wing, mass_kg, r.loiter_speed_m_s, air, true);
    r.loiter_power_W = r.loiter_wing.drag_N * r.loiter_speed_m_s / ac.rotor.propulsive_efficiency +
                       ac.avionics_power_W;
  }

  // The fuel cell's operating point for each distinct power (the polarization model solves
  // eq. 52 once per power).
  auto operating_point = [&](double power_W) {
    return fuel_cell_operating_point(fc, std::min(power_W, fc.rated_power_W), top);
  };
  const FuelCellOperatingPoint hover_op = operating_point(r.hover_power_W);
  const FuelCellOperatingPoint transition_op = r.transition_power_W == r.hover_power_W
                                                   ? hover_op
                                                   : operating_point(r.transition_power_W);
  const FuelCellOperatingPoint cruise_op = operating_point(r.cruise_power_W);
  const FuelCellOperatingPoint loiter_op =
      m.loiter_mode == LoiterMode::hover ? hover_op : operating_point(r.loiter_power_W);

  auto& seg = r.segments;
  auto at = [&seg](Segment s) -> SegmentResult& { return seg[static_cast<int>(s)]; };

  at(Segment::takeoff_hover).duration_s = m.takeoff_hover_s;
  fill_power(at(Segment::takeoff_hover), r.hover_power_W, fc, hover_op);

  at(Segment::climb_transition).duration_s = m.climb_transition_s;
  fill_power(at(Segment::climb_transition), r.transition_power_W, fc, transition_op);

  SegmentResult& out = at(Segment::cruise_out);
  out.airspeed_m_s = v;
  out.ground_speed_m_s = ground_out;
  out.distance_m = m.cruise_out_m;
  out.duration_s = m.cruise_out_m > 0.0 ? m.cruise_out_m / ground_out : 0.0;
  fill_power(out, r.cruise_power_W, fc, cruise_op);

  SegmentResult& loiter = at(Segment::loiter);
  loiter.duration_s = m.loiter_s;
  loiter.airspeed_m_s = r.loiter_speed_m_s;
  fill_power(loiter, r.loiter_power_W, fc, loiter_op);

  SegmentResult& ret = at(Segment::cruise_return);
  ret.airspeed_m_s = v;
  ret.ground_speed_m_s = ground_ret;
  ret.distance_m = m.cruise_return_m;
  ret.duration_s = m.cruise_return_m > 0.0 ? m.cruise_return_m / ground_ret : 0.0;
  fill_power(ret, r.cruise_power_W, fc, cruise_op);

  // Segment 6: P_trans t_3 (eq. 60); the descent is flown at hover power (no climb credit).
  at(Segment::transition_landing).duration_s = m.transition_landing_s;
  fill_power(at(Segment::transition_landing), r.hover_power_W, fc, hover_op);

  r.fuel_cell_curve_sufficient = true;
  for (const SegmentResult& s : seg) {
    r.energy_J += s.energy_J;        // eq. (60)
    r.hydrogen_kg += s.hydrogen_kg;  // eq. (56)
    r.battery_energy_J += s.battery_power_W * s.duration_s;
    r.duration_s += s.duration_s;
    r.fuel_cell_curve_sufficient = r.fuel_cell_curve_sufficient && s.within_fuel_cell_curve;
    if (s.duration_s > 0.0) r.peak_power_W = std::max(r.peak_power_W, s.power_W);
  }
  r.power_sufficient = r.peak_power_W <= fc.rated_power_W + ac.battery.max_power_W;
  r.hydrogen_with_reserve_kg = (1.0 + m.reserve_fraction) * r.hydrogen_kg;  // eq. (58)
  r.battery_capacity_J = ac.battery.mass_kg * ac.battery.specific_energy_Wh_kg * kJoulePerWh;
  r.battery_sufficient = r.battery_energy_J <= r.battery_capacity_J;
  return r;
}

}  // namespace h2vtol
