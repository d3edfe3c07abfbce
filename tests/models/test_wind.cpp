// Atmospheric disturbances: steady wind, the 1-cosine gust and Dryden turbulence (MIL-F-8785C
// continuous form and low-altitude parameters). The Dryden tests compare the generator's
// statistics with the analytic ones; every tolerance is derived below from the number of
// effectively independent samples.
#include <gtest/gtest.h>

#include "test_support.hpp"

#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "h2vtol/models/constants.hpp"
#include "h2vtol/models/error.hpp"
#include "h2vtol/models/rigid_body.hpp"
#include "h2vtol/models/wind.hpp"

namespace h2vtol {
namespace {

using test::expect_input_error_naming;

// ---------------------------------------------------------------------------------------------
// Steady wind and the 1-cosine gust

TEST(SteadyWind, FromTheNorthBlowsSouthAndMovesWithTheAir) {
  EXPECT_EQ(SteadyWind{}.velocity_ned_m_s, Eigen::Vector3d::Zero());
  // From the north (heading 0): the air moves south, wind_E = (-V, 0, 0).
  const SteadyWind north = steady_wind_from(5.0, 0.0);
  EXPECT_EQ(north.velocity_ned_m_s, Eigen::Vector3d(-5.0, 0.0, 0.0));
  // From the east (heading pi/2): the air moves west, (0, -V, 0).
  const SteadyWind east = steady_wind_from(5.0, 0.5 * kPi);
  EXPECT_NEAR(east.velocity_ned_m_s.x(), 0.0, 1e-15);
  EXPECT_NEAR(east.velocity_ned_m_s.y(), -5.0, 1e-15);
  EXPECT_EQ(east.velocity_ned_m_s.z(), 0.0);

  // Level, heading north at 20 m/s into the 5 m/s northerly: a 25 m/s headwind airspeed.
  const Eigen::Matrix3d level_north = rotation_ned_from_body(0.0, 0.0, 0.0);
  const Eigen::Vector3d v_rel =
      air_relative_velocity_B(Eigen::Vector3d(20.0, 0.0, 0.0), level_north,
                              north.velocity_ned_m_s, Eigen::Vector3d::Zero());
  EXPECT_EQ(v_rel, Eigen::Vector3d(25.0, 0.0, 0.0));

  // Drifting with the air at any attitude (v_B = R_EB^T wind_E): zero airspeed; a body-axis gust
  // then appears with the opposite sign, v_rel = -gust_B.
  const Eigen::Matrix3d R_EB = rotation_ned_from_body(0.3, -0.4, 2.0);
  const Eigen::Vector3d wind_E(3.0, -4.0, 1.0);
  const Eigen::Vector3d v_B = R_EB.transpose() * wind_E;
  EXPECT_LT(air_relative_velocity_B(v_B, R_EB, wind_E, Eigen::Vector3d::Zero()).norm(), 1e-14);
  const Eigen::Vector3d gust_B(0.5, -0.2, 1.0);
  EXPECT_LT((air_relative_velocity_B(v_B, R_EB, wind_E, gust_B) + gust_B).norm(), 1e-14);
}

OneCosineGust updraft() {
  OneCosineGust g;
  g.amplitude_m_s = 3.0;
  g.start_s = 2.0;
  g.duration_s = 1.5;
  g.direction_ned = Eigen::Vector3d(0.0, 0.0, -1.0);  // updraft: air moving up, -z in NED
  return g;
}

TEST(OneCosineGust, ZeroOutsideItsWindowAndPeakAtMidTime) {
  const OneCosineGust g = updraft();
  validate(g);
  for (double t : {-10.0, 0.0, 1.999, 3.501, 100.0}) {
    EXPECT_EQ(one_cosine_gust_ned_m_s(g, t), Eigen::Vector3d::Zero()) << "t = " << t;
  }
  // Ends: 1 - cos(0) = 0 and 1 - cos(2 pi) = 0, so the gust is continuous.
  EXPECT_EQ(one_cosine_gust_ned_m_s(g, 2.0), Eigen::Vector3d::Zero());
  EXPECT_LT(one_cosine_gust_ned_m_s(g, 3.5).norm(), 1e-15);
  // Mid-time t0 + T/2: A/2 (1 - cos(pi)) = A along n = (0, 0, -3).
  EXPECT_NEAR(one_cosine_gust_ned_m_s(g, 2.75).z(), -3.0, 1e-15);
  EXPECT_EQ(one_cosine_gust_ned_m_s(g, 2.75).head<2>(), Eigen::Vector2d::Zero());
  // Quarter time t0 + T/4: A/2 (1 - cos(pi/2)) = A/2; symmetric about the peak.
  EXPECT_NEAR(one_cosine_gust_ned_m_s(g, 2.375).z(), -1.5, 1e-15);
  EXPECT_NEAR(one_cosine_gust_ned_m_s(g, 3.125).z(), -1.5, 1e-15);
}

TEST(OneCosineGust, IntegralIsHalfAmplitudeTimesDuration) {
  // int_{t0}^{t0+T} A/2 (1 - cos(2 pi (t - t0)/T)) dt = A/2 [T - T/(2 pi) sin(2 pi)] = A T / 2:
  // the gust displaces the air by A T / 2 along n (here 3 * 1.5 / 2 = 2.25 m per component norm).
  // The trapezoidal rule is exact for a trigonometric polynomial over its whole period (the
  // samples of cos(2 pi k / n) sum to zero), so only rounding separates it from A T / 2; the
  // interval extends 1 s either side, where the gust is zero, with the window ends on the grid.
  OneCosineGust g = updraft();
  g.direction_ned = Eigen::Vector3d(1.0, 2.0, -2.0) / 3.0;  // a unit vector
  validate(g);
  const int n = 3500;  // h = 1 ms over [1, 4.5]
  const double t_begin = 1.0, h = 3.5 / n;
  Eigen::Vector3d integral = Eigen::Vector3d::Zero();
  for (int k = 0; k <= n; ++k) {
    const double weight = (k == 0 || k == n) ? 0.5 : 1.0;
    integral += weight * h * one_cosine_gust_ned_m_s(g, t_begin + k * h);
  }
  const Eigen::Vector3d expected = 0.5 * g.amplitude_m_s * g.duration_s * g.direction_ned;
  EXPECT_LT((integral - expected).norm(), 1e-12) << integral.transpose();
}

TEST(OneCosineGust, ValidationNamesTheField) {
  OneCosineGust g = updraft();
  g.duration_s = 0.0;
  expect_input_error_naming([&] { validate(g); }, "gust.duration_s");
  g = updraft();
  g.direction_ned = Eigen::Vector3d(0.0, 0.0, -2.0);
  expect_input_error_naming([&] { validate(g); }, "gust.direction_ned");
  g = updraft();
  g.amplitude_m_s = std::numeric_limits<double>::quiet_NaN();
  expect_input_error_naming([&] { validate(g); }, "gust.amplitude_m_s");
  g = updraft();
  g.start_s = std::numeric_limits<double>::infinity();
  expect_input_error_naming([&] { validate(g); }, "gust.start_s");
}

// ---------------------------------------------------------------------------------------------
// Random numbers

TEST(TurbulenceNoise, SplitMix64AndXoshiroMatchThePublishedVectors) {
  // SplitMix64 seeded 1234567 (Rosetta Code "Pseudo-random numbers/Splitmix64", Vigna's
  // splitmix64.c).
  std::uint64_t state = 1234567;
  for (std::uint64_t expected : {6457827717110365317ULL, 3203168211198807973ULL,
                                 9817491932198370423ULL, 4593380528125082431ULL,
                                 16408922859458223821ULL}) {
    EXPECT_EQ(splitmix64_next(state), expected);
  }
  // xoshiro256** from the state {1, 2, 3, 4} (the reference xoshiro256starstar.c outputs, also
  // the rand_xoshiro test vector).
  Xoshiro256StarStar g = Xoshiro256StarStar::from_state({1, 2, 3, 4});
  for (std::uint64_t expected :
       {11520ULL, 0ULL, 1509978240ULL, 1215971899390074240ULL, 1216172134540287360ULL,
        607988272756665600ULL, 16172922978634559625ULL, 8476171486693032832ULL,
        10595114339597558777ULL, 2904607092377533576ULL}) {
    EXPECT_EQ(g.next(), expected);
  }
}

TEST(TurbulenceNoise, StandardNormalMatchesTheGaussianMomentsAndDistribution) {
  // N independent N(0, 1): the sample mean has std 1/sqrt(N), the mean of z^2 has std sqrt(2/N)
  // (E z^4 - 1 = 2), the mean of z^4 has std sqrt(96/N) (E z^8 - (E z^4)^2 = 105 - 9), and the
  // fraction below a point c has std sqrt(p (1 - p) / N), p = Phi(c) = erfc(-c / sqrt 2) / 2.
  // The points cover the ziggurat's inner rectangles, wedges, the tail start r = 3.654 and the
  // tail. 5 sigma each.
  StandardNormal normal(42);
  const int n = 4'000'000;
  const std::array<double, 13> points = {-4.5, -3.6541528853610088, -3.0, -2.0, -1.0, -0.3, 0.0,
                                         0.7,  1.5,  2.5,  3.6541528853610088, 4.0, 5.0};
  std::array<long, 13> below{};
  double s1 = 0, s2 = 0, s4 = 0;
  for (int k = 0; k < n; ++k) {
    const double z = normal.next();
    s1 += z;
    s2 += z * z;
    s4 += z * z * z * z;
    for (std::size_t i = 0; i < points.size(); ++i) below[i] += z < points[i] ? 1 : 0;
  }
  EXPECT_NEAR(s1 / n, 0.0, 5.0 / std::sqrt(n));
  EXPECT_NEAR(s2 / n, 1.0, 5.0 * std::sqrt(2.0 / n));
  EXPECT_NEAR(s4 / n, 3.0, 5.0 * std::sqrt(96.0 / n));
  for (std::size_t i = 0; i < points.size(); ++i) {
    const double p = 0.5 * std::erfc(-points[i] / std::sqrt(2.0));
    EXPECT_NEAR(static_cast<double>(below[i]) / n, p, 5.0 * std::sqrt(p * (1.0 - p) / n))
        << "P(z < " << points[i] << ")";
  }
}

// ---------------------------------------------------------------------------------------------
// Dryden discretisation: exactness shown without statistics

// Normalised autocorrelations at x = V tau / L (MIL-F-8785C Dryden form):
double rho_longitudinal(double x) { return std::exp(-std::abs(x)); }
double rho_transverse(double x) {
  const double a = std::abs(x);
  return (1.0 - 0.5 * a) * std::exp(-a);
}

const std::vector<double> kStepRatios = {1e-9, 1e-6, 1e-3, 0.05, 0.3,  0.4999999,
                                         0.5,  0.5000001, 1.0, 3.0, 30.0, 1e3};

TEST(DrydenDiscretisation, StationaryVarianceIsExactlyOneForAnyStep) {
  // Discrete Lyapunov equation of the unit-covariance state: transition transition^T +
  // noise_gain noise_gain^T = I, for steps from 1e-9 to 1e3 scale lengths; then a stationary
  // state stays stationary whatever dt is.
  for (double x : kStepRatios) {
    const DrydenLongitudinalStep u = dryden_longitudinal_step(x);
    EXPECT_NEAR(u.transition * u.transition + u.noise_gain * u.noise_gain, 1.0, 1e-15) << x;
    EXPECT_GT(u.noise_gain, 0.0) << x;

    const DrydenTransverseStep v = dryden_transverse_step(x);
    const Eigen::Matrix2d P =
        v.transition * v.transition.transpose() + v.noise_gain * v.noise_gain.transpose();
    EXPECT_LT((P - Eigen::Matrix2d::Identity()).cwiseAbs().maxCoeff(), 1e-15) << x;
    EXPECT_EQ(v.noise_gain(0, 1), 0.0);
    EXPECT_GT(v.noise_gain(0, 0), 0.0) << x;
    EXPECT_GT(v.noise_gain(1, 1), 0.0) << x;
  }
  // Small steps, where the cancellation would bite: q11 = int_0^x 4 s^2 e^{-2s} ds ~ 4 x^3 / 3
  // and det(Q) ~ 4 x^4 / 3, so l22^2 = det / q11 ~ x (relative corrections O(x)).
  const double x = 1e-6;
  const DrydenTransverseStep v = dryden_transverse_step(x);
  EXPECT_NEAR(v.noise_gain(0, 0) * v.noise_gain(0, 0) / (4.0 * x * x * x / 3.0), 1.0, 1e-5);
  EXPECT_NEAR(v.noise_gain(1, 1) * v.noise_gain(1, 1) / x, 1.0, 1e-5);
  // Near x = 0.5, where the model switches from the series to the closed form, the closed form
  // q11 = 1 - e^{-2x} (1 + 2x + 2x^2) is accurate (q11 = 0.080, no severe cancellation): both
  // branches agree with it.
  for (double xs : {0.2, 0.4, 0.5 - 1e-12, 0.5, 0.7}) {
    const double l11 = dryden_transverse_step(xs).noise_gain(0, 0);
    const double q11 = 1.0 - std::exp(-2.0 * xs) * (1.0 + 2.0 * xs + 2.0 * xs * xs);
    EXPECT_NEAR(l11 * l11 / q11, 1.0, 1e-13) << xs;
  }
}

TEST(DrydenDiscretisation, StepsComposeAndReproduceTheAnalyticAutocorrelation) {
  // An exact discretisation is the flow of the filter: two steps x1, x2 equal one step x1 + x2
  // (an Euler step would not), and the normalised autocorrelation at lag x of the output
  // v = sigma c zeta is c transition(x) c^T, which must be (1 - x/2) e^{-x}.
  const Eigen::RowVector2d c = dryden_transverse_output();
  EXPECT_NEAR(c.norm(), 1.0, 1e-15);  // unit variance of v / sigma
  for (double x1 : {1e-3, 0.2, 0.7, 2.0}) {
    for (double x2 : {1e-4, 0.3, 1.5}) {
      const Eigen::Matrix2d two = dryden_transverse_step(x2).transition *
                                  dryden_transverse_step(x1).transition;
      const Eigen::Matrix2d one = dryden_transverse_step(x1 + x2).transition;
      EXPECT_LT((two - one).cwiseAbs().maxCoeff(), 1e-15) << x1 << " + " << x2;
      EXPECT_NEAR(dryden_longitudinal_step(x1).transition * dryden_longitudinal_step(x2).transition,
                  dryden_longitudinal_step(x1 + x2).transition, 1e-15);
    }
  }
  for (double x : {0.1, 0.5, 1.0, 2.0, 3.0, 5.0}) {
    const double r = (c * dryden_transverse_step(x).transition * c.transpose())(0, 0);
    EXPECT_NEAR(r, rho_transverse(x), 1e-15) << x;
    EXPECT_NEAR(dryden_longitudinal_step(x).transition, rho_longitudinal(x), 1e-16) << x;
  }
  // The generator: transition(h) = I + A_n h + O(h^2) with A_n = [[0, 1], [-1, -2]] per unit x,
  // the normalised form of z'' + 2 lambda z' + lambda^2 z (the double pole of (1 + (L/V) s)^2).
  const double h = 1e-7;
  Eigen::Matrix2d A_n;
  A_n << 0.0, 1.0, -1.0, -2.0;
  const Eigen::Matrix2d derivative =
      (dryden_transverse_step(h).transition - Eigen::Matrix2d::Identity()) / h;
  EXPECT_LT((derivative - A_n).cwiseAbs().maxCoeff(), 1e-6);
}

// ---------------------------------------------------------------------------------------------
// Dryden low-altitude parameters

TEST(DrydenLowAltitude, MatchesMilF8785cFormulas) {
  // h = 1000 ft = 304.8 m: 0.177 + 0.000823 * 1000 = 1, so L_u = L_v = L_w = h = 304.8 m and
  // sigma_u = sigma_v = sigma_w = 0.1 W20.
  const DrydenParams top = dryden_low_altitude(304.8, 10.0);
  EXPECT_NEAR(top.length_u_m, 304.8, 1e-9);
  EXPECT_NEAR(top.length_v_m, 304.8, 1e-9);
  EXPECT_NEAR(top.length_w_m, 304.8, 1e-12);
  EXPECT_NEAR(top.sigma_u_m_s, 1.0, 1e-12);
  EXPECT_NEAR(top.sigma_v_m_s, 1.0, 1e-12);
  EXPECT_NEAR(top.sigma_w_m_s, 1.0, 1e-12);
  // h = 100 ft = 30.48 m, W20 = 15 kt = 7.7167 m/s (light turbulence):
  // d = 0.177 + 0.0823 = 0.2593; d^1.2 = 0.197953, L_u = 100 / d^1.2 = 505.17 ft = 153.9756 m;
  // L_w = 30.48 m; sigma_w = 0.77167 m/s, sigma_u = sigma_w / d^0.4 = 1.715849 sigma_w.
  const double w20 = 15.0 * 1852.0 / 3600.0;
  const DrydenParams low = dryden_low_altitude(30.48, w20);
  EXPECT_NEAR(low.length_u_m, 153.9756, 1e-4);
  EXPECT_EQ(low.length_v_m, low.length_u_m);
  EXPECT_NEAR(low.length_w_m, 30.48, 1e-12);
  EXPECT_NEAR(low.sigma_w_m_s, 0.1 * w20, 1e-12);
  EXPECT_NEAR(low.sigma_u_m_s / low.sigma_w_m_s, 1.7158487, 1e-7);
  EXPECT_EQ(low.sigma_v_m_s, low.sigma_u_m_s);
  EXPECT_EQ(low.min_airspeed_m_s, 1.0);
  validate(low);
  // Outside 10-1000 ft, or a negative wind: named.
  expect_input_error_naming([] { dryden_low_altitude(3.0, 5.0); }, "turbulence.altitude_m");
  expect_input_error_naming([] { dryden_low_altitude(305.0, 5.0); }, "turbulence.altitude_m");
  expect_input_error_naming([] { dryden_low_altitude(50.0, -1.0); },
                            "turbulence.wind_speed_at_20ft_m_s");
}

// ---------------------------------------------------------------------------------------------
// Dryden generator statistics
//
// The test turbulence: V = 20 m/s and short scale lengths L_u = 2 m, L_v = 2.4 m, L_w = 1.2 m
// (correlation times L/V = 0.1, 0.12, 0.06 s), so that a few million steps hold 1e5-1e6
// independent samples. The generator sees V, dt and L only through x = V dt / L, so short
// lengths run the same code as real ones (x down to 1e-9 is checked deterministically above).
constexpr double kV = 20.0;
DrydenParams short_turbulence() {
  DrydenParams p{};
  p.sigma_u_m_s = 1.5;
  p.sigma_v_m_s = 1.0;
  p.sigma_w_m_s = 0.6;
  p.length_u_m = 2.0;
  p.length_v_m = 2.4;
  p.length_w_m = 1.2;
  return p;
}

// Second moments of a run: mean of y^2 and of y_k y_{k-m} per component (the mean is known to be
// zero, so these are the estimators of R(0) and R(m dt)).
struct RunMoments {
  Eigen::Array3d mean_square = Eigen::Array3d::Zero();
  std::vector<Eigen::Array3d> mean_lag_product;  // one per lag
};

RunMoments run_moments(DrydenTurbulence& t, long steps, const std::vector<int>& lags) {
  constexpr int kRing = 64;
  std::array<Eigen::Array3d, kRing> history{};
  RunMoments m;
  m.mean_lag_product.assign(lags.size(), Eigen::Array3d::Zero());
  for (long k = 0; k < steps; ++k) {
    const Eigen::Array3d y = t.step().array();
    history[k % kRing] = y;
    m.mean_square += y * y;
    for (std::size_t i = 0; i < lags.size(); ++i) {
      if (k >= lags[i]) m.mean_lag_product[i] += y * history[(k - lags[i]) % kRing];
    }
  }
  m.mean_square /= static_cast<double>(steps);
  for (std::size_t i = 0; i < lags.size(); ++i) {
    m.mean_lag_product[i] /= static_cast<double>(steps - lags[i]);
  }
  return m;
}

// Standard deviations of the estimators, from Isserlis' theorem for a zero-mean stationary
// Gaussian sequence with normalised autocorrelation rho_j = rho(j x) (exact at the sample times,
// since the discretisation is exact):
//   Var(mean of y_k y_{k+m}) = (sigma^4 / N) sum_j [rho_j^2 + rho_{j+m} rho_{j-m}],
// which for m = 0 is 2 sigma^4 / N_eff with N_eff = N / sum_j rho_j^2 the number of
// effectively independent samples (sum_j rho_j^2 ~ L / (V dt) for u, 0.625 L / (V dt) for v, w).
// The sum runs over |j| <= 80 / x + m, beyond which rho^2 < e^{-160}.
template <class Rho>
double lag_product_std(Rho rho, double x, int m, long n, double sigma) {
  const int J = static_cast<int>(std::ceil(80.0 / x)) + m;
  double sum = 0.0;
  for (int j = -J; j <= J; ++j) {
    sum += rho(j * x) * rho(j * x) + rho((j + m) * x) * rho((j - m) * x);
  }
  return sigma * sigma * std::sqrt(sum / static_cast<double>(n));
}

// 5 standard deviations: a correct generator fails one check with probability 6e-7 (the seeds are
// fixed, so the outcome is deterministic; the bound says the tolerance is not tuned to the seed).
constexpr double kSigmas = 5.0;

TEST(DrydenTurbulence, VarianceIsSigmaSquaredAtOneAndTwentyMillisecondSteps) {
  // x = V dt / L and N_eff = N / sum_j rho_j^2 (see lag_product_std):
  //   dt = 1 ms,  N = 4e6:  x_u = 0.01, N_eff,u = 4.0e4 (tolerance 3.5 % of sigma_u^2);
  //                         x_v = 0.0083, N_eff,v = 5.3e4 (3.1 %); x_w = 0.017, 1.1e5 (2.2 %);
  //   dt = 20 ms, N = 2e6:  x_u = 0.2, N_eff,u = 3.9e5 (1.1 %); x_v = 0.17, 5.2e5 (1.0 %);
  //                         x_w = 0.33, 9.8e5 (0.7 %).
  // An Euler-Maruyama step of the u filter would give sigma_u^2 / (1 - x/2): +11 % at 20 ms, ten
  // times the tolerance; the exact step gives sigma^2 at both.
  const DrydenParams p = short_turbulence();
  const Eigen::Array3d sigma(p.sigma_u_m_s, p.sigma_v_m_s, p.sigma_w_m_s);
  const Eigen::Array3d length(p.length_u_m, p.length_v_m, p.length_w_m);
  struct Case {
    double dt_s;
    long steps;
    std::uint64_t seed;
  };
  for (const Case& c : {Case{0.001, 4'000'000, 11}, Case{0.020, 2'000'000, 12}}) {
    DrydenTurbulence t(p, kV, c.dt_s, c.seed);
    const RunMoments m = run_moments(t, c.steps, {});
    for (int i = 0; i < 3; ++i) {
      const double x = kV * c.dt_s / length[i];
      const double tol =
          kSigmas * (i == 0 ? lag_product_std(rho_longitudinal, x, 0, c.steps, sigma[i])
                            : lag_product_std(rho_transverse, x, 0, c.steps, sigma[i]));
      EXPECT_NEAR(m.mean_square[i], sigma[i] * sigma[i], tol)
          << "component " << i << ", dt = " << c.dt_s << " s, tolerance " << tol;
    }
  }
}

TEST(DrydenTurbulence, LongitudinalAutocorrelationIsExponential) {
  // R_u(tau) / sigma_u^2 = exp(-V tau / L_u); dt = 20 ms, L_u / V = 0.1 s = 5 steps.
  // Lags 2, 5, 10 steps: x = 0.4, 1, 2, rho = 0.670, 0.368, 0.135; 5-sigma tolerances
  // 0.011, 0.009, 0.008 (lag_product_std with N = 2e6).
  const DrydenParams p = short_turbulence();
  const double dt = 0.02;
  const long n = 2'000'000;
  const std::vector<int> lags = {2, 5, 10};
  DrydenTurbulence t(p, kV, dt, 21);
  const RunMoments m = run_moments(t, n, lags);
  const double x = kV * dt / p.length_u_m;
  const double s2 = p.sigma_u_m_s * p.sigma_u_m_s;
  for (std::size_t i = 0; i < lags.size(); ++i) {
    const double tol =
        kSigmas * lag_product_std(rho_longitudinal, x, lags[i], n, p.sigma_u_m_s) / s2;
    EXPECT_NEAR(m.mean_lag_product[i][0] / s2, rho_longitudinal(lags[i] * x), tol)
        << "lag " << lags[i];
  }
}

TEST(DrydenTurbulence, TransverseAutocorrelationHasTheDrydenNegativeLobe) {
  // R_v(tau) / sigma_v^2 = (1 - V tau / (2 L_v)) exp(-V tau / L_v): zero at V tau = 2 L and
  // negative beyond (-0.0249 at 3 L), where a first-order (exponential) filter would give +0.050.
  // dt = 20 ms: L_v / V = 0.12 s = 6 steps, lags 3, 6, 12, 18 (x = 0.5, 1, 2, 3: rho = 0.455,
  // 0.184, 0, -0.0249, tolerances ~0.007-0.008); L_w / V = 0.06 s = 3 steps, lags 3, 6, 9
  // (x = 1, 2, 3, tolerances ~0.005).
  const DrydenParams p = short_turbulence();
  const double dt = 0.02;
  const long n = 2'000'000;
  const std::vector<int> lags = {3, 6, 9, 12, 18};
  DrydenTurbulence t(p, kV, dt, 31);
  const RunMoments m = run_moments(t, n, lags);
  for (int comp : {1, 2}) {
    const double sigma = comp == 1 ? p.sigma_v_m_s : p.sigma_w_m_s;
    const double length = comp == 1 ? p.length_v_m : p.length_w_m;
    const double x = kV * dt / length;
    const double s2 = sigma * sigma;
    for (std::size_t i = 0; i < lags.size(); ++i) {
      const double tol =
          kSigmas * lag_product_std(rho_transverse, x, lags[i], n, sigma) / s2;
      EXPECT_NEAR(m.mean_lag_product[i][comp] / s2, rho_transverse(lags[i] * x), tol)
          << "component " << comp << ", lag " << lags[i] << " (x = " << lags[i] * x << ")";
    }
  }
  // The lobe itself: at x = 3 (lag 18) the v estimate excludes zero at 5 sigma.
  const double x_v = kV * dt / p.length_v_m;
  const double s2_v = p.sigma_v_m_s * p.sigma_v_m_s;
  const double tol_v = kSigmas * lag_product_std(rho_transverse, x_v, 18, n, p.sigma_v_m_s) / s2_v;
  EXPECT_LT(m.mean_lag_product[4][1] / s2_v, -tol_v);
}

TEST(DrydenTurbulence, StaysStationaryWhileTheAirspeedChanges) {
  // An ensemble of M = 40 000 independent generators (one seed each), started at V = 0 and
  // accelerated to 25 m/s in 50 steps of 10 ms with set_airspeed every step. The normalised
  // states keep unit covariance through the changes, so at every step the ensemble variance is
  // sigma^2: independent members give a 5-sigma tolerance of 5 sqrt(2 / M) = 3.5 % of sigma^2.
  const DrydenParams p = short_turbulence();
  const Eigen::Array3d sigma(p.sigma_u_m_s, p.sigma_v_m_s, p.sigma_w_m_s);
  const int members = 40'000, steps = 50;
  Eigen::Array3d sum_sq_mid = Eigen::Array3d::Zero(), sum_sq_end = Eigen::Array3d::Zero();
  for (int k = 0; k < members; ++k) {
    DrydenTurbulence t(p, 0.0, 0.01, 1000 + static_cast<std::uint64_t>(k));
    for (int s = 1; s <= steps; ++s) {
      t.set_airspeed(25.0 * s / steps);
      const Eigen::Array3d y = t.step().array();
      if (s == steps / 2) sum_sq_mid += y * y;
      if (s == steps) sum_sq_end += y * y;
    }
  }
  const double tol = kSigmas * std::sqrt(2.0 / members);
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(sum_sq_mid[i] / members / (sigma[i] * sigma[i]), 1.0, tol) << i;
    EXPECT_NEAR(sum_sq_end[i] / members / (sigma[i] * sigma[i]), 1.0, tol) << i;
  }
}

TEST(DrydenTurbulence, HoverUsesTheMinimumAirspeedTimeScales) {
  // Below min_airspeed_m_s the time scales are those of min_airspeed_m_s (documented floor):
  // V = 0 and V = 1 m/s give the same sequence.
  const DrydenParams p = short_turbulence();
  DrydenTurbulence hover(p, 0.0, 0.001, 5);
  DrydenTurbulence slow(p, 1.0, 0.001, 5);
  EXPECT_EQ(hover.time_scale_airspeed_m_s(), 1.0);
  for (int k = 0; k < 100; ++k) EXPECT_EQ(hover.step(), slow.step());
}

TEST(DrydenTurbulence, SameSeedSameSequenceDifferentSeedDifferent) {
  const DrydenParams p = dryden_low_altitude(60.0, 7.7);
  DrydenTurbulence a(p, 5.0, 0.001, 123456789);
  DrydenTurbulence b(p, 5.0, 0.001, 123456789);
  DrydenTurbulence c(p, 5.0, 0.001, 123456790);
  EXPECT_EQ(a.current(), b.current());
  int differing = 0;
  for (int k = 0; k < 20'000; ++k) {
    if (k % 1000 == 0) {  // the same airspeed schedule for all three
      for (DrydenTurbulence* t : {&a, &b, &c}) t->set_airspeed(k * 1e-3);
    }
    const Eigen::Vector3d ya = a.step();
    const Eigen::Vector3d yb = b.step();
    const Eigen::Vector3d yc = c.step();
    ASSERT_EQ(ya, yb) << "step " << k;
    EXPECT_EQ(a.current(), ya);
    differing += (ya.array() != yc.array()).all() ? 1 : 0;
  }
  EXPECT_EQ(differing, 20'000);  // every component of every step differs
}

TEST(DrydenTurbulence, ZeroIntensityGivesExactlyZero) {
  DrydenParams p = short_turbulence();
  p.sigma_v_m_s = 0.0;  // only v calm
  DrydenTurbulence partly(p, 15.0, 0.001, 7);
  p.sigma_u_m_s = p.sigma_w_m_s = 0.0;  // all calm
  DrydenTurbulence calm(p, 15.0, 0.001, 7);
  EXPECT_EQ(calm.current(), Eigen::Vector3d::Zero());
  for (int k = 0; k < 10'000; ++k) {
    ASSERT_EQ(calm.step(), Eigen::Vector3d::Zero());
    const Eigen::Vector3d y = partly.step();
    ASSERT_EQ(y.y(), 0.0);
    ASSERT_NE(y.x(), 0.0);
  }
}

TEST(DrydenTurbulence, ValidationNamesTheField) {
  const DrydenParams good = short_turbulence();
  validate(good);
  struct Bad {
    double DrydenParams::*field;
    double value;
    const char* name;
  };
  for (const Bad& b : {Bad{&DrydenParams::sigma_u_m_s, -0.1, "turbulence.sigma_u_m_s"},
                       Bad{&DrydenParams::sigma_v_m_s, -1.0, "turbulence.sigma_v_m_s"},
                       Bad{&DrydenParams::sigma_w_m_s, -1e-9, "turbulence.sigma_w_m_s"},
                       Bad{&DrydenParams::length_u_m, 0.0, "turbulence.length_u_m"},
                       Bad{&DrydenParams::length_v_m, -3.0, "turbulence.length_v_m"},
                       Bad{&DrydenParams::length_w_m, 0.0, "turbulence.length_w_m"},
                       Bad{&DrydenParams::min_airspeed_m_s, 0.0, "turbulence.min_airspeed_m_s"},
                       Bad{&DrydenParams::sigma_u_m_s, std::numeric_limits<double>::quiet_NaN(),
                           "turbulence.sigma_u_m_s"}}) {
    DrydenParams p = good;
    p.*b.field = b.value;
    expect_input_error_naming([&] { validate(p); }, b.name);
    expect_input_error_naming([&] { DrydenTurbulence(p, 10.0, 0.001, 1); }, b.name);
  }
  // The message names the value and the range, e.g. "turbulence.sigma_u_m_s = -0.1: must be in
  // [0, inf)".
  DrydenParams p = good;
  p.length_v_m = -3.0;
  try {
    validate(p);
    ADD_FAILURE() << "no InputError";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()), "turbulence.length_v_m = -3: must be in (0, inf)");
  }
  expect_input_error_naming([&] { DrydenTurbulence(good, -1.0, 0.001, 1); },
                            "turbulence.airspeed_m_s");
  expect_input_error_naming([&] { DrydenTurbulence(good, 10.0, 0.0, 1); }, "turbulence.dt_s");
  DrydenTurbulence t(good, 10.0, 0.001, 1);
  expect_input_error_naming([&] { t.set_airspeed(-2.0); }, "turbulence.airspeed_m_s");
  expect_input_error_naming([&] { t.set_params(p); }, "turbulence.length_v_m");
}

}  // namespace
}  // namespace h2vtol
