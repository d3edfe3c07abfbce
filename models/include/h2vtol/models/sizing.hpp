#pragma once
// Iterative mass-energy sizing, seed section 10 (eq. 64-68).
#include <array>
#include <cmath>
#include <string_view>

#include "h2vtol/models/aircraft.hpp"
#include "h2vtol/models/mass.hpp"
#include "h2vtol/models/metrics.hpp"
#include "h2vtol/models/mission.hpp"

namespace h2vtol {

inline constexpr int kMaxSizingIterations = 200;

struct SizingParams {
  double initial_hydrogen_kg;       // m_H2^(0) (loaded)
  double tolerance_kg;              // epsilon of eq. (67)
  int max_iterations = 50;          // 1 .. kMaxSizingIterations
  double relaxation = 1.0;          // lambda of eq. (68); 1 = no relaxation
  double max_takeoff_mass_kg = 1000.0;  // runaway guard: above this the loop is `diverged`
};

void validate(const SizingParams& params);

enum class SizingStatus { converged, max_iterations, diverged, infeasible };
std::string_view sizing_status_name(SizingStatus status);

// A fixed-point iteration x <- lambda f(x) + (1 - lambda) x (eq. 67-68), allocation-free.
// Stops when |x_{k+1} - x_k| < tolerance (converged), when x leaves [0, max_x] or is not finite
// (diverged), when the steps have grown three times running while moving the same way or keep
// alternating with growing size (diverged), or after max_iterations.
struct FixedPointOptions {
  double tolerance;
  int max_iterations;
  double relaxation;
  double max_x;
};

struct FixedPointHistory {
  // x[0] = start, x[k] after iteration k; only x[0..iterations] are set (the rest is left
  // uninitialised on purpose: zeroing 1.6 kB per sizing costs as much as a mission).
  std::array<double, kMaxSizingIterations + 1> x;
  int iterations = 0;
};

enum class FixedPointStatus { converged, max_iterations, diverged, map_failed };

// `map(x, &fx)` returns false when f cannot be evaluated at x (then map_failed).
template <class Map>
FixedPointStatus iterate_fixed_point(Map&& map, double x0, const FixedPointOptions& options,
                                     FixedPointHistory& history) {
  history.x[0] = x0;
  history.iterations = 0;
  double x = x0;
  double previous_step = 0.0;
  int growing_same_way = 0;
  int growing_alternating = 0;
  const int cap = options.max_iterations < kMaxSizingIterations ? options.max_iterations
                                                                 : kMaxSizingIterations;
  for (int k = 1; k <= cap; ++k) {
    double fx = 0.0;
    if (!map(x, &fx)) return FixedPointStatus::map_failed;
    const double next = options.relaxation * fx + (1.0 - options.relaxation) * x;  // eq. (68)
    if (!std::isfinite(next)) return FixedPointStatus::diverged;  // never stored: no NaN/inf out
    history.x[k] = next;
    history.iterations = k;
    if (next < 0.0 || next > options.max_x) return FixedPointStatus::diverged;
    const double step = next - x;
    if (std::abs(step) < options.tolerance) return FixedPointStatus::converged;  // eq. (67)
    if (k > 1 && std::abs(step) > std::abs(previous_step)) {
      if ((step > 0.0) == (previous_step > 0.0)) {
        ++growing_same_way;
        growing_alternating = 0;
      } else {
        ++growing_alternating;
        growing_same_way = 0;
      }
    } else {
      growing_same_way = 0;
      growing_alternating = 0;
    }
    if (growing_same_way >= 3 || growing_alternating >= 4) return FixedPointStatus::diverged;
    previous_step = step;
    x = next;
  }
  return FixedPointStatus::max_iterations;
}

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
