#include "h2vtol/models/mass.hpp"

#include "check.hpp"
#include "h2vtol/models/storage.hpp"

namespace h2vtol {

void validate(const MassParams& m) {
  detail::require_range("airframe.mass_kg", m.airframe_kg, kAirframeMassRange_kg);
  detail::require_range("avionics.mass_kg", m.avionics_kg, kAvionicsMassRange_kg);
  detail::require_range("payload.mass_kg", m.payload_kg, kPayloadMassRange_kg);
}

MassBreakdown mass_breakdown(const MassParams& m, double fuel_cell_kg, double battery_kg,
                             double hydrogen_kg, double gd) {
  MassBreakdown b{};
  b.airframe_kg = m.airframe_kg;
  b.fuel_cell_kg = fuel_cell_kg;
  b.battery_kg = battery_kg;
  b.avionics_kg = m.avionics_kg;
  b.payload_kg = m.payload_kg;
  b.hydrogen_kg = hydrogen_kg;
  b.tank_system_kg = tank_system_mass_kg(hydrogen_kg, gd);  // eq. (59)
  b.tank_vessel_kg = b.tank_system_kg - hydrogen_kg;
  // eq. (66)
  b.total_kg = b.airframe_kg + b.fuel_cell_kg + b.tank_system_kg + b.battery_kg + b.avionics_kg +
               b.payload_kg;
  return b;
}

void validate(const InertiaParams& p) {
  detail::require_range("inertia.radius_of_gyration_x_m", p.radius_of_gyration_x_m,
                        kRadiusOfGyrationRange_m);
  detail::require_range("inertia.radius_of_gyration_y_m", p.radius_of_gyration_y_m,
                        kRadiusOfGyrationRange_m);
  detail::require_range("inertia.radius_of_gyration_z_m", p.radius_of_gyration_z_m,
                        kRadiusOfGyrationRange_m);
}

Eigen::Matrix3d diagonal_inertia_tensor(double mass_kg, const InertiaParams& p) {
  // eq. (2) with I_xy = I_xz = I_yz = 0.
  Eigen::Matrix3d inertia = Eigen::Matrix3d::Zero();
  inertia(0, 0) = mass_kg * p.radius_of_gyration_x_m * p.radius_of_gyration_x_m;
  inertia(1, 1) = mass_kg * p.radius_of_gyration_y_m * p.radius_of_gyration_y_m;
  inertia(2, 2) = mass_kg * p.radius_of_gyration_z_m * p.radius_of_gyration_z_m;
  return inertia;
}

}  // namespace h2vtol
