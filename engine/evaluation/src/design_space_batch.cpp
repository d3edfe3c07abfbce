#include "h2vtol/engine/evaluation/design_space_batch.hpp"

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
#include "h2vtol/models/storage.hpp"
#include "h2vtol/models/units.hpp"
#include "h2vtol/models/wing.hpp"
#include "h2vtol/numerics/select.hpp"
#include "judge_lanes.hpp"

namespace h2vtol {
namespace {

constexpr double kNone = detail::kNoCriterion;

// The lane a sampled field sets in a design-space study, or -1 when it has no effect there;
// `known` is false for a field the batch form does not cover (with the reason).
struct LaneOf {
  bool known;
  int lane;
  const char* why = nullptr;
};

LaneOf lane_of(std::string_view path, const ModelParams& p) {
  auto lane = [](MissionLane l) { return LaneOf{true, static_cast<int>(l)}; };
  auto sizing_lane = [](SizingLane l) {
    return LaneOf{true, kMissionLaneCount + static_cast<int>(l)};
  };
  constexpr LaneOf kNoEffect{true, -1};
  const AircraftParams& ac = p.aircraft;
  const bool per_leg = p.mission.wind.mode == WindMode::per_leg;
  // The hover download (components.cpp hover_download_fraction) depends on the radius and the
  // wing's area and span: the batch takes it as the study's.
  const bool download = ac.wing.download_drag_coefficient != 0.0 &&
                        ac.wing.type != WingType::none &&
                        ac.rotor.layout == RotorLayout::seed_vtol;
  if (path == "airframe.mass_kg") return lane(MissionLane::airframe_kg);
  if (path == "payload.mass_kg") return lane(MissionLane::payload_kg);
  if (path == "avionics.mass_kg") return lane(MissionLane::avionics_kg);
  if (path == "avionics.power_W") return lane(MissionLane::avionics_W);
  if (path == "fuel_cell.efficiency") return lane(MissionLane::fuel_cell_efficiency);
  if (path == "storage.gravimetric_density") {
    // A per-litre tank's mass does not depend on it.
    return ac.storage.tank_model == TankModel::gravimetric ? lane(MissionLane::gravimetric_density)
                                                           : kNoEffect;
  }
  if (path == "rotor.figure_of_merit") return lane(MissionLane::figure_of_merit);
  if (path == "rotor.motor_efficiency") return lane(MissionLane::motor_efficiency);
  if (path == "rotor.propulsive_efficiency") return lane(MissionLane::propulsive_efficiency);
  if (path == "wing.zero_lift_drag_coefficient") return lane(MissionLane::zero_lift_drag_coefficient);
  if (path == "wing.induced_drag_factor") {
    // Only the given K is used (eq. 17 otherwise).
    return ac.wing.induced_drag_model == InducedDragModel::given
               ? lane(MissionLane::induced_drag_factor)
               : kNoEffect;
  }
  if (path == "mission.cruise_speed_m_s") return lane(MissionLane::cruise_speed_m_s);
  if (path == "wind.speed_m_s") {
    // Head on the way out, tail on the way back; unused per leg. Two lanes: see make().
    return per_leg ? kNoEffect : lane(MissionLane::headwind_out_m_s);
  }
  if (path == "wind.headwind_out_m_s") {
    return per_leg ? lane(MissionLane::headwind_out_m_s) : kNoEffect;
  }
  if (path == "wind.headwind_return_m_s") {
    return per_leg ? lane(MissionLane::headwind_return_m_s) : kNoEffect;
  }
  if (path == "rotor.radius_m") {
    if (download) return {false, -1, "a hover download (wing.download_drag_coefficient > 0)"};
    return sizing_lane(SizingLane::rotor_radius_m);
  }
  if (path == "wing.area_m2") {
    if (download) return {false, -1, "a hover download (wing.download_drag_coefficient > 0)"};
    if (ac.wing.induced_drag_model != InducedDragModel::given) {
      return {false, -1, "wing.induced_drag_model = \"oswald\" (K of the aspect ratio)"};
    }
    if (ac.wing.mass_model == WingMassModel::areal) {
      return {false, -1, "wing.mass_model = \"areal\" (the wing's mass of its area)"};
    }
    return sizing_lane(SizingLane::wing_area_m2);
  }
  return {false, -1};
}

}  // namespace

std::unique_ptr<DesignSpaceBatch> DesignSpaceBatch::make(const Study& study,
                                                          const std::vector<int>& fields,
                                                          double gas_kg_per_L, std::string* why) {
  const ModelParams& p = study;
  const AircraftParams& ac = p.aircraft;
  const MissionParams& m = p.mission;
  if (const char* reason = sizing_batch_unsupported(ac, m)) {
    *why = reason;
    return nullptr;
  }
  std::unique_ptr<DesignSpaceBatch> b(new DesignSpaceBatch);
  for (size_t k = 0; k < fields.size(); ++k) {
    const SampledField& sf = study.sampled[static_cast<size_t>(fields[k])];
    if (sf.field == nullptr || sf.field->type != FieldType::real) {
      *why = "sampled field " + sf.path + " (not a real number)";
      return nullptr;
    }
    const LaneOf l = lane_of(sf.path, p);
    if (!l.known) {
      *why = "sampled field " + sf.path;
      if (l.why != nullptr) *why += std::string(" with ") + l.why;
      return nullptr;
    }
    b->fields_.push_back({static_cast<int>(k), sf.field->range, l.lane, false});
    if (sf.path == "wind.speed_m_s" && l.lane >= 0) {
      b->fields_.push_back({static_cast<int>(k), sf.field->range,
                            static_cast<int>(MissionLane::headwind_return_m_s), true});
    }
  }
  const Air air = study_air(p);
  const std::array<double, kMissionLaneCount> mission_lanes = mission_lane_values(ac, m);
  const std::array<double, kSizingLaneCount> sizing_lanes = sizing_lane_values(ac);
  std::copy(mission_lanes.begin(), mission_lanes.end(), b->fixed_.begin());
  std::copy(sizing_lanes.begin(), sizing_lanes.end(), b->fixed_.begin() + kMissionLaneCount);
  b->design_ = sizing_batch_design(ac, m, p.sizing, air, gas_kg_per_L);
  // criteria.cpp evaluate_criteria: the constants that do not vary per sample.
  b->cruise_out_m_ = m.cruise_out_m;
  b->cruise_return_m_ = m.cruise_return_m;
  b->thrust_capacity_N_ = ac.rotor.count * ac.rotor.max_thrust_N;
  b->min_thrust_to_weight_ = p.requirements.min_thrust_to_weight;
  const FlightStudyParams& f = p.flight;
  b->hub_spacing_m_ = min_hub_spacing_m(ac.rotor.layout, ac.rotor.count, f.front_rotor_x_m,
                                        f.rear_rotor_x_m, f.wing_rotor_y_m, f.arm_length_m);
  b->max_volume_L_ = ac.storage.max_volume_L;
  b->usable_fraction_ = ac.storage.usable_fraction;
  b->landing_factor_ = 1.0 + p.requirements.landing_reserve_fraction;
  b->available_power_W_ = net_rated_power_W(ac.fuel_cell) + battery_max_power_W(ac.battery);
  const BatteryParams& bat = ac.battery;
  b->battery_usable_Wh_ =
      battery_capacity_Wh(bat) * (bat.initial_state_of_charge - (1.0 - bat.depth_of_discharge));
  b->has_wing_ = ac.wing.type != WingType::none;
  b->max_lift_coefficient_ = ac.wing.max_lift_coefficient;
  return b;
}

void DesignSpaceBatch::evaluate(const double* values, std::size_t stride, std::size_t n,
                                double* outputs, uint8_t* status, uint32_t* failures,
                                double* limit_state, double* margins,
                                std::vector<uint32_t>* scalar) const {
  // Sub-blocks small enough for the lanes, the loop's state and the results to stay in cache.
  constexpr std::size_t kSub = 512;
  constexpr int kMissionColumns = 13;
  constexpr int kColumns = kMissionColumns + 3;  // + closed, hydrogen loaded, tank volume
  thread_local std::vector<double> scratch;
  scratch.resize(kSub * (kLaneCount + kColumns + kSizingBatchWorkColumns + 1 + kMarginColumns));
  double* lane_store = scratch.data();
  double* column_store = lane_store + kSub * kLaneCount;
  double* work = column_store + kSub * kColumns;
  double* in_range = work + kSub * kSizingBatchWorkColumns;
  double* margin_scratch = in_range + kSub;

  for (std::size_t base = 0; base < n; base += kSub) {
    const std::size_t m = std::min(kSub, n - base);
    // Lanes: the sampled column itself, or a column of the fixed value (negated wind: its own).
    std::array<const double*, kLaneCount> lanes{};
    bind_lanes(fields_, fixed_, values, stride, base, m, lane_store, kSub, in_range, lanes);
    auto col = [&](int k) { return column_store + static_cast<std::size_t>(k) * kSub; };
    const SizingBatchColumns sc{
        col(0),
        {col(1), col(2), col(3), col(4), col(5), col(6), col(7), col(8), col(9), col(10), col(11),
         col(12), col(13)},
        col(14),
        col(15)};
    std::array<const double*, kMissionLaneCount> mission_lanes{};
    std::copy(lanes.begin(), lanes.begin() + kMissionLaneCount, mission_lanes.begin());
    const std::array<const double*, kSizingLaneCount> sizing_lanes{
        lanes[kMissionLaneCount + static_cast<int>(SizingLane::rotor_radius_m)],
        lanes[kMissionLaneCount + static_cast<int>(SizingLane::wing_area_m2)]};
    size_aircraft_batch(design_, mission_lanes, sizing_lanes, m, sc, work);

    // Outputs, criteria and the guard (judge_lanes.hpp: sample.cpp size_design, judge and
    // guard_finite, criteria.cpp) of the converged designs.
    const MissionBatchColumns& mc = sc.mission;
    auto out = [&](int k) { return outputs + static_cast<std::size_t>(k) * stride + base; };
    std::array<double*, kOutputCount> o{};
    for (int k = 0; k < kOutputCount; ++k) o[static_cast<std::size_t>(k)] = out(k);
    const double* speed = lanes[static_cast<int>(MissionLane::cruise_speed_m_s)];
    const double* head_out = lanes[static_cast<int>(MissionLane::headwind_out_m_s)];
    const double* head_ret = lanes[static_cast<int>(MissionLane::headwind_return_m_s)];
    const double* radius = sizing_lanes[static_cast<int>(SizingLane::rotor_radius_m)];
    const detail::JudgeSettings c{cruise_out_m_ > 0.0, cruise_return_m_ > 0.0,
                                  min_thrust_to_weight_ > 0.0, battery_usable_Wh_ > 0.0,
                                  has_wing_, thrust_capacity_N_, landing_factor_,
                                  min_thrust_to_weight_, available_power_W_, battery_usable_Wh_,
                                  max_lift_coefficient_};
    // Settings of the study (the same for every sample) enter through pick() (select.hpp).
    const bool spacing_finite = std::isfinite(hub_spacing_m_);
    const bool volume_limit = max_volume_L_ > 0.0;
    // The limit state into the caller's column, or into scratch (one store path: no branch).
    double* g_out = limit_state ? limit_state + base : work;
    // The margins into the caller's columns, or into scratch (one store path: no branch).
    const detail::MarginColumns mo = margins ? detail::margin_columns(margins + base, stride)
                                             : detail::margin_columns(margin_scratch, kSub);
    const double usable_fraction = usable_fraction_, spacing = hub_spacing_m_, v_max = max_volume_L_;
#pragma GCC ivdep
    for (std::size_t j = 0; j < m; ++j) {
      const double h_loaded = sc.hydrogen_loaded_kg[j];
      const double diameter = 2.0 * radius[j];
      const double rotor_margin = pick(spacing_finite, (spacing - diameter) / diameter, kNone);
      const double tank_margin = pick(volume_limit, (v_max - sc.tank_volume_L[j]) / v_max, kNone);
      const detail::LaneVerdict r = detail::judge_lane(
          c, {mc.flown[j] != 0.0, mc.mass_kg[j], mc.tank_system_kg[j], mc.hydrogen_kg[j],
              mc.energy_J[j], mc.hover_power_W[j], mc.cruise_power_W[j], mc.peak_power_W[j],
              mc.battery_energy_J[j], mc.duration_s[j], mc.max_battery_depletion_J[j],
              mc.cruise_lift_coefficient[j], mc.cruise_required_lift_coefficient[j], speed[j],
              head_out[j], head_ret[j], h_loaded, h_loaded * usable_fraction, tank_margin,
              rotor_margin, in_range[j] != 0.0});
      for (int k = 0; k < kOutputCount; ++k) {
        o[static_cast<std::size_t>(k)][j] = r.outputs[static_cast<std::size_t>(k)];
      }
      status[base + j] = static_cast<uint8_t>(r.status);
      failures[base + j] = r.failures;
      g_out[j] = r.limit_state;
      detail::store_margins(r, mo, j);
    }
    // The designs whose fixed point did not converge: size_design (size_aircraft's fallback).
    for (std::size_t j = 0; j < m; ++j) {
      if (sc.closed[j] == 0.0) scalar->push_back(static_cast<uint32_t>(base + j));
    }
  }
}

}  // namespace h2vtol
