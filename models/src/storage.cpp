#include "h2vtol/models/storage.hpp"

#include <cmath>
#include <string>

#include "check.hpp"

namespace h2vtol {

const StoragePresetInfo& storage_preset_info(StoragePreset preset) {
  static const StoragePresetInfo kPresets[] = {
      // Vessel masses per litre: Type IV composite cylinders, assumed so that the gravimetric
      // density of a full tank falls in the seed's 3-5 % (350 bar: 0.0240 kg/L of gas and
      // 0.5 kg/L of vessel give 4.6 %; 700 bar: 0.0402 kg/L and 0.8 kg/L give 4.8 %).
      {"compressed_350bar", 0.04, 0.03, 0.05, "seed 8.3.1-8.3.2: 350-700 bar 3-5 %, 350 bar GD ~ 0.04", 350.0, 0.5},
      {"compressed_700bar", 0.05, 0.03, 0.05, "seed 8.3.1: compressed gas 350-700 bar 3-5 %", 700.0, 0.8},
      {"liquid", 0.15, 0.10, 0.20, "seed 8.3.1: liquid H2 (20 K) 10-20 %", 0.0, 0.0},
      {"metal_hydride", 0.015, 0.01, 0.02, "seed 8.3.1: 'lower density' than compressed gas; 1-2 % taken", 0.0, 0.0},
      {"custom", 0.04, 0.0, 1.0, "user value, GD in (0, 1)", 350.0, 0.5},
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
  detail::require_range("storage.pressure_bar", s.pressure_bar, kTankPressureRange_bar);
  detail::require_range("storage.temperature_K", s.temperature_K, kTankTemperatureRange_K);
  detail::require_range("storage.vessel_kg_per_L", s.vessel_kg_per_L,
                        kVesselMassPerLitreRange_kg_L);
  detail::require_range("storage.max_volume_L", s.max_volume_L, kTankVolumeRange_L);
  detail::require_range("storage.tank_volume_L", s.tank_volume_L, kTankVolumeRange_L);
  if (s.tank_model == TankModel::per_litre || s.max_volume_L > 0.0 || s.tank_volume_L > 0.0) {
    if (!(tank_pressure_bar(s) > 0.0)) {
      throw InputError("storage.pressure_bar",
                       std::string("storage.pressure_bar = 0: storage.preset = ") +
                           std::string(info.name) +
                           " has no gas pressure; give storage.pressure_bar in (0, 1000] for a "
                           "tank volume (storage.tank_model = \"per_litre\", max_volume_L or "
                           "tank_volume_L)");
    }
  }
  if (s.tank_model == TankModel::per_litre && !(vessel_kg_per_L(s) > 0.0)) {
    throw InputError("storage.vessel_kg_per_L",
                     "storage.vessel_kg_per_L = 0: give the vessel's mass per litre in (0, 20] "
                     "for storage.tank_model = \"per_litre\"");
  }
}

double tank_system_mass_kg(double hydrogen_kg, double gd) { return hydrogen_kg / gd; }  // eq. (59)

double hydrogen_compressibility(double p_Pa, double t_K) {
  // Lemmon, Huber and Leachman (2008), Table 1: normal hydrogen.
  static constexpr double a[9] = {0.05888460,    -0.06136111,   -0.002650473,
                                  0.002731125,   0.001802374,   -0.001150707,
                                  0.9588528e-4,  -0.1109040e-6, 0.1264403e-9};
  static constexpr double b[9] = {1.325, 1.87, 2.5, 2.8, 2.938, 3.14, 3.37, 3.75, 4.0};
  static constexpr double c[9] = {1.0, 1.0, 2.0, 2.0, 2.42, 2.63, 3.0, 4.0, 5.0};
  const double tau = 100.0 / t_K;
  const double p_MPa = p_Pa / 1e6;
  double z = 1.0;
  for (int i = 0; i < 9; ++i) z += a[i] * std::pow(tau, b[i]) * std::pow(p_MPa, c[i]);
  return z;
}

double hydrogen_density_kg_m3(double p_Pa, double t_K) {
  constexpr double kMolarMass_kg_mol = 2.01588e-3;  // H2 (Lemmon et al. 2008)
  constexpr double kGasConstant_J_mol_K = 8.314472;  // as in Lemmon et al. 2008
  return p_Pa * kMolarMass_kg_mol /
         (hydrogen_compressibility(p_Pa, t_K) * kGasConstant_J_mol_K * t_K);
}

double tank_pressure_bar(const StorageParams& s) {
  return s.pressure_bar > 0.0 ? s.pressure_bar : storage_preset_info(s.preset).pressure_bar;
}

double vessel_kg_per_L(const StorageParams& s) {
  return s.vessel_kg_per_L > 0.0 ? s.vessel_kg_per_L : storage_preset_info(s.preset).vessel_kg_per_L;
}

double gas_kg_per_L(const StorageParams& s) {
  const double p = tank_pressure_bar(s);
  return p > 0.0 ? hydrogen_density_kg_m3(p * 1e5, s.temperature_K) / 1000.0 : 0.0;
}

TankSizing size_tank(const StorageParams& s, double hydrogen_kg) {
  return size_tank(s, hydrogen_kg, gas_kg_per_L(s));
}

TankSizing size_tank(const StorageParams& s, double hydrogen_kg, double rho_L) {
  TankSizing t{};
  const double gas_volume_L = rho_L > 0.0 ? hydrogen_kg / rho_L : 0.0;
  if (s.tank_model == TankModel::gravimetric) {
    t.system_kg = tank_system_mass_kg(hydrogen_kg, s.gravimetric_density);  // eq. (59)
    t.vessel_kg = t.system_kg - hydrogen_kg;
    t.volume_L = s.tank_volume_L > 0.0 ? s.tank_volume_L : gas_volume_L;
    return t;
  }
  t.volume_L = s.tank_volume_L > 0.0 ? s.tank_volume_L : gas_volume_L;
  t.vessel_kg = vessel_kg_per_L(s) * t.volume_L;
  t.system_kg = t.vessel_kg + hydrogen_kg;
  return t;
}

double tank_capacity_kg(const StorageParams& s, double volume_L) {
  return gas_kg_per_L(s) * volume_L;
}

double hydrogen_for_system_mass_kg(const StorageParams& s, double system_kg) {
  return hydrogen_for_system_mass_kg(s, system_kg, gas_kg_per_L(s));
}

double hydrogen_for_system_mass_kg(const StorageParams& s, double system_kg, double rho_L) {
  if (s.tank_model == TankModel::gravimetric) return system_kg * s.gravimetric_density;
  if (s.tank_volume_L > 0.0) return system_kg - vessel_kg_per_L(s) * s.tank_volume_L;
  // system = h (1 + k / rho_L)
  return system_kg / (1.0 + vessel_kg_per_L(s) / rho_L);
}

}  // namespace h2vtol
