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
  double mass_kg;
  double specific_energy_Wh_kg;  // seed 12.5: Li-Po ~150-250 Wh/kg
  double max_power_W = 1.0e9;    // the most the battery can deliver on top of the fuel cell
};

void validate(const BatteryParams& params);

struct AircraftParams {
  MassParams mass;
  InertiaParams inertia;
  RotorParams rotor;
  WingParams wing;
  FuelCellParams fuel_cell;
  StorageParams storage;
  BatteryParams battery;
  double avionics_power_W;  // P_av, eq. (38), (43)
};

// Validates every part; throws InputError naming the first bad field.
void validate(const AircraftParams& params);

}  // namespace h2vtol
