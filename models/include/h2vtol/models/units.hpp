#pragma once
// Unit conversions, declared once: pi, degrees and radians, joules and watt-hours, seconds and
// hours. Results must not change when a call site moves to these names, and x * 180 / pi,
// x / (pi / 180) and x * (180 / pi) round differently: each form the code uses has its own name
// here, and a call site keeps the form it had.
namespace h2vtol {

inline constexpr double kPi = 3.14159265358979323846;

// Degrees to radians: deg * kDegToRad (pi / 180, rounded once). Radians to degrees either
// rad * kRadToDeg (180 / pi, rounded once), rad / kDegToRad, or rad_to_deg(rad) =
// rad * 180 / pi evaluated left to right -- three different roundings.
inline constexpr double kDegToRad = kPi / 180.0;
inline constexpr double kRadToDeg = 180.0 / kPi;
constexpr double deg_to_rad(double deg) { return deg * kDegToRad; }
constexpr double rad_to_deg(double rad) { return rad * 180.0 / kPi; }

// Energy and time: E_Wh = E_J / kJoulePerWh, t_h = t_s / kSecondsPerHour.
inline constexpr double kJoulePerWh = 3600.0;
inline constexpr double kSecondsPerHour = 3600.0;

}  // namespace h2vtol
