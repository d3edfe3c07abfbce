// The rare-event estimators (engine/uq/rare_event.hpp) on limit states whose failure probability is
// known in closed form: linear g = beta - a.u / |a| (P = Phi(-beta) exactly, in any dimension), the
// paraboloid g = beta - u_n + (kappa / 2) sum_{i<n} u_i^2 (P = E[Phi(-(beta + kappa chi2_{n-1} / 2))],
// a 1-D integral) and a series system of two orthogonal planes (P = 1 - (1 - p1)(1 - p2)). Every
// sampled result is deterministic (fixed seeds), so each check below is a fixed outcome; the
// statistical margins are derived where they are used.
#include <gtest/gtest.h>
#include <tbb/global_control.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <numeric>
#include <tuple>
#include <vector>

#include "h2vtol/engine/uq/rare_event.hpp"
#include "h2vtol/models/error.hpp"

namespace h2vtol {
namespace {

double Phi(double x) { return 0.5 * std::erfc(-x / std::sqrt(2.0)); }

// g = beta - a.u / |a|, evaluated over the batch with TBB (as the caller will): P = Phi(-beta),
// design point u* = beta a / |a|, alpha = a / |a|.
LimitStateBatch linear(double beta, std::vector<double> a) {
  const double na = std::sqrt(std::inner_product(a.begin(), a.end(), a.begin(), 0.0));
  for (double& x : a) x /= na;
  return [beta, a](const double* u, std::size_t n, int dim, double* g) {
    tbb::parallel_for(std::size_t{0}, n, [&](std::size_t j) {
      double s = 0.0;
      for (int i = 0; i < dim; ++i) s += a[static_cast<std::size_t>(i)] * u[j * static_cast<std::size_t>(dim) + static_cast<std::size_t>(i)];
      g[j] = beta - s;
    });
  };
}

// g = beta - u_n + (kappa / 2) sum_{i<n} u_i^2: the limit state's principal curvatures at
// u* = (0, ..., beta) are all kappa (|grad g| = 1 there).
LimitStateBatch paraboloid(double beta, double kappa) {
  return [beta, kappa](const double* u, std::size_t n, int dim, double* g) {
    tbb::parallel_for(std::size_t{0}, n, [&](std::size_t j) {
      const double* x = u + j * static_cast<std::size_t>(dim);
      double r2 = 0.0;
      for (int i = 0; i + 1 < dim; ++i) r2 += x[i] * x[i];
      g[j] = beta - x[dim - 1] + 0.5 * kappa * r2;
    });
  };
}

// The paraboloid's exact probability: given R = sum_{i<n} u_i^2 ~ chi2_{n-1}, failure is
// u_n > beta + kappa R / 2, so P = int_0^inf Phi(-(beta + kappa x / 2)) f_{n-1}(x) dx with
// f_k(x) = x^{k/2-1} e^{-x/2} / (2^{k/2} Gamma(k/2)). Composite Simpson on [0, 200] with 40000
// intervals (the chi2_5 tail beyond 200 is ~1e-40; the integrand is smooth for k >= 3).
double paraboloid_exact(double beta, double kappa, int n) {
  const double k = n - 1;
  auto f = [&](double x) {
    const double pdf = x <= 0.0 ? 0.0 : std::exp((k / 2 - 1) * std::log(x) - x / 2 - (k / 2) * std::log(2.0) - std::lgamma(k / 2));
    return Phi(-(beta + 0.5 * kappa * x)) * pdf;
  };
  const int m = 40000;
  const double a = 0.0, b = 200.0, h = (b - a) / m;
  double s = f(a) + f(b);
  for (int i = 1; i < m; ++i) s += (i % 2 == 1 ? 4.0 : 2.0) * f(a + i * h);
  return s * h / 3.0;
}

// --- FORM ---------------------------------------------------------------------------------------

TEST(RareEventForm, LinearExactIn2And10Dims) {
  for (const int dim : {2, 10}) {
    std::vector<double> a(static_cast<std::size_t>(dim));
    for (int i = 0; i < dim; ++i) a[static_cast<std::size_t>(i)] = 1.0 + i;  // a = (1, 2, ..., dim)
    const double na = std::sqrt(std::inner_product(a.begin(), a.end(), a.begin(), 0.0));
    const double beta = 2.5;
    for (const FormMethod method : {FormMethod::hlrf, FormMethod::slsqp}) {
      FormParams params;
      params.method = method;
      const FormResult r = form(linear(beta, a), dim, params);
      SCOPED_TRACE(testing::Message() << "dim " << dim << " method " << static_cast<int>(method));
      ASSERT_EQ(r.status, RareEventStatus::converged) << r.message;
      EXPECT_NEAR(r.beta, beta, 1e-6);
      EXPECT_NEAR(r.estimate, Phi(-2.5), 1e-6 * Phi(-2.5));  // Phi(-2.5) = 6.2097e-3
      double sum_factors = 0.0;
      for (int i = 0; i < dim; ++i) {
        const std::size_t k = static_cast<std::size_t>(i);
        EXPECT_NEAR(r.alpha[k], a[k] / na, 1e-8);  // alpha = a / |a|
        EXPECT_NEAR(r.design_point[k], beta * a[k] / na, 1e-6);
        sum_factors += r.importance_factors[k];
      }
      EXPECT_NEAR(sum_factors, 1.0, 1e-12);
      EXPECT_GT(r.evaluations, 0u);
      EXPECT_EQ(r.ci95.lo, r.estimate);
      EXPECT_EQ(r.cov, 0.0);
    }
  }
}

// COBYLA (derivative-free) on the same linear limit state: the design point to its tolerance
// (cobyla_tolerance_u = 1e-3 in u), alpha = u* / |u*| = a / |a|.
TEST(RareEventForm, CobylaLinearDesignPoint) {
  for (const int dim : {2, 10}) {
    std::vector<double> a(static_cast<std::size_t>(dim));
    for (int i = 0; i < dim; ++i) a[static_cast<std::size_t>(i)] = 1.0 + i;
    const double na = std::sqrt(std::inner_product(a.begin(), a.end(), a.begin(), 0.0));
    FormParams params;
    params.method = FormMethod::cobyla;
    const FormResult r = form(linear(2.5, a), dim, params);
    SCOPED_TRACE(testing::Message() << "dim " << dim);
    ASSERT_EQ(r.status, RareEventStatus::converged) << r.message;
    EXPECT_NEAR(r.beta, 2.5, 1e-3);
    for (int i = 0; i < dim; ++i) {
      const std::size_t k = static_cast<std::size_t>(i);
      EXPECT_NEAR(r.alpha[k], a[k] / na, 1e-3);
    }
    EXPECT_LE(r.g_at_design_point, 1e-6);  // on the failure side of the limit state
  }
}

// A staircase limit state, g = 0.05 ceil((beta - a.u / |a|) / 0.05): the margin of a
// time-stepped simulation, piecewise constant with steps of 0.05 in u along alpha. Its failure
// set is a.u / |a| >= beta exactly (g < 0 there, g >= 0.05 nearer the origin... g = 0 on the
// plane's step), so the design point is beta a / |a|. Central differences of step 1e-4 see 0
// almost everywhere: HL-RF stops without a design point; COBYLA's simplex (0.5) steps over the
// stairs and finds beta within a stair (0.05).
TEST(RareEventForm, CobylaFindsTheDesignPointOfAStaircase) {
  const int dim = 4;
  const std::vector<double> a{1.0, -2.0, 0.5, 1.5};
  const double na = std::sqrt(std::inner_product(a.begin(), a.end(), a.begin(), 0.0));
  const double beta = 3.0, stair = 0.05;
  const LimitStateBatch g = [&](const double* u, std::size_t n, int d, double* out) {
    for (std::size_t j = 0; j < n; ++j) {
      double s = 0.0;
      for (int i = 0; i < d; ++i) s += a[static_cast<std::size_t>(i)] * u[j * static_cast<std::size_t>(d) + static_cast<std::size_t>(i)];
      out[j] = stair * std::ceil((beta - s / na) / stair);
    }
  };
  FormParams hl;
  const FormResult h = form(g, dim, hl);
  EXPECT_NE(h.status, RareEventStatus::converged);  // zero FD gradient: no design point

  FormParams cp;
  cp.method = FormMethod::cobyla;
  const FormResult r = form(g, dim, cp);
  ASSERT_EQ(r.status, RareEventStatus::converged) << r.message;
  EXPECT_LE(r.g_at_design_point, 0.0);
  EXPECT_NEAR(r.beta, beta, stair);
  EXPECT_NEAR(r.estimate, Phi(-beta), Phi(-beta + stair) - Phi(-beta));
  for (int i = 0; i < dim; ++i) {
    EXPECT_NEAR(r.alpha[static_cast<std::size_t>(i)], a[static_cast<std::size_t>(i)] / na, 0.05);
  }
}

TEST(RareEventForm, NegativeBetaWhenTheOriginFails) {
  // g = -1.5 - (u1 + u2) / sqrt 2: g(0) = -1.5 < 0, beta = -1.5, P = Phi(1.5) = 0.93319.
  const FormResult r = form(linear(-1.5, {1.0, 1.0}), 2);
  ASSERT_EQ(r.status, RareEventStatus::converged) << r.message;
  EXPECT_LT(r.g_at_origin, 0.0);
  EXPECT_NEAR(r.beta, -1.5, 1e-6);
  EXPECT_NEAR(r.estimate, Phi(1.5), 1e-7);
  EXPECT_NEAR(r.alpha[0], 1.0 / std::sqrt(2.0), 1e-8);
}

TEST(RareEventForm, ForwardDifferencesAndNonlinearDesignPoint) {
  // The paraboloid's design point is (0, ..., beta) for kappa > 0 (|u|^2 = r^2 + (beta + kappa r^2/2)^2
  // grows with r); forward differences of step 1e-6 have error ~kappa h / 2 on the gradient.
  FormParams params;
  params.gradient = FiniteDifference::forward;
  params.gradient_step = 1e-6;
  const FormResult r = form(paraboloid(3.0, 0.2), 5, params);
  ASSERT_EQ(r.status, RareEventStatus::converged) << r.message;
  EXPECT_NEAR(r.beta, 3.0, 1e-5);
  EXPECT_NEAR(r.alpha[4], 1.0, 1e-6);
  // SLSQP from a start off the axis finds the same design point.
  FormParams slsqp;
  slsqp.method = FormMethod::slsqp;
  slsqp.start = {0.5, -0.3, 0.2, 0.1, 1.0};
  const FormResult s = form(paraboloid(3.0, 0.2), 5, slsqp);
  ASSERT_EQ(s.status, RareEventStatus::converged) << s.message;
  EXPECT_NEAR(s.beta, 3.0, 1e-5);
  EXPECT_NEAR(s.alpha[4], 1.0, 1e-5);
  // HL-RF from the same start, too.
  FormParams hlrf;
  hlrf.start = slsqp.start;
  const FormResult h = form(paraboloid(3.0, 0.2), 5, hlrf);
  ASSERT_EQ(h.status, RareEventStatus::converged) << h.message;
  EXPECT_NEAR(h.beta, 3.0, 1e-6);
}

// --- SORM ---------------------------------------------------------------------------------------

TEST(RareEventSorm, ParaboloidCurvaturesBreitungAndTheExactProbability) {
  const double beta = 3.0, kappa = 0.2;
  const int n = 6;
  const SormResult r = sorm(paraboloid(beta, kappa), n);
  ASSERT_EQ(r.status, RareEventStatus::converged) << r.message;
  ASSERT_EQ(r.curvatures.size(), 5u);
  // The Hessian of a quadratic by central differences is exact but for rounding: eps |g| / h^2
  // = 2e-16 * 3 / 1e-6 ~ 1e-9.
  for (const double k : r.curvatures) EXPECT_NEAR(k, kappa, 1e-6);
  // Breitung: Phi(-3) (1 + 3 * 0.2)^(-5/2) = 1.3499e-3 * 0.30881 = 4.1686e-4.
  const double breitung = Phi(-beta) * std::pow(1.0 + beta * kappa, -2.5);
  EXPECT_NEAR(r.breitung, breitung, 1e-6 * breitung);
  // Hohenbichler-Rackwitz: psi = phi(3) / Phi(-3) = 3.2831; Phi(-3) (1 + 0.2 psi)^(-5/2).
  const double psi = std::exp(-4.5) / std::sqrt(2 * M_PI) / Phi(-beta);
  EXPECT_NEAR(r.hohenbichler_rackwitz, Phi(-beta) * std::pow(1.0 + psi * kappa, -2.5), 1e-9);
  const double exact = paraboloid_exact(beta, kappa, n);
  const double form_error = std::fabs(r.form.estimate - exact);
  EXPECT_LT(std::fabs(r.breitung - exact), form_error);
  EXPECT_LT(std::fabs(r.hohenbichler_rackwitz - exact), form_error);
  EXPECT_LT(std::fabs(r.tvedt - exact), form_error);
  // Tvedt's is the estimate, and within 5 % of the exact value here (measured: see the report).
  EXPECT_EQ(r.estimate, r.tvedt);
  EXPECT_NEAR(r.estimate, exact, 0.05 * exact);
  RecordProperty("exact", std::to_string(exact));
  RecordProperty("breitung", std::to_string(r.breitung));
  RecordProperty("hohenbichler_rackwitz", std::to_string(r.hohenbichler_rackwitz));
  RecordProperty("tvedt", std::to_string(r.tvedt));
  // FORM + one Hessian of 2 n^2 = 72 points.
  EXPECT_EQ(r.evaluations, r.form.evaluations + 72u);
}

TEST(RareEventSorm, NegativeCurvatureRaisesTheProbability) {
  // kappa = -0.1, beta = 3 in 5 dims: the failure set is concave (it wraps the origin), P > Phi(-3).
  // The design point stays on the axis: d|u|^2 / d(r^2) = 1 + kappa beta = 0.7 > 0 at r = 0.
  // Breitung: Phi(-3) 0.7^(-2) = 1.3499e-3 * 2.0408 = 2.7549e-3.
  const double beta = 3.0, kappa = -0.1;
  const int n = 5;
  const SormResult r = sorm(paraboloid(beta, kappa), n);
  ASSERT_EQ(r.status, RareEventStatus::converged) << r.message;
  for (const double k : r.curvatures) EXPECT_NEAR(k, kappa, 1e-6);
  EXPECT_NEAR(r.breitung, Phi(-beta) * std::pow(0.7, -2.0), 1e-6 * r.breitung);
  const double exact = paraboloid_exact(beta, kappa, n);
  const double form_error = std::fabs(r.form.estimate - exact);
  EXPECT_GT(exact, r.form.estimate);
  EXPECT_LT(std::fabs(r.breitung - exact), form_error);
  EXPECT_LT(std::fabs(r.hohenbichler_rackwitz - exact), form_error);
  EXPECT_LT(std::fabs(r.tvedt - exact), form_error);
  RecordProperty("exact_concave", std::to_string(exact));
  RecordProperty("breitung_concave", std::to_string(r.breitung));
  RecordProperty("hohenbichler_rackwitz_concave", std::to_string(r.hohenbichler_rackwitz));
  RecordProperty("tvedt_concave", std::to_string(r.tvedt));
}

TEST(RareEventSorm, SingularCurvatureGivesAStatusNotNaN) {
  // 1 + beta kappa = 1 - 3 * 0.5 < 0: Breitung's factor has no real root.
  const std::vector<double> kappa{-0.5, 0.1};
  const SormFormulas f = sorm_formulas(3.0, kappa);
  EXPECT_EQ(f.status, RareEventStatus::curvature_singular);
  EXPECT_DOUBLE_EQ(f.breitung, Phi(-3.0));  // within 4 ulps: Boost.Math against the erfc form
  EXPECT_FALSE(std::isnan(f.tvedt));
  // Zero curvatures: all three are FORM's Phi(-beta) (Tvedt's A2 = A3 = 0).
  const std::vector<double> flat{0.0, 0.0, 0.0};
  const SormFormulas z = sorm_formulas(2.0, flat);
  EXPECT_EQ(z.status, RareEventStatus::converged);
  EXPECT_DOUBLE_EQ(z.breitung, Phi(-2.0));
  EXPECT_NEAR(z.tvedt, Phi(-2.0), 1e-15);
}

// --- Importance sampling and subset simulation on closed-form probabilities --------------------

struct LinearCase {
  double beta;  // Phi(-beta) = 1e-3, 1e-5, 1e-7
};
constexpr LinearCase kLinearCases[] = {{3.090232306}, {4.264890794}, {5.199337582}};
const std::vector<double> kDirection4{1.0, -2.0, 0.5, 1.5};

TEST(RareEventImportanceSampling, LinearProbabilitiesWithinTheirIntervals) {
  for (const LinearCase c : kLinearCases) {
    const double p = Phi(-c.beta);
    const LimitStateBatch g = linear(c.beta, kDirection4);
    const FormResult f = form(g, 4);
    ASSERT_EQ(f.status, RareEventStatus::converged);
    ImportanceSamplingParams params;
    params.seed = 11;
    params.batch_size = 200;
    const ImportanceSamplingResult r = importance_sampling(g, 4, f.design_point, params);
    SCOPED_TRACE(testing::Message() << "P = " << p << " estimate " << r.estimate << " cov " << r.cov
                                    << " evaluations " << r.evaluations << " + FORM " << f.evaluations);
    EXPECT_EQ(r.status, RareEventStatus::converged);
    EXPECT_LE(r.cov, 0.1);
    EXPECT_LE(r.ci95.lo, p);
    EXPECT_GE(r.ci95.hi, p);
    // For a plane, the per-sample CoV^2 of IS at u* is exp(beta^2) Phi(-2 beta) / Phi(-beta)^2 - 1
    // (~ sqrt(2 pi) beta / 2 - 1 = 5.5 at beta = 5.2): ~550 samples for cov 0.1; well under 1e4.
    EXPECT_LT(r.evaluations + f.evaluations, 2000u);
    RecordProperty("is_evaluations_" + std::to_string(c.beta), std::to_string(r.evaluations));
  }
}

TEST(RareEventImportanceSampling, ParaboloidAgainstTheIntegral) {
  const double beta = 3.5, kappa = 0.2;
  const int n = 6;
  const double exact = paraboloid_exact(beta, kappa, n);
  const LimitStateBatch g = paraboloid(beta, kappa);
  const FormResult f = form(g, n);
  ImportanceSamplingParams params;
  params.seed = 5;
  params.target_cov = 0.05;
  const ImportanceSamplingResult r = importance_sampling(g, n, f.design_point, params);
  SCOPED_TRACE(testing::Message() << "exact " << exact << " estimate " << r.estimate << " cov " << r.cov
                                  << " evaluations " << r.evaluations);
  EXPECT_EQ(r.status, RareEventStatus::converged);
  EXPECT_LE(r.ci95.lo, exact);
  EXPECT_GE(r.ci95.hi, exact);
}

// Two failure regions, u1 > 3 and u1 < -3.5: P = Phi(-3) + Phi(-3.5) = 1.3499e-3 + 2.3263e-4
// = 1.5825e-3. Centred at the first design point (3, 0) only, as FORM would give:
// - the plain proposal N(c, I) (defensive_fraction 0) almost never reaches u1 < -3.5 (that
//   takes z1 < -6.5, P ~ 4e-11 a sample): it estimates Phi(-3) with a small interval that
//   excludes the truth by 17 %;
// - the defensive mixture (a share 0.1 from N(0, I), weights <= 10) samples the second region
//   at its own rate and its interval covers the truth.
// 200 000 evaluations each (target_cov 0: the whole budget).
TEST(RareEventImportanceSampling, DefensiveMixtureCoversTheModeTheCentreMisses) {
  const LimitStateBatch g = [](const double* u, std::size_t n, int dim, double* out) {
    for (std::size_t j = 0; j < n; ++j) {
      const double u1 = u[j * static_cast<std::size_t>(dim)];
      out[j] = std::min(3.0 - u1, u1 + 3.5);
    }
  };
  const double exact = Phi(-3.0) + Phi(-3.5);
  const std::vector<double> centre{3.0, 0.0};
  ImportanceSamplingParams plain;
  plain.seed = 11;
  plain.target_cov = 0.0;
  plain.max_evaluations = 200000;
  plain.defensive_fraction = 0.0;
  const ImportanceSamplingResult a = importance_sampling(g, 2, centre, plain);
  EXPECT_NEAR(a.estimate, Phi(-3.0), 4.0 * a.cov * a.estimate);
  EXPECT_LT(a.ci95.hi, exact) << "the plain proposal's interval [" << a.ci95.lo << ", " << a.ci95.hi << "]";

  ImportanceSamplingParams defensive = plain;
  defensive.defensive_fraction = 0.1;
  const ImportanceSamplingResult b = importance_sampling(g, 2, centre, defensive);
  SCOPED_TRACE(testing::Message() << "exact " << exact << " estimate " << b.estimate << " cov " << b.cov);
  EXPECT_EQ(b.status, RareEventStatus::converged);
  EXPECT_LE(b.ci95.lo, exact);
  EXPECT_GE(b.ci95.hi, exact);
  // Its CoV is bounded by 1 / lambda times plain Monte Carlo's variance:
  // CoV^2 <= (1 / lambda) (1 - p) / (p N) = 10 / (1.5825e-3 * 2e5) = 0.0316: CoV <= 0.178.
  EXPECT_LE(b.cov, 0.178);
}

TEST(RareEventImportanceSampling, ScatterOverSeedsMatchesTheReportedCoV) {
  // 30 seeds at P = 1e-5, each run to cov 0.1: the scatter's s / mean against the mean reported
  // cov, in the band 0.6 - 1.6 (the relative standard error of s from 30 values is 13 %; see the
  // subset test below), and the mean within 3 standard errors of the truth.
  const double p = Phi(-kLinearCases[1].beta);
  const LimitStateBatch g = linear(kLinearCases[1].beta, kDirection4);
  const FormResult f = form(g, 4);
  const int repetitions = 30;
  std::vector<double> estimates;
  double mean_cov = 0.0;
  for (int k = 0; k < repetitions; ++k) {
    ImportanceSamplingParams params;
    params.seed = 100 + static_cast<std::uint64_t>(k);
    params.batch_size = 100;
    const ImportanceSamplingResult r = importance_sampling(g, 4, f.design_point, params);
    estimates.push_back(r.estimate);
    mean_cov += r.cov / repetitions;
  }
  const double mean = std::accumulate(estimates.begin(), estimates.end(), 0.0) / repetitions;
  double ss = 0.0;
  for (const double e : estimates) ss += (e - mean) * (e - mean);
  const double spread_cov = std::sqrt(ss / (repetitions - 1)) / mean;
  SCOPED_TRACE(testing::Message() << "mean " << mean << " spread cov " << spread_cov << " reported " << mean_cov);
  EXPECT_GT(spread_cov / mean_cov, 0.6);
  EXPECT_LT(spread_cov / mean_cov, 1.6);
  EXPECT_LT(std::fabs(mean - p), 3.0 * spread_cov * mean / std::sqrt(static_cast<double>(repetitions)));
  RecordProperty("is_spread_cov", std::to_string(spread_cov));
  RecordProperty("is_reported_cov", std::to_string(mean_cov));
}

TEST(RareEventSubset, LinearProbabilitiesWithinTheirIntervals) {
  for (const LinearCase c : kLinearCases) {
    const double p = Phi(-c.beta);
    SubsetParams params;
    params.seed = 3;
    const SubsetResult r = subset_simulation(linear(c.beta, kDirection4), 4, params);
    SCOPED_TRACE(testing::Message() << "P = " << p << " estimate " << r.estimate << " cov " << r.cov
                                    << " evaluations " << r.evaluations << " levels " << r.levels.size());
    EXPECT_EQ(r.status, RareEventStatus::converged) << r.message;
    EXPECT_LE(r.ci95.lo, p);
    EXPECT_GE(r.ci95.hi, p);
    // Levels: ceil(log10(1 / P)) = 3, 5, 7 (p0 = 0.1); evaluations N + (levels - 1) at most
    // Nc (Ns - 1) = 900 each (a chain step whose candidate equals the state is not evaluated).
    EXPECT_EQ(r.levels.size(), static_cast<std::size_t>(std::lround(-std::log10(p))));
    EXPECT_LE(r.evaluations, 1000u + 900u * (r.levels.size() - 1));
    EXPECT_EQ(r.levels.back().threshold, 0.0);
    RecordProperty("subset_evaluations_" + std::to_string(c.beta), std::to_string(r.evaluations));
  }
}

TEST(RareEventSubset, SeriesSystemOfTwoPlanes) {
  // g = min(3.5 - u1, 3.5 - u2): failure when u1 > 3.5 or u2 > 3.5, P = 1 - (1 - p1)^2 with
  // p1 = Phi(-3.5) = 2.3263e-4, P = 4.6521e-4. Two design points: a single-point IS would find half.
  const LimitStateBatch g = [](const double* u, std::size_t n, int dim, double* out) {
    for (std::size_t j = 0; j < n; ++j) out[j] = std::min(3.5 - u[j * dim], 3.5 - u[j * dim + 1]);
  };
  const double p1 = Phi(-3.5), exact = 1.0 - (1.0 - p1) * (1.0 - p1);
  SubsetParams params;
  params.seed = 8;
  params.samples_per_level = 2000;
  const SubsetResult r = subset_simulation(g, 4, params);
  SCOPED_TRACE(testing::Message() << "exact " << exact << " estimate " << r.estimate << " cov " << r.cov);
  EXPECT_EQ(r.status, RareEventStatus::converged);
  EXPECT_LE(r.ci95.lo, exact);
  EXPECT_GE(r.ci95.hi, exact);
}

// The scatter of R = 30 independent streams (std / mean) against the mean reported CoV. The spread's
// CoV from 30 values has a relative standard error of about 1 / sqrt(2 (R - 1)) = 13 % for a normal
// estimator (more for the skewed product of level estimates). Au & Beck's CoV takes the levels as
// uncorrelated, which they are not (each level's seeds come from the one before), so it is a lower
// bound, the sum of the level CoVs an upper one (Au & Beck 2001, sec. 5); measured over 400 runs
// of this plane: spread / cov = 0.98 with 2 levels, 1.29 with 4, 1.43 with 6 (see the header).
struct ScatterCheck {
  double mean, spread_cov, au_beck_cov, au_beck_upper;
};
ScatterCheck subset_scatter(double beta, int repetitions) {
  SubsetParams params;
  params.seed = 21;
  const SubsetRepeatedResult r = subset_simulation_repeated(linear(beta, kDirection4), 4, params, repetitions);
  EXPECT_EQ(r.status, RareEventStatus::converged);
  const double p = Phi(-beta);
  // The mean within 3 standard errors s / sqrt(R) of the truth, and the Student t interval holds it.
  const double se = r.spread_cov * r.estimate / std::sqrt(static_cast<double>(repetitions));
  EXPECT_LT(std::fabs(r.estimate - p), 3.0 * se);
  EXPECT_LE(r.ci95.lo, p);
  EXPECT_GE(r.ci95.hi, p);
  EXPECT_EQ(r.runs.size(), static_cast<std::size_t>(repetitions));
  return {r.estimate, r.spread_cov, r.mean_reported_cov, r.mean_reported_cov_upper};
}

TEST(RareEventSubset, ScatterOverSeedsMatchesTheAuBeckCoV) {
  // P = 1e-5: 5 to 6 levels. Expected spread / cov ~ 1.4 (above), so the band is 0.8 - 2.0 (1.4
  // -40 % / +40 %, three of the 13 % standard errors); and the spread below the upper bound
  // (with the same 3-error slack).
  const ScatterCheck c = subset_scatter(kLinearCases[1].beta, 30);
  SCOPED_TRACE(testing::Message() << "mean " << c.mean << " spread cov " << c.spread_cov << " Au-Beck cov "
                                  << c.au_beck_cov << " upper " << c.au_beck_upper);
  EXPECT_GT(c.spread_cov / c.au_beck_cov, 0.8);
  EXPECT_LT(c.spread_cov / c.au_beck_cov, 2.0);
  EXPECT_LT(c.spread_cov, 1.4 * c.au_beck_upper);
  RecordProperty("spread_cov", std::to_string(c.spread_cov));
  RecordProperty("au_beck_cov", std::to_string(c.au_beck_cov));
  RecordProperty("au_beck_cov_upper", std::to_string(c.au_beck_upper));
}

TEST(RareEventSubset, ScatterMatchesTheAuBeckCoVWithTwoLevels) {
  // P = Phi(-2) = 2.3e-2: two levels, one of them Markov chains; no inter-level correlation to
  // speak of, so the spread / cov ratio is 1 (measured 0.98 over 400 runs): band 0.6 - 1.4, three
  // 13 % standard errors either way.
  const ScatterCheck c = subset_scatter(2.0, 30);
  SCOPED_TRACE(testing::Message() << "mean " << c.mean << " spread cov " << c.spread_cov << " Au-Beck cov "
                                  << c.au_beck_cov);
  EXPECT_GT(c.spread_cov / c.au_beck_cov, 0.6);
  EXPECT_LT(c.spread_cov / c.au_beck_cov, 1.4);
  RecordProperty("spread_cov_two_levels", std::to_string(c.spread_cov));
  RecordProperty("au_beck_cov_two_levels", std::to_string(c.au_beck_cov));
}

// --- Plain Monte Carlo --------------------------------------------------------------------------

TEST(RareEventMonteCarlo, WilsonIntervalAndSampleSizeForCoV) {
  // beta = 2: P = Phi(-2) = 0.0227501; 1e5 samples: cov = sqrt((1 - P) / (P N)) = 0.0207.
  MonteCarloParams params;
  params.seed = 4;
  params.samples = 100000;
  const MonteCarloResult r = monte_carlo(linear(2.0, {1.0, 1.0, 1.0}), 3, params);
  const double p = Phi(-2.0);
  EXPECT_EQ(r.status, RareEventStatus::converged);
  EXPECT_EQ(r.evaluations, 100000u);
  EXPECT_LE(r.ci95.lo, p);
  EXPECT_GE(r.ci95.hi, p);
  EXPECT_NEAR(r.cov, std::sqrt((1.0 - r.estimate) / (r.estimate * 1e5)), 1e-15);
  // Wilson at k = 0, n = 100: hi = z^2 / (n + z^2) = 3.8415 / 103.84 = 0.036994.
  EXPECT_NEAR(wilson_interval(0, 100).hi, 3.841458820694124 / 103.841458820694124, 1e-12);
  EXPECT_EQ(wilson_interval(0, 100).lo, 0.0);
  // (1 - p) / (p cov^2) at p = 1e-5, cov = 0.1: 0.99999 / 1e-7 = 9999900.
  EXPECT_NEAR(monte_carlo_samples_for_cov(1e-5, 0.1), 9999900.0, 1e-6);
}

// --- Determinism --------------------------------------------------------------------------------

template <class R>
void expect_same(const R& a, const R& b) {
  EXPECT_EQ(std::memcmp(&a.estimate, &b.estimate, sizeof(double)), 0);
  EXPECT_EQ(std::memcmp(&a.cov, &b.cov, sizeof(double)), 0);
  EXPECT_EQ(a.evaluations, b.evaluations);
  EXPECT_EQ(a.status, b.status);
}

TEST(RareEventDeterminism, BitIdenticalAtOneAndTwoThreadsAndAnyBatchSize) {
  const LimitStateBatch g = paraboloid(3.0, 0.1);
  const int n = 4;
  auto run_all = [&](std::uint64_t batch) {
    const FormResult f = form(g, n);
    ImportanceSamplingParams is;
    is.target_cov = 0.0;  // the whole budget: the same samples whatever the batch size
    is.max_evaluations = 3000;
    is.batch_size = batch;
    SubsetParams ss;
    ss.samples_per_level = 500;
    MonteCarloParams mc;
    mc.samples = 20000;
    mc.batch_size = batch;
    return std::make_tuple(f, sorm(g, n, f), importance_sampling(g, n, f.design_point, is),
                           subset_simulation(g, n, ss), monte_carlo(g, n, mc));
  };
  decltype(run_all(1)) one, two, other_batch;
  {
    tbb::global_control c(tbb::global_control::max_allowed_parallelism, 1);
    one = run_all(1000);
  }
  {
    tbb::global_control c(tbb::global_control::max_allowed_parallelism, 2);
    two = run_all(1000);
    other_batch = run_all(333);
  }
  for (const auto* other : {&two, &other_batch}) {
    expect_same(std::get<0>(one), std::get<0>(*other));
    EXPECT_EQ(std::get<0>(one).design_point, std::get<0>(*other).design_point);
    expect_same(std::get<1>(one), std::get<1>(*other));
    expect_same(std::get<2>(one), std::get<2>(*other));
    expect_same(std::get<3>(one), std::get<3>(*other));
    expect_same(std::get<4>(one), std::get<4>(*other));
  }
  // Another seed, another result.
  SubsetParams ss;
  ss.samples_per_level = 500;
  ss.seed = 2;
  EXPECT_NE(subset_simulation(g, n, ss).estimate, std::get<3>(one).estimate);
}

// --- Robustness ---------------------------------------------------------------------------------

template <class R>
void expect_no_nan(const R& r) {
  EXPECT_FALSE(std::isnan(r.estimate));
  EXPECT_FALSE(std::isnan(r.cov));
  EXPECT_FALSE(std::isnan(r.ci95.lo));
  EXPECT_FALSE(std::isnan(r.ci95.hi));
}

TEST(RareEventRobustness, NoFailureRegionAndFailureEverywhere) {
  const LimitStateBatch safe = [](const double*, std::size_t n, int, double* g) { std::fill(g, g + n, 1.0); };
  const LimitStateBatch failed = [](const double*, std::size_t n, int, double* g) { std::fill(g, g + n, -1.0); };
  const std::vector<double> origin(3, 0.0);
  ImportanceSamplingParams is;
  is.max_evaluations = 2000;
  SubsetParams ss;
  ss.samples_per_level = 200;
  MonteCarloParams mc;
  mc.samples = 2000;

  const FormResult f_safe = form(safe, 3);
  EXPECT_EQ(f_safe.status, RareEventStatus::no_failure_region);
  EXPECT_EQ(f_safe.estimate, 0.0);
  expect_no_nan(f_safe);
  const SormResult s_safe = sorm(safe, 3);
  EXPECT_EQ(s_safe.status, RareEventStatus::no_failure_region);
  expect_no_nan(s_safe);
  const auto is_safe = importance_sampling(safe, 3, origin, is);
  EXPECT_EQ(is_safe.status, RareEventStatus::no_failures_observed);
  EXPECT_EQ(is_safe.estimate, 0.0);
  expect_no_nan(is_safe);
  const auto ss_safe = subset_simulation(safe, 3, ss);
  EXPECT_EQ(ss_safe.status, RareEventStatus::no_failures_observed);
  EXPECT_EQ(ss_safe.estimate, 0.0);
  expect_no_nan(ss_safe);
  const auto mc_safe = monte_carlo(safe, 3, mc);
  EXPECT_EQ(mc_safe.status, RareEventStatus::no_failures_observed);
  expect_no_nan(mc_safe);

  const FormResult f_failed = form(failed, 3);
  EXPECT_EQ(f_failed.status, RareEventStatus::failure_everywhere);
  EXPECT_EQ(f_failed.estimate, 1.0);
  expect_no_nan(f_failed);
  // IS centred at the origin: w = 1, every sample fails, P = 1 with zero variance.
  const auto is_failed = importance_sampling(failed, 3, origin, is);
  EXPECT_EQ(is_failed.estimate, 1.0);
  expect_no_nan(is_failed);
  const auto ss_failed = subset_simulation(failed, 3, ss);
  EXPECT_EQ(ss_failed.status, RareEventStatus::converged);
  EXPECT_EQ(ss_failed.estimate, 1.0);
  EXPECT_EQ(ss_failed.cov, 0.0);
  expect_no_nan(ss_failed);
  const auto mc_failed = monte_carlo(failed, 3, mc);
  EXPECT_EQ(mc_failed.estimate, 1.0);
  expect_no_nan(mc_failed);

  // g = exp(-u1) > 0 everywhere, approaching 0 as u1 -> inf: HL-RF walks out (u1 += 1 a step: it
  // is Newton's method on the exponential) until |g| <= tolerance_g g(0) = 1e-8, u1 = ln 1e8 = 18.4,
  // where it stops as converged with P = Phi(-18.4) ~ 1e-75: P_f = 0 exactly, and FORM's value is
  // as negligible (or, with a smaller tolerance_g, |u| passes max_beta: no_failure_region).
  const LimitStateBatch receding = [](const double* u, std::size_t n, int dim, double* g) {
    for (std::size_t j = 0; j < n; ++j) g[j] = std::exp(-u[j * dim]);
  };
  const FormResult f_receding = form(receding, 2);
  EXPECT_LT(f_receding.estimate, 1e-50) << rare_event_status_name(f_receding.status);
  FormParams tight;
  tight.tolerance_g = 1e-300;
  EXPECT_EQ(form(receding, 2, tight).status, RareEventStatus::no_failure_region);
  expect_no_nan(f_receding);
}

TEST(RareEventRobustness, NaNIsCountedAsFailure) {
  // g = 3 - u1, but NaN where u2 > 3: sampled estimators count the NaN as failures, so they
  // estimate P(u1 > 3 or u2 > 3) = 1 - (1 - Phi(-3))^2 = 2.6980e-3 and report the NaN count.
  const LimitStateBatch g = [](const double* u, std::size_t n, int dim, double* out) {
    for (std::size_t j = 0; j < n; ++j) out[j] = u[j * dim + 1] > 3.0 ? std::nan("") : 3.0 - u[j * dim];
  };
  const double p1 = Phi(-3.0), p_union = 1.0 - (1.0 - p1) * (1.0 - p1);
  MonteCarloParams mc;
  mc.samples = 200000;
  const MonteCarloResult r = monte_carlo(g, 2, mc);
  EXPECT_GT(r.nan_evaluations, 0u);
  EXPECT_LE(r.ci95.lo, p_union);
  EXPECT_GE(r.ci95.hi, p_union);
  SubsetParams ss;
  const SubsetResult s = subset_simulation(g, 2, ss);
  EXPECT_GT(s.nan_evaluations, 0u);
  expect_no_nan(s);
  EXPECT_LE(s.ci95.lo, p_union);
  EXPECT_GE(s.ci95.hi, p_union);
  // FORM from the origin never meets the NaN region (its points stay near u2 = 0).
  const FormResult f = form(g, 2);
  EXPECT_EQ(f.status, RareEventStatus::converged);
  EXPECT_NEAR(f.beta, 3.0, 1e-6);
  // g NaN everywhere: FORM stops at once.
  const LimitStateBatch nan_g = [](const double*, std::size_t n, int, double* out) {
    std::fill(out, out + n, std::nan(""));
  };
  const FormResult fn = form(nan_g, 2);
  EXPECT_EQ(fn.status, RareEventStatus::not_finite);
  expect_no_nan(fn);
}

TEST(RareEventValidation, BadParametersThrowNamingTheField) {
  SubsetParams ss;
  ss.p0 = 0.3;  // N p0 = 300 does not divide 1000
  EXPECT_THROW(subset_simulation(linear(3.0, {1.0}), 1, ss), InputError);
  FormParams fp;
  fp.gradient_step = 0.0;
  EXPECT_THROW(form(linear(3.0, {1.0}), 1, fp), InputError);
  for (const auto& [initial, tolerance, field] :
       {std::tuple{0.0, 1e-3, "form.cobyla_initial_step"}, std::tuple{11.0, 1e-3, "form.cobyla_initial_step"},
        std::tuple{1.0, 0.0, "form.cobyla_tolerance_u"}, std::tuple{1.0, 2.0, "form.cobyla_tolerance_u"}}) {
    FormParams cp;
    cp.method = FormMethod::cobyla;
    cp.cobyla_initial_step = initial;
    cp.cobyla_tolerance_u = tolerance;
    try {
      form(linear(3.0, {1.0}), 1, cp);
      ADD_FAILURE() << field << " accepted";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(field), std::string::npos) << e.what();
    }
  }
  const std::vector<double> wrong_size(2, 0.0);
  EXPECT_THROW(importance_sampling(linear(3.0, {1.0}), 1, wrong_size), InputError);
}

}  // namespace
}  // namespace h2vtol
