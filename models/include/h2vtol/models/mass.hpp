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

// The components sized for the takeoff mass (rotor.mass_model = "scaled", components.hpp): set
// by the sizing loop in the design it returns; 0 while airframe.mass_kg holds them.
struct ComponentMasses {
  double motors_kg = 0.0;  // all motors
  double escs_kg = 0.0;    // all speed controllers
};

// Every mass of eq. (66) beyond the seed's: the components the models size or scale
// (components.hpp), each 0 with the models off.
struct ComponentBreakdown {
  double motors_kg;
  double escs_kg;
  double propellers_kg;
  double wing_kg;
  double balance_of_plant_kg;
  double total_kg;
};

struct MassBreakdown {
  double airframe_kg;
  double fuel_cell_kg;
  double battery_kg;
  double avionics_kg;
  double payload_kg;
  double hydrogen_kg;        // m_H2 loaded
  double tank_system_kg;     // m_H2 / GD, eq. (59), hydrogen included
  double tank_vessel_kg;     // tank_system - hydrogen: the dry pressure vessel
  double tank_volume_L;      // the vessel's internal volume (real-gas density, storage.hpp)
  ComponentBreakdown components;
  double total_kg;           // eq. (66) (= eq. (1) with m_H2 + vessel), components included
};


// Radii of gyration about the principal body axes; I_jj = m k_j^2. The seed gives none: the
// defaults are assumed.
struct InertiaParams {
  double radius_of_gyration_x_m = 0.4;
  double radius_of_gyration_y_m = 0.35;
  double radius_of_gyration_z_m = 0.5;
};

// Allowed range of each radius (validate checks it).
// From 5 mm: I = m k^2 must stay a number the stability matrices can divide by (issue 11).
inline constexpr FieldRange kRadiusOfGyrationRange_m{0.005, false, 50.0, false};

void validate(const InertiaParams& params);

// eq. (2) with principal axes (I_xy = I_xz = I_yz = 0), as the seed assumes for initial analysis.
Eigen::Matrix3d diagonal_inertia_tensor(double mass_kg, const InertiaParams& inertia);

}  // namespace h2vtol
