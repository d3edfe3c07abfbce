#pragma once
// Iterative mass-energy sizing, seed section 10 (eq. 64-68).
#include <array>
#include <cmath>
#include <string_view>

#include "h2vtol/models/aircraft.hpp"
#include "h2vtol/models/field_range.hpp"
#include "h2vtol/models/mass.hpp"
#include "h2vtol/models/metrics.hpp"
#include "h2vtol/models/mission.hpp"
#include "h2vtol/numerics/fixed_point.hpp"
#include "h2vtol/numerics/root_finding.hpp"

namespace h2vtol {

inline constexpr int kMaxSizingIterations = kMaxFixedPointIterations;

struct SizingParams {
  double initial_hydrogen_kg = 0.5;  // m_H2^(0) (loaded; seed 13.2.2)
  double tolerance_kg = 0.01;       // epsilon of eq. (67) (seed 10.2)
  int max_iterations = 50;          // 1 .. kMaxSizingIterations
  double relaxation = 1.0;          // lambda of eq. (68); 1 = no relaxation
  double max_takeoff_mass_kg = 1000.0;  // runaway guard: above this the loop is `diverged`
};

// Allowed ranges (validate checks them; relaxation: kEfficiencyRange).
inline constexpr FieldRange kInitialHydrogenRange_kg{0.0, false, 10000.0, false};
inline constexpr FieldRange kSizingToleranceRange_kg{0.0, true, 1000.0, false};
inline constexpr FieldRange kSizingIterationsRange{1, false, kMaxSizingIterations, false};
inline constexpr FieldRange kMaxTakeoffMassRange_kg{0.0, true, 1e6, false};

void validate(const SizingParams& params);

// converged: a mass closure (eq. 67) was found, by the fixed-point iteration or, where that does
// not contract (or runs away from its start), by a bracketing root solve of the mass residual
// F(m) - m on [the mass without hydrogen, max_takeoff_mass_kg] (SizingResult::closure);
// no_closure: the residual has no root below sizing.max_takeoff_mass_kg (every mass needs more
// hydrogen than it carries); infeasible: the mission cannot be flown (a headwind).
// max_iterations and diverged describe the fixed-point iteration alone (size_aircraft no longer
// returns them: it falls back to the root solve).
enum class SizingStatus { converged, max_iterations, diverged, infeasible, no_closure };
enum class SizingClosure { fixed_point, bracketed, none };
std::string_view sizing_status_name(SizingStatus status);

struct SizingResult {
  SizingStatus status;
  SizingClosure closure;               // how the closure was found
  FixedPointStatus fixed_point;        // the fixed-point iteration's own outcome
  MissionInfeasibility infeasibility;  // set when status == infeasible
  int iterations;                      // mass updates performed (eq. 65-66 evaluations)
  FixedPointHistory mass_history_kg;   // m_total^(0) .. m_total^(iterations)
  MassBreakdown masses;                // at the final iterate
  MissionResult mission;               // flown at the final takeoff mass
  Metrics metrics;
  double hydrogen_required_kg;         // eq. (65) at the final mass (reserve included, loaded)
  // The aircraft as sized: the stack rating, battery, motors and ESCs and the rotors' maximum
  // thrust from the component models (components.hpp) at the final mass; the input aircraft
  // where every model is off. Flying it at masses.total_kg gives `mission`.
  AircraftParams aircraft;
};

// Sizes the aircraft: m_H2^(0) -> m_total^(0) (eq. 66); then repeatedly fly the mission at
// m_total^(k) (eq. 64, 60), take the hydrogen of eq. (65) (divided by the usable fraction), form
// m_total^(k+1) by eq. (66), relax by eq. (68) and test eq. (67). The final design has
// m_H2 = (m_total - m_fixed) GD so that eq. (66) holds exactly; its mission and metrics are
// evaluated at that mass.
// `with_metrics` = false leaves `metrics` zero (a Monte Carlo sample that needs none of them
// saves their cost).
SizingResult size_aircraft(const AircraftParams& aircraft, const MissionParams& mission,
                           const SizingParams& sizing, const Air& air, bool with_metrics = true);
// The same, bit for bit, with the storage's gas density given: `gas_kg_per_L` must be
// gas_kg_per_L(aircraft.storage) (storage.hpp), which a caller sizing many designs of one storage
// computes once (it is most of a gravimetric tank's cost).
SizingResult size_aircraft(const AircraftParams& aircraft, const MissionParams& mission,
                           const SizingParams& sizing, const Air& air, bool with_metrics,
                           double gas_kg_per_L);

// m_airframe + m_FC + m_battery + m_avionics + m_payload (+ the component models' masses,
// component_breakdown): the part of eq. (66) that does not depend on the hydrogen.
double fixed_mass_kg(const AircraftParams& aircraft);

// eq. (66) with the component models: the breakdown of an aircraft carrying `hydrogen_kg`.
MassBreakdown mass_breakdown(const AircraftParams& aircraft, double hydrogen_kg);
// The same with `gas_kg_per_L` = gas_kg_per_L(aircraft.storage).
MassBreakdown mass_breakdown(const AircraftParams& aircraft, double hydrogen_kg,
                             double gas_kg_per_L);

// The components sized for a takeoff mass whose mission needs `powers` (components.hpp): the
// stack's rating (fuel_cell.sizing, cell area scaled with it for the polarization model), the
// motors and ESCs and the rotors' maximum thrust (rotor.mass_model = "scaled"). Every other
// field is the input's.
AircraftParams size_components(const AircraftParams& aircraft, const MissionParams& mission,
                               const MissionPowers& powers, const Air& air);

// rotor.mass_model = "scaled": the motors and ESCs (and the rotors' maximum thrust) the scaling
// laws give for takeoff mass `mass_kg` (size_propulsion); nothing otherwise.
void size_drive(AircraftParams& aircraft, double mass_kg, const Air& air);

// The battery sized (battery.sizing = "mission") for a mission flown as `flown`: the larger of
// the mass for its deepest depletion within the allowed depth (specific energy x
// (initial state of charge - (1 - depth of discharge))) and the mass for its peak power
// (specific power).
double sized_battery_mass_kg(const BatteryParams& battery, const MissionResult& flown);

// The aircraft built for takeoff mass `mass_kg`: the components sized (size_components, and the
// battery), with the mission it flies. Returns false when the mission cannot be flown.
bool design_at_mass(const AircraftParams& aircraft, const MissionParams& mission, double mass_kg,
                    const Air& air, AircraftParams* sized, MissionResult* flown);

// An aircraft whose components were sized by size_aircraft (`sized`), with the values of
// `as_built` everywhere else: what a reliability flight flies (the nominal design's stack rating,
// battery, motors and thrust; the sample's efficiencies, masses, ...). With every model off it
// is `as_built`.
AircraftParams with_sized_components(const AircraftParams& as_built, const AircraftParams& sized);

}  // namespace h2vtol
