#pragma once
// A study: what a study file says, after defaults and overrides, as the models' parameter structs.
#include <string>
#include <vector>

#include "h2vtol/engine/uq/distributions.hpp"
#include "h2vtol/engine/uq/rare_event.hpp"
#include "h2vtol/engine/uq/sampler.hpp"
#include "h2vtol/engine/study/optimize_spec.hpp"

#include "h2vtol/models/aircraft.hpp"
#include "h2vtol/models/aircraft_dynamics.hpp"
#include "h2vtol/models/failure_flight.hpp"
#include "h2vtol/models/analysis.hpp"
#include "h2vtol/models/atmosphere.hpp"
#include "h2vtol/models/mission.hpp"
#include "h2vtol/models/sizing.hpp"
#include "h2vtol/models/transition.hpp"

namespace h2vtol {

struct Requirements {
  double min_thrust_to_weight = 1.5;     // seed 12.4
  double landing_reserve_fraction = 0.1;  // hydrogen left at landing, share of the hydrogen used
};

// What a study does (study.kind): size one design; sample designs and size each
// (design_space); size the nominal design once and fly it with sampled as-built and as-flown
// values (reliability); or both, an inner reliability sample per sampled design (nested).
// transition: size the nominal design once and fly its hover-to-cruise transition (6-DOF) with
// sampled mass, CG, inertia, wind and gust values.
// sensitivity: Sobol indices of a base kind's outputs (sensitivity.base) from the Saltelli design.
enum class StudyKind { sizing, design_space, reliability, nested, transition, sensitivity };

// How P(limit_state < 0) is estimated (study.estimator): plain sampling of the study's sampler,
// or a rare-event estimator in standard normal space (engine/uq/rare_event.hpp).
enum class Estimator { monte_carlo, form, importance_sampling, subset };
// The kind whose model a sensitivity study analyses.
enum class SensitivityBase { reliability, design_space, transition };
enum class FormMethodChoice { hlrf, slsqp, cobyla };

// [sensitivity]: the Saltelli design (N = study.samples base rows, N (d + 2) evaluations).
struct SensitivityStudyParams {
  SensitivityBase base = SensitivityBase::reliability;
  int bootstrap = 500;  // bootstrap resamples of the 95 % intervals
};

// [rare_event]: the settings of study.estimator's form, importance_sampling and subset.
// [rare_event]: where a setting is the estimator's own, its default is the estimator's
// (engine/uq/rare_event.hpp).
struct RareEventStudyParams {
  FormMethodChoice form_method = FormMethodChoice::hlrf;
  double gradient_step = FormParams{}.gradient_step;  // finite differences in standard normal space
  double target_cov = ImportanceSamplingParams{}.target_cov;  // importance sampling stops here
  int max_evaluations = 1000000; // importance sampling's budget
  int batch = static_cast<int>(ImportanceSamplingParams{}.batch_size);  // IS: between checks
  // Importance sampling: the share of samples from N(0, I) (the defensive mixture).
  double defensive_fraction = ImportanceSamplingParams{}.defensive_fraction;
  int samples_per_level = 2000;  // subset simulation: N per level
  double p0 = SubsetParams{}.p0; // subset simulation: the intermediate conditional probability
  int repetitions = 10;          // subset simulation: independent runs (their spread: the interval)
};

// The nominal design of a reliability or transition study: sized from the mission (size_aircraft)
// or the aircraft as built ([as_built], models/analysis.hpp).
enum class NominalDesignChoice { sized, as_built };

enum class StopStatistic { mean, quantile };

struct RunParams {
  StudyKind kind = StudyKind::sizing;
  NominalDesignChoice nominal_design = NominalDesignChoice::sized;
  int samples = 1000;        // samples (nested: outer designs)
  int seed = 1;
  SamplerKind sampler = SamplerKind::monte_carlo;
  int inner_samples = 1000;  // nested: reliability samples per design
  // [study.stop]: adaptive stopping (study.samples is then the most samples a run takes). The run
  // stops at the first checkpoint (every stop_every samples) where every target given holds.
  double stop_p_success_half_width = 0.0;  // 0: none
  double stop_relative_half_width = 0.0;   // of study_stop_output's statistic; 0: none
  StopStatistic stop_statistic = StopStatistic::mean;
  double stop_probability = 0.5;           // the quantile's probability (statistic quantile)
  int stop_every = 4096;
  int replicates = 8;        // sobol, latin_hypercube: sample i belongs to replicate i % R
  Estimator estimator = Estimator::monte_carlo;
  SensitivityStudyParams sensitivity{};
  RareEventStudyParams rare_event{};
};

// Coefficients of eq. (52): a preset's published fit (the AeroStak 200 W, or the Horizon H-series
// cell fitted to the FCS-C5000 curve), or the fuel_cell.polarization.* fields (custom).
enum class PolarizationPreset { aerostak_200w, horizon_h_series, custom };

// The 6-DOF model's fields beyond the sizing model (geometry of seed 2.3, aerodynamic
// derivatives of eq. 32-34 and the elevator, the transition of section 6.2 and its limits).
// Angles are in degrees here (as a study file gives them) and converted where the model is built
// (engine/evaluation/src/design.cpp). A field that lands one to one in a model's struct
// (AeroParams, VehicleGeometry, TransitionParams, OneCosineGust) takes that struct's default.
enum class TransitionModel { hover_power, simulated };  // segment 2 of the mission
enum class GustAxis { vertical, longitudinal, lateral };
enum class TiltScheduleChoice { smoothstep, linear };

struct FlightStudyParams {
  double front_rotor_x_m = 0.6;   // x_f (seed 2.3)
  double rear_rotor_x_m = -0.6;   // x_r: rotors 2-3 clear rotors 4-5 up to R = 0.3 m
  double wing_rotor_y_m = 0.8;    // y_w
  double arm_length_m = 0.5;      // multirotor / coaxial: hub distance from the centre
  double cg_offset_x_m = 0.0;     // CG ahead of the reference point
  double cg_offset_y_m = 0.0;     // CG to the right
  // C_Q of eq. (31); 0: derived from the rotor, sqrt(T_max / (2 rho A)) / (FM V_tip)
  // (controls.hpp, issue 16: the model's 0.01 was about 5 times too low).
  double torque_coefficient = 0.0;
  // Rotors 2-3's differential tilt for yaw (issue 16), +-10 deg about the scheduled tilt: the
  // range of a tri-tiltrotor's yaw tilt servo (assumed; 0: the seed's common tilt).
  double max_differential_tilt_deg = 10.0;
  double mean_chord_m = 0.0;      // 0: S / b
  double roll_moment_beta = AeroParams{}.roll_moment_beta;
  double pitch_moment_alpha = AeroParams{}.pitch_moment_alpha;
  double yaw_moment_beta = AeroParams{}.yaw_moment_beta;
  double pitch_moment_zero = AeroParams{}.pitch_moment_zero;
  // The elevator the seed's aircraft lacks (AeroParams defaults to the seed: none), without which
  // it cannot trim in cruise (aircraft_dynamics.hpp): C_m,de = -1 per rad, +-25 deg.
  double elevator_pitch_moment_per_rad = -1.0;
  double elevator_max_deg = 25.0;
  // Rate damping; 0: estimated from the geometry (controls.hpp, issue 16).
  double roll_damping = 0.0;
  double pitch_damping = 0.0;
  double yaw_damping = 0.0;
  double side_force_beta = 0.0;  // C_Y,beta; 0: the fin's estimate (controls.hpp)
  double tail_arm_m = 1.0;  // l_t = l_v behind the CG, for the damping estimates (assumed)
  // Ailerons and rudder (issue 16; the seed has none): the Aerosonde's derivatives of Beard &
  // McLain, "Small Unmanned Aircraft" (2012), appendix E (C_l,da 0.08, C_n,da 0.06, C_n,dr
  // -0.032, C_l,dr 0.105), +-25 deg as the elevator.
  double aileron_roll_moment_per_rad = 0.08;
  double aileron_yaw_moment_per_rad = 0.06;
  double aileron_max_deg = 25.0;
  double rudder_yaw_moment_per_rad = -0.032;
  double rudder_roll_moment_per_rad = 0.105;
  double rudder_max_deg = 25.0;
  double inertia_scale = 1.0;     // multiplies the eq. (2) tensor
  TiltScheduleChoice schedule = TiltScheduleChoice::smoothstep;
  double duration_s = TransitionParams{}.duration_s;
  double max_tilt_deg = kDefaultMaxTilt_deg;
  double target_airspeed_m_s = 0.0;  // 0: mission.cruise_speed_m_s
  double step_s = TransitionParams{}.step_s;
  double control_rate_Hz = TransitionParams{}.gains.control_rate_Hz;
  double max_time_s = TransitionParams{}.max_time_s;
  double altitude_m = TransitionParams{}.altitude_m;
  double speed_tolerance = TransitionParams{}.speed_tolerance;
  double hold_s = TransitionParams{}.hold_s;
  double max_altitude_loss_m = TransitionParams{}.max_altitude_loss_m;
  double max_pitch_deg = kDefaultMaxPitch_deg;
  double max_saturation_time_s = TransitionParams{}.max_saturation_time_s;
  // The consequence limits (models/transition_criteria.hpp: defaults and their sources).
  SaturationCriterion saturation_criterion = TransitionParams{}.saturation_criterion;
  double max_bank_deg = kDefaultMaxBank_deg;
  double max_heading_deviation_deg = kDefaultMaxHeadingDeviation_deg;
  double max_track_deviation_m = kDefaultMaxTrackDeviation_m;
  double min_airspeed_stall_ratio = kDefaultMinAirspeedStallRatio;
  double max_airspeed_ratio = kDefaultMaxAirspeedRatio;
  double max_time_to_cruise_s = kDefaultMaxTimeToCruise_s;
  double wind_speed_m_s = 0.0;
  double wind_from_deg = 0.0;        // relative to the heading: 0 head-on, 90 from the right
  double gust_amplitude_m_s = OneCosineGust{}.amplitude_m_s;
  double gust_start_s = OneCosineGust{}.start_s;
  double gust_duration_s = OneCosineGust{}.duration_s;
  GustAxis gust_axis = GustAxis::vertical;
  double turbulence_wind_at_20ft_m_s = 0.0;  // 0: no turbulence
  // Motor failures (issue 16, models/motor_failure.hpp): the holds before the tilt and after
  // cruise is reached (0: none), and the [failure] section.
  double hover_hold_s = TransitionParams{}.hover_hold_s;
  double cruise_hold_s = TransitionParams{}.cruise_hold_s;
  FailureStudyParams failure{};
  // The back-transition and landing (issue 16 item 3, models/landing.hpp: defaults, sources).
  TransitionPhase phase = TransitionPhase::forward;
  LandingParams landing{};  // every transition.* field of landing.hpp
  TransitionModel transition_model = TransitionModel::hover_power;
};
// The exposed time of each phase the flight flies (models/failure_flight.hpp: flight_phases).
FlightPhases failure_phases(const FlightStudyParams& flight);

// [published]: a published figure of the aircraft that `h2vtol analyze` predicts (studies/aircraft).
enum class PublishedQuantity {
  none,
  hover_endurance_s,
  loiter_endurance_s,
  cruise_endurance_s,
  cruise_range_m,
  best_range_m,
};
struct PublishedFigure {
  PublishedQuantity quantity = PublishedQuantity::none;
  double value = 0.0;  // s or m, as the quantity
};

// Every numeric and choice field of a study: what one sample copies and varies. Plain data
// (no strings, no heap), so a per-sample copy is a memcpy.
struct ModelParams {
  AircraftParams aircraft{};
  MissionParams mission{};
  SizingParams sizing{};
  AtmosphereParams atmosphere{};
  Requirements requirements{};
  FlightStudyParams flight{};
  PolarizationPreset polarization_preset = PolarizationPreset::aerostak_200w;
  RunParams run{};
  AsBuiltParams as_built{};
  PublishedFigure published{};
};

struct FieldSpec;

// Which values a sampled field stands for in a nested study: the design (outer sample) or the
// aircraft as built and flown (inner sample). design_space uses every sampled field as design,
// reliability every one as flight.
enum class Stage { design, flight };

struct SampledField {
  std::string path;
  const FieldSpec* field = nullptr;
  Distribution distribution;
  double nominal = 0.0;  // the value the nominal design is sized with (for a choice: its index)
  Stage stage = Stage::flight;  // default: design in a design_space study, else flight
  bool stage_given = false;     // the file says stage = ...
  int line = 0;
};

// A Spearman rank correlation between two sampled fields (Gaussian copula).
struct RankCorrelation {
  std::string a;
  std::string b;
  double rank = 0.0;
  int line = 0;
};

// [expect]: checks `h2vtol run` makes against the 95 % interval of the probability of success.
// [[expect.output]]: a statistic of an output whose 95 % interval must lie within [min, max]
// (a lower end >= min, an upper end <= max).
struct OutputExpectation {
  std::string output;
  StopStatistic statistic = StopStatistic::mean;
  double probability = 0.5;  // statistic quantile
  bool has_min = false;
  double min = 0.0;
  bool has_max = false;
  double max = 0.0;
  int line = 0;
};

struct Expectations {
  std::vector<OutputExpectation> outputs;
  bool has_p_success_min = false;
  double p_success_min = 0.0;  // passes when the interval's lower end is >= this
  bool has_p_success_max = false;
  double p_success_max = 1.0;  // passes when the interval's upper end is <= this
};

struct Study : ModelParams {
  std::string name;
  std::string description;
  std::vector<SampledField> sampled;        // in file order
  std::vector<RankCorrelation> correlations;
  Expectations expect;
  std::string stop_output;                  // study.stop.output ("" when none)
  OptimizeSpec optimize;                    // [optimize] (h2vtol optimize)
  // storage.gravimetric_density was not given: it follows the (possibly sampled) preset.
  bool gravimetric_density_from_preset = true;

  std::string source_path;              // the file it came from ("" when built in code)
  std::vector<std::string> fields_set;  // dotted paths given in the file or by --set
};

// "path=value" overrides, as given to --set.
struct Override {
  std::string path;
  std::string value;
};

// A study with every field at its default (the seed's section 13 values where it gives them).
Study default_study();

// Reads a TOML study file, applies the overrides, validates every field against the field table
// and the models' validators. Throws InputError whose message names the file, the line where
// known, the field, its value and the allowed range.
Study load_study(const std::string& path, const std::vector<Override>& overrides = {});

// The same from TOML text (source_name is used in messages).
Study parse_study(const std::string& toml_text, const std::string& source_name,
                  const std::vector<Override>& overrides = {});

// What a loaded study is allowed to be but probably should not: a reliability or transition
// study (or design space, nested) with no sampled field, whose samples are all the same flight.
// One message per warning, naming the file; `h2vtol run` prints them on stderr and runs.
std::vector<std::string> study_warnings(const Study& study);

// Parses "path=value" (the --set syntax). Throws InputError.
Override parse_override(const std::string& text);

// The air of the study's atmosphere.
Air study_air(const ModelParams& params);

// The effective study as TOML text (every field, sampled ones as distribution tables,
// correlations and expectations): parse_study of it gives the same study.
std::string study_to_toml(const Study& study);

const char* study_kind_name(StudyKind kind);
const char* estimator_name(Estimator estimator);
// The kind whose model a study's samples evaluate: study.kind, or sensitivity.base.
StudyKind model_kind(const RunParams& run);
const char* sampler_kind_name(SamplerKind kind);

}  // namespace h2vtol
