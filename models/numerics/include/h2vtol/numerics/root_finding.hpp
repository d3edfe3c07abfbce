#pragma once
// Bracketed root finding.
#include <cmath>

namespace h2vtol {

// Root of an increasing or decreasing f on [lo, hi] (f(lo), f(hi) of opposite signs or zero):
// Newton steps kept inside the bracket, bisection when a step would leave it.
template <class F, class DF>
double safeguarded_newton(F&& f, DF&& df, double lo, double hi) {
  const double f_lo = f(lo);
  double x = 0.5 * (lo + hi);
  for (int k = 0; k < 100; ++k) {
    const double fx = f(x);
    if (fx == 0.0) return x;
    if ((fx > 0.0) == (f_lo > 0.0)) {
      lo = x;
    } else {
      hi = x;
    }
    const double d = df(x);
    double next = d != 0.0 ? x - fx / d : 0.5 * (lo + hi);
    if (!(next > lo && next < hi)) next = 0.5 * (lo + hi);
    if (std::abs(next - x) <= 1e-14 * std::abs(x) || hi - lo <= 1e-15 * hi) return next;
    x = next;
  }
  return x;
}

}  // namespace h2vtol
