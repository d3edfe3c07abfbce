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
#include "judge_lanes.hpp"

namespace h2vtol {
namespace {

constexpr double kNone = detail::kNoCriterion;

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
                                double* limit_state, double* margins) const {
  // Sub-blocks small enough for the lanes and the mission's columns to stay in cache.
  constexpr std::size_t kSub = 512;
  constexpr int kMissionColumns = 13;
  thread_local std::vector<double> scratch;
  scratch.resize(kSub * (kMissionLaneCount + kMissionColumns + 1 + kMarginColumns));
  double* lane_store = scratch.data();
  double* mission_store = lane_store + kSub * kMissionLaneCount;
  double* in_range = mission_store + kSub * kMissionColumns;
  double* margin_scratch = in_range + kSub;

  for (std::size_t base = 0; base < n; base += kSub) {
    const std::size_t m = std::min(kSub, n - base);
    // Lanes: the sampled column itself, or a column of the fixed value (negated wind: its own).
    std::array<const double*, kMissionLaneCount> lanes{};
    bind_lanes(fields_, fixed_, values, stride, base, m, lane_store, kSub, in_range, lanes);
    auto mcol = [&](int k) { return mission_store + static_cast<std::size_t>(k) * kSub; };
    const MissionBatchColumns mc{mcol(0), mcol(1), mcol(2),  mcol(3),  mcol(4),  mcol(5), mcol(6),
                                 mcol(7), mcol(8), mcol(9), mcol(10), mcol(11), mcol(12)};
    fly_mission_batch(design_, lanes, m, mc);

    // Outputs, criteria and the guard (judge_lanes.hpp: sample.cpp judge and guard_finite,
    // criteria.cpp).
    auto out = [&](int k) { return outputs + static_cast<std::size_t>(k) * stride + base; };
    std::array<double*, kOutputCount> o{};
    for (int k = 0; k < kOutputCount; ++k) o[static_cast<std::size_t>(k)] = out(k);
    const double* speed = lanes[static_cast<int>(MissionLane::cruise_speed_m_s)];
    const double* head_out = lanes[static_cast<int>(MissionLane::headwind_out_m_s)];
    const double* head_ret = lanes[static_cast<int>(MissionLane::headwind_return_m_s)];
    const detail::JudgeSettings c{cruise_out_m_ > 0.0, cruise_return_m_ > 0.0,
                                  min_thrust_to_weight_ > 0.0, battery_usable_Wh_ > 0.0,
                                  has_wing_, thrust_capacity_N_, landing_factor_,
                                  min_thrust_to_weight_, available_power_W_, battery_usable_Wh_,
                                  max_lift_coefficient_};
    const double h_loaded = design_.hydrogen_loaded_kg, usable_kg = usable_kg_,
                 tank_margin = tank_volume_margin_, rotor_margin = rotor_clearance_margin_;
    // The limit state into the caller's column, or into scratch (one store path: no branch).
    double* g_out = limit_state ? limit_state + base : in_range;
    // The margins into the caller's columns, or into scratch (one store path: no branch).
    const detail::MarginColumns mo = margins ? detail::margin_columns(margins + base, stride)
                                             : detail::margin_columns(margin_scratch, kSub);
#pragma GCC ivdep
    for (std::size_t j = 0; j < m; ++j) {
      const detail::LaneVerdict r = detail::judge_lane(
          c, {mc.flown[j] != 0.0, mc.mass_kg[j], mc.tank_system_kg[j], mc.hydrogen_kg[j],
              mc.energy_J[j], mc.hover_power_W[j], mc.cruise_power_W[j], mc.peak_power_W[j],
              mc.battery_energy_J[j], mc.duration_s[j], mc.max_battery_depletion_J[j],
              mc.cruise_lift_coefficient[j], mc.cruise_required_lift_coefficient[j], speed[j],
              head_out[j], head_ret[j], h_loaded, usable_kg, tank_margin, rotor_margin,
              in_range[j] != 0.0});
      for (int k = 0; k < kOutputCount; ++k) {
        o[static_cast<std::size_t>(k)][j] = r.outputs[static_cast<std::size_t>(k)];
      }
      status[base + j] = static_cast<uint8_t>(r.status);
      failures[base + j] = r.failures;
      g_out[j] = r.limit_state;
      detail::store_margins(r, mo, j);
    }
  }
}

}  // namespace h2vtol
