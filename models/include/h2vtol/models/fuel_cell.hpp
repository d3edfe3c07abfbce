#pragma once
// Hydrogen fuel cell, seed section 8.1-8.2 (eq. 51-57).
#include "h2vtol/models/field_range.hpp"

namespace h2vtol {

enum class FuelCellModel { constant, polarization };
// Basis of eq. (51): V_ideal = 1.25 V on the lower heating value, 1.48 V on the higher one.
// The hydrogen flow of eq. (55) uses the heating value of the same basis, so both bases give
// the same hydrogen for the same cell voltage (to the 0.3 % the rounded voltages allow).
enum class HeatingValueBasis { lhv, hhv };

// eq. (52), per cell: V = V0 - b ln(i) - R i - m exp(n i), i in A/cm^2.
struct PolarizationCurve {
  double open_circuit_V;      // V_oc (V0)
  double tafel_V;             // b, with the natural logarithm
  double resistance_ohm_cm2;  // R_int
  double mass_transport_V;    // m
  double mass_transport_cm2_A;  // n
};

// The AeroStak 200 W fit used by Hoogendoorn (2018, "Fuel cell and battery hybrid UAV", TU Delft
// MSc thesis) and quoted in the FAST-OAD-CS23-HE documentation: V0 0.83 V, b 0.014 V,
// R 0.24 ohm cm^2, m 5.63e-6 V, n 11.42 cm^2/A, per cell.
PolarizationCurve aerostak_200w_curve();

// Defaults: the seed's 13.2.1 stack (2 kW, 1.5 kg, eta 0.55); for the polarization model 40 cells
// of 120 cm^2 (assumed; the seed gives no stack).
struct FuelCellParams {
  FuelCellModel model = FuelCellModel::constant;
  double efficiency = 0.55;     // eta_FC of eq. (53), used when model == constant
  double rated_power_W = 2000.0;  // stack rating; power above it comes from the battery
  double mass_kg = 1.5;         // stack mass, used when specific_power_W_kg == 0
  double specific_power_W_kg = 0.0;  // > 0: stack mass = rated_power_W / specific_power_W_kg
  HeatingValueBasis basis = HeatingValueBasis::lhv;
  PolarizationCurve curve = aerostak_200w_curve();
  int cell_count = 40;          // cells in series (polarization model)
  double cell_area_cm2 = 120.0;  // active area per cell (polarization model)
};

// Allowed ranges (validate checks them; efficiency: kEfficiencyRange).
inline constexpr FieldRange kRatedPowerRange_W{0.0, true, 1e7, false};
inline constexpr FieldRange kStackMassRange_kg{0.0, false, 10000.0, false};
inline constexpr FieldRange kSpecificPowerRange_W_kg{0.0, false, 100000.0, false};
inline constexpr FieldRange kCellCountRange{1, false, 10000, false};
inline constexpr FieldRange kCellAreaRange_cm2{0.0, true, 100000.0, false};
// eq. (52)'s coefficients.
inline constexpr FieldRange kOpenCircuitVoltageRange_V{0.0, true, 2.0, false};
inline constexpr FieldRange kTafelSlopeRange_V{0.0, false, 1.0, false};
inline constexpr FieldRange kCellResistanceRange_ohm_cm2{0.0, false, 10.0, false};
inline constexpr FieldRange kMassTransportRange_V{0.0, false, 1.0, false};
inline constexpr FieldRange kMassTransportRange_cm2_A{0.0, false, 100.0, false};

// Ranges of the single fields and, for the polarization model, that the rated power lies under
// the curve's maximum stack power.
void validate(const FuelCellParams& params);

// eq. (51): V_ideal = 1.25 V (LHV) or 1.48 V (HHV).
double ideal_cell_voltage_V(HeatingValueBasis basis);
double heating_value_J_kg(HeatingValueBasis basis);

// eq. (52). i_A_cm2 must be > 0.
double cell_voltage_V(const PolarizationCurve& curve, double current_density_A_cm2);

// P_stack(i) = N A i V(i).
double stack_power_W(const FuelCellParams& fc, double current_density_A_cm2);

// The current density of the curve's maximum stack power (P is concave in i, eq. 52).
struct MaxPowerPoint {
  double current_density_A_cm2;
  double power_W;
};
MaxPowerPoint polarization_max_power(const FuelCellParams& fc);

// Stack mass: rated_power_W / specific_power_W_kg when a specific power is given, else mass_kg.
double stack_mass_kg(const FuelCellParams& fc);

struct FuelCellOperatingPoint {
  double power_W;               // electrical power delivered by the stack
  double efficiency;            // eq. (51) or (53)
  double current_density_A_cm2; // polarization model only (0 for constant)
  double cell_voltage_V;        // polarization model only (0 for constant)
  double hydrogen_flow_kg_s;    // eq. (55)
  bool within_curve;            // false when power_W exceeds the curve's maximum
};

// Operating point for a delivered power 0 <= power_W. For the polarization model
// `max_power` must be polarization_max_power(fc) (passed in so a mission computes it once).
FuelCellOperatingPoint fuel_cell_operating_point(const FuelCellParams& fc, double power_W,
                                                 const MaxPowerPoint& max_power);

// eq. (55): m_dot = P / (eta_FC LHV).
double hydrogen_flow_kg_s(double power_W, double efficiency, double heating_value_J_kg);

// eq. (57): m_H2 = E / (eta_FC LHV).
double hydrogen_for_energy_kg(double energy_J, double efficiency, double heating_value_J_kg);

}  // namespace h2vtol
