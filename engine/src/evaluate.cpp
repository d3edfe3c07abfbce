#include "h2vtol/engine/evaluate.hpp"

#include <algorithm>

#include "h2vtol/engine/flight.hpp"
#include "h2vtol/models/constants.hpp"
#include "h2vtol/models/error.hpp"
#include "h2vtol/models/mission.hpp"
#include "h2vtol/models/storage.hpp"

namespace h2vtol {

std::string_view output_name(int o) {
  static constexpr std::string_view kNames[kOutputCount] = {
      "takeoff_mass_kg", "hydrogen_loaded_kg", "hydrogen_used_kg",       "hydrogen_margin_kg",
      "mission_energy_Wh", "hover_power_W",    "cruise_power_W",         "peak_power_W",
      "battery_energy_used_Wh", "thrust_to_weight", "tank_mass_kg",      "mission_time_min"};
  return kNames[o];
}

std::string_view output_unit(int o) {
  static constexpr std::string_view kUnits[kOutputCount] = {"kg", "kg", "kg", "kg", "Wh", "W",
                                                            "W",  "W",  "Wh", "-",  "kg", "min"};
  return kUnits[o];
}

std::string_view status_name(int s) {
  static constexpr std::string_view kNames[kStatusCount] = {
      "success", "criteria_failed", "sizing_max_iterations", "sizing_diverged",
      "mission_infeasible", "input_out_of_range"};
  return kNames[s];
}

std::string_view failure_bit_name(int bit) {
  static constexpr std::string_view kNames[kFailureBitCount] = {
      "hydrogen", "power", "battery_energy", "thrust_to_weight", "stall",
      "wind",     "sizing", "input_out_of_range", "fuel_cell_curve",
      "transition_altitude_loss", "transition_pitch", "transition_saturation",
      "transition_not_reached", "transition_diverged"};
  return kNames[bit];
}

namespace {

void set(SampleResult& r, Output o, double v) { r.outputs[static_cast<int>(o)] = v; }

// Outputs and success criteria of an aircraft of takeoff mass `mass_kg` carrying
// `hydrogen_loaded_kg` that flew `mission`.
void judge(const ModelParams& p, double mass_kg, double hydrogen_loaded_kg, double tank_kg,
           const MissionResult& mission, SampleResult& r) {
  const double weight_N = mass_kg * kGravity_m_s2;
  const double used = mission.hydrogen_kg;
  const double usable = hydrogen_loaded_kg * p.aircraft.storage.usable_fraction;
  const double margin = usable - used * (1.0 + p.requirements.landing_reserve_fraction);
  const double t_w = p.aircraft.rotor.count * p.aircraft.rotor.max_thrust_N / weight_N;  // eq. 82
  set(r, Output::takeoff_mass_kg, mass_kg);
  set(r, Output::hydrogen_loaded_kg, hydrogen_loaded_kg);
  set(r, Output::tank_mass_kg, tank_kg);
  set(r, Output::thrust_to_weight, t_w);
  if (t_w < p.requirements.min_thrust_to_weight) r.failures |= kFailThrustToWeight;
  if (mission.status != MissionStatus::ok) {
    r.failures |= kFailWind;
    r.status = SampleStatus::mission_infeasible;
    return;
  }
  set(r, Output::hydrogen_used_kg, used);
  set(r, Output::hydrogen_margin_kg, margin);
  set(r, Output::mission_energy_Wh, mission.energy_J / kJoulePerWh);
  set(r, Output::hover_power_W, mission.hover_power_W);
  set(r, Output::cruise_power_W, mission.cruise_power_W);
  set(r, Output::peak_power_W, mission.peak_power_W);
  set(r, Output::battery_energy_used_Wh, mission.battery_energy_J / kJoulePerWh);
  set(r, Output::mission_time_min, mission.duration_s / 60.0);
  if (margin < 0.0) r.failures |= kFailHydrogen;
  if (!mission.power_sufficient) r.failures |= kFailPower;
  if (!mission.battery_sufficient) r.failures |= kFailBatteryEnergy;
  if (!mission.fuel_cell_curve_sufficient) r.failures |= kFailFuelCellCurve;
  const bool loiter_flown = p.mission.loiter_mode == LoiterMode::cruise_min_power && p.mission.loiter_s > 0.0;
  if (mission.cruise_wing.stalled || (loiter_flown && mission.loiter_wing.stalled)) {
    r.failures |= kFailStall;
  }
  if (r.failures != 0 && r.status == SampleStatus::success) r.status = SampleStatus::criteria_failed;
}

}  // namespace

NominalDesign size_nominal(const ModelParams& params) {
  if (params.flight.transition_model == TransitionModel::simulated) {
    // Segment 2 at the simulated transition of the nominal design; the flights keep that power.
    Study s;
    static_cast<ModelParams&>(s) = params;
    const SizedDesign sized = size_with_simulated_transition(s);
    NominalDesign d{sized.study, sized.result, sized.result.masses.hydrogen_kg};
    d.params.flight.transition_model = TransitionModel::hover_power;  // power now fixed in mission
    return d;
  }
  NominalDesign d{params, size_aircraft(params.aircraft, params.mission, params.sizing,
                                        study_air(params)),
                  0.0};
  d.hydrogen_loaded_kg = d.sizing.masses.hydrogen_kg;
  return d;
}

SampleResult fly_design(const ModelParams& p, const NominalDesign& design, const Air& air) {
  SampleResult r;
  const double tank_kg =
      tank_system_mass_kg(design.hydrogen_loaded_kg, p.aircraft.storage.gravimetric_density);
  const double mass = fixed_mass_kg(p.aircraft) + tank_kg;  // eq. (66) with the as-built values
  const MissionResult mission = fly_mission(p.aircraft, p.mission, mass, air);
  judge(p, mass, design.hydrogen_loaded_kg, tank_kg, mission, r);
  return r;
}

SampleResult size_design(const ModelParams& p, const Air& air) {
  SampleResult r;
  const SizingResult s = size_aircraft(p.aircraft, p.mission, p.sizing, air, false);
  judge(p, s.masses.total_kg, s.masses.hydrogen_kg, s.masses.tank_system_kg, s.mission, r);
  switch (s.status) {
    case SizingStatus::converged: break;
    case SizingStatus::infeasible: r.status = SampleStatus::mission_infeasible; break;
    case SizingStatus::max_iterations:
      r.failures |= kFailSizing;
      r.status = SampleStatus::sizing_max_iterations;
      break;
    case SizingStatus::diverged:
      r.failures |= kFailSizing;
      r.status = SampleStatus::sizing_diverged;
      break;
  }
  return r;
}

std::string_view transition_output_name(int o) {
  static constexpr std::string_view kNames[kTransitionOutputCount] = {
      "takeoff_mass_kg", "time_to_cruise_s", "transition_energy_Wh", "altitude_loss_m",
      "altitude_gain_m", "max_pitch_deg",    "saturation_time_s",    "final_airspeed_m_s"};
  return kNames[o];
}

std::string_view transition_output_unit(int o) {
  static constexpr std::string_view kUnits[kTransitionOutputCount] = {"kg", "s", "Wh", "m",
                                                                      "m",  "deg", "s", "m/s"};
  return kUnits[o];
}

SampleResult fly_transition(const ModelParams& p, const NominalDesign& design, uint64_t seed) {
  SampleResult r;
  const double tank_kg =
      tank_system_mass_kg(design.hydrogen_loaded_kg, p.aircraft.storage.gravimetric_density);
  const double mass = fixed_mass_kg(p.aircraft) + tank_kg;  // eq. (66) with the as-built values
  TransitionResult t;
  try {
    t = simulate_transition(flight_model(p, mass), transition_params(p, seed));
  } catch (const InputError&) {
    // Sampled values each within their field's range can still break a relation between fields
    // (transition.max_time_s < a sampled duration_s): recorded like a value out of range.
    return out_of_range_sample();
  }
  auto set_t = [&](TransitionOutput o, double v) { r.outputs[static_cast<int>(o)] = v; };
  set_t(TransitionOutput::takeoff_mass_kg, mass);
  set_t(TransitionOutput::time_to_cruise_s, t.time_to_cruise_s);
  set_t(TransitionOutput::transition_energy_Wh, t.energy_J / kJoulePerWh);
  set_t(TransitionOutput::altitude_loss_m, t.altitude_loss_m);
  set_t(TransitionOutput::altitude_gain_m, t.altitude_gain_m);
  set_t(TransitionOutput::max_pitch_deg, t.max_pitch_rad * 180.0 / 3.14159265358979323846);
  set_t(TransitionOutput::saturation_time_s, t.saturation_time_s);
  set_t(TransitionOutput::final_airspeed_m_s, t.final_airspeed_m_s);
  if (t.failures & kTransitionAltitude) r.failures |= kFailTransitionAltitude;
  if (t.failures & kTransitionPitch) r.failures |= kFailTransitionPitch;
  if (t.failures & kTransitionSaturation) r.failures |= kFailTransitionSaturation;
  if (t.failures & kTransitionNotReached) r.failures |= kFailTransitionNotReached;
  if (t.failures & kTransitionDiverged) r.failures |= kFailTransitionDiverged;
  if (r.failures != 0) r.status = SampleStatus::criteria_failed;
  return r;
}

SampleResult out_of_range_sample() {
  SampleResult r;
  r.status = SampleStatus::input_out_of_range;
  r.failures = kFailInput;
  return r;
}

}  // namespace h2vtol
