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
  double pressure_bar;  // nominal working pressure of compressed gas (0: not a gas tank)
  // vessel mass per litre of internal volume (Type IV composite) for tank_model = per_litre
  double vessel_kg_per_L;
};

// Gravimetric density GD = m_H2 / (m_H2 + m_vessel), the seed's ranges (section 8.3.1):
// compressed gas 350-700 bar 3-5 % (350 bar: GD ~ 0.04, eq. 59); liquid 10-20 %; metal hydrides
// "lower density" (1-2 % taken here, below compressed gas as the seed says). custom: (0, 1).
const StoragePresetInfo& storage_preset_info(StoragePreset preset);

// How the vessel's mass follows from the hydrogen: gravimetric, eq. (59) m_tank = m_H2 / GD
// (the seed); per_litre, a vessel of vessel_kg_per_L per litre of the volume the hydrogen needs
// at the tank's pressure and temperature (real-gas density, hydrogen_density_kg_m3).
enum class TankModel { gravimetric, per_litre };

struct StorageParams {
  StoragePreset preset = StoragePreset::compressed_350bar;
  // GD, within the preset's range; by default the default preset's nominal value (0.04).
  double gravimetric_density =
      storage_preset_info(StoragePreset::compressed_350bar).nominal_gravimetric_density;
  double usable_fraction = 1.0; // share of the loaded hydrogen that can be drawn (0, 1]
  TankModel tank_model = TankModel::gravimetric;
  double pressure_bar = 0.0;      // fill pressure; 0: the preset's (350 or 700 bar)
  double temperature_K = 288.15;  // gas temperature at fill (15 C)
  double vessel_kg_per_L = 0.0;   // per_litre model; 0: the preset's
  double max_volume_L = 0.0;      // the largest vessel the airframe holds; 0: no limit
  // As built: the vessel's internal volume (0: sized to the hydrogen). With per_litre the
  // vessel's mass follows from it; it bounds the hydrogen that can be loaded.
  double tank_volume_L = 0.0;
};

// Allowed range of GD for any preset (validate checks the preset's own range within it, and this
// one for the custom preset); usable_fraction: kEfficiencyRange.
// From 0.01 % up (1e-300 gave an infinite tank mass).
inline constexpr FieldRange kGravimetricDensityRange{1e-4, false, 1.0, true};

inline constexpr FieldRange kTankPressureRange_bar{0.0, false, 1000.0, false};
inline constexpr FieldRange kTankTemperatureRange_K{200.0, false, 400.0, false};
inline constexpr FieldRange kVesselMassPerLitreRange_kg_L{0.0, false, 20.0, false};
inline constexpr FieldRange kTankVolumeRange_L{0.0, false, 1e6, false};

void validate(const StorageParams& params);

// eq. (59): m_tank = m_H2 / GD. As in eq. (66) and (84), this is the mass of the full storage
// system, hydrogen included (GD is hydrogen mass over system mass).
double tank_system_mass_kg(double hydrogen_kg, double gravimetric_density);

// Compressibility factor Z = p / (rho R T) of normal hydrogen: Lemmon, Huber and Leachman 2008,
// "Revised standardized equation for hydrogen gas densities for fuel consumption applications",
// J. Res. NIST 113(6), 341-350, eq. (5): Z = 1 + sum_i a_i (100 K / T)^b_i (p / 1 MPa)^c_i,
// 9 terms, valid 255-1000 K up to 120 MPa (0.01 % against the reference equation of state).
double hydrogen_compressibility(double pressure_Pa, double temperature_K);

// rho = p M / (Z R T), kg/m^3.
double hydrogen_density_kg_m3(double pressure_Pa, double temperature_K);

// The storage's fill pressure (pressure_bar, or the preset's) and vessel mass per litre.
double tank_pressure_bar(const StorageParams& storage);
double vessel_kg_per_L(const StorageParams& storage);

// The tank holding `hydrogen_kg` (loaded): its internal volume, its vessel's mass and the system
// mass (vessel + hydrogen). gravimetric: system = m_H2 / GD (eq. 59) and the volume the gas needs;
// per_litre: vessel = vessel_kg_per_L x volume, volume = tank_volume_L when given (as built) else
// the gas's volume.
struct TankSizing {
  double volume_L;
  double vessel_kg;
  double system_kg;
};
TankSizing size_tank(const StorageParams& storage, double hydrogen_kg);

// The gas density at the tank's fill pressure and temperature in kg per litre
// (hydrogen_density_kg_m3 / 1000; 0 for a storage without gas pressure). It depends on the
// storage's preset, pressure and temperature alone: a caller that sizes many tanks of one storage
// (the sizing loop) computes it once and passes it to the overloads below, which give the same
// bits as the ones that compute it (its 18 powers are most of a tank's cost).
double gas_kg_per_L(const StorageParams& storage);
// size_tank with `gas_kg_per_L` = gas_kg_per_L(storage).
TankSizing size_tank(const StorageParams& storage, double hydrogen_kg, double gas_kg_per_L);

// The hydrogen a tank of `volume_L` holds at the storage's pressure and temperature.
double tank_capacity_kg(const StorageParams& storage, double volume_L);

// The hydrogen of a storage system of mass `system_kg` (inverse of size_tank's system mass):
// system x GD (gravimetric; eq. 59 inverted), or, per_litre, what fills the vessel of the system
// mass.
double hydrogen_for_system_mass_kg(const StorageParams& storage, double system_kg);
// The same with `gas_kg_per_L` = gas_kg_per_L(storage).
double hydrogen_for_system_mass_kg(const StorageParams& storage, double system_kg,
                                   double gas_kg_per_L);

}  // namespace h2vtol
