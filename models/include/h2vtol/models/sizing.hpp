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

enum class SizingStatus { converged, max_iterations, diverged, infeasible };
std::string_view sizing_status_name(SizingStatus status);

struct SizingResult {
  SizingStatus status;
  MissionInfeasibility infeasibility;  // set when status == infeasible
  int iterations;                      // mass updates performed (eq. 65-66 evaluations)
  FixedPointHistory mass_history_kg;   // m_total^(0) .. m_total^(iterations)
  MassBreakdown masses;                // at the final iterate
  MissionResult mission;               // flown at the final takeoff mass
  Metrics metrics;
  double hydrogen_required_kg;         // eq. (65) at the final mass (reserve included, loaded)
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

// m_airframe + m_FC + m_battery + m_avionics + m_payload: the part of eq. (66) that does not
// depend on the hydrogen.
double fixed_mass_kg(const AircraftParams& aircraft);

}  // namespace h2vtol
