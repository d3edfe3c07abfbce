#include "check.hpp"
#include "h2vtol/models/aircraft.hpp"

namespace h2vtol {

void validate(const BatteryParams& b) {
  detail::require_non_negative("battery.mass_kg", b.mass_kg);
  detail::require_positive("battery.specific_energy_Wh_kg", b.specific_energy_Wh_kg);
  detail::require_non_negative("battery.max_power_W", b.max_power_W);
}

void validate(const AircraftParams& a) {
  validate(a.mass);
  validate(a.inertia);
  validate(a.rotor);
  validate(a.wing);
  validate(a.fuel_cell);
  validate(a.storage);
  validate(a.battery);
  detail::require_non_negative("avionics.power_W", a.avionics_power_W);
}

}  // namespace h2vtol
