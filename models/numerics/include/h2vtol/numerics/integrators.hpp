#pragma once
// Integrators for the 6-DOF equations of motion (issue 4): fixed-step classical Runge-Kutta and
// adaptive Dormand-Prince 5(4) with error control. Both work on Eigen fixed-size vectors and
// allocate nothing per step. f(t, x) returns dx/dt.
#include <Eigen/Core>
#include <algorithm>
#include <cmath>

namespace h2vtol {

// One classical RK4 step of size h: local error O(h^5), global O(h^4).
template <class F, int N>
Eigen::Matrix<double, N, 1> rk4_step(F&& f, double t, const Eigen::Matrix<double, N, 1>& x,
                                     double h) {
  const Eigen::Matrix<double, N, 1> k1 = f(t, x);
  const Eigen::Matrix<double, N, 1> k2 = f(t + 0.5 * h, (x + 0.5 * h * k1).eval());
  const Eigen::Matrix<double, N, 1> k3 = f(t + 0.5 * h, (x + 0.5 * h * k2).eval());
  const Eigen::Matrix<double, N, 1> k4 = f(t + h, (x + h * k3).eval());
  return x + h / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
}

// Integrates from t0 to t1 in n equal RK4 steps.
template <class F, int N>
Eigen::Matrix<double, N, 1> rk4_integrate(F&& f, double t0, const Eigen::Matrix<double, N, 1>& x0,
                                          double t1, int steps) {
  Eigen::Matrix<double, N, 1> x = x0;
  const double h = (t1 - t0) / steps;
  for (int k = 0; k < steps; ++k) x = rk4_step(f, t0 + k * h, x, h);
  return x;
}

struct AdaptiveOptions {
  double relative_tolerance = 1e-8;
  double absolute_tolerance = 1e-10;
  double initial_step = 1e-3;
  double min_step = 1e-12;
  double max_step = 1.0;
  long max_steps = 10000000;
};

enum class IntegrationStatus { reached_end, step_too_small, too_many_steps, non_finite };

template <int N>
struct AdaptiveResult {
  IntegrationStatus status;
  double t;                        // where it stopped (t1 when reached_end)
  Eigen::Matrix<double, N, 1> x;   // state there
  long accepted_steps;
  long rejected_steps;
};

// Dormand-Prince 5(4) (Dormand & Prince 1980; the coefficients of Hairer, Norsett & Wanner,
// "Solving ODEs I", table 5.2), local extrapolation (the 5th-order solution is propagated),
// error norm max_i |e_i| / (atol + rtol max(|x_i|, |x_new_i|)), step control
// h_new = h min(5, max(0.2, 0.9 err^(-1/5))). First-same-as-last reuse of the last stage.
template <class F, int N>
AdaptiveResult<N> dormand_prince_integrate(F&& f, double t0, const Eigen::Matrix<double, N, 1>& x0,
                                           double t1, const AdaptiveOptions& o = {}) {
  using V = Eigen::Matrix<double, N, 1>;
  constexpr double c2 = 1.0 / 5, c3 = 3.0 / 10, c4 = 4.0 / 5, c5 = 8.0 / 9;
  constexpr double a21 = 1.0 / 5;
  constexpr double a31 = 3.0 / 40, a32 = 9.0 / 40;
  constexpr double a41 = 44.0 / 45, a42 = -56.0 / 15, a43 = 32.0 / 9;
  constexpr double a51 = 19372.0 / 6561, a52 = -25360.0 / 2187, a53 = 64448.0 / 6561,
                   a54 = -212.0 / 729;
  constexpr double a61 = 9017.0 / 3168, a62 = -355.0 / 33, a63 = 46732.0 / 5247, a64 = 49.0 / 176,
                   a65 = -5103.0 / 18656;
  constexpr double b1 = 35.0 / 384, b3 = 500.0 / 1113, b4 = 125.0 / 192, b5 = -2187.0 / 6784,
                   b6 = 11.0 / 84;
  // e = b - b* (5th minus 4th order weights).
  constexpr double e1 = 71.0 / 57600, e3 = -71.0 / 16695, e4 = 71.0 / 1920, e5 = -17253.0 / 339200,
                   e6 = 22.0 / 525, e7 = -1.0 / 40;

  AdaptiveResult<N> r{IntegrationStatus::reached_end, t0, x0, 0, 0};
  double t = t0;
  V x = x0;
  double h = std::min(o.initial_step, t1 - t0);
  V k1 = f(t, x);
  while (t < t1) {
    if (r.accepted_steps + r.rejected_steps >= o.max_steps) {
      r.status = IntegrationStatus::too_many_steps;
      break;
    }
    h = std::min(h, t1 - t);
    const V k2 = f(t + c2 * h, (x + h * (a21 * k1)).eval());
    const V k3 = f(t + c3 * h, (x + h * (a31 * k1 + a32 * k2)).eval());
    const V k4 = f(t + c4 * h, (x + h * (a41 * k1 + a42 * k2 + a43 * k3)).eval());
    const V k5 = f(t + c5 * h, (x + h * (a51 * k1 + a52 * k2 + a53 * k3 + a54 * k4)).eval());
    const V k6 = f(t + h, (x + h * (a61 * k1 + a62 * k2 + a63 * k3 + a64 * k4 + a65 * k5)).eval());
    const V x_new = x + h * (b1 * k1 + b3 * k3 + b4 * k4 + b5 * k5 + b6 * k6);
    const V k7 = f(t + h, x_new);
    const V err = h * (e1 * k1 + e3 * k3 + e4 * k4 + e5 * k5 + e6 * k6 + e7 * k7);
    double norm = 0.0;
    for (int i = 0; i < x.size(); ++i) {
      const double scale =
          o.absolute_tolerance + o.relative_tolerance * std::max(std::abs(x[i]), std::abs(x_new[i]));
      norm = std::max(norm, std::abs(err[i]) / scale);
    }
    if (!std::isfinite(norm) || !x_new.allFinite()) {
      r.status = IntegrationStatus::non_finite;
      break;
    }
    const double factor = norm == 0.0 ? 5.0 : std::clamp(0.9 * std::pow(norm, -0.2), 0.2, 5.0);
    if (norm <= 1.0) {
      t += h;
      x = x_new;
      k1 = k7;  // first same as last
      ++r.accepted_steps;
      h = std::min(h * factor, o.max_step);
    } else {
      ++r.rejected_steps;
      h *= factor;
      if (h < o.min_step) {
        r.status = IntegrationStatus::step_too_small;
        break;
      }
    }
  }
  r.t = t;
  r.x = x;
  return r;
}

}  // namespace h2vtol
