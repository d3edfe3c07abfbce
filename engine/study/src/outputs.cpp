#include "h2vtol/engine/study/outputs.hpp"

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
      "mission_infeasible", "input_out_of_range", "sizing_no_closure", "model_not_finite"};
  return kNames[s];
}

std::string_view failure_bit_name(int bit) {
  static constexpr std::string_view kNames[kFailureBitCount] = {
      "hydrogen", "power", "battery_energy", "thrust_to_weight", "stall",
      "wind",     "sizing", "input_out_of_range", "fuel_cell_curve",
      "transition_altitude_loss", "transition_pitch", "transition_saturation",
      "transition_not_reached", "transition_diverged", "tank_volume", "rotor_clearance",
      "non_finite", "transition_bank", "transition_heading", "transition_track",
      "transition_airspeed_low", "transition_airspeed_high", "transition_hover_not_reached",
      "transition_no_touchdown", "transition_touchdown_sink_rate", "transition_touchdown_ground_speed"};
  return kNames[bit];
}

std::string_view transition_output_name(int o) {
  static constexpr std::string_view kNames[kTransitionAllOutputCount] = {
      "takeoff_mass_kg", "time_to_cruise_s", "transition_energy_Wh", "altitude_loss_m",
      "altitude_gain_m", "max_pitch_deg",    "saturation_time_s",    "final_airspeed_m_s",
      "max_bank_deg",    "max_heading_deviation_deg", "max_track_deviation_m",
      "min_wingborne_airspeed_m_s", "max_airspeed_m_s", "time_to_hover_s",
      "touchdown_sink_rate_m_s", "touchdown_ground_speed_m_s", "landing_altitude_loss_m",
      "landing_energy_Wh", "landing_max_pitch_deg", "landing_max_bank_deg",
      "landing_max_track_deviation_m"};
  return kNames[o];
}

std::string_view transition_output_unit(int o) {
  static constexpr std::string_view kUnits[kTransitionAllOutputCount] = {
      "kg", "s", "Wh", "m", "m", "deg", "s", "m/s", "deg", "deg", "m", "m/s", "m/s",
      "s",  "m/s", "m/s", "m", "Wh", "deg", "deg", "m"};
  return kUnits[o];
}

}  // namespace h2vtol
