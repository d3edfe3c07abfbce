#include "h2vtol/models/atmosphere.hpp"

#include <cmath>

#include "check.hpp"

namespace h2vtol {
namespace {
// ISA constants (ICAO Doc 7488); g0 here is the ISA standard gravity, used only in the
// barometric exponent, as the standard defines it.
constexpr double kT0_K = 288.15;
constexpr double kP0_Pa = 101325.0;
constexpr double kLapse_K_m = 0.0065;
constexpr double kR_J_kgK = 287.05287;
constexpr double kG0_m_s2 = 9.80665;
constexpr double kTropopause_m = 11000.0;
}  // namespace

void validate(const AtmosphereParams& params) {
  detail::require_range("atmosphere.altitude_m", params.altitude_m, 0.0, false, kTropopause_m,
                        false);
  detail::require_range("atmosphere.isa_offset_K", params.isa_offset_K, -60.0, false, 60.0, false);
}

Air isa_atmosphere(const AtmosphereParams& params) {
  const double t_isa = kT0_K - kLapse_K_m * params.altitude_m;
  const double pressure = kP0_Pa * std::pow(t_isa / kT0_K, kG0_m_s2 / (kR_J_kgK * kLapse_K_m));
  const double temperature = t_isa + params.isa_offset_K;
  return Air{temperature, pressure, pressure / (kR_J_kgK * temperature)};
}

}  // namespace h2vtol
