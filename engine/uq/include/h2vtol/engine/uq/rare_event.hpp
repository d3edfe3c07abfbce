#pragma once
// Rare-event probability estimators in standard normal space: P_f = P(g(U) < 0), U ~ N(0, I_dim),
// for a limit state g the caller supplies in batches (the caller wraps the model through the
// study's iso-probabilistic transform; nothing here knows about it).
//
//   form()                 design point by improved HL-RF (or NLopt SLSQP, or derivative-free
//                          NLopt COBYLA for step-like g), P = Phi(-beta)
//   sorm()                 principal curvatures at the design point; Breitung, Hohenbichler-
//                          Rackwitz and Tvedt's corrections
//   importance_sampling()  N(u*, I) proposal, batches until a target CoV or the budget
//   subset_simulation()    Au & Beck (2001), modified Metropolis; subset_simulation_repeated()
//                          runs independent streams and reports their spread
//   monte_carlo()          plain Monte Carlo, Wilson interval
//
// Every function is pure: its randomness is Philox4x32-10 keyed by params.seed with counters
// (index, ..., stream) (numerics/philox.hpp), so a result depends on (g, params) only, never on the
// thread count or on how the caller spreads a batch. Every result carries an estimate, a 95 %
// interval, a CoV, the number of g evaluations and a status; no field is NaN. Fields that are
// infinite are documented where they can be.
//
// g returning NaN: the sampling estimators count a NaN as a failure (the conservative reading: a
// model that cannot be evaluated there is not shown to be safe) and report how many in
// nan_evaluations; FORM treats a NaN trial point of its line search as a bad step (it
// backtracks) and stops with status not_finite when g or its gradient is NaN at an accepted point.
#include <cstddef>
#include <cstdint>
#include <functional>
#include <span>
#include <string>
#include <vector>

#include "h2vtol/engine/uq/statistics.hpp"

namespace h2vtol {

// g(u) for n points u (row-major, n x dim) into g[0..n); P_f = P(g(U) < 0), U ~ N(0, I_dim).
// Called with whole batches (a finite-difference stencil, an IS batch, a subset level's step) so
// that the caller can spread them over threads; it must be thread-safe and deterministic.
using LimitStateBatch = std::function<void(const double* u, std::size_t n, int dim, double* g)>;

enum class RareEventStatus {
  converged,             // FORM/SORM: tolerances met; sampling: target CoV reached / run complete
  max_iterations,        // FORM: iteration limit reached before the tolerances
  budget_exhausted,      // sampling: max_evaluations spent before target_cov (estimate still valid)
  no_failure_region,     // FORM: zero gradient with g > 0, or |u| grew past max_beta; P = 0
  failure_everywhere,    // FORM: zero gradient with g < 0 at the start (g(0) < 0 and flat)
  no_failures_observed,  // sampling: no sample with g < 0 (estimate 0, cov infinite)
  not_finite,            // FORM: g or its gradient is NaN/inf at an accepted point
  curvature_singular,    // SORM: 1 + beta kappa_i <= 0 for some i (the FORM value is reported)
  optimizer_failed,      // FORM (slsqp): NLopt returned an error
};

const char* rare_event_status_name(RareEventStatus status);


// Phi(x), the standard normal CDF (Boost.Math's, as the copula uses: erfc-based, accurate in the
// lower tail).
double standard_normal_cdf(double x);
// phi(x) = exp(-x^2 / 2) / sqrt(2 pi).
double standard_normal_pdf(double x);

// --- FORM -------------------------------------------------------------------------------------

enum class FormMethod {
  hlrf,   // improved HL-RF (Zhang & Der Kiureghian 1995): HL-RF direction, Armijo step on a merit
  slsqp,  // NLopt LD_SLSQP: min |u|^2 / 2 s.t. g(u) = 0, the FD gradient for the constraint
  cobyla, // NLopt LN_COBYLA: min |u|^2 / 2 s.t. g(u) <= 0, derivative-free (step-like g);
          // alpha = u* / |u*| (the FD gradient at u* is still computed, for SORM)
};

enum class FiniteDifference {
  central,  // (g(u + h e_i) - g(u - h e_i)) / 2h: 2 dim evaluations, error O(h^2)
  forward,  // (g(u + h e_i) - g(u)) / h: dim evaluations, error O(h)
};

struct FormParams {
  FormMethod method = FormMethod::hlrf;
  FiniteDifference gradient = FiniteDifference::central;
  // Finite-difference step in u (standard deviations). Central: truncation h^2 g''' / 6, rounding
  // eps |g| / h, both ~1e-9 relative for a smooth g of unit scale.
  double gradient_step = 1e-4;
  int max_iterations = 100;
  // Convergence (FERUM's two criteria): |g(u)| <= tolerance_g * max(|g(0)|, tiny), and
  // |u - (alpha . u) alpha| <= tolerance_u (u is parallel to the gradient), both at once.
  double tolerance_g = 1e-8;
  double tolerance_u = 1e-8;
  // Merit m(u) = |u|^2 / 2 + c |g(u)| with c = merit_gamma (|u| + 1) / |grad g| (> |u| / |grad g|,
  // Zhang & Der Kiureghian's condition for the HL-RF direction to descend on m; the + 1 keeps
  // c > 0 at u = 0, a scale-free form of FERUM's c = 2 |u| / |grad g| + 10).
  double merit_gamma = 2.0;
  // Armijo: step lambda = backtrack^k, accepted when m(u + lambda d) <= m(u) + armijo_c lambda
  // (grad m . d); at most max_line_search trials (the last is taken if none passes).
  double armijo_c = 1e-4;
  double backtrack = 0.5;
  int max_line_search = 20;
  // COBYLA: the simplex's initial size and the final step (xtol_abs) in u. The initial size
  // should exceed the scale of g's steps and wiggles; the tolerance is the design point's
  // accuracy (beta to about that much). Where COBYLA stops on the safe side (a stair short), the
  // ray through its point is followed out to the first failing point (see form_cobyla).
  double cobyla_initial_step = 2.0;
  double cobyla_tolerance_u = 1e-3;
  // |u| beyond this: no failure region within reach (Phi(-40) ~ 4e-350 underflows to 0).
  double max_beta = 40.0;
  // Start point (empty: the origin).
  std::vector<double> start;
};

// Throws InputError naming the field when a value is out of range (and dim < 1).
void validate(const FormParams& params, int dim);

struct FormResult {
  RareEventStatus status = RareEventStatus::converged;
  std::string message;
  double estimate = 0.0;   // Phi(-beta)
  Interval ci95;  // {estimate, estimate}: an approximation, not a sampling estimate
  double cov = 0.0;          // 0 for the same reason
  std::uint64_t evaluations = 0;  // g(start), g(0) if the start is elsewhere, stencils, line searches
  int iterations = 0;  // hlrf: HL-RF steps taken; slsqp: NLopt's constraint evaluations
  std::vector<double> design_point;  // u*
  // |u*|, negative when g(0) < 0; +inf for no_failure_region, -inf for failure_everywhere.
  double beta = 0.0;
  std::vector<double> alpha;               // -grad g / |grad g| at u*
  std::vector<double> importance_factors;  // alpha_i^2 (sum 1)
  std::vector<double> gradient;            // grad g at u*
  double g_at_design_point = 0.0;
  double g_at_origin = 0.0;
};

FormResult form(const LimitStateBatch& g, int dim, const FormParams& params = {});

// --- SORM -------------------------------------------------------------------------------------

struct SormParams {
  FormParams form;
  // Hessian by central differences of step h (2 dim^2 evaluations, one batch): diagonal
  // (g(+h e_i) - 2 g + g(-h e_i)) / h^2, off-diagonal (g(++) - g(+-) - g(-+) + g(--)) / 4 h^2.
  double hessian_step = 1e-3;
};

void validate(const SormParams& params, int dim);

struct SormResult {
  RareEventStatus status = RareEventStatus::converged;
  std::string message;
  double estimate = 0.0;     // Tvedt's (the most accurate of the three); FORM's if singular
  Interval ci95;  // {estimate, estimate}
  double cov = 0.0;
  std::uint64_t evaluations = 0;  // FORM's and the Hessian's
  FormResult form;
  std::vector<double> curvatures;  // kappa_i, i < dim - 1, ascending (> 0: failure set convex)
  double breitung = 0.0;           // Phi(-beta) prod (1 + beta kappa_i)^-1/2
  double hohenbichler_rackwitz = 0.0;  // Phi(-beta) prod (1 + psi kappa_i)^-1/2, psi = phi/Phi(-b)
  double tvedt = 0.0;                  // Tvedt (1990), three terms
};

// FORM (params.form), then the curvatures at its design point.
SormResult sorm(const LimitStateBatch& g, int dim, const SormParams& params = {});
// The curvatures at an existing FORM result's design point (its evaluations are added).
SormResult sorm(const LimitStateBatch& g, int dim, const FormResult& form_result,
                const SormParams& params = {});

// The three SORM formulas for given beta and curvatures (pure; status curvature_singular when a
// factor 1 + beta kappa_i or 1 + psi kappa_i is <= 0, the values then Phi(-beta)).
struct SormFormulas {
  RareEventStatus status = RareEventStatus::converged;
  double breitung = 0.0;
  double hohenbichler_rackwitz = 0.0;
  double tvedt = 0.0;
};
SormFormulas sorm_formulas(double beta, std::span<const double> curvatures);

// --- Importance sampling ------------------------------------------------------------------------

struct ImportanceSamplingParams {
  std::uint64_t seed = 1;
  std::uint64_t stream = 0;  // independent streams of one seed (repetitions)
  double target_cov = 0.1;   // stop after the batch where cov <= target_cov (0: run the budget)
  std::uint64_t max_evaluations = 100000;
  std::uint64_t batch_size = 1000;
  // No stop on the CoV before this many failures: the sample CoV of a handful is unreliable.
  std::uint64_t min_failures = 10;
  // Defensive mixture (Hesterberg 1995; Owen & Zhou 2000): each sample is drawn from N(0, I)
  // with this probability and from N(center, I) otherwise, weighted by the mixture,
  // w = phi(u) / (lambda phi(u) + (1 - lambda) phi(u - c)) <= 1 / lambda. The weights are
  // bounded, so a failure region the centre misses (a second design point, a mode FORM did not
  // find) is still sampled and the variance is at most 1 / lambda times plain Monte Carlo's; the
  // price is about lambda of the samples near the centre. 0: the plain N(center, I) proposal.
  double defensive_fraction = 0.1;
};

void validate(const ImportanceSamplingParams& params);

// Stopping on target_cov is checked after each batch, so with a target the run length (and the
// result) depends on batch_size; with target_cov = 0 it does not.
struct ImportanceSamplingResult {
  RareEventStatus status = RareEventStatus::converged;
  std::string message;
  double estimate = 0.0;     // mean of 1{g < 0} w
  Interval ci95;  // estimate +- 1.96 sd, lo floored at 0
  double cov = 0.0;          // sd / estimate; +inf when no failure was seen
  std::uint64_t evaluations = 0;
  std::uint64_t failures = 0;
  std::uint64_t nan_evaluations = 0;
};

// U ~ lambda N(0, I) + (1 - lambda) N(center, I) (lambda = defensive_fraction; 0 gives
// w = phi(u) / phi(u - c) = exp(-u.c + |c|^2 / 2)); center is usually FORM's design point
// (evaluations counts the sampling only; add the FORM result's). A failure set with several
// design points is sampled near one; the defensive component keeps the others' share unbiased
// but costly (its CoV shows it); subset simulation is the estimator for such sets.
// Sample i is the normal vector of Philox(seed; i, pair, stream) whatever the batch size, and the
// sums run in sample order, so runs of the same length are bit-identical at any batch size and
// thread count.
ImportanceSamplingResult importance_sampling(const LimitStateBatch& g, int dim,
                                             std::span<const double> center,
                                             const ImportanceSamplingParams& params = {});

// --- Subset simulation ------------------------------------------------------------------------

struct SubsetParams {
  std::uint64_t seed = 1;
  std::uint64_t stream = 0;  // subset_simulation_repeated sets stream = repetition
  std::uint64_t samples_per_level = 1000;  // N; Nc = N p0 chains must be an integer that divides N
  double p0 = 0.1;
  int max_levels = 20;  // p down to p0^max_levels
  // Modified Metropolis (Au & Beck 2001, sec. 3): each component's candidate
  // xi_j ~ N(x_j, proposal_std^2), kept with probability min(1, phi(xi_j) / phi(x_j)).
  double proposal_std = 1.0;
};

void validate(const SubsetParams& params);

struct SubsetLevel {
  double threshold = 0.0;  // b_i (the last level: 0)
  double probability = 0.0;  // p_i, conditional
  double gamma = 0.0;        // Au & Beck's chain-correlation factor (0 at level 0)
  double cov = 0.0;          // delta_i
  double acceptance = 0.0;   // accepted moves / proposed (level 0: 1)
};

struct SubsetResult {
  RareEventStatus status = RareEventStatus::converged;
  std::string message;
  double estimate = 0.0;     // prod p_i
  Interval ci95;  // estimate (1 +- 1.96 cov), lo floored at 0
  // sqrt(sum delta_i^2): Au & Beck's estimate with the levels taken uncorrelated, a lower bound.
  // The level estimators are positively correlated (each level's seeds come from the one before),
  // so the true CoV lies between cov and cov_upper = sum delta_i (fully correlated) (Au & Beck
  // 2001, sec. 5). Measured on a plane in 4 dims, N = 1000, 400 runs: spread / cov = 0.98 with 2
  // levels (P = 2.3e-2), 1.29 with 4 (4.8e-4), 1.43 with 6 (3.4e-6).
  double cov = 0.0;
  double cov_upper = 0.0;
  std::uint64_t evaluations = 0;
  std::uint64_t nan_evaluations = 0;
  std::vector<SubsetLevel> levels;
};

SubsetResult subset_simulation(const LimitStateBatch& g, int dim, const SubsetParams& params = {});

struct SubsetRepeatedResult {
  RareEventStatus status = RareEventStatus::converged;  // converged unless a run was not
  std::string message;
  double estimate = 0.0;          // mean of the runs' estimates
  Interval ci95;       // mean +- t_{0.975, R-1} s / sqrt(R), lo floored at 0
  double cov = 0.0;               // of the mean: s / (sqrt(R) mean)
  std::uint64_t evaluations = 0;  // all runs
  double spread_cov = 0.0;        // of one run, from the scatter: s / mean
  double mean_reported_cov = 0.0;  // mean of the runs' Au-Beck cov
  double mean_reported_cov_upper = 0.0;  // mean of the runs' cov_upper
  std::vector<SubsetResult> runs;
};

// `repetitions` runs of params with stream = 0 .. repetitions - 1 (>= 2).
SubsetRepeatedResult subset_simulation_repeated(const LimitStateBatch& g, int dim,
                                                const SubsetParams& params, int repetitions);

// --- Plain Monte Carlo ------------------------------------------------------------------------

struct MonteCarloParams {
  std::uint64_t seed = 1;
  std::uint64_t stream = 0;
  std::uint64_t samples = 100000;
  std::uint64_t batch_size = 10000;
};

void validate(const MonteCarloParams& params);

struct MonteCarloResult {
  RareEventStatus status = RareEventStatus::converged;
  std::string message;
  double estimate = 0.0;     // k / N
  Interval ci95;  // Wilson score interval
  double cov = 0.0;          // sqrt((1 - p) / (p N)); +inf when k = 0
  std::uint64_t evaluations = 0;
  std::uint64_t failures = 0;
  std::uint64_t nan_evaluations = 0;
};

MonteCarloResult monte_carlo(const LimitStateBatch& g, int dim, const MonteCarloParams& params = {});

// The plain Monte Carlo sample size for a CoV: N = (1 - p) / (p cov^2).
double monte_carlo_samples_for_cov(double p, double cov);

// (Wilson's score interval: statistics.hpp wilson_interval.)

}  // namespace h2vtol
