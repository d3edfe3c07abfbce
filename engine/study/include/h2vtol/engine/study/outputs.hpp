#pragma once
// What a study's samples store: the outputs of each study kind with their units, the /status
// codes and the /failure_modes bits (HDF5 layout in results/README.md), and the quantiles every
// summary reports. Names only: the criteria and kernels that set them are in engine/evaluation.
#include <array>
#include <cstdint>
#include <string_view>

namespace h2vtol {

// Outputs stored per sample (HDF5 /outputs/<name>).
enum class Output : int {
  takeoff_mass_kg,
  hydrogen_loaded_kg,
  hydrogen_used_kg,
  hydrogen_margin_kg,
  mission_energy_Wh,
  hover_power_W,
  cruise_power_W,
  peak_power_W,
  battery_energy_used_Wh,
  thrust_to_weight,
  tank_mass_kg,
  mission_time_min,
};
inline constexpr int kOutputCount = 12;
std::string_view output_name(int output);
std::string_view output_unit(int output);

// /status codes.
enum class SampleStatus : uint8_t {
  success = 0,
  criteria_failed = 1,       // flown (or sized), but a success criterion failed
  sizing_max_iterations = 2,
  sizing_diverged = 3,
  mission_infeasible = 4,    // a headwind at or above the airspeed
  input_out_of_range = 5,    // a sampled value outside its field's allowed range
  sizing_no_closure = 6,     // no mass closure below sizing.max_takeoff_mass_kg
  model_not_finite = 7,      // a model result was not a finite number (outputs stored as 0)
};
inline constexpr int kStatusCount = 8;
std::string_view status_name(int status);

// /failure_modes bits.
enum FailureBit : uint32_t {
  kFailHydrogen = 1u << 0,        // hydrogen carried < used + landing reserve
  kFailPower = 1u << 1,           // peak power > fuel cell rating + battery.max_power_W
  kFailBatteryEnergy = 1u << 2,   // battery drawn below 1 - battery.depth_of_discharge
  kFailThrustToWeight = 1u << 3,  // T_max / W < requirements.min_thrust_to_weight
  kFailStall = 1u << 4,           // cruise (or loiter) C_L above C_L,max
  kFailWind = 1u << 5,            // ground speed <= 0 on a leg
  kFailSizing = 1u << 6,          // design_space: no mass closure
  kFailInput = 1u << 7,           // a sampled value outside its field's range
  kFailFuelCellCurve = 1u << 8,   // a segment above the polarization curve's maximum power
  // study.kind = "transition" (seed 6.2.2 limits):
  kFailTransitionAltitude = 1u << 9,    // altitude loss > transition.max_altitude_loss_m
  kFailTransitionPitch = 1u << 10,      // |theta| > transition.max_pitch_deg
  kFailTransitionSaturation = 1u << 11, // saturated longer than transition.max_saturation_time_s
  kFailTransitionNotReached = 1u << 12, // cruise not reached within transition.max_time_to_cruise_s
  kFailTransitionDiverged = 1u << 13,   // the state left the envelope
  kFailTankVolume = 1u << 14,     // the tank needs more than storage.max_volume_L
  kFailRotorClearance = 1u << 15,  // neighbouring rotor disks overlap in the layout
  kFailNonFinite = 1u << 16,       // a model result was not a finite number
  // study.kind = "transition", the consequence limits (issue 16, models/transition_criteria.hpp):
  kFailTransitionBank = 1u << 17,          // |phi| > transition.max_bank_deg
  kFailTransitionHeading = 1u << 18,       // |psi| > transition.max_heading_deviation_deg
  kFailTransitionTrack = 1u << 19,         // |y_E| > transition.max_track_deviation_m
  kFailTransitionAirspeedLow = 1u << 20,   // wing-borne airspeed < min_airspeed_stall_ratio V_s
  kFailTransitionAirspeedHigh = 1u << 21,  // airspeed > max_airspeed_ratio V_target
  // study.kind = "transition", the back-transition and landing (issue 16 item 3,
  // models/back_transition.hpp; transition.phase = "back" or "both"):
  kFailTransitionHover = 1u << 22,          // hover not reached within max_time_to_hover_s
  kFailTransitionNoTouchdown = 1u << 23,    // no touchdown within landing_max_time_s
  kFailTransitionTouchdownSink = 1u << 24,  // sink rate at contact > max_touchdown_sink_rate_m_s
  kFailTransitionTouchdownSpeed = 1u << 25, // ground speed at contact > max_touchdown_ground_speed_m_s
};
inline constexpr int kFailureBitCount = 26;
// The bits a file or summary of the other kinds lists (reliability, design_space, nested and
// the optimizer: bits 0-16, as before the transition's consequence bits, which only a
// transition sets; their files stay as they were). transition_kind: the study flies the
// transition (kind transition, or a sensitivity or rare-event study of one).
inline constexpr int kMissionFailureBitCount = 17;
constexpr int listed_failure_bits(bool transition_kind) {
  return transition_kind ? kFailureBitCount : kMissionFailureBitCount;
}
std::string_view failure_bit_name(int bit);

// study.kind = "transition": outputs (HDF5 /outputs/<name>) of one simulated transition.
enum class TransitionOutput : int {
  takeoff_mass_kg,
  time_to_cruise_s,
  transition_energy_Wh,
  altitude_loss_m,
  altitude_gain_m,
  max_pitch_deg,
  saturation_time_s,
  final_airspeed_m_s,
  // The consequence metrics (issue 16, models/transition_criteria.hpp):
  max_bank_deg,
  max_heading_deviation_deg,
  max_track_deviation_m,
  min_wingborne_airspeed_m_s,  // 0 when the tilt never completed
  max_airspeed_m_s,
  // The back-transition and landing (transition.phase = "back" or "both" only: a forward
  // study's file has the 13 above alone): time to hover from the start of the back-transition,
  // sink rate and ground speed at contact (0 without one), the altitude lost below the
  // commanded profile, the energy of the back-transition and landing, and its largest |theta|,
  // |phi| and |y_E| (the consequence limits of transition_criteria.hpp apply to it too).
  time_to_hover_s,
  touchdown_sink_rate_m_s,
  touchdown_ground_speed_m_s,
  landing_altitude_loss_m,
  landing_energy_Wh,
  landing_max_pitch_deg,
  landing_max_bank_deg,
  landing_max_track_deviation_m,
};
inline constexpr int kTransitionOutputCount = 13;      // the forward transition's
inline constexpr int kLandingOutputCount = 8;          // the back-transition's, after them
inline constexpr int kTransitionAllOutputCount = kTransitionOutputCount + kLandingOutputCount;
std::string_view transition_output_name(int output);
std::string_view transition_output_unit(int output);

// The quantiles of every output summary (run, optimize): 5, 50, 95 and 99 %.
inline constexpr std::array<double, 4> kSummaryQuantiles = {0.05, 0.50, 0.95, 0.99};

}  // namespace h2vtol
