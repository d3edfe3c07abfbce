#pragma once
// Sizing consistent with the 6-DOF trim (issue 16 item 5, beyond the seed):
// - rotor.hover_thrust_split = "trimmed" sizes the hover power (eq. 38) from the per-rotor
//   thrusts of the hover trim (trim.hpp trim_hover) instead of equal shares: the seed layout's
//   3-vs-2 spin and unequal arms need unequal thrusts, and sum_i T_i^(3/2) grows with the
//   spread. The trim's thrusts are m g times shares s_i that do not depend on the mass (the
//   trim is linear in m g below the thrust limits), so the sizing multiplies its equal-share
//   induced power by sqrt(n) sum_i s_i^(3/2) (rotor.hpp hover_split_power_factor).
// - the usable thrust-to-weight: the largest collective thrust with the moments balanced
//   (thrust_capacity.hpp) over the weight, beside eq. (82)'s n T_max / W.
#include <array>

#include "h2vtol/engine/study/study.hpp"
#include "h2vtol/models/effectiveness.hpp"
#include "h2vtol/models/sizing.hpp"

namespace h2vtol {

struct HoverThrustShares {
  std::array<double, kRotorCount> share;  // T_i / sum T of the hover trim
  double power_factor;                    // sqrt(n) sum_i s_i^(3/2)
};

// The shares of the study's layout (its geometry and CG as flight_model builds them). Throws
// InputError naming rotor.hover_thrust_split when the layout is not the seed's 5-rotor one or
// no hover trim exists.
HoverThrustShares trimmed_hover_shares(const ModelParams& params);

// p.aircraft for the sizing and the mission: itself with the equal split (the default, no
// copy), else a copy in `storage` with hover_split_power_factor from trimmed_hover_shares.
const AircraftParams& hover_split_aircraft(const ModelParams& params, AircraftParams& storage);

// The usable thrust-to-weight of an aircraft (as sized or built, its T_max) at takeoff mass m:
// max_balanced_thrust_N over m g, in the study's layout; -1 where the 6-DOF layout does not
// apply (rotor.count != 5 or rotor.layout not seed_vtol).
double usable_thrust_to_weight(const ModelParams& params, const AircraftParams& aircraft,
                               double mass_kg);

}  // namespace h2vtol
