#include "h2vtol/models/atmosphere.hpp"

#include <cmath>

#include "check.hpp"
#include "h2vtol/models/constants.hpp"

namespace h2vtol {
namespace {
// ISA constants (ICAO Doc 7488); g0 here is the ISA standard gravity, used only in the
// barometric exponent, as the standard defines it.
constexpr double kT0_K = 288.15;
constexpr double kP0_Pa = 101325.0;
constexpr double kLapse_K_m = 0.0065;
constexpr double kR_J_kgK = 287.05287;
constexpr double kG0_m_s2 = 9.80665;
}  // namespace

void validate(const AtmosphereParams& params) {
  detail::require_range("atmosphere.altitude_m", params.altitude_m, kAtmosphereAltitudeRange_m);
  detail::require_range("atmosphere.isa_offset_K", params.isa_offset_K, kIsaOffsetRange_K);
}

Air isa_atmosphere(const AtmosphereParams& params) {
  const double t_isa = kT0_K - kLapse_K_m * params.altitude_m;
  const double pressure = kP0_Pa * std::pow(t_isa / kT0_K, kG0_m_s2 / (kR_J_kgK * kLapse_K_m));
  const double temperature = t_isa + params.isa_offset_K;
  // rho = p / (R T), written as rho0 (p / p0) (T0 / T) so that sea level gives the seed's
  // 1.225 kg/m^3 exactly (p0 / (R T0) = 1.2250001 with the rounded ISA constants).
  const double density = kSeaLevelDensity_kg_m3 * (pressure / kP0_Pa) * (kT0_K / temperature);
  return Air{temperature, pressure, density};
}

}  // namespace h2vtol
