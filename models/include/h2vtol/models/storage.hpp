#pragma once
// Hydrogen storage, seed section 8.3 (eq. 59).
#include <string_view>

#include "h2vtol/models/field_range.hpp"

namespace h2vtol {

enum class StoragePreset { compressed_350bar, compressed_700bar, liquid, metal_hydride, custom };

struct StoragePresetInfo {
  std::string_view name;
  double nominal_gravimetric_density;
  double min_gravimetric_density;
  double max_gravimetric_density;
  std::string_view source;
};

// Gravimetric density GD = m_H2 / (m_H2 + m_vessel), the seed's ranges (section 8.3.1):
// compressed gas 350-700 bar 3-5 % (350 bar: GD ~ 0.04, eq. 59); liquid 10-20 %; metal hydrides
// "lower density" (1-2 % taken here, below compressed gas as the seed says). custom: (0, 1).
const StoragePresetInfo& storage_preset_info(StoragePreset preset);

struct StorageParams {
  StoragePreset preset = StoragePreset::compressed_350bar;
  // GD, within the preset's range; by default the default preset's nominal value (0.04).
  double gravimetric_density =
      storage_preset_info(StoragePreset::compressed_350bar).nominal_gravimetric_density;
  double usable_fraction = 1.0; // share of the loaded hydrogen that can be drawn (0, 1]
};

// Allowed range of GD for any preset (validate checks the preset's own range within it, and this
// one for the custom preset); usable_fraction: kEfficiencyRange.
inline constexpr FieldRange kGravimetricDensityRange{0.0, true, 1.0, true};

void validate(const StorageParams& params);

// eq. (59): m_tank = m_H2 / GD. As in eq. (66) and (84), this is the mass of the full storage
// system, hydrogen included (GD is hydrogen mass over system mass).
double tank_system_mass_kg(double hydrogen_kg, double gravimetric_density);

}  // namespace h2vtol
