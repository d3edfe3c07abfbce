// Each fact declared once. A study's defaults are the models' defaults: default_study() equals
// the default-constructed parameter structs field by field (and the 6-DOF model and transition
// built from it equal AircraftDynamicsParams{} and TransitionParams{} where the mapping is one
// to one). The field table's range of a field that lands in a model is the range that model's
// validator checks, and a model's InputError carries the field it is about, which the study
// loader turns into the file and line where that field was set.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <string>
#include <tuple>
#include <vector>

#include "h2vtol/engine/evaluation/design.hpp"
#include "h2vtol/engine/study/fields.hpp"
#include "h2vtol/engine/study/study.hpp"
#include "h2vtol/models/controls.hpp"
#include "h2vtol/models/error.hpp"

namespace h2vtol {
namespace {

// ---------------------------------------------------------------------------------------------
// Defaults

TEST(Defaults, StudyAircraftIsTheModelsDefaultAircraft) {
  const Study s = default_study();
  const AircraftParams& a = s.aircraft;

  const MassParams mass{};
  EXPECT_EQ(a.mass.airframe_kg, mass.airframe_kg);
  EXPECT_EQ(a.mass.avionics_kg, mass.avionics_kg);
  EXPECT_EQ(a.mass.payload_kg, mass.payload_kg);

  const InertiaParams inertia{};
  EXPECT_EQ(a.inertia.radius_of_gyration_x_m, inertia.radius_of_gyration_x_m);
  EXPECT_EQ(a.inertia.radius_of_gyration_y_m, inertia.radius_of_gyration_y_m);
  EXPECT_EQ(a.inertia.radius_of_gyration_z_m, inertia.radius_of_gyration_z_m);

  const RotorParams rotor{};
  EXPECT_EQ(a.rotor.count, rotor.count);
  EXPECT_EQ(a.rotor.radius_m, rotor.radius_m);
  EXPECT_EQ(a.rotor.figure_of_merit, rotor.figure_of_merit);
  EXPECT_EQ(a.rotor.motor_efficiency, rotor.motor_efficiency);
  EXPECT_EQ(a.rotor.propulsive_efficiency, rotor.propulsive_efficiency);
  EXPECT_EQ(a.rotor.max_thrust_N, rotor.max_thrust_N);

  const WingParams wing{};
  EXPECT_EQ(a.wing.area_m2, wing.area_m2);
  EXPECT_EQ(a.wing.span_m, wing.span_m);
  EXPECT_EQ(a.wing.zero_lift_drag_coefficient, wing.zero_lift_drag_coefficient);
  EXPECT_EQ(a.wing.induced_drag_model, wing.induced_drag_model);
  EXPECT_EQ(a.wing.induced_drag_factor, wing.induced_drag_factor);
  EXPECT_EQ(a.wing.oswald_efficiency, wing.oswald_efficiency);
  EXPECT_EQ(a.wing.max_lift_coefficient, wing.max_lift_coefficient);
  EXPECT_EQ(a.wing.zero_lift_coefficient, wing.zero_lift_coefficient);
  EXPECT_EQ(a.wing.lift_coefficient_mode, wing.lift_coefficient_mode);
  EXPECT_EQ(a.wing.cruise_lift_coefficient, wing.cruise_lift_coefficient);

  const FuelCellParams fc{};
  EXPECT_EQ(a.fuel_cell.model, fc.model);
  EXPECT_EQ(a.fuel_cell.efficiency, fc.efficiency);
  EXPECT_EQ(a.fuel_cell.rated_power_W, fc.rated_power_W);
  EXPECT_EQ(a.fuel_cell.mass_kg, fc.mass_kg);
  EXPECT_EQ(a.fuel_cell.specific_power_W_kg, fc.specific_power_W_kg);
  EXPECT_EQ(a.fuel_cell.basis, fc.basis);
  EXPECT_EQ(a.fuel_cell.curve.open_circuit_V, fc.curve.open_circuit_V);
  EXPECT_EQ(a.fuel_cell.curve.tafel_V, fc.curve.tafel_V);
  EXPECT_EQ(a.fuel_cell.curve.resistance_ohm_cm2, fc.curve.resistance_ohm_cm2);
  EXPECT_EQ(a.fuel_cell.curve.mass_transport_V, fc.curve.mass_transport_V);
  EXPECT_EQ(a.fuel_cell.curve.mass_transport_cm2_A, fc.curve.mass_transport_cm2_A);
  EXPECT_EQ(a.fuel_cell.cell_count, fc.cell_count);
  EXPECT_EQ(a.fuel_cell.cell_area_cm2, fc.cell_area_cm2);

  const StorageParams storage{};
  EXPECT_EQ(a.storage.preset, storage.preset);
  EXPECT_EQ(a.storage.gravimetric_density, storage.gravimetric_density);
  EXPECT_EQ(a.storage.usable_fraction, storage.usable_fraction);
  // A loaded study that does not give GD takes the preset's nominal value: the same 0.04.
  EXPECT_EQ(parse_study("", "empty.toml").aircraft.storage.gravimetric_density,
            storage.gravimetric_density);

  const BatteryParams battery{};
  EXPECT_EQ(a.battery.mass_kg, battery.mass_kg);
  EXPECT_EQ(a.battery.specific_energy_Wh_kg, battery.specific_energy_Wh_kg);
  EXPECT_EQ(a.battery.max_power_W, battery.max_power_W);

  EXPECT_EQ(a.avionics_power_W, AircraftParams{}.avionics_power_W);
}

TEST(Defaults, StudyMissionSizingAndAtmosphereAreTheModelsDefaults) {
  const Study s = default_study();
  const MissionParams m{};
  EXPECT_EQ(s.mission.takeoff_hover_s, m.takeoff_hover_s);
  EXPECT_EQ(s.mission.climb_transition_s, m.climb_transition_s);
  EXPECT_EQ(s.mission.climb_rate_m_s, m.climb_rate_m_s);
  EXPECT_EQ(s.mission.transition_power_W, m.transition_power_W);
  EXPECT_EQ(s.mission.cruise_out_m, m.cruise_out_m);
  EXPECT_EQ(s.mission.cruise_speed_m_s, m.cruise_speed_m_s);
  EXPECT_EQ(s.mission.loiter_s, m.loiter_s);
  EXPECT_EQ(s.mission.loiter_mode, m.loiter_mode);
  EXPECT_EQ(s.mission.cruise_return_m, m.cruise_return_m);
  EXPECT_EQ(s.mission.transition_landing_s, m.transition_landing_s);
  EXPECT_EQ(s.mission.reserve_fraction, m.reserve_fraction);
  EXPECT_EQ(s.mission.wind.mode, m.wind.mode);
  EXPECT_EQ(s.mission.wind.speed_m_s, m.wind.speed_m_s);
  EXPECT_EQ(s.mission.wind.headwind_out_m_s, m.wind.headwind_out_m_s);
  EXPECT_EQ(s.mission.wind.headwind_return_m_s, m.wind.headwind_return_m_s);

  const SizingParams z{};
  EXPECT_EQ(s.sizing.initial_hydrogen_kg, z.initial_hydrogen_kg);
  EXPECT_EQ(s.sizing.tolerance_kg, z.tolerance_kg);
  EXPECT_EQ(s.sizing.max_iterations, z.max_iterations);
  EXPECT_EQ(s.sizing.relaxation, z.relaxation);
  EXPECT_EQ(s.sizing.max_takeoff_mass_kg, z.max_takeoff_mass_kg);

  const AtmosphereParams atm{};
  EXPECT_EQ(s.atmosphere.altitude_m, atm.altitude_m);
  EXPECT_EQ(s.atmosphere.isa_offset_K, atm.isa_offset_K);
}

TEST(Defaults, StudyFlightModelIsTheModelsDefaultWhereTheMappingIsOneToOne) {
  const Study s = default_study();
  const AircraftDynamicsParams m = flight_model(s, 10.0);
  const AircraftDynamicsParams d{};
  EXPECT_EQ(m.rotor_inflow, d.rotor_inflow);
  EXPECT_EQ(m.max_thrust_N, d.max_thrust_N);
  EXPECT_EQ(m.figure_of_merit, d.figure_of_merit);  // 0.75 (the model had 0.7)
  EXPECT_EQ(m.motor_efficiency, d.motor_efficiency);
  EXPECT_EQ(m.avionics_power_W, d.avionics_power_W);  // 20 W (the model had 0)
  // Issue 16: C_Q (0 in the study) is derived from the rotor (controls.hpp), not the model's 0.01.
  const RotorParams rotor{};
  EXPECT_EQ(s.flight.torque_coefficient, 0.0);
  EXPECT_EQ(m.geometry.torque_coefficient,
            derived_torque_coefficient(rotor.max_thrust_N, m.density_kg_m3, m.rotor_disk_area_m2,
                                       rotor.figure_of_merit, rotor.tip_speed_m_s));
  // The wing's values come from WingParams, the moment derivatives from AeroParams' defaults.
  const WingParams w{};
  EXPECT_EQ(m.aero.area_m2, w.area_m2);
  EXPECT_EQ(m.aero.span_m, w.span_m);
  EXPECT_EQ(m.aero.zero_lift_coefficient, w.zero_lift_coefficient);
  EXPECT_EQ(m.aero.zero_lift_drag_coefficient, w.zero_lift_drag_coefficient);
  EXPECT_EQ(m.aero.induced_drag_factor, w.induced_drag_factor);
  EXPECT_EQ(m.aero.max_lift_coefficient, d.aero.max_lift_coefficient);
  EXPECT_EQ(m.aero.roll_moment_beta, d.aero.roll_moment_beta);
  EXPECT_EQ(m.aero.pitch_moment_alpha, d.aero.pitch_moment_alpha);
  EXPECT_EQ(m.aero.yaw_moment_beta, d.aero.yaw_moment_beta);
  EXPECT_EQ(m.aero.pitch_moment_zero, d.aero.pitch_moment_zero);
  // Issue 16: the rate damping (0 in the study) is estimated from the geometry (controls.hpp).
  EXPECT_EQ(m.aero.roll_damping, estimated_roll_damping(m.aero.lift_slope_per_rad));
  EXPECT_EQ(m.aero.pitch_damping, estimated_pitch_damping(m.aero.pitch_moment_alpha,
                                                          s.flight.tail_arm_m, m.aero.mean_chord_m));
  EXPECT_EQ(m.aero.yaw_damping,
            estimated_yaw_damping(m.aero.yaw_moment_beta, s.flight.tail_arm_m, m.aero.span_m));
  EXPECT_EQ(m.aero.side_force_beta,
            estimated_side_force_beta(m.aero.yaw_moment_beta, s.flight.tail_arm_m, m.aero.span_m));
  // The model's defaults are the seed's: no surfaces but the study's, no differential tilt.
  EXPECT_EQ(d.aero.aileron_max_rad, 0.0);
  EXPECT_EQ(d.aero.rudder_max_rad, 0.0);
  EXPECT_EQ(d.max_differential_tilt_rad, 0.0);
  EXPECT_EQ(m.aero.aileron_roll_moment_per_rad, 0.08);  // Beard & McLain (2012), Aerosonde
  EXPECT_EQ(m.aero.rudder_yaw_moment_per_rad, -0.032);
  EXPECT_EQ(m.aero.aileron_max_rad, 25.0 * kDegToRad);
  EXPECT_EQ(m.aero.rudder_max_rad, 25.0 * kDegToRad);
  EXPECT_EQ(m.max_differential_tilt_rad, 10.0 * kDegToRad);
  // Deliberately different: AeroParams defaults to the seed's aircraft, which has no elevator
  // (aircraft_dynamics.hpp); the study's default aircraft has the tail it needs to trim in
  // cruise, C_m,de = -1 per rad and +-25 deg (FlightStudyParams).
  EXPECT_EQ(d.aero.elevator_pitch_moment_per_rad, 0.0);
  EXPECT_EQ(d.aero.elevator_max_rad, 0.0);
  EXPECT_EQ(m.aero.elevator_pitch_moment_per_rad, -1.0);
  EXPECT_EQ(m.aero.elevator_max_rad, 25.0 * kDegToRad);
}

TEST(Defaults, StudyTransitionIsTheModelsDefaultTransition) {
  const Study s = default_study();
  const TransitionParams t = transition_params(s, static_cast<uint64_t>(s.run.seed));
  const TransitionParams d{};
  EXPECT_EQ(t.schedule, d.schedule);
  EXPECT_EQ(t.duration_s, d.duration_s);
  EXPECT_EQ(t.max_tilt_rad, d.max_tilt_rad);  // 90 deg
  // transition.target_airspeed_m_s = 0 means mission.cruise_speed_m_s: 20 m/s, the model's 20.
  EXPECT_EQ(s.flight.target_airspeed_m_s, 0.0);
  EXPECT_EQ(t.target_airspeed_m_s, d.target_airspeed_m_s);
  EXPECT_EQ(t.step_s, d.step_s);
  EXPECT_EQ(t.max_time_s, d.max_time_s);  // 30 s (the model had 25)
  EXPECT_EQ(t.altitude_m, d.altitude_m);
  EXPECT_EQ(t.speed_tolerance, d.speed_tolerance);
  EXPECT_EQ(t.wing_rotor_fraction, d.wing_rotor_fraction);
  EXPECT_EQ(t.hold_s, d.hold_s);
  EXPECT_EQ(t.max_altitude_loss_m, d.max_altitude_loss_m);
  EXPECT_EQ(t.max_pitch_rad, d.max_pitch_rad);  // 20 deg (the model had 0.35 rad = 20.05 deg)
  EXPECT_EQ(t.max_saturation_time_s, d.max_saturation_time_s);
  EXPECT_EQ(t.saturation_criterion, d.saturation_criterion);  // a diagnostic (issue 16)
  EXPECT_EQ(t.max_bank_rad, d.max_bank_rad);
  EXPECT_EQ(t.max_heading_deviation_rad, d.max_heading_deviation_rad);
  EXPECT_EQ(t.max_track_deviation_m, d.max_track_deviation_m);
  EXPECT_EQ(t.min_airspeed_stall_ratio, d.min_airspeed_stall_ratio);
  EXPECT_EQ(t.max_airspeed_ratio, d.max_airspeed_ratio);
  EXPECT_EQ(t.max_time_to_cruise_s, d.max_time_to_cruise_s);
  EXPECT_EQ(t.wind.velocity_ned_m_s, d.wind.velocity_ned_m_s);
  EXPECT_EQ(t.gust.amplitude_m_s, d.gust.amplitude_m_s);
  EXPECT_EQ(t.gust.start_s, d.gust.start_s);  // 4 s (the model had 0)
  EXPECT_EQ(t.gust.duration_s, d.gust.duration_s);
  EXPECT_EQ(t.gust.direction_ned, d.gust.direction_ned);  // transition.gust_axis = "vertical"
  EXPECT_EQ(t.turbulence, d.turbulence);
  EXPECT_EQ(t.turbulence_seed, d.turbulence_seed);  // study.seed = 1
  EXPECT_EQ(t.gains.control_rate_Hz, d.gains.control_rate_Hz);
}

// ---------------------------------------------------------------------------------------------
// Ranges: the table's are the models'

// The models' check of one study field: the validator it lands in.
std::function<void(const ModelParams&)> model_check(std::string_view path) {
  static const std::vector<std::string_view> kTransition = {
      "transition.back_duration_s", "transition.back_cruise_hold_s", "transition.descent_rate_m_s",
      "transition.final_descent_rate_m_s", "transition.final_altitude_m",
      "transition.max_touchdown_sink_rate_m_s", "transition.max_touchdown_ground_speed_m_s",
      "transition.max_time_to_hover_s", "transition.landing_max_time_s",
      "transition.motor_out_final_descent_rate_m_s",
      "transition.duration_s", "transition.max_tilt_deg", "transition.step_s",
      "transition.control_rate_Hz", "transition.max_time_s", "transition.altitude_m",
      "transition.speed_tolerance", "transition.hold_s", "transition.max_altitude_loss_m",
      "transition.max_pitch_deg", "transition.max_saturation_time_s",
      "transition.max_bank_deg", "transition.max_heading_deviation_deg",
      "transition.max_track_deviation_m", "transition.min_airspeed_stall_ratio",
      "transition.max_airspeed_ratio", "transition.max_time_to_cruise_s",
      "transition.gust_amplitude_m_s", "transition.gust_start_s", "transition.gust_duration_s",
      "transition.hover_hold_s", "transition.cruise_hold_s"};
  static const std::vector<std::string_view> kDynamics = {
      "aero.roll_moment_beta", "aero.pitch_moment_alpha", "aero.yaw_moment_beta",
      "aero.pitch_moment_zero", "aero.elevator_pitch_moment_per_rad", "aero.roll_damping",
      "aero.pitch_damping", "aero.yaw_damping", "aero.side_force_beta", "rotor.torque_coefficient",
      "aero.aileron_roll_moment_per_rad", "aero.aileron_yaw_moment_per_rad",
      "aero.aileron_max_deg", "aero.rudder_yaw_moment_per_rad", "aero.rudder_roll_moment_per_rad",
      "aero.rudder_max_deg", "rotor.max_differential_tilt_deg"};
  // Only in the engine: the study's own settings, requirements, the layout, the angles and the
  // winds that are converted (degrees, a speed and a bearing), the 0-means-default fields.
  static const std::vector<std::string_view> kEngineOnly = {
      "inertia.scale", "aero.mean_chord_m", "aero.elevator_max_deg", "aero.tail_arm_m",
      "transition.target_airspeed_m_s", "transition.wind_speed_m_s", "transition.wind_from_deg",
      "transition.turbulence_wind_at_20ft_m_s"};
  auto in = [&](const std::vector<std::string_view>& list) {
    return std::find(list.begin(), list.end(), path) != list.end();
  };
  if (in(kTransition)) {
    return [](const ModelParams& p) { transition_params(p, 1); };
  }
  if (path.starts_with("failure.")) {  // [failure] (models/motor_failure.hpp)
    return [](const ModelParams& p) {
      const FlightStudyParams& f = p.flight;
      validate(f.failure, failure_phases(f));
    };
  }
  if (in(kDynamics)) {
    return [](const ModelParams& p) { flight_model(p, 10.0); };
  }
  if (in(kEngineOnly) || path.starts_with("study.") || path.starts_with("requirements.") ||
      path.starts_with("geometry.") || path.starts_with("published.") ||
      path.starts_with("sensitivity.") || path.starts_with("rare_event.")) {
    return nullptr;
  }
  if (path.starts_with("as_built.")) {
    return [](const ModelParams& p) { validate(p.as_built); };
  }
  return [](const ModelParams& p) {
    validate(p.aircraft);
    validate(p.mission);
    validate(p.sizing);
    validate(p.atmosphere);
  };
}

// A default study set up so that `path`'s check is reached (the validators check some fields
// only for the model that uses them).
ModelParams params_reaching(std::string_view path) {
  ModelParams p = default_study();
  if (path.starts_with("fuel_cell.polarization.") || path == "fuel_cell.cell_count" ||
      path == "fuel_cell.cell_area_cm2") {
    p.aircraft.fuel_cell.model = FuelCellModel::polarization;
    p.aircraft.fuel_cell.rated_power_W = 500.0;  // under the 40 x 120 cm^2 stack's maximum
  }
  if (path == "wing.oswald_efficiency") {
    p.aircraft.wing.induced_drag_model = InducedDragModel::oswald;
  }
  if (path == "storage.gravimetric_density") p.aircraft.storage.preset = StoragePreset::custom;
  if (path.starts_with("transition.gust_")) p.flight.gust_amplitude_m_s = 1.0;  // a gust
  return p;
}

// The model's name of a study field: the study path, but for the gust, which the wind model
// names on its own (gust.start_s for transition.gust_start_s).
std::string model_field(std::string_view path) {
  if (path.starts_with("transition.gust_")) return "gust." + std::string(path.substr(16));
  return std::string(path);
}

TEST(Ranges, EachModelFieldsTableRangeIsWhatItsModelAccepts) {
  int checked = 0;
  for (const FieldSpec& f : study_fields()) {
    if (f.type != FieldType::real && f.type != FieldType::integer) continue;
    const auto check = model_check(f.path);
    if (!check) continue;
    ModelParams p = params_reaching(f.path);
    auto set = [&](double v) {
      if (f.type == FieldType::integer) {
        f.set_choice(p, static_cast<int>(v));
      } else {
        f.set_real(p, v);
      }
    };
    EXPECT_NO_THROW(check(p)) << f.path << " at its default";
    // Just outside each finite bound (a closed bound by a relative 1e-6, beyond the round-off
    // of the degree fields' conversion to radians and back; an integer by one).
    auto outside = [&](double bound, bool open, double direction) {
      if (open) return bound;
      const double step =
          f.type == FieldType::integer ? 1.0 : 1e-6 * std::max(1.0, std::abs(bound));
      return bound + direction * step;
    };
    for (const auto& [bound, open, direction] :
         {std::tuple{f.range.min, f.range.min_open, -1.0}, std::tuple{f.range.max, f.range.max_open, 1.0}}) {
      if (!std::isfinite(bound)) continue;
      const double v = outside(bound, open, direction);
      ASSERT_FALSE(f.in_range(v)) << f.path << " = " << v;
      p = params_reaching(f.path);
      set(v);
      try {
        check(p);
        ADD_FAILURE() << f.path << " = " << v << ": outside the table's " << f.range_text()
                      << " but its model accepts it";
      } catch (const InputError& e) {
        EXPECT_EQ(e.field(), model_field(f.path)) << e.what();
        EXPECT_NE(std::string(e.what()).find(model_field(f.path)), std::string::npos) << e.what();
      }
      ++checked;
    }
  }
  EXPECT_GT(checked, 100);  // two bounds of the ~80 model fields
}

// ---------------------------------------------------------------------------------------------
// Field identity

TEST(FieldIdentity, AModelErrorCarriesItsField) {
  RotorParams r{};
  r.radius_m = 0.0;
  try {
    validate(r);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "rotor.radius_m");
    EXPECT_STREQ(e.what(), "rotor.radius_m = 0: must be in [0.005, 10]");
  }
  // A check written out in the validator (the preset's range of GD) carries it too.
  try {
    validate(StorageParams{StoragePreset::liquid, 0.05, 1.0});
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "storage.gravimetric_density");
  }
  // An error about no single field carries none.
  MissionParams m{};
  m.wind.speed_m_s = NAN;
  try {
    validate(m);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "");
    EXPECT_STREQ(e.what(), "wind: speeds must be finite");
  }
  EXPECT_EQ(InputError("no field").field(), "");
}

// The message of the InputError that parsing `text` throws, and its field.
struct LoadError {
  std::string message;
  std::string field;
};
LoadError load_error(const std::string& text, const std::vector<Override>& overrides = {}) {
  try {
    parse_study(text, "facts.toml", overrides);
  } catch (const InputError& e) {
    return {e.what(), e.field()};
  }
  return {};
}

TEST(FieldIdentity, TheLoaderPutsACrossFieldErrorOnTheLineOfItsField) {
  // GD = 0.08 is inside the table's (0, 1) but outside the 350 bar preset's [0.03, 0.05]: only
  // the model's validator, which relates the two fields, rejects it, naming GD; the loader finds
  // the line GD was set on (5), not the preset's (2).
  const LoadError e = load_error(
      "[storage]\npreset = \"compressed_350bar\"\nusable_fraction = 0.9\n\n"
      "gravimetric_density = 0.08\n");
  EXPECT_EQ(e.field, "storage.gravimetric_density");
  EXPECT_EQ(e.message.rfind("facts.toml:5: storage.gravimetric_density = 0.08: must be in "
                            "[0.03, 0.05] for storage.preset = compressed_350bar",
                            0),
            0u)
      << e.message;
  // Given by --set instead, the loader says so.
  const LoadError s = load_error("[storage]\npreset = \"compressed_350bar\"\n",
                                 {parse_override("storage.gravimetric_density=0.08")});
  EXPECT_EQ(s.message.rfind("facts.toml (--set): storage.gravimetric_density = 0.08: ", 0), 0u)
      << s.message;
  // The rated power above the polarization curve's maximum: the line of rated_power_W (4).
  const LoadError p = load_error(
      "[fuel_cell]\nmodel = \"polarization\"\ncell_area_cm2 = 1.0\nrated_power_W = 2000\n");
  EXPECT_EQ(p.field, "fuel_cell.rated_power_W");
  EXPECT_EQ(p.message.rfind("facts.toml:4: fuel_cell.rated_power_W = 2000: must not exceed", 0),
            0u)
      << p.message;
}

}  // namespace
}  // namespace h2vtol
