#pragma once
// Universal constants of the seed document, section 1.1.1. kPi and the unit conversions
// (kJoulePerWh among them) are in units.hpp.
#include "h2vtol/models/units.hpp"

namespace h2vtol {

// seed 1.1.1: g = 9.81 m/s^2 (the seed's value, used throughout the model).
inline constexpr double kGravity_m_s2 = 9.81;
// seed 1.1.1: LHV_H2 = 33.33 kWh/kg.
inline constexpr double kLhvH2_Wh_kg = 33330.0;
inline constexpr double kLhvH2_J_kg = kLhvH2_Wh_kg * kJoulePerWh;
// Higher heating value of hydrogen, 141.88 MJ/kg = 39.41 kWh/kg (not in the seed; used only when
// the fuel cell's efficiency is on the HHV basis of eq. 51, V_ideal = 1.48 V).
inline constexpr double kHhvH2_Wh_kg = 39410.0;
inline constexpr double kHhvH2_J_kg = kHhvH2_Wh_kg * kJoulePerWh;
// seed 1.1.1: sea-level ISA density.
inline constexpr double kSeaLevelDensity_kg_m3 = 1.225;

}  // namespace h2vtol
