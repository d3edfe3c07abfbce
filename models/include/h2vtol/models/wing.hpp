#pragma once
// Wing aerodynamics, seed section 4 (eq. 14-17), 6.3 (eq. 40-44) and 9.3.1 (eq. 61).
#include "h2vtol/models/atmosphere.hpp"
#include "h2vtol/models/field_range.hpp"

namespace h2vtol {

enum class InducedDragModel { given, oswald };  // K given directly, or K = 1 / (pi e AR)
enum class LiftCoefficientMode { fixed, required };  // C_L fixed (seed 13), or from L = m g
// A wing carries the weight in cruise (the seed's aircraft), or none: a rotorcraft flies
// edgewise on its rotors (eq. 12) with a body drag area.
enum class WingType { fixed, none };
// in_airframe: the wing's structure is in airframe.mass_kg (the seed); areal: its own mass,
// areal_density x S + span_density x b^2 (components.hpp).
enum class WingMassModel { in_airframe, areal };

// Defaults: the seed's section 13.2.1 wing.
struct WingParams {
  double area_m2 = 0.8;           // S
  double span_m = 2.0;            // b
  double zero_lift_drag_coefficient = 0.025;  // C_D,0
  InducedDragModel induced_drag_model = InducedDragModel::given;
  double induced_drag_factor = 0.05;  // K, used when induced_drag_model == given
  double oswald_efficiency = 0.85;  // e, used when induced_drag_model == oswald (seed 4.1.2)
  double max_lift_coefficient = 1.4;  // C_L,max for the stall check (seed silent; assumed)
  double zero_lift_coefficient = 0.0;  // C_L,0 of eq. (15)
  // C_L from L = m g (the seed example keeps its fixed 0.6: studies/seed_example.toml).
  LiftCoefficientMode lift_coefficient_mode = LiftCoefficientMode::required;
  double cruise_lift_coefficient = 0.6;  // C_L when lift_coefficient_mode == fixed
  WingType type = WingType::fixed;
  WingMassModel mass_model = WingMassModel::in_airframe;
  double areal_density_kg_m2 = 1.2;  // skin, ribs: mass per m^2 of planform (areal model)
  double span_density_kg_m2 = 0.05;   // spar: mass per m^2 of span squared (areal model)
  // Hover download: the rotor wake on the wing adds a vertical drag D = C_D,v (S under the
  // rotors / A) T (momentum theory, wake dynamic pressure 2 rho v_h^2 = T / A); 0: none.
  double download_drag_coefficient = 0.0;
};

// Allowed ranges (validate checks them; oswald_efficiency: kEfficiencyRange).
// From 0.01 m2 up (1e-300 m2 gave an infinite cruise power).
inline constexpr FieldRange kWingAreaRange_m2{0.01, false, 1000.0, false};
// From 5 cm: below it the aspect ratio b^2 / S of the smallest wing area tends to 0 and the
// induced drag to infinity (trim; issue 11).
inline constexpr FieldRange kWingSpanRange_m{0.05, false, 100.0, false};
inline constexpr FieldRange kZeroLiftDragCoefficientRange{0.0, true, 1.0, false};
inline constexpr FieldRange kInducedDragFactorRange{0.0, true, 1.0, false};
inline constexpr FieldRange kMaxLiftCoefficientRange{0.0, true, 5.0, false};
inline constexpr FieldRange kZeroLiftCoefficientRange{-1.0, false, 2.0, false};
inline constexpr FieldRange kCruiseLiftCoefficientRange{0.0, true, 5.0, false};
inline constexpr FieldRange kWingArealDensityRange_kg_m2{0.0, false, 100.0, false};
inline constexpr FieldRange kWingSpanDensityRange_kg_m2{0.0, false, 100.0, false};
inline constexpr FieldRange kDownloadDragCoefficientRange{0.0, false, 2.0, false};

void validate(const WingParams& params);

// AR = b^2 / S (section 4.1).
double aspect_ratio(double span_m, double area_m2);

// eq. (15): C_L,alpha = 2 pi / (1 + 2 / AR), per radian.
double lift_curve_slope_per_rad(double aspect_ratio);

// eq. (15): C_L = C_L,0 + C_L,alpha alpha.
double lift_coefficient(double zero_lift_coefficient, double lift_curve_slope_per_rad,
                        double alpha_rad);

// eq. (17): K = 1 / (pi e AR), or the given K.
double induced_drag_factor(const WingParams& wing);

// eq. (14): L = 1/2 rho V^2 S C_L.
double lift_N(double density_kg_m3, double airspeed_m_s, double area_m2, double lift_coefficient);

// eq. (17): C_D = C_D,0 + K C_L^2.
double drag_coefficient(double zero_lift_drag_coefficient, double induced_drag_factor,
                        double lift_coefficient);

// eq. (16): D = 1/2 rho V^2 S C_D.
double drag_N(double density_kg_m3, double airspeed_m_s, double area_m2, double drag_coefficient);

// eq. (61): (L/D)max = 1 / (2 sqrt(C_D,0 K)), reached at C_L = sqrt(C_D,0 / K).
double max_lift_to_drag(double zero_lift_drag_coefficient, double induced_drag_factor);

// eq. (44) as printed: V = sqrt(2 m g / (rho S)) sqrt(K / C_D,0). It is dimensionally a speed
// but flies at C_L = C_D,0 / K, which is neither the minimum-drag nor the minimum-power lift
// coefficient of the polar of eq. (17); kept so the report can show what the seed's formula gives.
double seed_eq44_speed_m_s(double mass_kg, double density_kg_m3, double area_m2,
                           double zero_lift_drag_coefficient, double induced_drag_factor);

// Minimum-drag (maximum L/D, eq. 61) speed: V = sqrt(2 m g / (rho S)) (K / C_D,0)^(1/4), where
// C_L = sqrt(C_D,0 / K). Eq. (44) with its inner square root read as a fourth root.
double min_drag_speed_m_s(double mass_kg, double density_kg_m3, double area_m2,
                          double zero_lift_drag_coefficient, double induced_drag_factor);

// True minimum-power speed of the parabolic polar of eq. (17): P = D V is least where
// C_L = sqrt(3 C_D,0 / K), i.e. V_Pmin = 3^(-1/4) x the minimum-drag speed. What the seed's
// eq. (44) is named for; used for loiter and for eq. (63).
double min_power_speed_m_s(double mass_kg, double density_kg_m3, double area_m2,
                           double zero_lift_drag_coefficient, double induced_drag_factor);

// Stall speed, V_s = sqrt(2 m g / (rho S C_L,max)), from eq. (14) with L = m g.
double stall_speed_m_s(double mass_kg, double density_kg_m3, double area_m2,
                       double max_lift_coefficient);

// The wing in steady level flight at airspeed V (eq. 14-17, 40-42).
struct WingFlight {
  double lift_coefficient;           // C_L used (fixed or required)
  double required_lift_coefficient;  // C_L for L = m g, eq. (41)-(42)
  double angle_of_attack_rad;        // alpha from eq. (15) at the C_L used
  double drag_coefficient;           // eq. (17)
  double lift_N;                     // eq. (14)
  double drag_N;                     // eq. (16); thrust = drag, eq. (40)
  double lift_to_weight;             // L / (m g); 1 when the C_L is required
  bool stalled;                      // C_L used (or required) above C_L,max
};

// `lift_coefficient_mode` picks C_L: fixed at the wing's cruise_lift_coefficient, or required for
// L = m g. `force_required` = true always uses the required C_L (loiter at its own speed).
// airspeed_m_s must be > 0.
WingFlight wing_level_flight(const WingParams& wing, double mass_kg, double airspeed_m_s,
                             const Air& air, bool force_required = false);

}  // namespace h2vtol
