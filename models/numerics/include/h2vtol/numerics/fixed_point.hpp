#pragma once
// A relaxed fixed-point iteration with divergence detection (the seed's sizing loop, eq. 67-68,
// is its one user; nothing here knows about aircraft).
#include <array>
#include <cmath>

namespace h2vtol {

// The most iterations a history holds (sizing.max_iterations is capped at this).
inline constexpr int kMaxFixedPointIterations = 200;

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
  std::array<double, kMaxFixedPointIterations + 1> x;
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
  const int cap = options.max_iterations < kMaxFixedPointIterations ? options.max_iterations
                                                                 : kMaxFixedPointIterations;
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

}  // namespace h2vtol
