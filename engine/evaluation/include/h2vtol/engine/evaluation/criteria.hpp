#pragma once
// The success criteria, once: for a design flown on its mission, one signed relative margin per
// criterion and the failure bits, a criterion failing exactly when its margin is < 0 (the bits
// are computed from the margins). `h2vtol run` stores the bits, `h2vtol size` prints them as
// design checks, and `h2vtol optimize` takes the smallest margin as the limit state of its
// chance constraint.
#include <array>
#include <cstdint>
#include <string_view>

#include "h2vtol/engine/study/outputs.hpp"
#include "h2vtol/engine/study/study.hpp"
#include "h2vtol/models/mission.hpp"
#include "h2vtol/models/sizing.hpp"
#include "h2vtol/models/back_transition.hpp"
#include "h2vtol/models/transition.hpp"

namespace h2vtol {

enum class Criterion : int {
  hydrogen,          // (usable hydrogen - used x (1 + landing reserve)) / usable hydrogen
  power,             // (P_FC,net + P_batt,max - P_peak) / (P_FC,net + P_batt,max)
  battery_energy,    // (usable - deepest depletion) / usable, in Wh; usable = capacity x
                     // (initial charge - (1 - depth of discharge))
  thrust_to_weight,  // (T_max n / W - min) / min (eq. 82; none when the minimum is 0)
  cruise_stall,      // (C_L,max - max(C_L flown, C_L required)) / C_L,max at cruise (a wing)
  loiter_stall,      // (C_L,max - C_L required) / C_L,max at the loiter speed (loiter on the wing)
  ground_speed,      // (V - headwind) / V on the worst leg flown (0: the leg cannot be flown)
  fuel_cell_curve,   // no continuous margin: -kMarginlessFailure when a segment is above the
                     // polarization curve's maximum power
  tank_volume,       // (V_max - V_tank) / V_max (none when storage.max_volume_L = 0)
  rotor_clearance,   // (closest hub spacing - 2 R) / (2 R) in the layout (components.hpp)
};
inline constexpr int kCriterionCount = 10;
std::string_view criterion_name(int criterion);
// The /failure_modes bit a criterion sets (both stall criteria set kFailStall, ground_speed
// kFailWind).
uint32_t criterion_failure_bit(Criterion criterion);

// The margin of a failure that has no continuous margin (the fuel cell curve, a leg flown at a
// ground speed of exactly 0).
inline constexpr double kMarginlessFailure = 1e-6;

struct CriteriaResult {
  // Per criterion; +infinity where it does not apply (the mission was not flown, no loiter on
  // the wing, no thrust-to-weight minimum).
  std::array<double, kCriterionCount> margin{};
  uint32_t failures = 0;      // FailureBit mask of the criteria with margin < 0
  bool mission_flown = true;  // false when a leg's ground speed is not positive
  // A margin that is not a number (a model result that could not be computed) fails.
  bool ok(Criterion c) const { return margin[static_cast<int>(c)] >= 0.0; }
  bool all_ok() const { return failures == 0; }
  // The limit state g: the smallest margin, 1 when no criterion applies, -1 when a margin is not
  // a number or -inf; g < 0 exactly when a criterion fails.
  double limit_state() const;
};

// The criteria of the aircraft `aircraft` (as sized or built: rotors, wing, fuel cell, battery,
// storage) carrying `hydrogen_loaded_kg` in a tank of `tank_volume_L` that flew `mission` at a
// thrust-to-weight ratio of `thrust_to_weight` (eq. 82), against the study's requirements,
// mission and layout (`p`).
CriteriaResult evaluate_criteria(const ModelParams& p, const AircraftParams& aircraft,
                                 double hydrogen_loaded_kg, double tank_volume_L,
                                 double thrust_to_weight, const MissionResult& mission);

// The design checks of `h2vtol size` (seed 12.4, the peak-power and battery checks): the criteria
// of the sized design.
struct DesignChecks {
  CriteriaResult criteria;
  bool thrust_to_weight_ok;  // T_max / W >= requirements.min_thrust_to_weight (seed 12.4)
  bool cruise_stall_ok;      // cruise C_L (fixed or required) <= C_L,max
  bool loiter_stall_ok;
  bool battery_ok;           // battery capacity covers the energy above the fuel cell rating
  bool power_ok;             // peak power <= fuel cell rating + battery.max_power_W
  bool fuel_cell_curve_ok;   // every segment under the polarization curve's maximum
  bool hydrogen_ok;          // usable hydrogen >= used x (1 + requirements.landing_reserve_fraction)
  bool ground_speed_ok;      // every cruise leg has a positive ground speed
  bool tank_volume_ok;       // the tank fits storage.max_volume_L
  bool rotor_clearance_ok;   // no two rotor disks overlap

  bool all_ok() const { return criteria.all_ok(); }
};

DesignChecks check_design(const Study& study, const SizingResult& result);

// The success criteria of a simulated transition (study.kind = "transition", the limits of
// models/transition.hpp, seed 6.2.2, and the consequence limits of
// models/transition_criteria.hpp), as signed relative margins: each < 0 exactly when
// simulate_transition sets its failure bit (transition_failures).
enum class TransitionCriterion : int {
  altitude_loss,    // (max loss - loss) / max loss; -1 when the aircraft hit the ground
  pitch,            // (max pitch - max |theta|) / max pitch
  saturation_time,  // (max time - time saturated) / max time (max 0: -time saturated); +inf
                    // unless transition.saturation_criterion = "limit"
  reached,          // (max time to cruise - time to cruise) / max time to cruise;
                    // -kMarginlessFailure when never reached
  divergence,       // +inf, -kMarginlessFailure when the state left the envelope
  bank,             // (max bank - max |phi|) / max bank
  heading,          // (max deviation - max |psi|) / max deviation
  track,            // (max deviation - max |y_E|) / max deviation
  airspeed_low,     // (min wing-borne V - k V_s) / (k V_s), k = min_airspeed_stall_ratio;
                    // +inf when k = 0 or the tilt never completed
  airspeed_high,    // (k V_target - max V) / (k V_target), k = max_airspeed_ratio; +inf at k = 0
};
inline constexpr int kTransitionCriterionCount = 10;
std::string_view transition_criterion_name(int criterion);

// The margins (margin[0..kTransitionCriterionCount), the rest +inf) and failure bits (the
// /failure_modes transition bits) of transition `t` flown against the limits of `params`.
CriteriaResult evaluate_transition_criteria(const TransitionParams& params,
                                            const TransitionResult& t);

// The back-transition and landing's criteria (transition.phase = "back" or "both", models/
// back_transition.hpp), their margins after the transition's (margin_landing_<name>):
enum class LandingCriterion : int {
  hover_time,            // (max time - time to hover) / max time; -kMarginlessFailure when never
  touchdown_sink_rate,   // (max - sink rate at contact) / max; -kMarginlessFailure without contact
  touchdown_ground_speed,  // (max - ground speed at contact) / max; likewise
};
inline constexpr int kLandingCriterionCount = 3;
std::string_view landing_criterion_name(int criterion);
// margin[0..kLandingCriterionCount) and the /failure_modes bits of the landing `b` (its
// consequence bits, as the transition's, included) against `params`; the consequence
// criteria's margins of the landing are folded into the limit state only (their bits show).
CriteriaResult evaluate_landing_criteria(const TransitionParams& params, const BackTransitionResult& b);

}  // namespace h2vtol
