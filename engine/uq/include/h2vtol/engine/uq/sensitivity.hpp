#pragma once
// Global sensitivity analysis: pure estimators over columns of doubles (no I/O, no study).
//
// 1. Variance-based (Sobol) indices by the Saltelli scheme: the caller evaluates the model on
//    the N (d + 2) rows that saltelli_rows() builds from N points of a 2d-dimensional uniform
//    design, and saltelli_indices() returns the first-order and total indices with percentile
//    bootstrap intervals (A. Saltelli, P. Annoni, I. Azzini, F. Campolongo, M. Ratto,
//    S. Tarantola, "Variance based sensitivity analysis of model output. Design and estimator
//    for the total sensitivity index", Comput. Phys. Commun. 181 (2010) 259-270, table 2;
//    M. J. W. Jansen, "Analysis of variance designs for model output", Comput. Phys. Commun. 117
//    (1999) 35-43, for the total index).
// 2. Given-data measures from one plain sample (x: n x d column-major, y: n values): the
//    first-order index by binning (the correlation ratio, E. Plischke, E. Borgonovo,
//    C. L. Smith, "Global sensitivity measures from given data", Eur. J. Oper. Res. 226 (2013)
//    536-550), Spearman rank correlations, standardised regression coefficients, and the
//    attribution of failures to inputs.
//
// Every result is finite-or-flagged on finite input: a constant output or input gives 0 with a
// flag set, never NaN. Non-finite inputs are refused (InputError naming the argument and the
// index). Bootstrap resamples draw their rows from Philox4x32-10 (numerics/philox.hpp) keyed by
// (BootstrapOptions::seed, resample), so every interval is bit-identical at any thread count.
#include <cstddef>
#include <cstdint>
#include <vector>

#include "h2vtol/engine/uq/statistics.hpp"  // Interval

namespace h2vtol {

// Percentile bootstrap (B. Efron, R. J. Tibshirani, "An introduction to the bootstrap", 1993,
// ch. 13.3): `resamples` resamples of the n sample rows drawn with replacement; the interval is
// the (1 - confidence) / 2 and (1 + confidence) / 2 quantiles of the resampled estimates
// (linear interpolation between order statistics, Hyndman-Fan type 7).
struct BootstrapOptions {
  int resamples = 500;       // B, in [1, 1e6]; Efron-Tibshirani sec. 19.3 ask >= 500 for 95 % ends
  std::uint64_t seed = 0;    // Philox key of the resamples' rows
  double confidence = 0.95;  // in (0, 1)
};
// Throws InputError ("sensitivity.bootstrap.resamples", "... .confidence") out of range.
void validate(const BootstrapOptions& options);

// ---------------------------------------------------------------------------------------------
// Saltelli scheme
// ---------------------------------------------------------------------------------------------

// The model evaluations of a Saltelli design with N base rows and d inputs: N (d + 2)
// (A, B and the d matrices A_B^i; Saltelli 2010 sec. 3).
constexpr std::size_t saltelli_evaluations(std::size_t n, int d) {
  return n * (static_cast<std::size_t>(d) + 2);
}

// The d + 2 rows of one Saltelli design point, row-major, d values each, into rows[0 .. (d+2) d):
//   row 0:      a  = ab_point[0 .. d)       (a row of A)
//   row 1:      b  = ab_point[d .. 2d)      (the same row of B)
//   row 2 + i:  a with its column i from b  (the row of A_B^i, Saltelli 2010 sec. 3), i < d.
// ab_point is one point of a 2d-dimensional uniform design (e.g. Sampler(sobol, seed, N, 2d, 1)):
// Saltelli 2010 sec. 3 takes A and B as the two halves of one quasi-random point. The values are
// copied as given (map them to the inputs' distributions before or after, either way). Evaluate
// the model on row 0 into f_a[j], row 1 into f_b[j] and row 2 + i into f_ab[i N + j].
void saltelli_rows(const double* ab_point, int d, double* rows);

struct SobolIndices {
  std::vector<double> first_order;     // S_i, i < d
  std::vector<double> total;           // ST_i
  std::vector<Interval> first_order_ci;  // percentile bootstrap at options.confidence
  std::vector<Interval> total_ci;
  double mean = 0.0;                   // of the 2N values of A and B
  double variance = 0.0;               // V: of the 2N values of A and B (divisor 2N)
  std::size_t base_samples = 0;        // N
  std::size_t evaluations = 0;         // N (d + 2)
  int resamples = 0;                   // B
  // The values of A and B are all equal: V = 0, every index and interval end 0.
  bool constant = false;
};

// Sobol indices from the model values of a Saltelli design: f_a[j], f_b[j] (j < n) on the rows
// of A and B, f_ab[i n + j] on the rows of A_B^i (i < d). With the values centred on their
// pooled mean m and V = (1/2N) sum_j ((f_A - m)^2 + (f_B - m)^2):
//   S_i  = (1/N) sum_j (f_B - m) (f_ABi - f_A) / V     (Saltelli 2010, table 2, line (b))
//   ST_i = (1/2N) sum_j (f_A - f_ABi)^2 / V           (Jansen 1999; Saltelli 2010 table 2 (f))
// (centring changes no expectation: sum_j (f_ABi - f_A) has expectation 0; it removes the m
// sum (f_ABi - f_A) term's noise). Neither estimate is clipped to [0, 1]: at small N a small
// index can come out negative, which is information about its error. Each bootstrap resample
// recomputes m, V and the sums over its rows (a resample with V = 0 gives 0). Throws InputError
// for n < 2, d < 1, a non-finite value, or bad options.
SobolIndices saltelli_indices(const double* f_a, const double* f_b, const double* f_ab,
                              std::size_t n, int d, const BootstrapOptions& options = {});

// ---------------------------------------------------------------------------------------------
// Given data: one plain sample. x[i n + j] is input i of sample j (column-major, i < d, j < n).
// Each throws InputError for n < 2 (binning: n < 4), d < 1 or a non-finite value.
// ---------------------------------------------------------------------------------------------

struct BinningOptions {
  // M, bins per input; 0: floor(sqrt(n)). Used as min(M, n / 2) (two samples a bin at least,
  // for the within-bin variance), and at least 2. See binned_first_order for the choice.
  int bins = 0;
  BootstrapOptions bootstrap;
};

struct BinnedFirstOrder {
  std::vector<double> first_order;       // S_i, bias-corrected, not clipped
  std::vector<Interval> first_order_ci;  // percentile bootstrap, the bins held fixed
  std::vector<int> bins;                 // bins used for input i (tie groups may merge bins)
  std::vector<std::uint8_t> constant_input;  // 1: input i takes one value (S_i = 0, ci [0, 0])
  bool constant_output = false;          // y takes one value: every S_i = 0, ci [0, 0]
  int resamples = 0;
};

// First-order index S_i = Var(E[y | x_i]) / Var(y) by the correlation ratio over a partition of
// x_i's range (Plischke, Borgonovo, Smith 2013, sec. 3): the samples sorted by x_i (ties kept
// together, in the bin of their first member) and cut into M bins of equal count; then with the
// one-way analysis of variance sums SS_t = sum_j (y_j - ybar)^2, SS_w = sum_b sum_{j in b}
// (y_j - ybar_b)^2, SS_b = SS_t - SS_w,
//   S_i = (SS_b - (M - 1) SS_w / (n - M)) / SS_t,
// the correlation ratio SS_b / SS_t less its expectation under independence: if y does not
// depend on x_i, E SS_b = (M - 1) sigma^2 and E SS_w / (n - M) = sigma^2 (the ANOVA mean squares),
// so the corrected numerator has expectation 0 (the epsilon^2 of T. L. Kelley, "An unbiased
// correlation ratio measure", PNAS 21 (1935) 554-559).
// Bins M ~ sqrt(n): the discretisation bias (the variation of E[y | x_i] inside a bin lost to
// SS_w) falls as 1/M^2 = 1/n for smooth E[y | x_i], below the 1/sqrt(n) sampling error, while
// after the correction the M bin means add a noise of relative size sqrt(2 M) / n = O(n^-3/4),
// also below it; n^(1/3) bins would leave a bias of order n^(-2/3) (Ishigami x2 at n = 2^15:
// about -0.006 against -0.0003 at 181 bins).
// The interval: percentile bootstrap over the rows with each sample's bin fixed (the bins of the
// full sample; a conditional bootstrap that ignores the edges' own variability), moved by the
// bias correction: resampled rows estimate the bootstrap world's index, the sample's uncorrected
// SS_b / SS_t, so the percentile ends are moved by S_i - SS_b / SS_t (sensitivity.cpp).
BinnedFirstOrder binned_first_order(const double* x, std::size_t n, int d, const double* y,
                                    const BinningOptions& options = {});

struct RankCorrelations {
  std::vector<double> spearman;           // rho_S(x_i, y)
  std::vector<Interval> spearman_ci;      // Fisher z, variance 1.06 / (n - 3)
  std::vector<std::uint8_t> constant_input;  // 1: input i takes one value (rho = 0, ci [0, 0])
  bool constant_output = false;           // y takes one value: every rho = 0, ci [0, 0]
};

// Spearman's rank correlation of each input with y: Pearson's correlation of the ranks, ties
// given their average rank. Interval tanh(atanh(rho) -+ z_{(1+c)/2} sqrt(1.06 / (n - 3)))
// (E. C. Fieller, H. O. Hartley, E. S. Pearson, "Tests for rank correlation coefficients. I",
// Biometrika 44 (1957) 470-481); n <= 3: [-1, 1]; |rho| = 1: [rho, rho].
RankCorrelations spearman_correlations(const double* x, std::size_t n, int d, const double* y,
                                       double confidence = 0.95);

struct RegressionCoefficients {
  std::vector<double> src;                // SRC_i
  double r_squared = 0.0;                 // of the fit, in [0, 1]
  std::vector<std::uint8_t> constant_input;  // 1: input i left out of the fit (SRC_i = 0)
  bool constant_output = false;           // every SRC_i = 0, R^2 = 0
  bool rank_deficient = false;            // collinear inputs: the QR's basic solution
};

// Standardised regression coefficients: the least-squares fit of (y - ybar) / s_y on the
// (x_i - xbar_i) / s_i (s: sample standard deviations) by Eigen's column-pivoting Householder
// QR; SRC_i = b_i s_i / s_y of the plain regression. For a linear model with independent inputs
// SRC_i^2 = S_i and sum SRC_i^2 = R^2 (A. Saltelli et al., "Global sensitivity analysis. The
// primer", Wiley 2008, sec. 1.2.5). R^2 = 1 - SS_res / SS_t.
RegressionCoefficients standardised_regression(const double* x, std::size_t n, int d,
                                               const double* y);

struct FailureAttribution {
  std::size_t failures = 0;
  std::size_t successes = 0;
  // failures > 0 and successes > 0: the differences below are estimated. If not, the means of
  // the empty group and every difference and interval end are 0 (and ranking is 0 .. d-1).
  bool contrast = false;
  std::vector<double> failed_mean;        // mean of x_i over the failed samples
  std::vector<double> successful_mean;    // over the successful ones
  // (failed_mean - successful_mean) / s_p, s_p the pooled within-group standard deviation
  // sqrt(((n_f - 1) s_f^2 + (n_s - 1) s_s^2) / (n - 2)) (Cohen's d).
  std::vector<double> standardised_difference;
  std::vector<Interval> standardised_difference_ci;
  // 1: input i takes one value within each group and the groups' values differ: s_p = 0, the
  // input separates failures from successes; its standardised difference is +-infinity (and its
  // interval [d, d]), ranked first.
  std::vector<std::uint8_t> separating;
  std::vector<std::uint8_t> constant_input;  // 1: input i takes one value: difference 0, ci [0, 0]
  // The inputs by decreasing |standardised difference| (ties: lower index first).
  std::vector<int> ranking;
};

// Attribution of failures to inputs: failed[j] != 0 marks sample j failed. The interval is
// Welch's interval of the difference of means, diff -+ t_{nu, (1+c)/2} sqrt(s_f^2/n_f +
// s_s^2/n_s) with the Welch-Satterthwaite nu (B. L. Welch, "The generalization of 'Student's'
// problem when several different population variances are involved", Biometrika 34 (1947) 28-35),
// divided by s_p (s_p taken as known). A group of one sample has no variance of its own: then
// the pooled interval, diff -+ t_{n-2} s_p sqrt(1/n_f + 1/n_s). n = 2 (one sample a group): no
// s_p; the input is marked as above by whether the two values differ.
FailureAttribution failure_attribution(const double* x, std::size_t n, int d,
                                       const std::uint8_t* failed, double confidence = 0.95);

}  // namespace h2vtol
