#include "h2vtol/engine/study/fields.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "h2vtol/models/aircraft_dynamics.hpp"
#include "h2vtol/models/field_range.hpp"
#include "h2vtol/models/transition.hpp"

namespace h2vtol {
namespace {

// The range of a field that exists only in the engine (the study's own settings, the 6-DOF
// layout and the angles in degrees, the requirements); a field that lands in a model's parameter
// struct takes the model's range, declared beside the struct (kRotorRadiusRange_m, ...).
constexpr FieldRange range(double min, bool min_open, double max, bool max_open) {
  return {min, min_open, max, max_open};
}

// Field builders. Captureless lambdas become the accessor function pointers. A numeric or choice
// field's default is its member's in-class default (`defaults`, a default-constructed
// ModelParams: the models' parameter structs carry their defaults, the engine's structs theirs);
// a text field's default is given here.
#define H2_REAL(PATH, MEMBER, UNIT, RANGE, MEANING)                                         \
  FieldSpec {                                                                              \
    PATH, FieldType::real, UNIT, RANGE, defaults.MEMBER, "", {}, MEANING,                  \
        [](const ModelParams& s) -> double { return s.MEMBER; },                           \
        [](ModelParams& s, double v) { s.MEMBER = v; }, nullptr, nullptr, nullptr, nullptr \
  }

#define H2_INT(PATH, MEMBER, RANGE, MEANING)                                                \
  FieldSpec {                                                                              \
    PATH, FieldType::integer, "-", FieldRange{(RANGE).min, false, (RANGE).max, false},     \
        static_cast<double>(defaults.MEMBER), "", {}, MEANING, nullptr, nullptr,           \
        [](const ModelParams& s) -> int { return s.MEMBER; },                              \
        [](ModelParams& s, int v) { s.MEMBER = v; }, nullptr, nullptr                      \
  }

#define H2_CHOICE(PATH, MEMBER, ENUM, CHOICES, MEANING)                                     \
  FieldSpec {                                                                              \
    PATH, FieldType::choice, "-", FieldRange{}, 0,                                         \
        (CHOICES)[static_cast<size_t>(defaults.MEMBER)], CHOICES, MEANING, nullptr,        \
        nullptr, [](const ModelParams& s) -> int { return static_cast<int>(s.MEMBER); },   \
        [](ModelParams& s, int v) { s.MEMBER = static_cast<ENUM>(v); }, nullptr, nullptr   \
  }

#define H2_TEXT(PATH, MEMBER, DEF, MEANING)                                                 \
  FieldSpec {                                                                              \
    PATH, FieldType::text, "-", FieldRange{}, 0, DEF, {}, MEANING, nullptr, nullptr,        \
        nullptr, nullptr, [](const Study& s) -> const std::string& { return s.MEMBER; },   \
        [](Study& s, std::string v) { s.MEMBER = std::move(v); }                           \
  }

using SV = std::vector<std::string_view>;

// The table. Choice lists are in the order of their enums. Defaults (in the structs): the seed's
// section 13 example where it gives a value; otherwise the value stated in the meaning.
const std::vector<FieldSpec>& table() {
  static const ModelParams defaults{};
  static const std::vector<FieldSpec> kFields = {
      H2_TEXT("study.name", name, "unnamed", "name of the study (results/<name>.h5)"),
      H2_TEXT("study.description", description, "", "free text"),
      H2_CHOICE("study.kind", run.kind, StudyKind,
                (SV{"sizing", "design_space", "reliability", "nested", "transition", "sensitivity"}),
                "sizing: one design; design_space: sample and size designs; reliability: size "
                "the nominal design, fly sampled as-built/as-flown values; nested: both; "
                "transition: size the nominal design, fly its 6-DOF transition per sample; "
                "sensitivity: Sobol indices of sensitivity.base's outputs (Saltelli design)"),
      H2_CHOICE("study.estimator", run.estimator, Estimator,
                (SV{"monte_carlo", "form", "importance_sampling", "subset"}),
                "reliability, design_space, transition: how P(limit_state < 0) is estimated: "
                "the study's sampler, FORM with SORM, importance sampling at the FORM design "
                "point, or subset simulation ([rare_event] settings)"),
      H2_INT("study.samples", run.samples, range(1, false, 2000000000, false),
             "samples of a run (nested: outer designs); --samples overrides"),
      H2_INT("study.seed", run.seed, range(0, false, 2147483647, false),
             "study seed: sample i's random numbers depend only on (seed, i)"),
      H2_CHOICE("study.sampler", run.sampler, SamplerKind,
                (SV{"monte_carlo", "latin_hypercube", "sobol"}),
                "plain Monte Carlo (Boost.Random), Latin hypercube, or scrambled Sobol"),
      H2_INT("study.inner_samples", run.inner_samples, range(1, false, 100000000, false),
             "nested: reliability samples flown per sampled design"),
      H2_INT("study.replicates", run.replicates, range(2, false, 1024, false),
             "latin_hypercube, sobol: independent randomisations whose spread gives the interval "
             "(sample i belongs to replicate i mod R)"),
      H2_CHOICE("study.nominal_design", run.nominal_design, NominalDesignChoice,
                (SV{"sized", "as_built"}),
                "reliability, transition: the nominal design sized from the mission, or the "
                "aircraft as built ([as_built]: fuel_cell.sizing and battery.sizing \"given\")"),
      H2_REAL("study.stop.p_success_half_width", run.stop_p_success_half_width, "-",
              range(0, false, 0.5, false),
              "adaptive stopping: stop once the 95 % interval of P(success) is at most this wide "
              "on each side (0: no such target); study.samples is then the most samples"),
      H2_TEXT("study.stop.output", stop_output, "",
              "adaptive stopping: the output whose statistic must be resolved (\"\": none)"),
      H2_CHOICE("study.stop.statistic", run.stop_statistic, StopStatistic, (SV{"mean", "quantile"}),
                "adaptive stopping: the statistic of study.stop.output that is watched"),
      H2_REAL("study.stop.probability", run.stop_probability, "-", range(0, true, 1, true),
              "adaptive stopping: the watched quantile's probability (statistic = \"quantile\")"),
      H2_REAL("study.stop.relative_half_width", run.stop_relative_half_width, "-",
              range(0, false, 1, false),
              "adaptive stopping: stop once the watched statistic's 95 % interval half width is at "
              "most this fraction of its value (0: no such target)"),
      H2_INT("study.stop.every", run.stop_every, range(1, false, 2000000000, false),
             "adaptive stopping: samples (nested: designs) between checks, a multiple of 1024 "
             "for reliability, design_space studies; the convergence record's checkpoints"),
      H2_CHOICE("sensitivity.base", run.sensitivity.base, SensitivityBase,
                (SV{"reliability", "design_space", "transition"}),
                "study.kind = \"sensitivity\": the kind whose outputs are analysed"),
      H2_INT("sensitivity.bootstrap", run.sensitivity.bootstrap, range(100, false, 100000, false),
             "study.kind = \"sensitivity\": bootstrap resamples of the indices' 95 % intervals"),
      H2_CHOICE("rare_event.form_method", run.rare_event.form_method, FormMethodChoice,
                (SV{"hlrf", "slsqp", "cobyla"}),
                "FORM's design point search: improved HL-RF with a line search, NLopt SLSQP, or "
                "NLopt COBYLA (derivative-free: for step-like margins, the transition kind's)"),
      H2_REAL("rare_event.gradient_step", run.rare_event.gradient_step, "-",
              range(1e-8, false, 0.1, false),
              "FORM, SORM: finite-difference step in standard normal space"),
      H2_REAL("rare_event.target_cov", run.rare_event.target_cov, "-", range(0.001, false, 1, false),
              "importance sampling: stop at this coefficient of variation of the estimate"),
      H2_INT("rare_event.max_evaluations", run.rare_event.max_evaluations,
             range(100, false, 2000000000, false),
             "importance sampling: the most model evaluations after FORM's"),
      H2_INT("rare_event.batch", run.rare_event.batch, range(10, false, 10000000, false),
             "importance sampling: evaluations between checks of the coefficient of variation"),
      H2_REAL("rare_event.defensive_fraction", run.rare_event.defensive_fraction, "-",
              range(0.0, false, 0.9, false),
              "importance sampling: share of samples from N(0, I) beside N(u*, I) (a defensive "
              "mixture: weights <= 1 / share, failure regions FORM missed still sampled; 0: none)"),
      H2_INT("rare_event.samples_per_level", run.rare_event.samples_per_level,
             range(100, false, 100000000, false), "subset simulation: samples per level"),
      H2_REAL("rare_event.p0", run.rare_event.p0, "-", range(0.01, false, 0.5, false),
              "subset simulation: the conditional probability of each intermediate level"),
      H2_INT("rare_event.repetitions", run.rare_event.repetitions, range(2, false, 10000, false),
             "subset simulation: independent runs; their spread gives the interval"),

      H2_REAL("airframe.mass_kg", aircraft.mass.airframe_kg, "kg", kAirframeMassRange_kg,
              "m_airframe: structure, wings, fuselage, motors, ESCs (eq. 1; seed 13.2.1: 5.0); "
              "without what the component models add (rotor.mass_model, wing.mass_model)"),
      H2_REAL("payload.mass_kg", aircraft.mass.payload_kg, "kg", kPayloadMassRange_kg,
              "m_payload (eq. 1; seed 13.1: 2.0)"),
      H2_REAL("avionics.mass_kg", aircraft.mass.avionics_kg, "kg", kAvionicsMassRange_kg,
              "m_avionics (eq. 1; seed 13.2.1: 0.3)"),
      H2_REAL("avionics.power_W", aircraft.avionics_power_W, "W", kAvionicsPowerRange_W,
              "P_av added to every segment's power (eq. 38, 43; seed 13.2.2: 20)"),

      H2_REAL("battery.mass_kg", aircraft.battery.mass_kg, "kg", kBatteryMassRange_kg,
              "m_battery, backup battery (eq. 1; seed 13.2.1: 0.5)"),
      H2_REAL("battery.specific_energy_Wh_kg", aircraft.battery.specific_energy_Wh_kg, "Wh/kg",
              kBatterySpecificEnergyRange_Wh_kg,
              "battery capacity per kg for the peak-power check (seed 12.5: Li-Po 150-250)"),
      H2_REAL("battery.max_power_W", aircraft.battery.max_power_W, "W", kBatteryMaxPowerRange_W,
              "most the battery adds to the fuel cell when battery.specific_power_W_kg = 0 (seed "
              "silent; assumed 75 Wh at 20 C)"),
      H2_CHOICE("battery.sizing", aircraft.battery.sizing, BatterySizing, (SV{"given", "mission"}),
                "given: battery.mass_kg; mission: sized for the peak power above the stack's net "
                "rating and the energy it supplies (needs battery.specific_power_W_kg)"),
      H2_REAL("battery.specific_power_W_kg", aircraft.battery.specific_power_W_kg, "W/kg",
              kBatterySpecificPowerRange_W_kg,
              "> 0: most the battery delivers = mass x this (Li-Po 35 C at 191 Wh/kg: 6700, "
              "FAST-UAV); 0: battery.max_power_W"),
      H2_REAL("battery.depth_of_discharge", aircraft.battery.depth_of_discharge, "-",
              kEfficiencyRange, "share of the capacity that may be drawn (FAST-UAV Li-Po: 0.8)"),
      H2_REAL("battery.initial_state_of_charge", aircraft.battery.initial_state_of_charge, "-",
              kEfficiencyRange, "state of charge at takeoff"),
      H2_REAL("battery.recharge_power_W", aircraft.battery.recharge_power_W, "W",
              kRechargePowerRange_W,
              "stack power put back into the battery in cruise and loiter (up to the stack's "
              "spare net power) until the takeoff charge is restored; 0: no recharge"),
      H2_REAL("battery.charge_efficiency", aircraft.battery.charge_efficiency, "-",
              kEfficiencyRange, "energy stored over energy drawn from the stack when recharging"),

      H2_CHOICE("fuel_cell.model", aircraft.fuel_cell.model, FuelCellModel,
                (SV{"constant", "polarization"}),
                "constant efficiency (eq. 53) or the polarization curve (eq. 51-52)"),
      H2_REAL("fuel_cell.efficiency", aircraft.fuel_cell.efficiency, "-", kEfficiencyRange,
              "eta_FC of the constant model (eq. 53; seed 13.2.1: 0.55)"),
      H2_REAL("fuel_cell.rated_power_W", aircraft.fuel_cell.rated_power_W, "W", kRatedPowerRange_W,
              "stack rating; power above it comes from the battery (seed 13.2.1: 2 kW stack)"),
      H2_REAL("fuel_cell.mass_kg", aircraft.fuel_cell.mass_kg, "kg", kStackMassRange_kg,
              "m_FC when fuel_cell.specific_power_W_kg = 0 (seed 13.2.1: 1.5)"),
      H2_REAL("fuel_cell.specific_power_W_kg", aircraft.fuel_cell.specific_power_W_kg, "W/kg",
              kSpecificPowerRange_W_kg,
              "> 0: m_FC = rated_power_W / specific_power_W_kg; 0: use fuel_cell.mass_kg"),
      H2_CHOICE("fuel_cell.basis", aircraft.fuel_cell.basis, HeatingValueBasis, (SV{"lhv", "hhv"}),
                "eq. 51 V_ideal: lhv 1.25 V (with LHV 33.33 kWh/kg) or hhv 1.48 V (HHV 39.41)"),
      H2_CHOICE("fuel_cell.sizing", aircraft.fuel_cell.sizing, FuelCellSizing,
                (SV{"given", "peak", "continuous"}),
                "given: fuel_cell.rated_power_W; peak: rated for the largest segment power; "
                "continuous: for the largest cruise or loiter power (+ battery recharge), the "
                "battery covering hover; both x fuel_cell.power_margin (needs "
                "fuel_cell.specific_power_W_kg)"),
      H2_REAL("fuel_cell.power_margin", aircraft.fuel_cell.power_margin, "-",
              kFuelCellPowerMarginRange, "sized rating over the power the stack must carry"),
      H2_REAL("fuel_cell.balance_of_plant_kg_per_kW", aircraft.fuel_cell.balance_of_plant_kg_per_kW,
              "kg/kW", kBalanceOfPlantRange_kg_per_kW,
              "balance-of-plant mass (fans or compressor, humidifier, controls) per kW of rating"),
      H2_REAL("fuel_cell.parasitic_fraction", aircraft.fuel_cell.parasitic_fraction, "-",
              kParasiticFractionRange,
              "share of the stack's gross power the plant consumes (the hydrogen burns for the "
              "gross power; net = gross (1 - share))"),
      H2_REAL("fuel_cell.degradation_factor", aircraft.fuel_cell.degradation_factor, "-",
              kEfficiencyRange, "multiplies the stack efficiency (an aged stack < 1)"),
      H2_INT("fuel_cell.cell_count", aircraft.fuel_cell.cell_count, kCellCountRange,
             "cells in series (polarization model; assumed 40)"),
      H2_REAL("fuel_cell.cell_area_cm2", aircraft.fuel_cell.cell_area_cm2, "cm2",
              kCellAreaRange_cm2, "active area per cell (polarization model; assumed 120)"),
      H2_CHOICE("fuel_cell.polarization.preset", polarization_preset, PolarizationPreset,
                (SV{"aerostak_200w", "horizon_h_series", "custom"}),
                "eq. 52 coefficients: AeroStak 200 W fit (Hoogendoorn 2018), Horizon H-series "
                "cell fitted to the FCS-C5000 curve (second-hand digitisation, 100 cm2 reference "
                "area, RMS 1.6 mV; tests/tools/fit_polarization.py), or custom"),
      H2_REAL("fuel_cell.polarization.open_circuit_V", aircraft.fuel_cell.curve.open_circuit_V, "V",
              kOpenCircuitVoltageRange_V, "V_oc of eq. 52, per cell (custom preset)"),
      H2_REAL("fuel_cell.polarization.tafel_V", aircraft.fuel_cell.curve.tafel_V, "V",
              kTafelSlopeRange_V, "b of eq. 52, natural log, per cell (custom preset)"),
      H2_REAL("fuel_cell.polarization.resistance_ohm_cm2",
              aircraft.fuel_cell.curve.resistance_ohm_cm2, "ohm cm2", kCellResistanceRange_ohm_cm2,
              "R_int of eq. 52 (custom preset)"),
      H2_REAL("fuel_cell.polarization.mass_transport_V", aircraft.fuel_cell.curve.mass_transport_V,
              "V", kMassTransportRange_V, "m of eq. 52 (custom preset)"),
      H2_REAL("fuel_cell.polarization.mass_transport_cm2_A",
              aircraft.fuel_cell.curve.mass_transport_cm2_A, "cm2/A", kMassTransportRange_cm2_A,
              "n of eq. 52 (custom preset)"),

      H2_CHOICE("storage.preset", aircraft.storage.preset, StoragePreset,
                (SV{"compressed_350bar", "compressed_700bar", "liquid", "metal_hydride", "custom"}),
                "hydrogen storage; sets the default and allowed range of GD (seed 8.3)"),
      H2_REAL("storage.gravimetric_density", aircraft.storage.gravimetric_density, "-",
              kGravimetricDensityRange,
              "GD = m_H2 / m_tank system (eq. 59); default: the preset's (350 bar: 0.04)"),
      H2_REAL("storage.usable_fraction", aircraft.storage.usable_fraction, "-", kEfficiencyRange,
              "share of the loaded hydrogen that can be drawn"),
      H2_CHOICE("storage.tank_model", aircraft.storage.tank_model, TankModel,
                (SV{"gravimetric", "per_litre"}),
                "vessel mass from GD (eq. 59) or per litre of the volume the gas needs at "
                "storage.pressure_bar (real-gas density, Lemmon et al. 2008)"),
      H2_REAL("storage.pressure_bar", aircraft.storage.pressure_bar, "bar",
              kTankPressureRange_bar, "fill pressure; 0: the preset's (350 or 700 bar)"),
      H2_REAL("storage.temperature_K", aircraft.storage.temperature_K, "K",
              kTankTemperatureRange_K, "gas temperature at fill (288.15 K = 15 C)"),
      H2_REAL("storage.vessel_kg_per_L", aircraft.storage.vessel_kg_per_L, "kg/L",
              kVesselMassPerLitreRange_kg_L,
              "per_litre: vessel mass per litre; 0: the preset's (350 bar 0.5, 700 bar 0.8)"),
      H2_REAL("storage.max_volume_L", aircraft.storage.max_volume_L, "L", kTankVolumeRange_L,
              "largest vessel the airframe holds (criterion tank_volume); 0: no limit"),
      H2_REAL("storage.tank_volume_L", aircraft.storage.tank_volume_L, "L", kTankVolumeRange_L,
              "as built: the vessel's volume (analyze; per_litre: its mass); 0: sized"),

      H2_INT("rotor.count", aircraft.rotor.count, kRotorCountRange,
             "identical lifting rotors sharing the hover thrust (seed: 3 tilt + 2 wing)"),
      H2_REAL("rotor.radius_m", aircraft.rotor.radius_m, "m", kRotorRadiusRange_m,
              "R_i (seed 13.2.2: 0.25)"),
      H2_REAL("rotor.figure_of_merit", aircraft.rotor.figure_of_merit, "-", kEfficiencyRange,
              "FM (eq. 10; seed 13.2.2: 0.75)"),
      H2_REAL("rotor.motor_efficiency", aircraft.rotor.motor_efficiency, "-", kEfficiencyRange,
              "eta_motor, motor and ESC (eq. 11; seed 13.2.2: 0.85)"),
      H2_REAL("rotor.propulsive_efficiency", aircraft.rotor.propulsive_efficiency, "-",
              kEfficiencyRange, "eta_prop in forward flight (eq. 43, 62; seed 13.2.1: 0.75)"),
      H2_REAL("rotor.max_thrust_N", aircraft.rotor.max_thrust_N, "N", kRotorMaxThrustRange_N,
              "T_i,max per rotor for T/W (eq. 82); seed silent: 36 N gives its T/W 1.8 at 10.2 kg"),
      H2_CHOICE("rotor.layout", aircraft.rotor.layout, RotorLayout,
                (SV{"seed_vtol", "multirotor", "coaxial"}),
                "seed 2.3 five-motor VTOL; a flat multirotor of rotor.count arms (quad 4, hexa "
                "6, octo 8); coaxial pairs on rotor.count / 2 arms"),
      H2_REAL("rotor.coaxial_interference", aircraft.rotor.coaxial_interference, "-",
              kCoaxialInterferenceRange,
              "kappa_int on a coaxial pair's induced power (Leishman 2006, 4.14: 1.281)"),
      H2_CHOICE("rotor.mass_model", aircraft.rotor.mass_model, PropulsionMassModel,
                (SV{"in_airframe", "scaled"}),
                "motors, ESCs and blades in airframe.mass_kg with rotor.max_thrust_N (seed), or "
                "sized for rotor.design_thrust_to_weight by the Budinger et al. (2020) laws"),
      H2_REAL("rotor.design_thrust_to_weight", aircraft.rotor.design_thrust_to_weight, "-",
              kDesignThrustToWeightRange,
              "scaled: the motors deliver this x m g in all (their maximum thrust)"),
      H2_REAL("rotor.tip_speed_m_s", aircraft.rotor.tip_speed_m_s, "m/s", kTipSpeedRange_m_s,
              "scaled: blade tip speed at maximum thrust (FAST-UAV N D limit: 139.6 m/s); also "
              "the 6-DOF model's C_Q when rotor.torque_coefficient = 0"),
      H2_CHOICE("rotor.forward_flight_model", aircraft.rotor.forward_flight_model,
                ForwardFlightModel, (SV{"figure_of_merit", "profile_power"}),
                "edgewise flight without a wing (eq. 12): the hover losses 1/FM on the induced "
                "power (seed), or the profile power held at hover and grown by 1 + 4.65 mu^2, "
                "mu = V / rotor.tip_speed_m_s (Leishman 2006)"),
      H2_REAL("rotor.torque_coefficient", flight.torque_coefficient, "-", kTorqueCoefficientRange,
              "C_Q of eq. (31): reaction torque C_Q T R; 0: from the rotor, "
              "sqrt(T_max / (2 rho A)) / (FM V_tip) (momentum theory)"),
      H2_REAL("rotor.max_differential_tilt_deg", flight.max_differential_tilt_deg, "deg",
              kDifferentialTiltRange_deg,
              "rotors 2-3 tilt by +-delta about the scheduled tilt for yaw (beyond the seed; "
              "0: common tilt)"),
      H2_CHOICE("rotor.hover_thrust_split", aircraft.rotor.hover_thrust_split, HoverThrustSplit,
                (SV{"equal", "trimmed"}),
                "hover power (eq. 38) from equal thrust shares (seed), or from the 6-DOF hover "
                "trim's per-rotor thrusts (rotor.layout = \"seed_vtol\", 5 rotors; beyond the seed)"),

      H2_REAL("wing.area_m2", aircraft.wing.area_m2, "m2", kWingAreaRange_m2,
              "S (seed 13.2.1: 0.8)"),
      H2_REAL("wing.span_m", aircraft.wing.span_m, "m", kWingSpanRange_m, "b (seed 13.2.1: 2.0)"),
      H2_REAL("wing.zero_lift_drag_coefficient", aircraft.wing.zero_lift_drag_coefficient, "-",
              kZeroLiftDragCoefficientRange, "C_D,0 (eq. 17; seed 13.2.1: 0.025)"),
      H2_CHOICE("wing.induced_drag_model", aircraft.wing.induced_drag_model, InducedDragModel,
                (SV{"given", "oswald"}),
                "K given (wing.induced_drag_factor) or 1/(pi e AR) (eq. 17)"),
      H2_REAL("wing.induced_drag_factor", aircraft.wing.induced_drag_factor, "-",
              kInducedDragFactorRange, "K (eq. 17; seed 13.2.1: 0.05)"),
      H2_REAL("wing.oswald_efficiency", aircraft.wing.oswald_efficiency, "-", kEfficiencyRange,
              "e (eq. 17; seed 4.1.2: 0.8-0.9)"),
      H2_REAL("wing.max_lift_coefficient", aircraft.wing.max_lift_coefficient, "-",
              kMaxLiftCoefficientRange, "C_L,max for the stall check (seed silent; assumed 1.4)"),
      H2_REAL("wing.zero_lift_coefficient", aircraft.wing.zero_lift_coefficient, "-",
              kZeroLiftCoefficientRange, "C_L,0 of eq. 15"),
      H2_CHOICE("wing.lift_coefficient_mode", aircraft.wing.lift_coefficient_mode,
                LiftCoefficientMode, (SV{"fixed", "required"}),
                "cruise C_L fixed (seed 13) or required for L = m g (eq. 41-42)"),
      H2_REAL("wing.cruise_lift_coefficient", aircraft.wing.cruise_lift_coefficient, "-",
              kCruiseLiftCoefficientRange, "C_L,cruise when fixed (seed 13.2.1: 0.6)"),
      H2_CHOICE("wing.type", aircraft.wing.type, WingType, (SV{"fixed", "none"}),
                "a wing carries the weight in cruise, or none: forward flight on the rotors "
                "(eq. 12) with body.drag_area_m2, no stall criterion"),
      H2_CHOICE("wing.mass_model", aircraft.wing.mass_model, WingMassModel,
                (SV{"in_airframe", "areal"}),
                "wing structure in airframe.mass_kg (seed), or areal_density S + span_density b^2"),
      H2_REAL("wing.areal_density_kg_m2", aircraft.wing.areal_density_kg_m2, "kg/m2",
              kWingArealDensityRange_kg_m2, "areal: skin and ribs per m2 of planform (assumed)"),
      H2_REAL("wing.span_density_kg_m2", aircraft.wing.span_density_kg_m2, "kg/m2",
              kWingSpanDensityRange_kg_m2, "areal: spar mass per m2 of span squared (assumed)"),
      H2_REAL("wing.download_drag_coefficient", aircraft.wing.download_drag_coefficient, "-",
              kDownloadDragCoefficientRange,
              "hover download D/T = C_D,v S_under / (4 A) of the wake of rotors 4-5 on the wing "
              "(1: about 10 % for the seed, as quoted for tilt rotors); 0: none"),
      H2_REAL("body.drag_area_m2", aircraft.body_drag_area_m2, "m2", kBodyDragAreaRange_m2,
              "C_D S of the body in forward flight without a wing (wing.type = none)"),

      H2_REAL("inertia.radius_of_gyration_x_m", aircraft.inertia.radius_of_gyration_x_m, "m",
              kRadiusOfGyrationRange_m, "k_x, I_xx = m k_x^2 (eq. 2; seed silent, assumed)"),
      H2_REAL("inertia.radius_of_gyration_y_m", aircraft.inertia.radius_of_gyration_y_m, "m",
              kRadiusOfGyrationRange_m, "k_y, I_yy = m k_y^2 (eq. 2; seed silent, assumed)"),
      H2_REAL("inertia.radius_of_gyration_z_m", aircraft.inertia.radius_of_gyration_z_m, "m",
              kRadiusOfGyrationRange_m, "k_z, I_zz = m k_z^2 (eq. 2; seed silent, assumed)"),
      H2_REAL("inertia.scale", flight.inertia_scale, "-", range(0, true, 10, false),
              "multiplies the eq. (2) inertia tensor (as-built uncertainty)"),

      H2_REAL("mission.takeoff_hover_s", mission.takeoff_hover_s, "s", kSegmentTimeRange_s,
              "segment 1, t_1 at P_hover (seed 13.1: 5 min)"),
      H2_REAL("mission.climb_transition_s", mission.climb_transition_s, "s", kSegmentTimeRange_s,
              "segment 2, t_2 at P_trans (= hover power plus climb)"),
      H2_REAL("mission.climb_rate_m_s", mission.climb_rate_m_s, "m/s", kClimbRateRange_m_s,
              "V_climb in segment 2: m g V_climb added to the ideal power"),
      H2_REAL("mission.cruise_out_m", mission.cruise_out_m, "m", kCruiseDistanceRange_m,
              "segment 3, d_out (seed 13.1: 50 km in all)"),
      H2_REAL("mission.cruise_speed_m_s", mission.cruise_speed_m_s, "m/s", kCruiseSpeedRange_m_s,
              "V_cruise, airspeed (seed 13.1: 20)"),
      H2_REAL("mission.loiter_s", mission.loiter_s, "s", kSegmentTimeRange_s,
              "segment 4, t_loiter"),
      H2_CHOICE("mission.loiter_mode", mission.loiter_mode, LoiterMode,
                (SV{"hover", "cruise_min_power"}), "loiter hovering, or cruising at V_Pmin"),
      H2_REAL("mission.cruise_return_m", mission.cruise_return_m, "m", kCruiseDistanceRange_m,
              "segment 5, d_ret (seed 13.1: 50 km in all)"),
      H2_REAL("mission.transition_landing_s", mission.transition_landing_s, "s",
              kSegmentTimeRange_s, "segment 6, t_3 at hover power"),
      H2_REAL("mission.reserve_fraction", mission.reserve_fraction, "-", kReserveFractionRange,
              "f_reserve (eq. 58, 65; seed 13.2.2: 40 %)"),
      H2_CHOICE("mission.transition_model", flight.transition_model, TransitionModel,
                (SV{"hover_power", "simulated"}),
                "segment 2 at hover (+ climb) power, or at the energy and time of the simulated "
                "6-DOF transition (h2vtol simulate) of the sized design"),

      H2_CHOICE("wind.mode", mission.wind.mode, WindMode, (SV{"head_out_tail_back", "per_leg"}),
                "wind.speed_m_s head out and tail back, or a headwind per leg"),
      H2_REAL("wind.speed_m_s", mission.wind.speed_m_s, "m/s", kWindSpeedRange_m_s,
              "along-track wind speed (head_out_tail_back)"),
      H2_REAL("wind.headwind_out_m_s", mission.wind.headwind_out_m_s, "m/s", kHeadwindRange_m_s,
              "headwind on the outbound leg, < 0 tailwind (per_leg)"),
      H2_REAL("wind.headwind_return_m_s", mission.wind.headwind_return_m_s, "m/s",
              kHeadwindRange_m_s, "headwind on the return leg, < 0 tailwind (per_leg)"),

      H2_REAL("geometry.front_rotor_x_m", flight.front_rotor_x_m, "m", range(0, true, 10, false),
              "x_f of rotor 1 ahead of the reference point (seed 2.3)"),
      H2_REAL("geometry.rear_rotor_x_m", flight.rear_rotor_x_m, "m", range(-10, false, 0, true),
              "x_r of rotors 2-3 (< 0: aft; rotors 2-3 clear 4-5 when |x_r| >= 2 R)"),
      H2_REAL("geometry.wing_rotor_y_m", flight.wing_rotor_y_m, "m", range(0, true, 50, false),
              "y_w of rotors 2-5 (semi-span station)"),
      H2_REAL("geometry.arm_length_m", flight.arm_length_m, "m", range(0, true, 50, false),
              "multirotor / coaxial: hub distance from the centre (rotor clearance check)"),
      H2_REAL("geometry.cg_offset_x_m", flight.cg_offset_x_m, "m", range(-1, false, 1, false),
              "CG ahead of the reference point (shifts every r_i)"),
      H2_REAL("geometry.cg_offset_y_m", flight.cg_offset_y_m, "m", range(-1, false, 1, false),
              "CG to the right of the centre line"),
      H2_REAL("aero.mean_chord_m", flight.mean_chord_m, "m", range(0, false, 100, false),
              "c-bar of eq. (33); 0: S / b"),
      H2_REAL("aero.roll_moment_beta", flight.roll_moment_beta, "1/rad",
              kRollMomentBetaRange_per_rad,
              "C_l,beta of eq. (32) (the seed gives none; < 0 is dihedral-stable)"),
      H2_REAL("aero.pitch_moment_alpha", flight.pitch_moment_alpha, "1/rad",
              kPitchMomentAlphaRange_per_rad,
              "C_m,alpha of eq. (33) (the seed gives none; < 0 is stable)"),
      H2_REAL("aero.yaw_moment_beta", flight.yaw_moment_beta, "1/rad", kYawMomentBetaRange_per_rad,
              "C_n,beta of eq. (34) (> 0 is weathercock-stable)"),
      H2_REAL("aero.pitch_moment_zero", flight.pitch_moment_zero, "-", kPitchMomentZeroRange,
              "C_m0 added to eq. (33) (beyond the seed)"),
      H2_REAL("aero.elevator_pitch_moment_per_rad", flight.elevator_pitch_moment_per_rad, "1/rad",
              kElevatorPitchMomentRange_per_rad,
              "C_m,de added to eq. (33): the tail the seed's model lacks (0: no elevator)"),
      H2_REAL("aero.elevator_max_deg", flight.elevator_max_deg, "deg", range(0, false, 45, false),
              "elevator deflection limit"),
      H2_REAL("aero.roll_damping", flight.roll_damping, "-", kRollDampingRange,
              "C_l,p per p b / (2 V) (beyond the seed); 0: strip theory, -C_La / 6"),
      H2_REAL("aero.pitch_damping", flight.pitch_damping, "-", kPitchDampingRange,
              "C_m,q per q c / (2 V) (beyond the seed); 0: the tail's, -2 |C_m,alpha| l_t / c"),
      H2_REAL("aero.yaw_damping", flight.yaw_damping, "-", kYawDampingRange,
              "C_n,r per r b / (2 V) (beyond the seed); 0: the fin's, -2 |C_n,beta| l_v / b"),
      H2_REAL("aero.side_force_beta", flight.side_force_beta, "1/rad", kSideForceBetaRange_per_rad,
              "C_Y,beta added to eq. (21) (beyond the seed); 0: the fin's, -|C_n,beta| b / l_v"),
      H2_REAL("aero.tail_arm_m", flight.tail_arm_m, "m", range(0, true, 10, false),
              "tail arm l_t = l_v behind the CG, for the rate-damping estimates"),
      H2_REAL("aero.aileron_roll_moment_per_rad", flight.aileron_roll_moment_per_rad, "1/rad",
              kAileronRollMomentRange_per_rad,
              "C_l,da added to eq. (32) (0: no ailerons; Aerosonde, Beard & McLain 2012: 0.08)"),
      H2_REAL("aero.aileron_yaw_moment_per_rad", flight.aileron_yaw_moment_per_rad, "1/rad",
              kSurfaceCrossMomentRange_per_rad, "C_n,da added to eq. (34) (Aerosonde: 0.06)"),
      H2_REAL("aero.aileron_max_deg", flight.aileron_max_deg, "deg", kSurfaceMaxRange_deg,
              "aileron deflection limit"),
      H2_REAL("aero.rudder_yaw_moment_per_rad", flight.rudder_yaw_moment_per_rad, "1/rad",
              kRudderYawMomentRange_per_rad,
              "C_n,dr added to eq. (34) (0: no rudder; Aerosonde: -0.032)"),
      H2_REAL("aero.rudder_roll_moment_per_rad", flight.rudder_roll_moment_per_rad, "1/rad",
              kSurfaceCrossMomentRange_per_rad, "C_l,dr added to eq. (32) (Aerosonde: 0.105)"),
      H2_REAL("aero.rudder_max_deg", flight.rudder_max_deg, "deg", kSurfaceMaxRange_deg,
              "rudder deflection limit"),

      H2_CHOICE("transition.schedule", flight.schedule, TiltScheduleChoice,
                (SV{"smoothstep", "linear"}), "tilt schedule: eq. (39) or phi_max t / t_trans"),
      H2_REAL("transition.duration_s", flight.duration_s, "s", kTransitionDurationRange_s,
              "t_trans of eq. (39)"),
      H2_REAL("transition.max_tilt_deg", flight.max_tilt_deg, "deg", kMaxTiltRange_deg,
              "phi_max of eq. (39)"),
      H2_REAL("transition.target_airspeed_m_s", flight.target_airspeed_m_s, "m/s",
              range(0, false, kTargetAirspeedRange_m_s.max, kTargetAirspeedRange_m_s.max_open),
              "airspeed to reach; 0: mission.cruise_speed_m_s"),
      H2_REAL("transition.step_s", flight.step_s, "s", kTransitionStepRange_s, "fixed RK4 step"),
      H2_REAL("transition.control_rate_Hz", flight.control_rate_Hz, "Hz", kControlRateRange_Hz,
              "controller and allocator update rate (<= 1 / step_s)"),
      H2_REAL("transition.max_time_s", flight.max_time_s, "s", kTransitionMaxTimeRange_s,
              "simulated time at most (>= duration_s)"),
      H2_REAL("transition.altitude_m", flight.altitude_m, "m", kTransitionAltitudeRange_m,
              "height above ground at the start (Dryden scale lengths, MIL-F-8785C)"),
      H2_REAL("transition.speed_tolerance", flight.speed_tolerance, "-", kSpeedToleranceRange,
              "cruise reached within this share of the target airspeed"),
      H2_REAL("transition.hold_s", flight.hold_s, "s", kHoldTimeRange_s,
              "the cruise condition must hold this long"),
      H2_REAL("transition.max_altitude_loss_m", flight.max_altitude_loss_m, "m",
              kMaxAltitudeLossRange_m, "limit: altitude lost below the start (seed 6.2.2)"),
      H2_REAL("transition.max_pitch_deg", flight.max_pitch_deg, "deg", kMaxPitchRange_deg,
              "limit: |theta| < theta_max (seed 6.2.2)"),
      H2_REAL("transition.max_saturation_time_s", flight.max_saturation_time_s, "s",
              kMaxSaturationTimeRange_s,
              "limit: time an actuator is at its limit to hold altitude and attitude "
              "(with saturation_criterion = \"limit\")"),
      H2_CHOICE("transition.saturation_criterion", flight.saturation_criterion, SaturationCriterion,
                (SV{"diagnostic", "limit"}),
                "the time saturated: an output only, or a failure past max_saturation_time_s"),
      H2_REAL("transition.max_bank_deg", flight.max_bank_deg, "deg", kMaxBankRange_deg,
              "limit: |phi| (ArduPilot's default lean-angle limit, 30)"),
      H2_REAL("transition.max_heading_deviation_deg", flight.max_heading_deviation_deg, "deg",
              kMaxHeadingDeviationRange_deg,
              "limit: |psi| off the heading (FAA ACS heading tolerance, 10)"),
      H2_REAL("transition.max_track_deviation_m", flight.max_track_deviation_m, "m",
              kMaxTrackDeviationRange_m,
              "limit: lateral distance from the intended track (5: the altitude loss limit sideways)"),
      H2_REAL("transition.min_airspeed_stall_ratio", flight.min_airspeed_stall_ratio, "-",
              kMinAirspeedStallRatioRange,
              "limit: airspeed >= this x V_s once t >= duration_s (1.2 V_s, 14 CFR 25.107; 0: off)"),
      H2_REAL("transition.max_airspeed_ratio", flight.max_airspeed_ratio, "-",
              kMaxAirspeedRatioRange,
              "limit: airspeed <= this x the target airspeed (V_D >= 1.25 V_C, 14 CFR 23.335; 0: off)"),
      H2_REAL("transition.max_time_to_cruise_s", flight.max_time_to_cruise_s, "s",
              kMaxTimeToCruiseRange_s,
              "limit: cruise reached within this time (PX4 VT_TRANS_TIMEOUT, 15)"),
      H2_REAL("transition.wind_speed_m_s", flight.wind_speed_m_s, "m/s", range(0, false, 50, false),
              "steady wind during the transition"),
      H2_REAL("transition.wind_from_deg", flight.wind_from_deg, "deg",
              range(-360, false, 360, false),
              "where the wind comes from relative to the heading: 0 head-on, 90 right"),
      H2_REAL("transition.gust_amplitude_m_s", flight.gust_amplitude_m_s, "m/s",
              kGustAmplitudeRange_m_s, "1-cosine gust peak (0: none; vertical > 0: updraft)"),
      H2_REAL("transition.gust_start_s", flight.gust_start_s, "s", kGustStartRange_s,
              "gust start time"),
      H2_REAL("transition.gust_duration_s", flight.gust_duration_s, "s", kGustDurationRange_s,
              "whole 1-cosine wave"),
      H2_CHOICE("transition.gust_axis", flight.gust_axis, GustAxis,
                (SV{"vertical", "longitudinal", "lateral"}),
                "gust direction: up, against the heading, or from the left"),
      H2_REAL("transition.turbulence_wind_at_20ft_m_s", flight.turbulence_wind_at_20ft_m_s, "m/s",
              range(0, false, 40, false),
              "Dryden turbulence (MIL-F-8785C low altitude) for this W20 wind; 0: none"),
      // Motor failures (issue 16 item 4, models/motor_failure.hpp).
      H2_REAL("transition.hover_hold_s", flight.hover_hold_s, "s", kPhaseHoldRange_s,
              "hover before the tilt starts (the tilt's times count from its end); 0: none"),
      H2_REAL("transition.cruise_hold_s", flight.cruise_hold_s, "s", kPhaseHoldRange_s,
              "flight in cruise after cruise is reached, the criteria watching; 0: none"),
      // The back-transition and landing (issue 16 item 3, models/landing.hpp).
      H2_CHOICE("transition.phase", flight.phase, TransitionPhase, (SV{"forward", "back", "both"}),
                "transition kind and simulate: hover-to-cruise, cruise-to-hover and landing, "
                "or both in one flight"),
      H2_REAL("transition.back_duration_s", flight.landing.back_duration_s, "s", kBackDurationRange_s,
              "t_trans of the reversed eq. (39); 0: duration_s"),
      H2_REAL("transition.back_cruise_hold_s", flight.landing.cruise_hold_s, "s", kCruiseHoldRange_s,
              "phase back: cruise held before the back-transition starts; both: after cruise is reached"),
      H2_REAL("transition.descent_rate_m_s", flight.landing.descent_rate_m_s, "m/s", kDescentRateRange_m_s,
              "commanded descent after hover (PX4 MPC_Z_VEL_MAX_DN, 1)"),
      H2_REAL("transition.final_descent_rate_m_s", flight.landing.final_descent_rate_m_s, "m/s",
              kDescentRateRange_m_s, "descent below final_altitude_m (ArduPilot Q_LAND_SPEED, 0.5)"),
      H2_REAL("transition.final_altitude_m", flight.landing.final_altitude_m, "m", kFinalAltitudeRange_m,
              "height of the final descent (ArduPilot Q_LAND_FINAL_ALT, 6)"),
      H2_REAL("transition.max_touchdown_sink_rate_m_s", flight.landing.max_touchdown_sink_rate_m_s, "m/s",
              kMaxTouchdownSinkRateRange_m_s,
              "limit: sink rate at contact (7 ft/s, CS/14 CFR 23.473(d))"),
      H2_REAL("transition.max_touchdown_ground_speed_m_s", flight.landing.max_touchdown_ground_speed_m_s,
              "m/s", kMaxTouchdownGroundSpeedRange_m_s,
              "limit: ground speed at contact (PX4 LNDMC_XY_VEL_MAX, 1.5)"),
      H2_REAL("transition.max_time_to_hover_s", flight.landing.max_time_to_hover_s, "s",
              kMaxTimeToHoverRange_s, "limit: hover reached within this time of the back-transition"),
      H2_REAL("transition.landing_max_time_s", flight.landing.landing_max_time_s, "s",
              kLandingMaxTimeRange_s, "back-transition and landing simulated at most this long"),
      H2_REAL("transition.motor_out_final_descent_rate_m_s", flight.landing.motor_out_final_descent_rate_m_s,
              "m/s", kMotorOutFinalDescentRateRange_m_s,
              "final descent with a known failed motor; 0: descent_rate_m_s (no slow-down)"),

      H2_CHOICE("failure.model", flight.failure.model, FailureModel,
                (SV{"none", "rate", "probability"}),
                "transition: a motor failure per sample: none; rate_per_hour per motor "
                "(exponential time over the exposed time); probability per flight in a phase"),
      H2_CHOICE("failure.rotor", flight.failure.rotor, FailureRotorChoice,
                (SV{"any", "1", "2", "3", "4", "5"}), "the motor that fails: any (uniform over 1-5) or one"),
      H2_REAL("failure.rate_per_hour", flight.failure.rate_per_hour, "1/h", kFailureRateRange_per_hour,
              "failure.model = rate: failures per motor flight hour (assumed 1e-4)"),
      H2_REAL("failure.probability", flight.failure.probability, "-", kFailureProbabilityRange,
              "failure.model = probability: chance of a failure per flight"),
      H2_CHOICE("failure.phase", flight.failure.phase, FailurePhaseChoice,
                (SV{"hover", "transition", "cruise", "back_transition", "landing", "any"}),
                "failure.model = probability: the phase it happens in (hover needs "
                "transition.hover_hold_s > 0, cruise a cruise hold, back_transition and landing "
                "transition.phase back or both)"),
      H2_CHOICE("failure.timing", flight.failure.timing, FailureTiming, (SV{"uniform", "fixed"}),
                "failure.model = probability: uniform in the phase, or fixed_time_s after its start"),
      H2_REAL("failure.fixed_time_s", flight.failure.fixed_time_s, "s", kFailureTimeRange_s,
              "failure.timing = fixed: the time after the phase's start (below the phase's time)"),
      H2_REAL("failure.detection_delay_s", flight.failure.detection_delay_s, "s",
              kFailureDetectionDelayRange_s,
              "the controller allocates to the failed motor this long before it knows"),
      H2_REAL("failure.recovery_bank_deg", flight.failure.recovery_bank_deg, "deg",
              kRecoveryAngleRange_deg,
              "outcome landed needs max |phi| within this (AURTA upset threshold, 45)"),
      H2_REAL("failure.recovery_pitch_deg", flight.failure.recovery_pitch_deg, "deg",
              kRecoveryAngleRange_deg,
              "outcome landed needs max |theta| within this (AURTA upset threshold, 25)"),
      H2_REAL("atmosphere.altitude_m", atmosphere.altitude_m, "m", kAtmosphereAltitudeRange_m,
              "ISA troposphere altitude (0: rho = 1.225, seed 1.1.1)"),
      H2_REAL("atmosphere.isa_offset_K", atmosphere.isa_offset_K, "K", kIsaOffsetRange_K,
              "ISA temperature offset"),

      H2_REAL("sizing.initial_hydrogen_kg", sizing.initial_hydrogen_kg, "kg",
              kInitialHydrogenRange_kg, "m_H2^(0), the guess (seed 13.2.2: 0.5)"),
      H2_REAL("sizing.tolerance_kg", sizing.tolerance_kg, "kg", kSizingToleranceRange_kg,
              "epsilon of eq. 67 (seed 10.2: 0.01)"),
      H2_INT("sizing.max_iterations", sizing.max_iterations, kSizingIterationsRange,
             "iteration cap"),
      H2_REAL("sizing.relaxation", sizing.relaxation, "-", kEfficiencyRange,
              "lambda of eq. 68; 1 = none (seed 10.3: 0.5-0.7 if oscillating)"),
      H2_REAL("sizing.max_takeoff_mass_kg", sizing.max_takeoff_mass_kg, "kg",
              kMaxTakeoffMassRange_kg,
              "the heaviest closure looked for: none below it is status no_closure"),

      H2_REAL("as_built.takeoff_mass_kg", as_built.takeoff_mass_kg, "kg", kAsBuiltMassRange_kg,
              "analyze, study.nominal_design = \"as_built\": the takeoff mass as weighed; 0: "
              "the sum of the parts (eq. 66)"),
      H2_REAL("as_built.hydrogen_kg", as_built.hydrogen_kg, "kg", kAsBuiltMassRange_kg,
              "as built: hydrogen loaded at takeoff; 0: a full tank of storage.tank_volume_L at "
              "storage.pressure_bar and storage.temperature_K"),
      H2_REAL("as_built.tank_vessel_kg", as_built.tank_vessel_kg, "kg", kAsBuiltMassRange_kg,
              "as built: the dry vessel; 0: the storage model's for the full tank (per_litre: "
              "kg/L x volume; gravimetric: m_H2,full (1/GD - 1))"),
      H2_CHOICE("published.quantity", published.quantity, PublishedQuantity,
                (SV{"none", "hover_endurance_s", "loiter_endurance_s", "cruise_endurance_s",
                    "cruise_range_m", "best_range_m"}),
                "analyze: the published figure of the aircraft the study predicts"),
      H2_REAL("published.value", published.value, "s or m", range(0.0, false, 1e12, false),
              "analyze: the published figure (seconds or metres, as published.quantity)"),

      H2_REAL("requirements.min_thrust_to_weight", requirements.min_thrust_to_weight, "-",
              range(0, true, 10, false), "T_max/W required (seed 12.4: > 1.5)"),
      H2_REAL("requirements.landing_reserve_fraction", requirements.landing_reserve_fraction, "-",
              range(0, false, 10, false),
              "hydrogen that must remain at landing, as a share of the hydrogen used"),
  };
  return kFields;
}

#undef H2_REAL
#undef H2_INT
#undef H2_CHOICE
#undef H2_TEXT

std::string number_text(double v) {
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  std::ostringstream out;
  out.precision(10);
  out << v;
  return out.str();
}

size_t edit_distance(std::string_view a, std::string_view b) {
  std::vector<size_t> row(b.size() + 1);
  for (size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (size_t i = 1; i <= a.size(); ++i) {
    size_t diag = row[0];
    row[0] = i;
    for (size_t j = 1; j <= b.size(); ++j) {
      const size_t up = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diag + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diag = up;
    }
  }
  return row[b.size()];
}

}  // namespace

bool FieldSpec::can_vary() const {
  if (type == FieldType::text) return false;
  return !path.starts_with("study.") && !path.starts_with("sizing.") &&
         !path.starts_with("as_built.") && !path.starts_with("published.") &&
         !path.starts_with("fuel_cell.polarization.preset");
}

bool FieldSpec::in_range(double v) const { return contains(range, v); }

std::string range_text(const FieldRange& range) {
  return std::string(range.min_open ? "(" : "[") + number_text(range.min) + ", " +
         number_text(range.max) + (range.max_open ? ")" : "]");
}

std::string FieldSpec::range_text() const {
  switch (type) {
    case FieldType::real:
    case FieldType::integer: return h2vtol::range_text(range);
    case FieldType::choice: {
      std::string out = "one of ";
      for (size_t i = 0; i < choices.size(); ++i) {
        out += (i ? ", " : "") + std::string("\"") + std::string(choices[i]) + "\"";
      }
      return out;
    }
    case FieldType::text: return "text";
  }
  return "";
}

std::string FieldSpec::default_string() const {
  switch (type) {
    case FieldType::real: return number_text(default_number);
    case FieldType::integer: return number_text(default_number);
    case FieldType::choice:
    case FieldType::text: return "\"" + std::string(default_text) + "\"";
  }
  return "";
}

std::string FieldSpec::value_string(const Study& s) const {
  switch (type) {
    case FieldType::real: return number_text(get_real(s));
    case FieldType::integer: return std::to_string(get_choice(s));
    case FieldType::choice: return "\"" + std::string(choices[get_choice(s)]) + "\"";
    case FieldType::text: return "\"" + get_text(s) + "\"";
  }
  return "";
}

std::span<const FieldSpec> study_fields() { return table(); }

const FieldSpec* find_field(std::string_view path) {
  for (const FieldSpec& f : table()) {
    if (f.path == path) return &f;
  }
  return nullptr;
}

std::string closest_field(std::string_view path) {
  std::string best;
  size_t best_distance = std::max<size_t>(3, path.size() / 4) + 1;
  for (const FieldSpec& f : table()) {
    const size_t d = edit_distance(path, f.path);
    if (d < best_distance) {
      best_distance = d;
      best = std::string(f.path);
    }
  }
  return best;
}

}  // namespace h2vtol
