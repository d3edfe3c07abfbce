#pragma once
// Mass build-up (seed eq. 1 and 66) and the inertia tensor (eq. 2).
#include <Eigen/Core>

namespace h2vtol {

struct MassParams {
  double airframe_kg;  // structure, wings, fuselage, motors, ESCs
  double avionics_kg;  // flight controller, sensors, telemetry
  double payload_kg;
};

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

// Radii of gyration about the principal body axes; I_jj = m k_j^2.
struct InertiaParams {
  double radius_of_gyration_x_m;
  double radius_of_gyration_y_m;
  double radius_of_gyration_z_m;
};

void validate(const InertiaParams& params);

// eq. (2) with principal axes (I_xy = I_xz = I_yz = 0), as the seed assumes for initial analysis.
Eigen::Matrix3d diagonal_inertia_tensor(double mass_kg, const InertiaParams& inertia);

}  // namespace h2vtol
