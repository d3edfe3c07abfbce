#pragma once
// The thrust the rotors can give with the moments balanced (issue 16 item 5, beyond the seed).
// Eq. (82) counts n T_max; with unequal arms and the 3-vs-2 spin of the seed layout (seed 2.3)
// not every rotor can run at T_max without a pitch, roll or yaw moment, so the usable
// collective thrust is smaller.
#include <array>

#include "h2vtol/models/effectiveness.hpp"

namespace h2vtol {

// The largest collective thrust sum_i T_i at zero tilt whose moments (the rows M_x, M_y, M_z of
// wrench_effectiveness: eq. 27 and the reaction torques of eq. 30-31) are all zero, each
// rotor within [0, max_thrust_N[i]] (a failed rotor: 0). A linear program, solved exactly by
// visiting its vertices: every split of the rotors into ones at a bound (0 or T_max) and free
// ones that the three moment equations determine. 0 when only all-zero thrusts balance.
double max_balanced_thrust_N(const VehicleGeometry& geometry,
                             const std::array<double, kRotorCount>& max_thrust_N);

}  // namespace h2vtol
