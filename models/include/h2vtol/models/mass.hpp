#pragma once
// Mass build-up (seed eq. 1 and 66) and the inertia tensor (eq. 2).
#include <Eigen/Core>

#include "h2vtol/models/field_range.hpp"

namespace h2vtol {

// Defaults: the seed's section 13 example.
struct MassParams {
  double airframe_kg = 5.0;  // structure, wings, fuselage, motors, ESCs (seed 13.2.1)
  double avionics_kg = 0.3;  // flight controller, sensors, telemetry (seed 13.2.1)
  double payload_kg = 2.0;   // seed 13.1
};

// Allowed ranges (validate checks them).
inline constexpr FieldRange kAirframeMassRange_kg{0.0, true, 10000.0, false};
inline constexpr FieldRange kAvionicsMassRange_kg{0.0, false, 1000.0, false};
inline constexpr FieldRange kPayloadMassRange_kg{0.0, false, 10000.0, false};

void validate(const MassParams& params);

struct MassBreakdown {
  double airframe_kg;
  double fuel_cell_kg;
  double battery_kg;
  double avionics_kg;
  double payload_kg;
  double hydrogen_kg;        // m_H2 loaded
  double tank_system_kg;     // m_H2 / GD, eq. (59), hydrogen included
  double tank_vessel_kg;     // tank_system - hydrogen: the dry pressure vessel
  double total_kg;           // eq. (66) (= eq. (1) with m_H2 + vessel)
};

// eq. (66): m_total = m_airframe + m_FC + m_H2 / GD + m_battery + m_avionics + m_payload.
MassBreakdown mass_breakdown(const MassParams& mass, double fuel_cell_kg, double battery_kg,
                             double hydrogen_kg, double gravimetric_density);

// Radii of gyration about the principal body axes; I_jj = m k_j^2. The seed gives none: the
// defaults are assumed.
struct InertiaParams {
  double radius_of_gyration_x_m = 0.4;
  double radius_of_gyration_y_m = 0.35;
  double radius_of_gyration_z_m = 0.5;
};

// Allowed range of each radius (validate checks it).
inline constexpr FieldRange kRadiusOfGyrationRange_m{0.0, true, 50.0, false};

void validate(const InertiaParams& params);

// eq. (2) with principal axes (I_xy = I_xz = I_yz = 0), as the seed assumes for initial analysis.
Eigen::Matrix3d diagonal_inertia_tensor(double mass_kg, const InertiaParams& inertia);

}  // namespace h2vtol
