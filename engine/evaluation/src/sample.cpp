#include "h2vtol/engine/evaluation/sample.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "h2vtol/engine/evaluation/criteria.hpp"
#include "h2vtol/engine/evaluation/design.hpp"
#include "h2vtol/engine/evaluation/hover_split.hpp"
#include "h2vtol/models/back_transition.hpp"
#include "h2vtol/models/constants.hpp"
#include "h2vtol/models/error.hpp"
#include "h2vtol/models/failure_flight.hpp"
#include "h2vtol/models/mission.hpp"
#include "h2vtol/models/storage.hpp"
#include "h2vtol/models/units.hpp"

namespace h2vtol {

namespace {

// The nominal design's tank as built, with the sample's storage values (GD, vessel per litre):
// gravimetric, eq. (59) for the loaded hydrogen; per_litre, the nominal vessel's volume.
TankSizing as_built_tank(const StorageParams& storage, const NominalDesign& design) {
  StorageParams s = storage;
  if (s.tank_model == TankModel::per_litre && s.tank_volume_L == 0.0) {
    s.tank_volume_L = design.sizing.masses.tank_volume_L;
  }
  return size_tank(s, design.hydrogen_loaded_kg);
}

}  // namespace

double flight_mass_kg(const AircraftParams& ac, const NominalDesign& design) {
  return fixed_mass_kg(ac) + as_built_tank(ac.storage, design).system_kg + design.mass_offset_kg;
}

namespace {

void set(SampleResult& r, Output o, double v) { r.outputs[static_cast<int>(o)] = v; }

// The criteria's margins as a sample stores them (stored_margin).
void set_margins(SampleResult& r, const CriteriaResult& c) {
  for (size_t k = 0; k < kMarginColumns; ++k) r.margins[k] = stored_margin(c.margin[k]);
}

// Outputs and success criteria (criteria.hpp) of the aircraft `ac` (as sized or built) of
// takeoff mass `mass_kg` carrying `hydrogen_loaded_kg` in `tank` that flew `mission`.
void judge(const ModelParams& p, const AircraftParams& ac, double mass_kg,
           double hydrogen_loaded_kg, const TankSizing& tank, const MissionResult& mission,
           SampleResult& r) {
  const double weight_N = mass_kg * kGravity_m_s2;
  const double used = mission.hydrogen_kg;
  const double usable = hydrogen_loaded_kg * ac.storage.usable_fraction;
  const double margin = usable - used * (1.0 + p.requirements.landing_reserve_fraction);
  const double t_w = ac.rotor.count * ac.rotor.max_thrust_N / weight_N;  // eq. 82
  const double tank_kg = tank.system_kg;
  const CriteriaResult criteria =
      evaluate_criteria(p, ac, hydrogen_loaded_kg, tank.volume_L, t_w, mission);
  r.failures = criteria.failures;
  r.limit_state = criteria.limit_state();
  set_margins(r, criteria);
  set(r, Output::takeoff_mass_kg, mass_kg);
  set(r, Output::hydrogen_loaded_kg, hydrogen_loaded_kg);
  set(r, Output::tank_mass_kg, tank_kg);
  set(r, Output::thrust_to_weight, t_w);
  if (!criteria.mission_flown) {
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
  if (r.failures != 0) r.status = SampleStatus::criteria_failed;
}

// The safety net of every sample: an output or limit state that is not a finite number (a model
// pushed beyond what its formulas survive) makes the sample model_not_finite with the failure
// bit non_finite, its non-finite outputs stored as 0: a results file never holds a NaN or inf.
void guard_finite(SampleResult& r, int outputs) {
  bool finite = std::isfinite(r.limit_state);
  for (int k = 0; k < outputs; ++k) {
    if (!std::isfinite(r.outputs[k])) {
      r.outputs[k] = 0.0;
      finite = false;
    }
  }
  if (finite) return;
  r.status = SampleStatus::model_not_finite;
  r.failures |= kFailNonFinite;
  r.limit_state = -1.0;
}

}  // namespace

SampleResult fly_design(const ModelParams& p, const NominalDesign& design, const Air& air) {
  SampleResult r;
  // The nominal design's sized components with the sample's as-built values.
  AircraftParams split;
  const AircraftParams ac = with_sized_components(hover_split_aircraft(p, split), design.sizing.aircraft);
  const TankSizing tank = as_built_tank(ac.storage, design);
  const double mass = flight_mass_kg(ac, design);  // eq. (66) with the as-built values
  const MissionResult mission = fly_mission(ac, p.mission, mass, air);
  judge(p, ac, mass, design.hydrogen_loaded_kg, tank, mission, r);
  guard_finite(r, kOutputCount);
  return r;
}

SampleResult size_design(const ModelParams& p, const Air& air, SizingResult* sizing) {
  return size_design(p, air, gas_kg_per_L(p.aircraft.storage), sizing);
}

SampleResult size_design(const ModelParams& p, const Air& air, double gas_kg_per_L,
                         SizingResult* sizing) {
  SampleResult r;
  SizingResult own;
  SizingResult& s = sizing ? *sizing : own;
  AircraftParams split;
  s = size_aircraft(hover_split_aircraft(p, split), p.mission, p.sizing, air, false, gas_kg_per_L);
  const TankSizing tank{s.masses.tank_volume_L, s.masses.tank_vessel_kg, s.masses.tank_system_kg};
  judge(p, s.aircraft, s.masses.total_kg, s.masses.hydrogen_kg, tank, s.mission, r);
  switch (s.status) {
    case SizingStatus::converged: break;
    case SizingStatus::no_closure:
      r.failures |= kFailSizing;
      r.status = SampleStatus::sizing_no_closure;
      break;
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
  if (r.failures & kFailSizing) r.limit_state = std::min(r.limit_state, -kMarginlessFailure);
  guard_finite(r, kOutputCount);
  return r;
}

SampleResult fly_transition(const ModelParams& p, const NominalDesign& design, uint64_t seed,
                            FailureSample* failure) {
  SampleResult r;
  ModelParams built = p;
  built.aircraft = with_sized_components(p.aircraft, design.sizing.aircraft);
  const double mass = flight_mass_kg(built.aircraft, design);  // eq. (66)
  TransitionFlight flight;
  TransitionParams tp;
  try {
    tp = transition_params(built, seed);
    const AircraftDynamicsParams model = flight_model(built, mass);
    if (failure) {
      // The failure drawn over the flown phases, the flight with it and its outcome
      // (models/failure_flight.hpp: landed needs a flown landing with the rotor out).
      const FailureStudyParams& fp = p.flight.failure;
      const FlightPhases phases = flight_phases(tp);
      validate(fp, phases);
      tp.failure = draw_motor_failure(fp, phases, failure->uniforms);
      const FailureFlight ff = simulate_failure_flight(
          model, tp, {fp.recovery_bank_deg * kDegToRad, fp.recovery_pitch_deg * kDegToRad});
      flight = ff.flight;
      failure->outputs[0] = ff.failed_rotor;
      failure->outputs[1] = ff.failure_time_s;
      failure->outputs[2] = static_cast<double>(static_cast<int>(ff.failure_phase));
      failure->outputs[3] = static_cast<double>(static_cast<int>(ff.outcome));
    } else {
      flight = simulate_transition_flight(model, tp);
    }
  } catch (const InputError&) {
    // Sampled values each within their field's range can still break a relation between fields
    // (transition.max_time_s < a sampled duration_s): recorded like a value out of range.
    return out_of_range_sample();
  }
  auto set_t = [&](TransitionOutput o, double v) { r.outputs[static_cast<int>(o)] = v; };
  set_t(TransitionOutput::takeoff_mass_kg, mass);
  CriteriaResult criteria;
  if (tp.phase != TransitionPhase::back) {  // the forward transition's outputs (else 0)
    const TransitionResult& t = flight.forward;
    set_t(TransitionOutput::time_to_cruise_s, t.time_to_cruise_s);
    set_t(TransitionOutput::transition_energy_Wh, t.energy_J / kJoulePerWh);
    set_t(TransitionOutput::altitude_loss_m, t.altitude_loss_m);
    set_t(TransitionOutput::altitude_gain_m, t.altitude_gain_m);
    set_t(TransitionOutput::max_pitch_deg, rad_to_deg(t.max_pitch_rad));
    set_t(TransitionOutput::saturation_time_s, t.saturation_time_s);
    set_t(TransitionOutput::final_airspeed_m_s, t.final_airspeed_m_s);
    set_t(TransitionOutput::max_bank_deg, rad_to_deg(t.max_bank_rad));
    set_t(TransitionOutput::max_heading_deviation_deg, rad_to_deg(t.max_heading_deviation_rad));
    set_t(TransitionOutput::max_track_deviation_m, t.max_track_deviation_m);
    set_t(TransitionOutput::min_wingborne_airspeed_m_s, t.min_wingborne_airspeed_m_s);
    set_t(TransitionOutput::max_airspeed_m_s, t.max_airspeed_m_s);
    criteria = evaluate_transition_criteria(tp, t);
  } else {
    criteria.margin.fill(std::numeric_limits<double>::infinity());
  }
  r.failures = criteria.failures;
  r.limit_state = criteria.limit_state();
  set_margins(r, criteria);
  int n_outputs = kTransitionOutputCount;
  if (tp.phase != TransitionPhase::forward) {
    const BackTransitionResult& b = flight.back;
    set_t(TransitionOutput::time_to_hover_s, b.time_to_hover_s);
    set_t(TransitionOutput::touchdown_sink_rate_m_s, b.touchdown_sink_rate_m_s);
    set_t(TransitionOutput::touchdown_ground_speed_m_s, b.touchdown_ground_speed_m_s);
    set_t(TransitionOutput::landing_altitude_loss_m, b.altitude_loss_m);
    set_t(TransitionOutput::landing_energy_Wh, b.energy_J / kJoulePerWh);
    set_t(TransitionOutput::landing_max_pitch_deg, rad_to_deg(b.max_pitch_rad));
    set_t(TransitionOutput::landing_max_bank_deg, rad_to_deg(b.max_bank_rad));
    set_t(TransitionOutput::landing_max_track_deviation_m, b.max_track_deviation_m);
    const CriteriaResult landing = evaluate_landing_criteria(tp, b);
    r.failures |= landing.failures;
    r.limit_state = std::min(r.limit_state, landing.limit_state());
    for (int k = 0; k < kLandingCriterionCount; ++k) {
      r.landing_margins[static_cast<size_t>(k)] = stored_margin(landing.margin[static_cast<size_t>(k)]);
    }
    n_outputs = kTransitionAllOutputCount;
  }
  if (r.failures != 0) r.status = SampleStatus::criteria_failed;
  guard_finite(r, n_outputs);
  return r;
}

SampleResult out_of_range_sample() {
  SampleResult r;
  r.status = SampleStatus::input_out_of_range;
  r.failures = kFailInput;
  r.limit_state = -1.0;
  return r;
}

}  // namespace h2vtol
