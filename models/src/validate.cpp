#include "check.hpp"
#include "h2vtol/models/aircraft.hpp"

namespace h2vtol {

void validate(const BatteryParams& b) {
  detail::require_range("battery.mass_kg", b.mass_kg, kBatteryMassRange_kg);
  detail::require_range("battery.specific_energy_Wh_kg", b.specific_energy_Wh_kg,
                        kBatterySpecificEnergyRange_Wh_kg);
  detail::require_range("battery.max_power_W", b.max_power_W, kBatteryMaxPowerRange_W);
}

void validate(const AircraftParams& a) {
  validate(a.mass);
  validate(a.inertia);
  validate(a.rotor);
  validate(a.wing);
  validate(a.fuel_cell);
  validate(a.storage);
  validate(a.battery);
  detail::require_range("avionics.power_W", a.avionics_power_W, kAvionicsPowerRange_W);
}

}  // namespace h2vtol
