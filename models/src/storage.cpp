#include "h2vtol/models/storage.hpp"

#include <string>

#include "check.hpp"

namespace h2vtol {

const StoragePresetInfo& storage_preset_info(StoragePreset preset) {
  static const StoragePresetInfo kPresets[] = {
      {"compressed_350bar", 0.04, 0.03, 0.05, "seed 8.3.1-8.3.2: 350-700 bar 3-5 %, 350 bar GD ~ 0.04"},
      {"compressed_700bar", 0.05, 0.03, 0.05, "seed 8.3.1: compressed gas 350-700 bar 3-5 %"},
      {"liquid", 0.15, 0.10, 0.20, "seed 8.3.1: liquid H2 (20 K) 10-20 %"},
      {"metal_hydride", 0.015, 0.01, 0.02, "seed 8.3.1: 'lower density' than compressed gas; 1-2 % taken"},
      {"custom", 0.04, 0.0, 1.0, "user value, GD in (0, 1)"},
  };
  return kPresets[static_cast<int>(preset)];
}

void validate(const StorageParams& s) {
  const StoragePresetInfo& info = storage_preset_info(s.preset);
  if (s.preset == StoragePreset::custom) {
    detail::require_range("storage.gravimetric_density", s.gravimetric_density,
                          kGravimetricDensityRange);
  } else {
    const double gd = s.gravimetric_density;
    if (!(gd >= info.min_gravimetric_density && gd <= info.max_gravimetric_density)) {
      throw InputError("storage.gravimetric_density",
                       "storage.gravimetric_density = " + detail::format_value(gd) +
                       ": must be in [" + detail::format_value(info.min_gravimetric_density) +
                       ", " + detail::format_value(info.max_gravimetric_density) +
                       "] for storage.preset = " + std::string(info.name) + " (" +
                       std::string(info.source) + "); use storage.preset = \"custom\" for (0, 1)");
    }
  }
  detail::require_efficiency("storage.usable_fraction", s.usable_fraction);
}

double tank_system_mass_kg(double hydrogen_kg, double gd) { return hydrogen_kg / gd; }  // eq. (59)

}  // namespace h2vtol
