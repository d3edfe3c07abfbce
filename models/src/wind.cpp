#include "h2vtol/models/wind.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <string>

#include "check.hpp"
#include "h2vtol/models/constants.hpp"
#include "h2vtol/models/error.hpp"

namespace h2vtol {
namespace {
constexpr double kFoot_m = 0.3048;
// MIL-F-8785C low-altitude region: 10 ft <= h <= 1000 ft.
constexpr double kLowAltitudeMin_m = 10.0 * kFoot_m;
constexpr double kLowAltitudeMax_m = 1000.0 * kFoot_m;
// Below this x = V dt / L, q11 = 1 - e^{-2x}(1 + 2x + 2x^2) ~ 4x^3/3 loses digits to
// cancellation; its series int_0^x 4 s^2 e^{-2s} ds = 4 x^3 sum_n (-2x)^n / (n! (n + 3)) is used.
// Evaluated by Horner's rule in x with c_n = (-2)^n / (n! (n + 3)); at x < 0.5 the neglected terms
// are below (2x)^20 / 20! < 5e-19 of the sum (~1/3).
constexpr double kSeriesBelow = 0.5;
constexpr int kSeriesTerms = 20;
constexpr std::array<double, kSeriesTerms> q11_series_coefficients() {
  std::array<double, kSeriesTerms> c{};
  double power_over_factorial = 1.0;  // (-2)^n / n!
  for (int n = 0; n < kSeriesTerms; ++n) {
    c[n] = power_over_factorial / (n + 3);
    power_over_factorial *= -2.0 / (n + 1);
  }
  return c;
}
constexpr std::array<double, kSeriesTerms> kQ11Series = q11_series_coefficients();
}  // namespace


SteadyWind steady_wind_from(double speed_m_s, double from_heading_rad) {
  return SteadyWind{-speed_m_s * Eigen::Vector3d(std::cos(from_heading_rad),
                                                 std::sin(from_heading_rad), 0.0)};
}

Eigen::Vector3d air_relative_velocity_B(const Eigen::Vector3d& v_B, const Eigen::Matrix3d& R_EB,
                                        const Eigen::Vector3d& wind_E,
                                        const Eigen::Vector3d& gust_B) {
  return v_B - R_EB.transpose() * wind_E - gust_B;
}

void validate(const OneCosineGust& g) {
  detail::require_range("gust.amplitude_m_s", g.amplitude_m_s, kGustAmplitudeRange_m_s);
  detail::require_range("gust.start_s", g.start_s, kGustStartRange_s);
  detail::require_range("gust.duration_s", g.duration_s, kGustDurationRange_s);
  const double norm = g.direction_ned.norm();
  if (!g.direction_ned.allFinite() || !(std::abs(norm - 1.0) <= 1e-9)) {
    throw InputError("gust.direction_ned", "gust.direction_ned: |n| = " +
                                               detail::format_value(norm) +
                                               ": must be a unit vector (within 1e-9)");
  }
}

Eigen::Vector3d one_cosine_gust_ned_m_s(const OneCosineGust& g, double t_s) {
  const double tau = t_s - g.start_s;
  if (!(tau >= 0.0 && tau <= g.duration_s)) return Eigen::Vector3d::Zero();
  // v = A/2 (1 - cos(2 pi tau / T)) n
  return 0.5 * g.amplitude_m_s * (1.0 - std::cos(2.0 * kPi * tau / g.duration_s)) *
         g.direction_ned;
}

void validate(const DrydenParams& p) {
  detail::require_non_negative("turbulence.sigma_u_m_s", p.sigma_u_m_s);
  detail::require_non_negative("turbulence.sigma_v_m_s", p.sigma_v_m_s);
  detail::require_non_negative("turbulence.sigma_w_m_s", p.sigma_w_m_s);
  detail::require_positive("turbulence.length_u_m", p.length_u_m);
  detail::require_positive("turbulence.length_v_m", p.length_v_m);
  detail::require_positive("turbulence.length_w_m", p.length_w_m);
  detail::require_positive("turbulence.min_airspeed_m_s", p.min_airspeed_m_s);
}

DrydenParams dryden_low_altitude(double altitude_m, double wind_speed_at_20ft_m_s) {
  detail::require_range("turbulence.altitude_m", altitude_m, kLowAltitudeMin_m, false,
                        kLowAltitudeMax_m, false);
  detail::require_non_negative("turbulence.wind_speed_at_20ft_m_s", wind_speed_at_20ft_m_s);
  const double h_ft = altitude_m / kFoot_m;
  const double d = 0.177 + 0.000823 * h_ft;
  DrydenParams p{};
  // MIL-F-8785C low altitude: L_w = h, L_u = L_v = h / (0.177 + 0.000823 h)^1.2 (ft)
  p.length_w_m = altitude_m;
  p.length_u_m = altitude_m / std::pow(d, 1.2);
  p.length_v_m = p.length_u_m;
  // sigma_w = 0.1 W20, sigma_u / sigma_w = sigma_v / sigma_w = 1 / (0.177 + 0.000823 h)^0.4
  p.sigma_w_m_s = 0.1 * wind_speed_at_20ft_m_s;
  p.sigma_u_m_s = p.sigma_w_m_s / std::pow(d, 0.4);
  p.sigma_v_m_s = p.sigma_u_m_s;
  return p;
}

DrydenLongitudinalStep dryden_longitudinal_step(double x) {
  // zeta_{k+1} = e^{-x} zeta_k + sqrt(1 - e^{-2x}) n_k: exact for the Gauss-Markov process of
  // autocorrelation exp(-V tau / L); expm1 keeps 1 - e^{-2x} ~ 2x accurate for small x.
  const double em1 = std::expm1(-x);
  return DrydenLongitudinalStep{1.0 + em1, std::sqrt(-em1 * (2.0 + em1))};
}

DrydenTransverseStep dryden_transverse_step(double x) {
  const double em1 = std::expm1(-x);  // e^{-x} - 1, accurate for small x
  const double e = 1.0 + em1;
  const double e2 = e * e;
  const double one_minus_e2 = -em1 * (2.0 + em1);  // 1 - e^{-2x}
  DrydenTransverseStep s;
  // e^{A_n x} of the normalised critically damped filter (double pole), see the header.
  s.transition << e * (1.0 + x), e * x,  //
      -e * x, e * (1.0 - x);
  // I - transition transition^T
  double q11;
  if (x < kSeriesBelow) {
    double sum = kQ11Series[kSeriesTerms - 1];
    for (int n = kSeriesTerms - 2; n >= 0; --n) sum = sum * x + kQ11Series[n];
    q11 = 4.0 * x * x * x * sum;  // int_0^x 4 s^2 e^{-2s} ds
  } else {
    q11 = 1.0 - e2 * (1.0 + 2.0 * x + 2.0 * x * x);
  }
  const double q12 = 2.0 * x * x * e2;
  const double q22 = one_minus_e2 + 2.0 * x * (1.0 - x) * e2;
  // Lower Cholesky factor; l22^2 = det / q11 ~ x for small x (max: a guard against rounding).
  const double l11 = std::sqrt(q11);
  const double l21 = l11 > 0.0 ? q12 / l11 : 0.0;
  const double l22 = std::sqrt(std::max(q22 - l21 * l21, 0.0));
  s.noise_gain << l11, 0.0,  //
      l21, l22;
  return s;
}

DrydenTurbulence::DrydenTurbulence(const DrydenParams& params, double airspeed_m_s, double dt_s,
                                   std::uint64_t seed)
    : params_(params), airspeed_m_s_(airspeed_m_s), dt_s_(dt_s), noise_(seed) {
  validate(params_);
  detail::require_non_negative("turbulence.airspeed_m_s", airspeed_m_s_);
  detail::require_positive("turbulence.dt_s", dt_s_);
  discretise();
  // Stationary start: zeta ~ N(0, I).
  zeta_u_ = noise_.next();
  zeta_v_ << noise_.next(), noise_.next();
  zeta_w_ << noise_.next(), noise_.next();
}

void DrydenTurbulence::discretise() {
  time_scale_airspeed_m_s_ = std::max(airspeed_m_s_, params_.min_airspeed_m_s);
  const double distance_m = time_scale_airspeed_m_s_ * dt_s_;  // V dt
  step_u_ = dryden_longitudinal_step(distance_m / params_.length_u_m);
  step_v_ = dryden_transverse_step(distance_m / params_.length_v_m);
  step_w_ = dryden_transverse_step(distance_m / params_.length_w_m);
}

void DrydenTurbulence::set_airspeed(double airspeed_m_s) {
  detail::require_non_negative("turbulence.airspeed_m_s", airspeed_m_s);
  airspeed_m_s_ = airspeed_m_s;
  // Same time scales (e.g. hovering below the floor): nothing to recompute.
  if (std::max(airspeed_m_s_, params_.min_airspeed_m_s) == time_scale_airspeed_m_s_) return;
  discretise();
}

void DrydenTurbulence::set_params(const DrydenParams& params) {
  validate(params);
  params_ = params;
  discretise();
}

Eigen::Vector3d DrydenTurbulence::step() {
  const double n_u = noise_.next();
  const Eigen::Vector2d n_v(noise_.next(), noise_.next());
  const Eigen::Vector2d n_w(noise_.next(), noise_.next());
  zeta_u_ = step_u_.transition * zeta_u_ + step_u_.noise_gain * n_u;
  zeta_v_ = step_v_.transition * zeta_v_ + step_v_.noise_gain * n_v;
  zeta_w_ = step_w_.transition * zeta_w_ + step_w_.noise_gain * n_w;
  return current();
}

Eigen::Vector3d DrydenTurbulence::current() const {
  // u = sigma_u zeta_u; v = sigma_v (zeta_1 + sqrt(3) zeta_2) / 2 (same for w).
  const Eigen::RowVector2d c = dryden_transverse_output();
  return Eigen::Vector3d(params_.sigma_u_m_s * zeta_u_, params_.sigma_v_m_s * (c * zeta_v_)(0),
                         params_.sigma_w_m_s * (c * zeta_w_)(0));
}

}  // namespace h2vtol
