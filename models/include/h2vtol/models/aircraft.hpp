#pragma once
// The whole aircraft's parameters, one struct per model.
#include "h2vtol/models/fuel_cell.hpp"
#include "h2vtol/models/mass.hpp"
#include "h2vtol/models/rotor.hpp"
#include "h2vtol/models/storage.hpp"
#include "h2vtol/models/wing.hpp"

namespace h2vtol {

// Backup battery: covers the power above the fuel cell's rating.
struct BatteryParams {
  double mass_kg = 0.5;                  // seed 13.2.1
  double specific_energy_Wh_kg = 150.0;  // seed 12.5: Li-Po ~150-250 Wh/kg
  // The most the battery can deliver on top of the fuel cell; the seed is silent: 75 Wh at 20 C
  // assumed.
  double max_power_W = 1500.0;
};

// Allowed ranges (validate checks them).
inline constexpr FieldRange kBatteryMassRange_kg{0.0, false, 10000.0, false};
inline constexpr FieldRange kBatterySpecificEnergyRange_Wh_kg{0.0, true, 1000.0, false};
inline constexpr FieldRange kBatteryMaxPowerRange_W{0.0, false, 1e7, false};

void validate(const BatteryParams& params);

struct AircraftParams {
  MassParams mass;
  InertiaParams inertia;
  RotorParams rotor;
  WingParams wing;
  FuelCellParams fuel_cell;
  StorageParams storage;
  BatteryParams battery;
  double avionics_power_W = 20.0;  // P_av, eq. (38), (43) (seed 13.2.2)
};

// Allowed range of avionics_power_W (validate checks it).
inline constexpr FieldRange kAvionicsPowerRange_W{0.0, false, 100000.0, false};

// Validates every part; throws InputError naming the first bad field.
void validate(const AircraftParams& params);

}  // namespace h2vtol
