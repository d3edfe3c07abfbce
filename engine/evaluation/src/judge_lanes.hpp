#pragma once
// One sample's outputs, success criteria, limit state and finite-value guard from its flown
// mission, for the batch loops of reliability_batch.cpp and design_space_batch.cpp: sample.cpp's
// judge and guard_finite and criteria.cpp's margins, the same operations in the same order,
// written without branches so that the loops that inline it vectorise. Private to the
// evaluation library.
#include <array>
#include <cstddef>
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
  // SampleResult::margins, as stored (sample.hpp stored_margin: not applying 0, not a number
  // -1), all 0 for inputs out of range; loiter_stall and fuel_cell_curve never apply in the
  // batch form (stored 0; store_margins writes them).
  double margin_hydrogen, margin_power, margin_battery_energy, margin_thrust_to_weight,
      margin_cruise_stall, margin_ground_speed, margin_tank_volume, margin_rotor_clearance;
};

// The margin columns of a batch loop, by Criterion (the two that never apply in the batch form,
// loiter_stall and fuel_cell_curve, are written 0). Named pointers, hoisted before the loop.
struct MarginColumns {
  double *hydrogen, *power, *battery_energy, *thrust_to_weight, *cruise_stall, *loiter_stall,
      *ground_speed, *fuel_cell_curve, *tank_volume, *rotor_clearance;
};
// Column k of a block: at[k] + j, k by Criterion.
inline MarginColumns margin_columns(double* first, std::size_t stride) {
  auto c = [&](Criterion k) { return first + static_cast<std::size_t>(k) * stride; };
  return {c(Criterion::hydrogen),        c(Criterion::power),        c(Criterion::battery_energy),
          c(Criterion::thrust_to_weight), c(Criterion::cruise_stall), c(Criterion::loiter_stall),
          c(Criterion::ground_speed),    c(Criterion::fuel_cell_curve), c(Criterion::tank_volume),
          c(Criterion::rotor_clearance)};
}
[[gnu::always_inline]] inline void store_margins(const LaneVerdict& r, const MarginColumns& m,
                                                 std::size_t j) {
  m.hydrogen[j] = r.margin_hydrogen;
  m.power[j] = r.margin_power;
  m.battery_energy[j] = r.margin_battery_energy;
  m.thrust_to_weight[j] = r.margin_thrust_to_weight;
  m.cruise_stall[j] = r.margin_cruise_stall;
  m.loiter_stall[j] = 0.0;
  m.ground_speed[j] = r.margin_ground_speed;
  m.fuel_cell_curve[j] = 0.0;
  m.tank_volume[j] = r.margin_tank_volume;
  m.rotor_clearance[j] = r.margin_rotor_clearance;
}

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
  // sample.hpp stored_margin, through pick(): a margin that is the same in every lane (the tank
  // or rotor margin of a reliability study) makes a `c ? a : b` that GCC 12 does not vectorise.
  auto margin = [ok](double x) {
    const double kept = pick(std::isfinite(x), x, pick(x > 0.0, 0.0, -1.0));
    return pick(ok, kept, 0.0);
  };
  r.margin_hydrogen = margin(hydrogen);
  r.margin_power = margin(power);
  r.margin_battery_energy = margin(battery);
  r.margin_thrust_to_weight = margin(tw);
  r.margin_cruise_stall = margin(stall);
  r.margin_ground_speed = margin(ground);
  r.margin_tank_volume = margin(tank_margin);
  r.margin_rotor_clearance = margin(rotor_margin);
  return r;
}

}  // namespace h2vtol::detail
