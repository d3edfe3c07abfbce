#include "h2vtol/engine/evaluation/design.hpp"

#include <algorithm>
#include <cmath>
#include <complex>
#include <cstdio>
#include <vector>

#include "h2vtol/engine/evaluation/criteria.hpp"
#include "h2vtol/engine/evaluation/hover_split.hpp"
#include "h2vtol/engine/evaluation/sample.hpp"
#include "h2vtol/engine/study/fields.hpp"
#include "h2vtol/models/constants.hpp"
#include "h2vtol/models/controls.hpp"
#include "h2vtol/models/error.hpp"
#include "h2vtol/models/mass.hpp"
#include "h2vtol/models/metrics.hpp"
#include "h2vtol/models/storage.hpp"
#include "h2vtol/models/units.hpp"
#include "h2vtol/models/wing.hpp"

namespace h2vtol {

std::vector<std::string> design_warnings(const SizingResult& r) {
  std::vector<std::string> out;
  const WingParams& w = r.aircraft.wing;
  const WingFlight& cruise = r.mission.cruise_wing;
  if (w.type != WingType::none && w.lift_coefficient_mode == LiftCoefficientMode::fixed &&
      r.mission.status == MissionStatus::ok && std::abs(cruise.lift_to_weight - 1.0) > 0.05) {
    const double weight = r.masses.total_kg * kGravity_m_s2;
    char buf[400];
    std::snprintf(buf, sizeof buf,
                  "wing.lift_coefficient_mode = \"fixed\": C_L %.3g gives %.1f N of lift in "
                  "cruise against a weight of %.1f N (L/W %.3f; L = W needs C_L %.3g); set "
                  "wing.lift_coefficient_mode = \"required\" for C_L from L = W",
                  cruise.lift_coefficient, cruise.lift_N, weight, cruise.lift_to_weight,
                  cruise.required_lift_coefficient);
    out.emplace_back(buf);
  }
  return out;
}

std::string failed_criteria(const CriteriaResult& criteria) {
  std::string out;
  for (int k = 0; k < kCriterionCount; ++k) {
    if (!criteria.ok(static_cast<Criterion>(k))) {
      if (!out.empty()) out += ", ";
      out += criterion_name(k);
    }
  }
  return out;
}

AircraftDynamicsParams flight_model(const ModelParams& p, double mass_kg) {
  validate_six_dof_rotor_count(p.aircraft.rotor.count);
  const FlightStudyParams& f = p.flight;
  AircraftDynamicsParams m;
  m.body.mass_kg = mass_kg;
  m.body.inertia_kg_m2 = diagonal_inertia_tensor(mass_kg, p.aircraft.inertia) * f.inertia_scale;  // eq. (2)
  const double density = study_air(p).density_kg_m3;
  const double disk_area = kPi * p.aircraft.rotor.radius_m * p.aircraft.rotor.radius_m;
  const double torque_coefficient =
      f.torque_coefficient != 0.0
          ? f.torque_coefficient
          : derived_torque_coefficient(p.aircraft.rotor.max_thrust_N, density, disk_area,
                                       p.aircraft.rotor.figure_of_merit,
                                       p.aircraft.rotor.tip_speed_m_s);
  if (f.torque_coefficient == 0.0 && !contains(kTorqueCoefficientRange, torque_coefficient)) {
    char buf[320];
    std::snprintf(buf, sizeof buf,
                  "rotor.torque_coefficient = 0 derives C_Q = sqrt(T_max / (2 rho A)) / (FM V_tip) "
                  "= %.4g from the rotor (rotor.max_thrust_N, radius_m, figure_of_merit, "
                  "tip_speed_m_s), outside [0, %g]: set rotor.torque_coefficient",
                  torque_coefficient, kTorqueCoefficientRange.max);
    throw InputError("rotor.torque_coefficient", buf);
  }
  m.geometry = seed_layout(f.front_rotor_x_m, f.rear_rotor_x_m, f.wing_rotor_y_m,
                           p.aircraft.rotor.radius_m, torque_coefficient);
  for (RotorGeometry& r : m.geometry.rotors) {
    r.position_m -= Eigen::Vector3d(f.cg_offset_x_m, f.cg_offset_y_m, 0.0);  // r_i from the CG
  }
  const WingParams& w = p.aircraft.wing;
  m.aero = {w.area_m2,
            w.span_m,
            f.mean_chord_m > 0.0 ? f.mean_chord_m : w.area_m2 / w.span_m,
            w.zero_lift_coefficient,
            lift_curve_slope_per_rad(aspect_ratio(w.span_m, w.area_m2)),  // eq. (15)
            w.zero_lift_drag_coefficient,
            induced_drag_factor(w),  // eq. (17)
            f.roll_moment_beta,
            f.pitch_moment_alpha,
            f.yaw_moment_beta};
  m.aero.max_lift_coefficient = w.max_lift_coefficient;
  m.aero.pitch_moment_zero = f.pitch_moment_zero;
  m.aero.elevator_pitch_moment_per_rad = f.elevator_pitch_moment_per_rad;
  m.aero.elevator_max_rad =
      f.elevator_pitch_moment_per_rad != 0.0 ? f.elevator_max_deg * kDegToRad : 0.0;
  // Rate damping: given, or (0) estimated from the geometry (controls.hpp).
  m.aero.roll_damping =
      f.roll_damping != 0.0 ? f.roll_damping : estimated_roll_damping(m.aero.lift_slope_per_rad);
  m.aero.pitch_damping = f.pitch_damping != 0.0
                             ? f.pitch_damping
                             : estimated_pitch_damping(m.aero.pitch_moment_alpha, f.tail_arm_m,
                                                       m.aero.mean_chord_m);
  m.aero.yaw_damping = f.yaw_damping != 0.0
                           ? f.yaw_damping
                           : estimated_yaw_damping(m.aero.yaw_moment_beta, f.tail_arm_m,
                                                   m.aero.span_m);
  m.aero.side_force_beta = f.side_force_beta != 0.0
                               ? f.side_force_beta
                               : estimated_side_force_beta(m.aero.yaw_moment_beta, f.tail_arm_m,
                                                           m.aero.span_m);
  m.aero.aileron_roll_moment_per_rad = f.aileron_roll_moment_per_rad;
  m.aero.aileron_yaw_moment_per_rad = f.aileron_yaw_moment_per_rad;
  m.aero.aileron_max_rad = f.aileron_roll_moment_per_rad != 0.0 ? f.aileron_max_deg * kDegToRad : 0.0;
  m.aero.rudder_yaw_moment_per_rad = f.rudder_yaw_moment_per_rad;
  m.aero.rudder_roll_moment_per_rad = f.rudder_roll_moment_per_rad;
  m.aero.rudder_max_rad = f.rudder_yaw_moment_per_rad != 0.0 ? f.rudder_max_deg * kDegToRad : 0.0;
  m.max_differential_tilt_rad = f.max_differential_tilt_deg * kDegToRad;
  m.density_kg_m3 = density;
  m.rotor_disk_area_m2 = disk_area;
  m.max_thrust_N = p.aircraft.rotor.max_thrust_N;
  m.figure_of_merit = p.aircraft.rotor.figure_of_merit;
  m.motor_efficiency = p.aircraft.rotor.motor_efficiency;
  m.avionics_power_W = p.aircraft.avionics_power_W;
  validate(m);
  return m;
}

TransitionParams transition_params(const ModelParams& p, uint64_t turbulence_seed) {
  const FlightStudyParams& f = p.flight;
  TransitionParams t;
  t.schedule = f.schedule == TiltScheduleChoice::linear ? TiltSchedule::linear : TiltSchedule::smoothstep;
  t.duration_s = f.duration_s;
  t.max_tilt_rad = f.max_tilt_deg * kDegToRad;
  t.target_airspeed_m_s = f.target_airspeed_m_s > 0.0 ? f.target_airspeed_m_s : p.mission.cruise_speed_m_s;
  t.step_s = f.step_s;
  t.max_time_s = f.max_time_s;
  t.altitude_m = f.altitude_m;
  t.speed_tolerance = f.speed_tolerance;
  t.hold_s = f.hold_s;
  t.max_altitude_loss_m = f.max_altitude_loss_m;
  t.max_pitch_rad = f.max_pitch_deg * kDegToRad;
  t.max_saturation_time_s = f.max_saturation_time_s;
  t.saturation_criterion = f.saturation_criterion;
  t.max_bank_rad = f.max_bank_deg * kDegToRad;
  t.max_heading_deviation_rad = f.max_heading_deviation_deg * kDegToRad;
  t.max_track_deviation_m = f.max_track_deviation_m;
  t.min_airspeed_stall_ratio = f.min_airspeed_stall_ratio;
  t.max_airspeed_ratio = f.max_airspeed_ratio;
  t.max_time_to_cruise_s = f.max_time_to_cruise_s;
  // The aircraft heads north: a wind from the relative bearing b comes from heading b.
  t.wind = steady_wind_from(f.wind_speed_m_s, f.wind_from_deg * kDegToRad);
  t.gust.amplitude_m_s = f.gust_amplitude_m_s;
  t.gust.start_s = f.gust_start_s;
  t.gust.duration_s = f.gust_duration_s;
  t.gust.direction_ned = f.gust_axis == GustAxis::vertical       ? Eigen::Vector3d(0, 0, -1)  // up
                         : f.gust_axis == GustAxis::longitudinal ? Eigen::Vector3d(-1, 0, 0)  // head-on
                                                                 : Eigen::Vector3d(0, 1, 0);  // from the left
  t.turbulence = f.turbulence_wind_at_20ft_m_s > 0.0;
  if (t.turbulence) t.dryden = dryden_low_altitude(f.altitude_m, f.turbulence_wind_at_20ft_m_s);
  t.turbulence_seed = turbulence_seed;
  t.gains.control_rate_Hz = f.control_rate_Hz;
  t.hover_hold_s = f.hover_hold_s;
  t.cruise_hold_s = f.cruise_hold_s;
  t.phase = f.phase;
  t.landing = f.landing;
  validate(t);
  validate(t.landing);
  return t;
}

SizedDesign size_with_simulated_transition(const Study& study, TransitionResult* last, int* passes) {
  Study s = study;
  s.flight.transition_model = TransitionModel::hover_power;
  SizedDesign d = size_study(s);
  TransitionResult tr;
  int n = 0;
  for (; n < 10 && d.result.status == SizingStatus::converged; ++n) {
    ModelParams built = s;
    built.aircraft = d.result.aircraft;  // the sized components (thrust limit)
    const AircraftDynamicsParams model = flight_model(built, d.result.masses.total_kg);
    tr = simulate_transition(model, transition_params(s, static_cast<uint64_t>(s.run.seed)));
    const double t = tr.time_to_cruise_s;  // >= transition.duration_s > 0
    s.mission.climb_transition_s = t;
    // E / t > 0 (hover power at least); the floor only keeps it from reading as "not set" (0).
    s.mission.transition_power_W = std::max(tr.energy_J / t, 1e-6);
    s.mission.climb_rate_m_s = 0.0;
    const double before = d.result.masses.total_kg;
    d = size_study(s);
    if (std::abs(d.result.masses.total_kg - before) < s.sizing.tolerance_kg) {
      ++n;
      break;
    }
  }
  d.study.flight.transition_model = TransitionModel::simulated;
  if (last) *last = tr;
  if (passes) *passes = n;
  return d;
}

FlightDesign size_for_flight(const Study& study) {
  FlightDesign fd;
  if (study.flight.transition_model == TransitionModel::simulated) {
    fd.sized = size_with_simulated_transition(study, &fd.transition_result, &fd.transition_passes);
    fd.transition_simulated = true;
  } else {
    fd.sized = size_study(study);
  }
  if (fd.sized.result.status != SizingStatus::converged) {
    throw DesignNotSized(study.source_path + ": the design does not size (status " +
                     std::string(sizing_status_name(fd.sized.result.status)) +
                     "); `h2vtol size` shows why");
  }
  ModelParams built = fd.sized.study;
  built.aircraft = fd.sized.result.aircraft;  // the sized components (thrust limit)
  fd.model = flight_model(built, fd.sized.result.masses.total_kg);
  fd.transition = transition_params(fd.sized.study, static_cast<uint64_t>(study.run.seed));
  return fd;
}

SizedDesign size_study(const Study& study) {
  if (study.flight.transition_model == TransitionModel::simulated) {
    return size_with_simulated_transition(study);
  }
  AircraftParams split;
  SizedDesign d{study,
                size_aircraft(hover_split_aircraft(study, split), study.mission, study.sizing,
                              study_air(study)),
                {}};
  d.checks = check_design(study, d.result);
  return d;
}

namespace {

// Segment 2 of `p`'s mission at the simulated transition of `aircraft` at `mass_kg` (its mean
// power over its time to cruise), as the sizing does (size_with_simulated_transition).
TransitionResult simulate_segment_2(ModelParams& p, const AircraftParams& aircraft, double mass_kg) {
  ModelParams built = p;
  built.aircraft = aircraft;
  const TransitionResult tr = simulate_transition(
      flight_model(built, mass_kg), transition_params(p, static_cast<uint64_t>(p.run.seed)));
  p.mission.climb_transition_s = tr.time_to_cruise_s;
  p.mission.transition_power_W = std::max(tr.energy_J / tr.time_to_cruise_s, 1e-6);
  p.mission.climb_rate_m_s = 0.0;
  p.flight.transition_model = TransitionModel::hover_power;  // power now fixed in the mission
  return tr;
}

}  // namespace

AsBuiltDesign analyze_as_built(const Study& study) {
  AsBuiltDesign d;
  d.study = study;
  const Air air = study_air(study);
  if (study.flight.transition_model == TransitionModel::simulated) {
    const AsBuiltAircraft b =
        resolve_as_built(study.aircraft, study.as_built, study.mission, air);
    d.transition_result = simulate_segment_2(d.study, b.aircraft, b.takeoff_mass_kg);
    d.transition_simulated = true;
  }
  AircraftParams split;
  d.analysis = analyze_aircraft(hover_split_aircraft(d.study, split), d.study.as_built,
                                d.study.mission, air);
  const FixedAircraftAnalysis& a = d.analysis;
  d.criteria = evaluate_criteria(d.study, a.built.aircraft, a.built.hydrogen_kg,
                                 a.built.tank_volume_L, a.thrust_to_weight, a.mission);
  if (d.transition_simulated) d.study.flight.transition_model = TransitionModel::simulated;
  return d;
}

double predicted_value(const FixedAircraftAnalysis& a, PublishedQuantity q) {
  switch (q) {
    case PublishedQuantity::none: return 0.0;
    case PublishedQuantity::hover_endurance_s: return a.hover.endurance_s;
    case PublishedQuantity::loiter_endurance_s: return a.loiter.endurance_s;
    case PublishedQuantity::cruise_endurance_s: return a.cruise.endurance_s;
    case PublishedQuantity::cruise_range_m: return a.cruise.range_m;
    case PublishedQuantity::best_range_m: return a.best_range.range_m;
  }
  return 0.0;
}

std::string published_quantity_name(PublishedQuantity q) {
  // The field table's choice names (fields.cpp), in the enum's order.
  return std::string(find_field("published.quantity")->choices[static_cast<size_t>(q)]);
}

Study as_built_study(const SizedDesign& design) {
  Study s = design.study;
  const SizingResult& r = design.result;
  FuelCellParams& fc = s.aircraft.fuel_cell;
  fc.sizing = FuelCellSizing::given;
  fc.rated_power_W = r.aircraft.fuel_cell.rated_power_W;
  fc.cell_area_cm2 = r.aircraft.fuel_cell.cell_area_cm2;
  s.aircraft.battery.sizing = BatterySizing::given;
  s.aircraft.battery.mass_kg = r.aircraft.battery.mass_kg;
  s.aircraft.storage.tank_volume_L = r.masses.tank_volume_L;
  s.as_built.takeoff_mass_kg = r.masses.total_kg;
  s.as_built.hydrogen_kg = r.masses.hydrogen_kg;
  s.as_built.tank_vessel_kg = r.masses.tank_vessel_kg;
  if (s.run.kind == StudyKind::reliability || s.run.kind == StudyKind::transition) {
    s.run.nominal_design = NominalDesignChoice::as_built;
  }
  for (const char* path : {"fuel_cell.sizing", "fuel_cell.rated_power_W", "fuel_cell.cell_area_cm2",
                           "battery.sizing", "battery.mass_kg", "storage.tank_volume_L",
                           "as_built.takeoff_mass_kg", "as_built.hydrogen_kg",
                           "as_built.tank_vessel_kg", "study.nominal_design"}) {
    s.fields_set.emplace_back(path);
  }
  return s;
}

namespace {

// The nominal design as built: its mission flown at the takeoff mass, the weighed mass's
// difference from the parts kept as an offset for the flights.
NominalDesign as_built_nominal(const ModelParams& params) {
  NominalDesign d{params, {}, 0.0};
  const Air air = study_air(params);
  AircraftParams split;
  AsBuiltAircraft b =
      resolve_as_built(hover_split_aircraft(params, split), params.as_built, params.mission, air);
  if (params.flight.transition_model == TransitionModel::simulated) {
    simulate_segment_2(d.params, b.aircraft, b.takeoff_mass_kg);
  }
  SizingResult& s = d.sizing;
  s.status = SizingStatus::converged;
  s.closure = SizingClosure::none;
  s.fixed_point = FixedPointStatus::converged;
  s.infeasibility = MissionInfeasibility::none;
  s.iterations = 0;
  s.mass_history_kg = {};
  s.masses = b.parts;
  s.masses.total_kg = b.takeoff_mass_kg;  // as weighed (the parts' sum when not weighed)
  s.aircraft = b.aircraft;
  s.mission = fly_mission(b.aircraft, d.params.mission, b.takeoff_mass_kg, air);
  s.metrics = compute_metrics(b.aircraft, b.takeoff_mass_kg, b.hydrogen_kg, s.mission, air);
  s.hydrogen_required_kg = s.mission.hydrogen_with_reserve_kg / b.aircraft.storage.usable_fraction;
  if (s.mission.status != MissionStatus::ok) {
    s.status = SizingStatus::infeasible;
    s.infeasibility = s.mission.reason;
  }
  d.hydrogen_loaded_kg = b.hydrogen_kg;
  // The parts' sum the flights form (sample.cpp) at the nominal values.
  const double parts = flight_mass_kg(with_sized_components(d.params.aircraft, b.aircraft), d);
  d.mass_offset_kg = b.takeoff_mass_kg - parts;
  return d;
}

}  // namespace

NominalDesign size_nominal(const ModelParams& params) {
  if (params.run.nominal_design == NominalDesignChoice::as_built) return as_built_nominal(params);
  if (params.flight.transition_model == TransitionModel::simulated) {
    // Segment 2 at the simulated transition of the nominal design; the flights keep that power.
    Study s;
    static_cast<ModelParams&>(s) = params;
    const SizedDesign sized = size_with_simulated_transition(s);
    NominalDesign d{sized.study, sized.result, sized.result.masses.hydrogen_kg};
    d.params.flight.transition_model = TransitionModel::hover_power;  // power now fixed in mission
    return d;
  }
  AircraftParams split;
  NominalDesign d{params, size_aircraft(hover_split_aircraft(params, split), params.mission,
                                        params.sizing, study_air(params)),
                  0.0};
  d.hydrogen_loaded_kg = d.sizing.masses.hydrogen_kg;
  return d;
}

}  // namespace h2vtol
