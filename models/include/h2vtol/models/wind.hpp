#pragma once
// Atmospheric disturbances for the transition simulation (airspeed 0-30 m/s, altitude 30-120 m):
// a steady wind in NED, a discrete 1-cosine gust, and Dryden continuous turbulence after
// MIL-F-8785C (1980, atmospheric disturbance models), with its low-altitude scale lengths
// and intensities.
//
// Sign convention: every velocity here is the velocity of the AIR MASS, not of the aircraft. The
// aircraft's air-relative velocity is v_B - R_EB^T wind_E - gust_B (air_relative_velocity_B).
// A wind blowing FROM the north (towards the south) is wind_E = (-V, 0, 0); an updraft is
// (0, 0, -w) in NED (z down).
#include <Eigen/Core>
#include <array>
#include <cmath>
#include <cstdint>

#include "h2vtol/models/field_range.hpp"
#include "h2vtol/numerics/random.hpp"

namespace h2vtol {

// ---------------------------------------------------------------------------------------------
// Steady wind

struct SteadyWind {
  Eigen::Vector3d velocity_ned_m_s = Eigen::Vector3d::Zero();  // air-mass velocity, NED
};

// Horizontal wind of `speed_m_s` blowing FROM the heading `from_heading_rad` (0 = from the north,
// pi/2 = from the east, the meteorological convention):
// wind_E = -speed (cos(from), sin(from), 0). From the north: (-V, 0, 0).
SteadyWind steady_wind_from(double speed_m_s, double from_heading_rad);

// Air-relative velocity in body axes, the velocity the aerodynamics sees:
// v_rel_B = v_B - R_EB^T wind_E - gust_B (R_EB: body to NED, rotation_ned_from_body).
Eigen::Vector3d air_relative_velocity_B(const Eigen::Vector3d& v_B, const Eigen::Matrix3d& R_EB,
                                        const Eigen::Vector3d& wind_E,
                                        const Eigen::Vector3d& gust_B);

// ---------------------------------------------------------------------------------------------
// Discrete gust

// Full-wave 1-cosine gust, the shape of CS-25.341(a) (U = U_ds/2 (1 - cos(pi s / H)), 0 <= s <= 2H,
// here in time with T = 2H / V) and of MIL-F-8785C's discrete gust, whose ramp
// v_m/2 (1 - cos(pi x / d_m)) is the first half of this shape:
//   v(t) = A/2 (1 - cos(2 pi (t - t0) / T)) n   for t0 <= t <= t0 + T,   0 otherwise,
// peak A at t0 + T/2, along the unit NED direction n ((0, 0, -1): an updraft of amplitude A).
struct OneCosineGust {
  double amplitude_m_s = 0.0;  // A, peak air velocity (< 0 reverses n); 0: no gust
  double start_s = 4.0;        // t0
  double duration_s = 1.0;     // T, the whole wave (= 2 H / V in CS-25 terms)
  Eigen::Vector3d direction_ned = Eigen::Vector3d(0.0, 0.0, -1.0);  // n, unit vector
};

// Allowed ranges (validate checks them; the study's transition.gust_* fields read them).
inline constexpr FieldRange kGustAmplitudeRange_m_s{-30.0, false, 30.0, false};
inline constexpr FieldRange kGustStartRange_s{0.0, false, 600.0, false};
inline constexpr FieldRange kGustDurationRange_s{0.0, true, 60.0, false};

// Throws InputError naming "gust.amplitude_m_s", "gust.start_s", "gust.duration_s" or
// "gust.direction_ned" (finite, |n| = 1 within 1e-9).
void validate(const OneCosineGust& gust);

// Air-mass velocity of the gust in NED at time t (no checks: validate the gust once).
Eigen::Vector3d one_cosine_gust_ned_m_s(const OneCosineGust& gust, double t_s);

// ---------------------------------------------------------------------------------------------
// Dryden turbulence, MIL-F-8785C continuous form (temporal frequency w = V Omega):
//   Phi_u(w) = sigma_u^2 (2 L_u / (pi V)) / (1 + (L_u w / V)^2)
//   Phi_v(w) = sigma_v^2 (L_v / (pi V)) (1 + 3 (L_v w / V)^2) / (1 + (L_v w / V)^2)^2,
//   Phi_w the same with sigma_w, L_w; each with integral over 0 <= w < inf equal to sigma^2.
// Autocorrelations (the Fourier pairs, Taylor's frozen turbulence):
//   R_u(tau) = sigma_u^2 exp(-V tau / L_u),
//   R_v(tau) = sigma_v^2 (1 - V tau / (2 L_v)) exp(-V tau / L_v)   (R_w the same with L_w).
// The components are returned along the turbulence axes, taken as the body axes (x forward,
// z down), the usual simplification at small incidence and sideslip; MIL-HDBK-1797 orients the
// low-altitude components along the horizontal mean wind and the vertical instead, which a caller
// can apply by rotating the result. No gust angular rates (p_g, q_g, r_g) are modelled.

struct DrydenParams {
  double sigma_u_m_s;  // RMS turbulence intensities, >= 0
  double sigma_v_m_s;
  double sigma_w_m_s;
  double length_u_m;  // scale lengths L_u, L_v, L_w, > 0
  double length_v_m;
  double length_w_m;
  // Floor of the airspeed in the time scales L / V. Taylor's frozen-turbulence hypothesis that
  // maps the spatial spectra to time fails as V -> 0 (hover); below this airspeed the time scales
  // are those of min_airspeed_m_s (L / 1 m/s = 30-300 s at 30-120 m: a slowly wandering wind).
  double min_airspeed_m_s = 1.0;  // > 0
};

// Throws InputError naming the field ("turbulence.sigma_u_m_s = -1: must be in [0, inf)",
// "turbulence.length_v_m = 0: must be in (0, inf)", "turbulence.min_airspeed_m_s").
void validate(const DrydenParams& params);

// MIL-F-8785C low-altitude Dryden parameters (10 ft <= h <= 1000 ft), with h in feet:
//   L_w = h,  L_u = L_v = h / (0.177 + 0.000823 h)^1.2,
//   sigma_w = 0.1 W20,  sigma_u / sigma_w = sigma_v / sigma_w = 1 / (0.177 + 0.000823 h)^0.4,
// W20 the mean wind speed at 20 ft (6.1 m) above ground (MIL-F-8785C: light turbulence
// W20 = 15 kt = 7.7 m/s, moderate 30 kt, severe 45 kt). Lengths returned in metres.
// Throws InputError naming "turbulence.altitude_m" (3.048 to 304.8 m) or
// "turbulence.wind_speed_at_20ft_m_s" (>= 0).
DrydenParams dryden_low_altitude(double altitude_m, double wind_speed_at_20ft_m_s);

// Exact discretisation of the shaping filters in normalised form: each filter state zeta has unit
// stationary covariance, and one step of x = V dt / L (distance flown per step over the scale
// length) is zeta_{k+1} = transition zeta_k + noise_gain n_k, n_k ~ N(0, I), with
// noise_gain noise_gain^T = I - transition transition^T (the discrete Lyapunov equation of a
// stationary process), so the variance stays exactly 1 for any dt. Public for the tests.

// H_u(s) = sigma_u sqrt(2 L_u / (pi V)) / (1 + (L_u / V) s): the Gauss-Markov process
// u = sigma_u zeta, zeta_{k+1} = exp(-x) zeta_k + sqrt(1 - exp(-2 x)) n_k.
struct DrydenLongitudinalStep {
  double transition;
  double noise_gain;
};
DrydenLongitudinalStep dryden_longitudinal_step(double distance_over_length);

// H_v(s) = sigma_v sqrt(L_v / (pi V)) (1 + sqrt(3) (L_v / V) s) / (1 + (L_v / V) s)^2, realised
// with z'' + 2 lambda z' + lambda^2 z = n (lambda = V / L, n white of two-sided intensity pi, the
// normalisation of the MIL-F-8785C spectra) and v = K (lambda^2 z + sqrt(3) lambda z'),
// K = sigma_v sqrt(L_v / (pi V)). The stationary covariance of (z, z') is
// diag(pi / (4 lambda^3), pi / (4 lambda)); scaling the states by it gives
//   v = sigma_v (zeta_1 + sqrt(3) zeta_2) / 2,
//   transition = exp(-x) [[1 + x, x], [-x, 1 - x]]   (e^{A dt}, double pole -lambda),
//   I - transition transition^T = [[q11, q12], [q12, q22]]:
//     q11 = 1 - e^{-2x} (1 + 2x + 2x^2) = int_0^x 4 s^2 e^{-2s} ds (a series below x = 0.5),
//     q12 = 2 x^2 e^{-2x},  q22 = 1 - e^{-2x} (1 - 2x + 2x^2),
// and noise_gain its lower Cholesky factor.
struct DrydenTransverseStep {
  Eigen::Matrix2d transition;
  Eigen::Matrix2d noise_gain;  // lower triangular
};
DrydenTransverseStep dryden_transverse_step(double distance_over_length);
// The output row c of v = sigma_v c zeta: c = (1/2, sqrt(3)/2), |c| = 1.
inline constexpr double kDrydenHalfSqrt3 = 0.86602540378443864676;  // sqrt(3) / 2
inline Eigen::RowVector2d dryden_transverse_output() {
  return Eigen::RowVector2d(0.5, kDrydenHalfSqrt3);
}

// ---------------------------------------------------------------------------------------------
// Dryden turbulence generator: the three shaping filters driven by unit white noise, discretised
// exactly for a fixed step dt (dryden_*_step), so the stationary variance is sigma^2 for any dt
// and the autocorrelation at lags k dt is R(k dt) exactly. The filter states start drawn from
// their stationary distribution: the turbulence is stationary from the first sample, with no
// start-up transient. Deterministic: the same (params, airspeed, dt, seed) and the same calls
// give the same sequence. No allocation; step() is a few dozen flops and five normal deviates
// (~25 ns).
class DrydenTurbulence {
 public:
  // Throws InputError from validate(params), or naming "turbulence.airspeed_m_s" (>= 0) or
  // "turbulence.dt_s" (> 0). The time scales use max(airspeed, params.min_airspeed_m_s).
  DrydenTurbulence(const DrydenParams& params, double airspeed_m_s, double dt_s,
                   std::uint64_t seed);

  // Advances one step dt and returns the gust velocity (u_g, v_g, w_g), body axes, m/s.
  Eigen::Vector3d step();
  // The gust velocity of the last step (before the first step, the initial stationary sample).
  Eigen::Vector3d current() const;

  // Recomputes the discretisation for a new airspeed (the transition goes 0 -> 25 m/s), keeping
  // the filter states: the states have unit covariance whatever V is, so the turbulence stays
  // stationary with intensity sigma through the change. Costs three expm1 and a few sqrt
  // (~0.1 us, about five steps; nothing when the time-scale airspeed is unchanged, e.g. below
  // the floor): call it every step, or when V has changed by a per cent or so (the time scales
  // L / V then err by that fraction). Throws as the constructor for V < 0.
  void set_airspeed(double airspeed_m_s);
  // New intensities and scale lengths (e.g. dryden_low_altitude as the altitude changes), the
  // same way: validated, states kept, output rescaled at once.
  void set_params(const DrydenParams& params);

  const DrydenParams& params() const { return params_; }
  // The airspeed the time scales use: max(airspeed, params().min_airspeed_m_s).
  double time_scale_airspeed_m_s() const { return time_scale_airspeed_m_s_; }
  double dt_s() const { return dt_s_; }

 private:
  void discretise();

  DrydenParams params_;
  double airspeed_m_s_;
  double time_scale_airspeed_m_s_ = 0.0;
  double dt_s_;
  DrydenLongitudinalStep step_u_{};
  DrydenTransverseStep step_v_{};
  DrydenTransverseStep step_w_{};
  double zeta_u_ = 0.0;  // normalised filter states, unit stationary covariance
  Eigen::Vector2d zeta_v_ = Eigen::Vector2d::Zero();
  Eigen::Vector2d zeta_w_ = Eigen::Vector2d::Zero();
  StandardNormal noise_;
};

}  // namespace h2vtol
