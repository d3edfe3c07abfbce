#pragma once
// One sample's outputs, success criteria, limit state and finite-value guard from its flown
// mission, for the batch loops of reliability_batch.cpp and design_space_batch.cpp: sample.cpp's
// judge and guard_finite and criteria.cpp's margins, the same operations in the same order,
// written without branches so that the loops that inline it vectorise. Private to the
// evaluation library.
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>

#include "h2vtol/engine/evaluation/criteria.hpp"
#include "h2vtol/engine/study/outputs.hpp"
#include "h2vtol/models/constants.hpp"
#include "h2vtol/models/units.hpp"
#include "h2vtol/numerics/select.hpp"

namespace h2vtol::detail {

// +inf: a criterion that does not apply (criteria.cpp).
inline constexpr double kNoCriterion = std::numeric_limits<double>::infinity();

// The study's settings, the same for every sample (criteria.cpp evaluate_criteria).
struct JudgeSettings {
  bool out_leg, ret_leg;   // a cruise leg of non-zero length: its ground speed must be positive
  bool tw_applies;         // requirements.min_thrust_to_weight > 0
  bool battery_positive;   // usable battery energy > 0
  bool has_wing;
  double thrust_capacity_N, landing_factor, min_thrust_to_weight, available_power_W,
      battery_usable_Wh, max_lift_coefficient;
};

// One sample's mission (fly_mission, zeroed where not flown) and what the criteria read beside it.
struct LaneMission {
  bool flown;
  double mass_kg, tank_system_kg, hydrogen_kg, energy_J, hover_power_W, cruise_power_W,
      peak_power_W, battery_energy_J, duration_s, max_battery_depletion_J,
      cruise_lift_coefficient, cruise_required_lift_coefficient;
  double cruise_speed_m_s, headwind_out_m_s, headwind_return_m_s;
  double hydrogen_loaded_kg, usable_kg;    // in the tank, and its usable share
  double tank_margin, rotor_margin;        // criteria.cpp's, kNoCriterion when not applying
  bool in_range;                           // every sampled input inside its field's range
};

struct LaneVerdict {
  std::array<double, kOutputCount> outputs;  // by Output
  uint32_t status, failures;
  double limit_state;
  // SampleResult::margins by Criterion, as stored (sample.hpp stored_margin: not applying 0,
  // not a number -1; loiter_stall and fuel_cell_curve never apply in the batch form), all 0 for
  // inputs out of range.
  std::array<double, kCriterionCount> margins;
};

[[gnu::always_inline]] inline LaneVerdict judge_lane(const JudgeSettings& c, const LaneMission& l) {
  const bool flown = l.flown;
  const double mass = l.mass_kg;
  const double weight = mass * kGravity_m_s2;
  const double t_w = c.thrust_capacity_N / weight;  // eq. 82
  const double used = l.hydrogen_kg;
  const double margin_kg = l.usable_kg - used * c.landing_factor;
  const double tank = l.tank_system_kg;
  const double used_out = flown ? used : 0.0;
  const double margin_out = flown ? margin_kg : 0.0;
  const double energy_out = flown ? l.energy_J / kJoulePerWh : 0.0;
  const double hover_out = flown ? l.hover_power_W : 0.0;
  const double cruise_out = flown ? l.cruise_power_W : 0.0;
  const double peak = l.peak_power_W;
  const double peak_out = flown ? peak : 0.0;
  const double batt_out = flown ? l.battery_energy_J / kJoulePerWh : 0.0;
  const double time_out = flown ? l.duration_s / 60.0 : 0.0;
  const double h_loaded = l.hydrogen_loaded_kg;

  // Margins of criteria.cpp, +inf where a criterion does not apply.
  const double v = l.cruise_speed_m_s;
  double ground = kNoCriterion;
  ground = pick(c.out_leg, min_of(ground, (v - l.headwind_out_m_s) / v), ground);
  ground = pick(c.ret_leg, min_of(ground, (v - l.headwind_return_m_s) / v), ground);
  ground = ground == 0.0 ? -kMarginlessFailure : ground;
  const double min_tw = c.min_thrust_to_weight;
  const double tw = pick(c.tw_applies, (t_w - min_tw) / min_tw, kNoCriterion);
  const double usable = l.usable_kg;
  const double hydrogen_if_flown =
      pick(usable > 0.0, margin_kg / usable, margin_kg < 0.0 ? -1.0 : 0.0);
  const double hydrogen = flown ? hydrogen_if_flown : kNoCriterion;
  const double available_W = c.available_power_W;
  const double power = flown ? (available_W - peak) / available_W : kNoCriterion;
  const double used_Wh = l.max_battery_depletion_J / kJoulePerWh;
  const double battery_usable_Wh = c.battery_usable_Wh;
  const double battery_if_flown =
      pick(c.battery_positive, (battery_usable_Wh - used_Wh) / battery_usable_Wh,
           used_Wh > 0.0 ? -1.0 : kNoCriterion);
  const double battery = flown ? battery_if_flown : kNoCriterion;
  const double cl_max = c.max_lift_coefficient;
  const double stall_if_flown =
      (cl_max - max_of(l.cruise_lift_coefficient, l.cruise_required_lift_coefficient)) / cl_max;
  const double stall = flown ? pick(c.has_wing, stall_if_flown, kNoCriterion) : kNoCriterion;
  const double tank_margin = l.tank_margin, rotor_margin = l.rotor_margin;
  uint32_t bits = 0;
  bits |= hydrogen >= 0.0 ? 0u : kFailHydrogen;
  bits |= power >= 0.0 ? 0u : kFailPower;
  bits |= battery >= 0.0 ? 0u : kFailBatteryEnergy;
  bits |= tw >= 0.0 ? 0u : kFailThrustToWeight;
  bits |= stall >= 0.0 ? 0u : kFailStall;
  bits |= ground >= 0.0 ? 0u : kFailWind;
  bits |= tank_margin >= 0.0 ? 0u : kFailTankVolume;
  bits |= rotor_margin >= 0.0 ? 0u : kFailRotorClearance;
  // CriteriaResult::limit_state: the smallest margin, -1 if one is not a number, 1 if none.
  auto is_nan = [](double x) { return std::isnan(x) ? 1.0 : 0.0; };  // (selects vectorise)
  const bool nan = is_nan(hydrogen) + is_nan(power) + is_nan(battery) + is_nan(tw) +
                       is_nan(stall) + is_nan(ground) + is_nan(tank_margin) +
                       is_nan(rotor_margin) > 0.0;
  // In criteria.cpp's order (hydrogen, power, battery, T/W, stall, ground, tank, rotors).
  double g = min_of(min_of(min_of(min_of(kNoCriterion, hydrogen), power), battery), tw);
  g = min_of(min_of(min_of(min_of(g, stall), ground), tank_margin), rotor_margin);
  g = nan ? -1.0 : (std::isfinite(g) ? g : (g > 0.0 ? 1.0 : -1.0));
  uint32_t st = !flown ? static_cast<uint32_t>(SampleStatus::mission_infeasible)
                : bits != 0 ? static_cast<uint32_t>(SampleStatus::criteria_failed)
                            : static_cast<uint32_t>(SampleStatus::success);
  // guard_finite: a value that is not finite is stored as 0 and fails the sample.
  // x * 0 is 0 for a finite x and NaN otherwise: the sum is finite exactly when all are.
  const bool finite = std::isfinite(
      g * 0.0 + mass * 0.0 + tank * 0.0 + t_w * 0.0 + used_out * 0.0 + margin_out * 0.0 +
      energy_out * 0.0 + hover_out * 0.0 + cruise_out * 0.0 + peak_out * 0.0 + batt_out * 0.0 +
      time_out * 0.0 + h_loaded * 0.0);
  st = finite ? st : static_cast<uint32_t>(SampleStatus::model_not_finite);
  bits = finite ? bits : (bits | kFailNonFinite);
  g = finite ? g : -1.0;
  // An input outside its field's range: out_of_range_sample (all outputs 0).
  const bool ok = l.in_range;
  st = ok ? st : static_cast<uint32_t>(SampleStatus::input_out_of_range);
  bits = ok ? bits : kFailInput;
  g = ok ? g : -1.0;
  auto store = [ok](double x) {
    const double kept = std::isfinite(x) ? x : 0.0;
    return ok ? kept : 0.0;
  };
  LaneVerdict r;
  auto set = [&](Output o, double x) { r.outputs[static_cast<int>(o)] = store(x); };
  set(Output::takeoff_mass_kg, mass);
  set(Output::hydrogen_loaded_kg, h_loaded);
  set(Output::hydrogen_used_kg, used_out);
  set(Output::hydrogen_margin_kg, margin_out);
  set(Output::mission_energy_Wh, energy_out);
  set(Output::hover_power_W, hover_out);
  set(Output::cruise_power_W, cruise_out);
  set(Output::peak_power_W, peak_out);
  set(Output::battery_energy_used_Wh, batt_out);
  set(Output::thrust_to_weight, t_w);
  set(Output::tank_mass_kg, tank);
  set(Output::mission_time_min, time_out);
  r.status = st;
  r.failures = bits;
  r.limit_state = g;
  // sample.hpp stored_margin, written with selects.
  auto margin = [ok](double x) {
    const double kept = std::isfinite(x) ? x : (x > 0.0 ? 0.0 : -1.0);
    return ok ? kept : 0.0;
  };
  auto set_margin = [&](Criterion k, double x) { r.margins[static_cast<int>(k)] = margin(x); };
  set_margin(Criterion::hydrogen, hydrogen);
  set_margin(Criterion::power, power);
  set_margin(Criterion::battery_energy, battery);
  set_margin(Criterion::thrust_to_weight, tw);
  set_margin(Criterion::cruise_stall, stall);
  set_margin(Criterion::loiter_stall, kNoCriterion);  // (stored as 0)
  set_margin(Criterion::ground_speed, ground);
  set_margin(Criterion::fuel_cell_curve, kNoCriterion);
  set_margin(Criterion::tank_volume, tank_margin);
  set_margin(Criterion::rotor_clearance, rotor_margin);
  return r;
}

}  // namespace h2vtol::detail
