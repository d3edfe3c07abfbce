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

namespace h2vtol {
namespace {

constexpr double kNone = std::numeric_limits<double>::infinity();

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
                                double* limit_state, std::vector<uint32_t>* scalar) const {
  // Sub-blocks small enough for the lanes, the loop's state and the results to stay in cache.
  constexpr std::size_t kSub = 512;
  constexpr int kMissionColumns = 13;
  constexpr int kColumns = kMissionColumns + 3;  // + closed, hydrogen loaded, tank volume
  thread_local std::vector<double> scratch;
  scratch.resize(kSub * (kLaneCount + kColumns + kSizingBatchWorkColumns + 1));
  double* lane_store = scratch.data();
  double* column_store = lane_store + kSub * kLaneCount;
  double* work = column_store + kSub * kColumns;
  double* in_range = work + kSub * kSizingBatchWorkColumns;

  for (std::size_t base = 0; base < n; base += kSub) {
    const std::size_t m = std::min(kSub, n - base);
    // Lanes: the sampled column itself, or a column of the fixed value (negated wind: its own).
    std::array<const double*, kLaneCount> lanes{};
    for (int l = 0; l < kLaneCount; ++l) {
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

    // Outputs, criteria and the guard (sample.cpp size_design, judge and guard_finite,
    // criteria.cpp) of the converged designs.
    const MissionBatchColumns& mc = sc.mission;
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
    const double* radius = sizing_lanes[static_cast<int>(SizingLane::rotor_radius_m)];
    // Settings of the study (the same for every sample) enter through pick() (select.hpp).
    const bool out_leg = cruise_out_m_ > 0.0, ret_leg = cruise_return_m_ > 0.0;
    const bool tw_applies = min_thrust_to_weight_ > 0.0;
    const bool battery_positive = battery_usable_Wh_ > 0.0;
    const bool spacing_finite = std::isfinite(hub_spacing_m_);
    const bool volume_limit = max_volume_L_ > 0.0;
    // The limit state into the caller's column, or into scratch (one store path: no branch).
    double* g_out = limit_state ? limit_state + base : work;
    // The study's constants as locals (not re-read through `this` after each store).
    const double thrust_capacity_N = thrust_capacity_N_, usable_fraction = usable_fraction_,
                 landing_factor = landing_factor_, min_tw = min_thrust_to_weight_,
                 available_W = available_power_W_, battery_usable_Wh = battery_usable_Wh_,
                 cl_max = max_lift_coefficient_, spacing = hub_spacing_m_,
                 v_max = max_volume_L_;
    const bool has_wing = has_wing_;
#pragma GCC ivdep
    for (std::size_t j = 0; j < m; ++j) {
      const bool flown = mc.flown[j] != 0.0;
      const double mass = mc.mass_kg[j];
      const double h_loaded = sc.hydrogen_loaded_kg[j];
      const double weight = mass * kGravity_m_s2;
      const double used = mc.hydrogen_kg[j];
      const double usable = h_loaded * usable_fraction;
      const double margin_kg = usable - used * landing_factor;
      const double t_w = thrust_capacity_N / weight;  // eq. 82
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
      const double diameter = 2.0 * radius[j];
      const double rotor_margin = pick(spacing_finite, (spacing - diameter) / diameter, kNone);
      const double tank_margin = pick(volume_limit, (v_max - sc.tank_volume_L[j]) / v_max, kNone);
      const double hydrogen_if_flown =
          usable > 0.0 ? margin_kg / usable : (margin_kg < 0.0 ? -1.0 : 0.0);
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
      double g = min_of(min_of(min_of(min_of(kNone, hydrogen), power), battery), tw);
      g = min_of(min_of(min_of(min_of(g, stall), ground), tank_margin), rotor_margin);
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
    // The designs whose fixed point did not converge: size_design (size_aircraft's fallback).
    for (std::size_t j = 0; j < m; ++j) {
      if (sc.closed[j] == 0.0) scalar->push_back(static_cast<uint32_t>(base + j));
    }
  }
}

}  // namespace h2vtol
