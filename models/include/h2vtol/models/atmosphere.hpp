#pragma once
// ISA troposphere (0 to 11 km). The seed uses rho = 1.225 kg/m^3 (section 1.1.1), which is the
// ISA sea-level value this model returns at altitude 0 with no temperature offset.
#include "h2vtol/models/field_range.hpp"

namespace h2vtol {

struct AtmosphereParams {
  double altitude_m = 0.0;    // geopotential altitude, 0 to 11 000 m (troposphere)
  double isa_offset_K = 0.0;  // ISA temperature offset (hot/cold day), K
};

// Allowed ranges (validate checks them): the troposphere, and +-60 K.
inline constexpr FieldRange kAtmosphereAltitudeRange_m{0.0, false, 11000.0, false};
inline constexpr FieldRange kIsaOffsetRange_K{-60.0, false, 60.0, false};

struct Air {
  double temperature_K;
  double pressure_Pa;
  double density_kg_m3;
};

// Throws InputError naming "atmosphere.altitude_m" or "atmosphere.isa_offset_K".
void validate(const AtmosphereParams& params);

// T = T0 - L h + dT;  p = p0 (T_isa / T0)^(g0 / (R L));  rho = p / (R T).
// The offset changes temperature and density, not pressure (pressure altitude is kept).
Air isa_atmosphere(const AtmosphereParams& params);

}  // namespace h2vtol
