#include "h2vtol/engine/evaluation/criteria.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

#include "h2vtol/models/components.hpp"
#include "h2vtol/models/constants.hpp"

namespace h2vtol {

std::string_view criterion_name(int c) {
  static constexpr std::string_view kNames[kCriterionCount] = {
      "hydrogen",     "power",        "battery_energy", "thrust_to_weight",
      "cruise_stall", "loiter_stall", "ground_speed",   "fuel_cell_curve",
      "tank_volume",  "rotor_clearance"};
  return kNames[c];
}

uint32_t criterion_failure_bit(Criterion c) {
  switch (c) {
    case Criterion::hydrogen: return kFailHydrogen;
    case Criterion::power: return kFailPower;
    case Criterion::battery_energy: return kFailBatteryEnergy;
    case Criterion::thrust_to_weight: return kFailThrustToWeight;
    case Criterion::cruise_stall:
    case Criterion::loiter_stall: return kFailStall;
    case Criterion::ground_speed: return kFailWind;
    case Criterion::fuel_cell_curve: return kFailFuelCellCurve;
    case Criterion::tank_volume: return kFailTankVolume;
    case Criterion::rotor_clearance: return kFailRotorClearance;
  }
  return 0;
}

double CriteriaResult::limit_state() const {
  double g = std::numeric_limits<double>::infinity();
  for (double m : margin) {
    if (std::isnan(m)) return -1.0;
    g = std::min(g, m);
  }
  // +inf: no criterion applies; -inf: one fails beyond any scale.
  return std::isfinite(g) ? g : (g > 0.0 ? 1.0 : -1.0);
}

CriteriaResult evaluate_criteria(const ModelParams& p, const AircraftParams& ac,
                                 double hydrogen_loaded_kg, double tank_volume_L,
                                 double thrust_to_weight, const MissionResult& mission) {
  constexpr double kNone = std::numeric_limits<double>::infinity();
  CriteriaResult c;
  c.margin.fill(kNone);
  auto set = [&c](Criterion k, double m) { c.margin[static_cast<int>(k)] = m; };

  // Ground speed on each leg flown (mission.cpp): (V - headwind) / V; a leg needs V > headwind.
  const double v = p.mission.cruise_speed_m_s;
  double head_out = p.mission.wind.speed_m_s;
  double head_ret = -p.mission.wind.speed_m_s;
  if (p.mission.wind.mode == WindMode::per_leg) {
    head_out = p.mission.wind.headwind_out_m_s;
    head_ret = p.mission.wind.headwind_return_m_s;
  }
  double ground = kNone;
  if (p.mission.cruise_out_m > 0.0) ground = std::min(ground, (v - head_out) / v);
  if (p.mission.cruise_return_m > 0.0) ground = std::min(ground, (v - head_ret) / v);
  if (ground == 0.0) ground = -kMarginlessFailure;
  set(Criterion::ground_speed, ground);

  // Thrust-to-weight (eq. 82).
  const double tw_min = p.requirements.min_thrust_to_weight;
  if (tw_min > 0.0) set(Criterion::thrust_to_weight, (thrust_to_weight - tw_min) / tw_min);

  // Rotor disks must not overlap in the layout (components.hpp).
  const FlightStudyParams& f = p.flight;
  const double spacing = min_hub_spacing_m(ac.rotor.layout, ac.rotor.count, f.front_rotor_x_m,
                                           f.rear_rotor_x_m, f.wing_rotor_y_m, f.arm_length_m);
  if (std::isfinite(spacing)) {
    const double diameter = 2.0 * ac.rotor.radius_m;
    set(Criterion::rotor_clearance, (spacing - diameter) / diameter);
  }
  // The tank must fit the airframe.
  const double v_max = ac.storage.max_volume_L;
  if (v_max > 0.0) set(Criterion::tank_volume, (v_max - tank_volume_L) / v_max);

  c.mission_flown = mission.status == MissionStatus::ok;
  if (c.mission_flown) {
    // Hydrogen: the margin as a share of the usable hydrogen.
    const double usable = hydrogen_loaded_kg * ac.storage.usable_fraction;
    const double margin_kg =
        usable - mission.hydrogen_kg * (1.0 + p.requirements.landing_reserve_fraction);
    set(Criterion::hydrogen, usable > 0.0 ? margin_kg / usable : (margin_kg < 0.0 ? -1.0 : 0.0));
    // Peak power against the fuel cell's net rating + the battery's most.
    const double available = net_rated_power_W(ac.fuel_cell) + battery_max_power_W(ac.battery);
    set(Criterion::power, (available - mission.peak_power_W) / available);
    // The battery's deepest depletion against the charge it may give (state of charge down to
    // 1 - depth of discharge).
    const BatteryParams& b = ac.battery;
    const double capacity_Wh = battery_capacity_Wh(b);
    const double usable_Wh = capacity_Wh * (b.initial_state_of_charge - (1.0 - b.depth_of_discharge));
    const double used_Wh = mission.max_battery_depletion_J / kJoulePerWh;
    if (usable_Wh > 0.0) {
      set(Criterion::battery_energy, (usable_Wh - used_Wh) / usable_Wh);
    } else if (used_Wh > 0.0) {
      set(Criterion::battery_energy, -1.0);
    }
    // Stall: the C_L flown and the C_L required against C_L,max at cruise, and at the loiter
    // speed when the loiter is flown on the wing.
    if (ac.wing.type != WingType::none) {
      const double cl_max = ac.wing.max_lift_coefficient;
      const WingFlight& cruise = mission.cruise_wing;
      set(Criterion::cruise_stall,
          (cl_max - std::max(cruise.lift_coefficient, cruise.required_lift_coefficient)) / cl_max);
      if (p.mission.loiter_mode == LoiterMode::cruise_min_power && p.mission.loiter_s > 0.0) {
        set(Criterion::loiter_stall,
            (cl_max - mission.loiter_wing.required_lift_coefficient) / cl_max);
      }
    }
    if (!mission.fuel_cell_curve_sufficient) set(Criterion::fuel_cell_curve, -kMarginlessFailure);
  }
  for (int k = 0; k < kCriterionCount; ++k) {
    if (!c.ok(static_cast<Criterion>(k))) c.failures |= criterion_failure_bit(static_cast<Criterion>(k));
  }
  return c;
}

DesignChecks check_design(const Study& study, const SizingResult& r) {
  DesignChecks d{};
  d.criteria = evaluate_criteria(study, r.aircraft, r.masses.hydrogen_kg, r.masses.tank_volume_L,
                                 r.metrics.thrust_to_weight, r.mission);
  const CriteriaResult& c = d.criteria;
  d.thrust_to_weight_ok = c.ok(Criterion::thrust_to_weight);
  d.cruise_stall_ok = c.ok(Criterion::cruise_stall);
  d.loiter_stall_ok = c.ok(Criterion::loiter_stall);
  d.battery_ok = c.ok(Criterion::battery_energy);
  d.power_ok = c.ok(Criterion::power);
  d.fuel_cell_curve_ok = c.ok(Criterion::fuel_cell_curve);
  d.hydrogen_ok = c.ok(Criterion::hydrogen);
  d.ground_speed_ok = c.ok(Criterion::ground_speed);
  d.tank_volume_ok = c.ok(Criterion::tank_volume);
  d.rotor_clearance_ok = c.ok(Criterion::rotor_clearance);
  return d;
}

std::string_view transition_criterion_name(int c) {
  static constexpr std::string_view kNames[kTransitionCriterionCount] = {
      "transition_altitude_loss", "transition_pitch", "transition_saturation_time",
      "transition_reached", "transition_divergence", "transition_bank", "transition_heading",
      "transition_track", "transition_airspeed_low", "transition_airspeed_high"};
  return kNames[c];
}

CriteriaResult evaluate_transition_criteria(const TransitionParams& tp, const TransitionResult& t) {
  constexpr double kNone = std::numeric_limits<double>::infinity();
  CriteriaResult c;
  c.margin.fill(kNone);
  auto set = [&c](TransitionCriterion k, double m) { c.margin[static_cast<int>(k)] = m; };
  // A limit L on a value x >= 0 that fails when x > L: (L - x) / L, or -x for L = 0 (both are
  // < 0 exactly when x > L).
  auto relative = [](double limit, double x) { return limit > 0.0 ? (limit - x) / limit : -x; };
  set(TransitionCriterion::altitude_loss,
      t.hit_ground ? -1.0 : relative(tp.max_altitude_loss_m, t.altitude_loss_m));
  set(TransitionCriterion::pitch, relative(tp.max_pitch_rad, t.max_pitch_rad));
  if (tp.saturation_criterion == SaturationCriterion::limit) {
    set(TransitionCriterion::saturation_time,
        relative(tp.max_saturation_time_s, t.saturation_time_s));
  }
  const bool reached = (t.failures & kTransitionNotReached) == 0;
  // Reached within max_time_to_cruise_s (> 0): the margin is < 0 exactly when it came later.
  set(TransitionCriterion::reached,
      reached ? relative(tp.max_time_to_cruise_s, t.time_to_cruise_s) : -kMarginlessFailure);
  if (t.failures & kTransitionDiverged) set(TransitionCriterion::divergence, -kMarginlessFailure);
  set(TransitionCriterion::bank, relative(tp.max_bank_rad, t.max_bank_rad));
  set(TransitionCriterion::heading, relative(tp.max_heading_deviation_rad, t.max_heading_deviation_rad));
  set(TransitionCriterion::track, relative(tp.max_track_deviation_m, t.max_track_deviation_m));
  // A lower limit L on x: (x - L) / L, < 0 exactly when x < L. The wing-borne minimum is 0 in
  // the result when the tilt never completed (no limit then: the bit is not set either).
  const double v_min = tp.min_airspeed_stall_ratio * t.stall_speed_m_s;
  const bool wingborne = t.simulated_s >= tp.duration_s;  // a step with t >= t_trans was flown
  if (v_min > 0.0 && wingborne) {
    set(TransitionCriterion::airspeed_low, (t.min_wingborne_airspeed_m_s - v_min) / v_min);
  }
  if (tp.max_airspeed_ratio > 0.0) {
    set(TransitionCriterion::airspeed_high,
        relative(tp.max_airspeed_ratio * tp.target_airspeed_m_s, t.max_airspeed_m_s));
  }
  constexpr std::pair<std::uint32_t, std::uint32_t> kBits[] = {
      {kTransitionAltitude, kFailTransitionAltitude},
      {kTransitionPitch, kFailTransitionPitch},
      {kTransitionSaturation, kFailTransitionSaturation},
      {kTransitionNotReached, kFailTransitionNotReached},
      {kTransitionDiverged, kFailTransitionDiverged},
      {kTransitionBank, kFailTransitionBank},
      {kTransitionHeading, kFailTransitionHeading},
      {kTransitionTrack, kFailTransitionTrack},
      {kTransitionAirspeedLow, kFailTransitionAirspeedLow},
      {kTransitionAirspeedHigh, kFailTransitionAirspeedHigh}};
  for (const auto& [model_bit, file_bit] : kBits) {
    if (t.failures & model_bit) c.failures |= file_bit;
  }
  return c;
}

std::string_view landing_criterion_name(int c) {
  static constexpr std::string_view kNames[kLandingCriterionCount] = {
      "landing_hover_time", "landing_touchdown_sink_rate", "landing_touchdown_ground_speed"};
  return kNames[c];
}

CriteriaResult evaluate_landing_criteria(const TransitionParams& tp, const BackTransitionResult& b) {
  constexpr double kNone = std::numeric_limits<double>::infinity();
  const LandingParams& lp = tp.landing;
  CriteriaResult c;
  c.margin.fill(kNone);
  auto set = [&c](LandingCriterion k, double m) { c.margin[static_cast<int>(k)] = m; };
  auto relative = [](double limit, double x) { return limit > 0.0 ? (limit - x) / limit : -x; };
  set(LandingCriterion::hover_time,
      b.reached_hover ? relative(lp.max_time_to_hover_s, b.time_to_hover_s) : -kMarginlessFailure);
  set(LandingCriterion::touchdown_sink_rate,
      b.touched_down ? relative(lp.max_touchdown_sink_rate_m_s, b.touchdown_sink_rate_m_s)
                     : -kMarginlessFailure);
  set(LandingCriterion::touchdown_ground_speed,
      b.touched_down ? relative(lp.max_touchdown_ground_speed_m_s, b.touchdown_ground_speed_m_s)
                     : -kMarginlessFailure);
  constexpr std::pair<std::uint32_t, std::uint32_t> kBits[] = {
      {kTransitionAltitude, kFailTransitionAltitude},
      {kTransitionPitch, kFailTransitionPitch},
      {kTransitionSaturation, kFailTransitionSaturation},
      {kTransitionDiverged, kFailTransitionDiverged},
      {kTransitionBank, kFailTransitionBank},
      {kTransitionHeading, kFailTransitionHeading},
      {kTransitionTrack, kFailTransitionTrack},
      {kTransitionAirspeedLow, kFailTransitionAirspeedLow},
      {kTransitionAirspeedHigh, kFailTransitionAirspeedHigh},
      {kTransitionHoverNotReached, kFailTransitionHover},
      {kTransitionNoTouchdown, kFailTransitionNoTouchdown},
      {kTransitionTouchdownSink, kFailTransitionTouchdownSink},
      {kTransitionTouchdownSpeed, kFailTransitionTouchdownSpeed}};
  for (const auto& [model_bit, file_bit] : kBits) {
    if (b.failures & model_bit) c.failures |= file_bit;
  }
  // A consequence failure of the landing without a margin here: the limit state says so.
  if ((b.failures & ~static_cast<std::uint32_t>(kTransitionHoverNotReached | kTransitionNoTouchdown |
                                                  kTransitionTouchdownSink | kTransitionTouchdownSpeed)) != 0) {
    c.margin[kLandingCriterionCount] = -kMarginlessFailure;
  }
  return c;
}

}  // namespace h2vtol
