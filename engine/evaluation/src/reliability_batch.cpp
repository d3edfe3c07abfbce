#include "h2vtol/engine/evaluation/reliability_batch.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string_view>

#include "h2vtol/engine/evaluation/criteria.hpp"
#include "h2vtol/engine/evaluation/sample.hpp"
#include "h2vtol/engine/study/fields.hpp"
#include "h2vtol/models/components.hpp"
#include "h2vtol/models/constants.hpp"
#include "h2vtol/models/fuel_cell.hpp"
#include "h2vtol/models/sizing.hpp"
#include "h2vtol/models/storage.hpp"
#include "h2vtol/models/units.hpp"
#include "h2vtol/models/wing.hpp"
#include "h2vtol/numerics/select.hpp"

namespace h2vtol {
namespace {

constexpr double kNone = std::numeric_limits<double>::infinity();

// The lane a sampled field sets in a study, or -1 when it has no effect there; `known` is false
// for a field the batch form does not cover.
struct LaneOf {
  bool known;
  int lane;
  bool negated;
};

LaneOf lane_of(std::string_view path, const ModelParams& p) {
  auto lane = [](MissionLane l) { return LaneOf{true, static_cast<int>(l), false}; };
  const bool per_leg = p.mission.wind.mode == WindMode::per_leg;
  if (path == "airframe.mass_kg") return lane(MissionLane::airframe_kg);
  if (path == "payload.mass_kg") return lane(MissionLane::payload_kg);
  if (path == "avionics.mass_kg") return lane(MissionLane::avionics_kg);
  if (path == "avionics.power_W") return lane(MissionLane::avionics_W);
  if (path == "fuel_cell.efficiency") return lane(MissionLane::fuel_cell_efficiency);
  if (path == "storage.gravimetric_density") {
    // A per-litre tank's mass does not depend on it.
    return p.aircraft.storage.tank_model == TankModel::gravimetric
               ? lane(MissionLane::gravimetric_density)
               : LaneOf{true, -1, false};
  }
  if (path == "rotor.figure_of_merit") return lane(MissionLane::figure_of_merit);
  if (path == "rotor.motor_efficiency") return lane(MissionLane::motor_efficiency);
  if (path == "rotor.propulsive_efficiency") return lane(MissionLane::propulsive_efficiency);
  if (path == "wing.zero_lift_drag_coefficient") return lane(MissionLane::zero_lift_drag_coefficient);
  if (path == "wing.induced_drag_factor") {
    // Only the given K is used (eq. 17 otherwise).
    return p.aircraft.wing.induced_drag_model == InducedDragModel::given
               ? lane(MissionLane::induced_drag_factor)
               : LaneOf{true, -1, false};
  }
  if (path == "mission.cruise_speed_m_s") return lane(MissionLane::cruise_speed_m_s);
  if (path == "wind.speed_m_s") {
    // Head on the way out, tail on the way back; unused per leg. Two lanes: see make().
    return per_leg ? LaneOf{true, -1, false} : lane(MissionLane::headwind_out_m_s);
  }
  if (path == "wind.headwind_out_m_s") {
    return per_leg ? lane(MissionLane::headwind_out_m_s) : LaneOf{true, -1, false};
  }
  if (path == "wind.headwind_return_m_s") {
    return per_leg ? lane(MissionLane::headwind_return_m_s) : LaneOf{true, -1, false};
  }
  return {false, -1, false};
}

}  // namespace

std::unique_ptr<ReliabilityBatch> ReliabilityBatch::make(const Study& study,
                                                          const NominalDesign& design,
                                                          const std::vector<int>& fields,
                                                          std::string* why) {
  const AircraftParams ac = with_sized_components(design.params.aircraft, design.sizing.aircraft);
  const MissionParams& m = design.params.mission;
  if (const char* reason = mission_batch_unsupported(ac, m)) {
    *why = reason;
    return nullptr;
  }
  std::unique_ptr<ReliabilityBatch> b(new ReliabilityBatch);
  for (size_t k = 0; k < fields.size(); ++k) {
    const SampledField& sf = study.sampled[static_cast<size_t>(fields[k])];
    if (sf.field == nullptr || sf.field->type != FieldType::real) {
      *why = "sampled field " + sf.path + " (not a real number)";
      return nullptr;
    }
    const LaneOf l = lane_of(sf.path, design.params);
    if (!l.known) {
      *why = "sampled field " + sf.path;
      return nullptr;
    }
    b->fields_.push_back({static_cast<int>(k), sf.field->range, l.lane, false});
    if (sf.path == "wind.speed_m_s" && l.lane >= 0) {
      b->fields_.push_back({static_cast<int>(k), sf.field->range,
                            static_cast<int>(MissionLane::headwind_return_m_s), true});
    }
  }
  const Air air = study_air(design.params);
  b->fixed_ = mission_lane_values(ac, m);
  b->design_ = mission_batch_design(ac, m, air, design.hydrogen_loaded_kg,
                                    design.sizing.masses.tank_volume_L, design.mass_offset_kg);
  // criteria.cpp evaluate_criteria: the margins and constants that do not vary per sample.
  const ModelParams& p = design.params;
  b->cruise_out_m_ = m.cruise_out_m;
  b->cruise_return_m_ = m.cruise_return_m;
  b->thrust_capacity_N_ = ac.rotor.count * ac.rotor.max_thrust_N;
  b->min_thrust_to_weight_ = p.requirements.min_thrust_to_weight;
  const FlightStudyParams& f = p.flight;
  const double spacing = min_hub_spacing_m(ac.rotor.layout, ac.rotor.count, f.front_rotor_x_m,
                                           f.rear_rotor_x_m, f.wing_rotor_y_m, f.arm_length_m);
  const double diameter = 2.0 * ac.rotor.radius_m;
  b->rotor_clearance_margin_ = std::isfinite(spacing) ? (spacing - diameter) / diameter : kNone;
  // The tank's volume is the nominal tank's (sample.cpp as_built_tank): fixed.
  StorageParams s = ac.storage;
  if (s.tank_model == TankModel::per_litre && s.tank_volume_L == 0.0) {
    s.tank_volume_L = design.sizing.masses.tank_volume_L;
  }
  const double volume_L = size_tank(s, design.hydrogen_loaded_kg).volume_L;
  const double v_max = ac.storage.max_volume_L;
  b->tank_volume_margin_ = v_max > 0.0 ? (v_max - volume_L) / v_max : kNone;
  b->usable_kg_ = design.hydrogen_loaded_kg * ac.storage.usable_fraction;
  b->landing_factor_ = 1.0 + p.requirements.landing_reserve_fraction;
  b->available_power_W_ = net_rated_power_W(ac.fuel_cell) + battery_max_power_W(ac.battery);
  const BatteryParams& bat = ac.battery;
  b->battery_usable_Wh_ =
      battery_capacity_Wh(bat) * (bat.initial_state_of_charge - (1.0 - bat.depth_of_discharge));
  b->has_wing_ = ac.wing.type != WingType::none;
  b->max_lift_coefficient_ = ac.wing.max_lift_coefficient;
  return b;
}

void ReliabilityBatch::evaluate(const double* values, std::size_t stride, std::size_t n,
                                double* outputs, uint8_t* status, uint32_t* failures,
                                double* limit_state) const {
  // Sub-blocks small enough for the lanes and the mission's columns to stay in cache.
  constexpr std::size_t kSub = 512;
  constexpr int kMissionColumns = 13;
  thread_local std::vector<double> scratch;
  scratch.resize(kSub * (kMissionLaneCount + kMissionColumns + 1));
  double* lane_store = scratch.data();
  double* mission_store = lane_store + kSub * kMissionLaneCount;
  double* in_range = mission_store + kSub * kMissionColumns;

  for (std::size_t base = 0; base < n; base += kSub) {
    const std::size_t m = std::min(kSub, n - base);
    // Lanes: the sampled column itself, or a column of the fixed value (negated wind: its own).
    std::array<const double*, kMissionLaneCount> lanes{};
    for (int l = 0; l < kMissionLaneCount; ++l) {
      double* column = lane_store + static_cast<std::size_t>(l) * kSub;
      std::fill(column, column + m, fixed_[static_cast<std::size_t>(l)]);
      lanes[static_cast<std::size_t>(l)] = column;
    }
    std::fill(in_range, in_range + m, 1.0);
    for (const Field& f : fields_) {
      const double* x = values + static_cast<std::size_t>(f.column) * stride + base;
      if (!f.negated) {
        const FieldRange r = f.range;
        for (std::size_t j = 0; j < m; ++j) {
          // fields.cpp FieldSpec::in_range (field_range.hpp contains), without branches.
          const bool ok = std::isfinite(x[j]) && (r.min_open ? x[j] > r.min : x[j] >= r.min) &&
                          (r.max_open ? x[j] < r.max : x[j] <= r.max);
          in_range[j] = ok ? in_range[j] : 0.0;
        }
      }
      if (f.lane < 0) continue;
      if (f.negated) {
        double* column = lane_store + static_cast<std::size_t>(f.lane) * kSub;
        for (std::size_t j = 0; j < m; ++j) column[j] = -x[j];
      } else {
        lanes[static_cast<std::size_t>(f.lane)] = x;
      }
    }
    auto mcol = [&](int k) { return mission_store + static_cast<std::size_t>(k) * kSub; };
    const MissionBatchColumns mc{mcol(0), mcol(1), mcol(2),  mcol(3),  mcol(4),  mcol(5), mcol(6),
                                 mcol(7), mcol(8), mcol(9), mcol(10), mcol(11), mcol(12)};
    fly_mission_batch(design_, lanes, m, mc);

    // Outputs, criteria and the guard (sample.cpp judge and guard_finite, criteria.cpp).
    auto out = [&](Output o) {
      return outputs + static_cast<std::size_t>(static_cast<int>(o)) * stride + base;
    };
    double* __restrict o_mass = out(Output::takeoff_mass_kg);
    double* __restrict o_loaded = out(Output::hydrogen_loaded_kg);
    double* __restrict o_used = out(Output::hydrogen_used_kg);
    double* __restrict o_margin = out(Output::hydrogen_margin_kg);
    double* __restrict o_energy = out(Output::mission_energy_Wh);
    double* __restrict o_hover = out(Output::hover_power_W);
    double* __restrict o_cruise = out(Output::cruise_power_W);
    double* __restrict o_peak = out(Output::peak_power_W);
    double* __restrict o_batt = out(Output::battery_energy_used_Wh);
    double* __restrict o_tw = out(Output::thrust_to_weight);
    double* __restrict o_tank = out(Output::tank_mass_kg);
    double* __restrict o_time = out(Output::mission_time_min);
    const double* speed = lanes[static_cast<int>(MissionLane::cruise_speed_m_s)];
    const double* head_out = lanes[static_cast<int>(MissionLane::headwind_out_m_s)];
    const double* head_ret = lanes[static_cast<int>(MissionLane::headwind_return_m_s)];
    const double h_loaded = design_.hydrogen_loaded_kg;
    // Settings of the study (the same for every sample) enter through pick() (select.hpp).
    const bool out_leg = cruise_out_m_ > 0.0, ret_leg = cruise_return_m_ > 0.0;
    const bool tw_applies = min_thrust_to_weight_ > 0.0;
    const bool usable_positive = usable_kg_ > 0.0;
    const bool battery_positive = battery_usable_Wh_ > 0.0;
    const uint32_t fixed_bits = (tank_volume_margin_ >= 0.0 ? 0u : kFailTankVolume) |
                                (rotor_clearance_margin_ >= 0.0 ? 0u : kFailRotorClearance);
    // The limit state into the caller's column, or into scratch (one store path: no branch).
    double* g_out = limit_state ? limit_state + base : in_range;
    // The study's constants as locals (not re-read through `this` after each store).
    const double thrust_capacity_N = thrust_capacity_N_, usable_kg = usable_kg_,
                 landing_factor = landing_factor_, min_tw = min_thrust_to_weight_,
                 available_W = available_power_W_, battery_usable_Wh = battery_usable_Wh_,
                 cl_max = max_lift_coefficient_, tank_margin = tank_volume_margin_,
                 rotor_margin = rotor_clearance_margin_;
    const bool has_wing = has_wing_;
#pragma GCC ivdep
    for (std::size_t j = 0; j < m; ++j) {
      const bool flown = mc.flown[j] != 0.0;
      const double mass = mc.mass_kg[j];
      const double weight = mass * kGravity_m_s2;
      const double t_w = thrust_capacity_N / weight;  // eq. 82
      const double used = mc.hydrogen_kg[j];
      const double margin_kg = usable_kg - used * landing_factor;
      const double tank = mc.tank_system_kg[j];
      const double used_out = flown ? used : 0.0;
      const double margin_out = flown ? margin_kg : 0.0;
      const double energy_out = flown ? mc.energy_J[j] / kJoulePerWh : 0.0;
      const double hover_out = flown ? mc.hover_power_W[j] : 0.0;
      const double cruise_out = flown ? mc.cruise_power_W[j] : 0.0;
      const double peak = mc.peak_power_W[j];
      const double peak_out = flown ? peak : 0.0;
      const double batt_out = flown ? mc.battery_energy_J[j] / kJoulePerWh : 0.0;
      const double time_out = flown ? mc.duration_s[j] / 60.0 : 0.0;

      // Margins of criteria.cpp, +inf where a criterion does not apply.
      const double vj = speed[j];
      double ground = kNone;
      ground = pick(out_leg, min_of(ground, (vj - head_out[j]) / vj), ground);
      ground = pick(ret_leg, min_of(ground, (vj - head_ret[j]) / vj), ground);
      ground = ground == 0.0 ? -kMarginlessFailure : ground;
      const double tw = pick(tw_applies, (t_w - min_tw) / min_tw, kNone);
      const double hydrogen_if_flown =
          pick(usable_positive, margin_kg / usable_kg, margin_kg < 0.0 ? -1.0 : 0.0);
      const double hydrogen = flown ? hydrogen_if_flown : kNone;
      const double power = flown ? (available_W - peak) / available_W : kNone;
      const double used_Wh = mc.max_battery_depletion_J[j] / kJoulePerWh;
      const double battery_if_flown =
          pick(battery_positive, (battery_usable_Wh - used_Wh) / battery_usable_Wh,
               used_Wh > 0.0 ? -1.0 : kNone);
      const double battery = flown ? battery_if_flown : kNone;
      const double stall_if_flown =
          (cl_max -
           max_of(mc.cruise_lift_coefficient[j], mc.cruise_required_lift_coefficient[j])) /
              cl_max;
      const double stall = flown ? pick(has_wing, stall_if_flown, kNone) : kNone;
      uint32_t bits = fixed_bits;
      bits |= hydrogen >= 0.0 ? 0u : kFailHydrogen;
      bits |= power >= 0.0 ? 0u : kFailPower;
      bits |= battery >= 0.0 ? 0u : kFailBatteryEnergy;
      bits |= tw >= 0.0 ? 0u : kFailThrustToWeight;
      bits |= stall >= 0.0 ? 0u : kFailStall;
      bits |= ground >= 0.0 ? 0u : kFailWind;
      // CriteriaResult::limit_state: the smallest margin, -1 if one is not a number, 1 if none.
      auto is_nan = [](double x) { return std::isnan(x) ? 1.0 : 0.0; };  // (selects vectorise)
      const bool nan = is_nan(hydrogen) + is_nan(power) + is_nan(battery) + is_nan(tw) +
                           is_nan(stall) + is_nan(ground) > 0.0;
      // In criteria.cpp's order (hydrogen, power, battery, T/W, stall, ground, tank, rotors).
      double g = min_of(min_of(min_of(min_of(kNone, hydrogen), power), battery), tw);
      g = min_of(min_of(min_of(min_of(g, stall), ground), tank_margin),
                 rotor_margin);
      g = nan ? -1.0 : (std::isfinite(g) ? g : 1.0);
      uint32_t st = !flown ? static_cast<uint32_t>(SampleStatus::mission_infeasible)
                    : bits != 0 ? static_cast<uint32_t>(SampleStatus::criteria_failed)
                                : static_cast<uint32_t>(SampleStatus::success);
      // guard_finite: a value that is not finite is stored as 0 and fails the sample.
      // x * 0 is 0 for a finite x and NaN otherwise: the sum is finite exactly when all are.
      const bool finite = std::isfinite(
          g * 0.0 + mass * 0.0 + tank * 0.0 + t_w * 0.0 + used_out * 0.0 + margin_out * 0.0 +
          energy_out * 0.0 + hover_out * 0.0 + cruise_out * 0.0 + peak_out * 0.0 +
          batt_out * 0.0 + time_out * 0.0 + h_loaded * 0.0);
      st = finite ? st : static_cast<uint32_t>(SampleStatus::model_not_finite);
      bits = finite ? bits : (bits | kFailNonFinite);
      g = finite ? g : -1.0;
      // An input outside its field's range: out_of_range_sample (all outputs 0).
      const bool ok = in_range[j] != 0.0;
      st = ok ? st : static_cast<uint32_t>(SampleStatus::input_out_of_range);
      bits = ok ? bits : kFailInput;
      g = ok ? g : -1.0;
      auto store = [ok](double x) {
        const double kept = std::isfinite(x) ? x : 0.0;
        return ok ? kept : 0.0;
      };
      o_mass[j] = store(mass);
      o_loaded[j] = store(h_loaded);
      o_used[j] = store(used_out);
      o_margin[j] = store(margin_out);
      o_energy[j] = store(energy_out);
      o_hover[j] = store(hover_out);
      o_cruise[j] = store(cruise_out);
      o_peak[j] = store(peak_out);
      o_batt[j] = store(batt_out);
      o_tw[j] = store(t_w);
      o_tank[j] = store(tank);
      o_time[j] = store(time_out);
      status[base + j] = static_cast<uint8_t>(st);
      failures[base + j] = bits;
      g_out[j] = g;
    }
  }
}

}  // namespace h2vtol
