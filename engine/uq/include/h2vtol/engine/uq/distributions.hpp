#pragma once
// Probability distributions of sampled study fields. A sample is drawn by inversion: every
// sampler (Monte Carlo, Latin hypercube, Sobol) produces u in (0, 1) and `quantile` maps it.
#include <cstddef>
#include <string>
#include <vector>

#include "h2vtol/models/field_range.hpp"

namespace h2vtol {

enum class DistributionKind {
  fixed,             // value
  uniform,           // [min, max]
  normal,            // mean, std
  truncated_normal,  // parent normal (mean, std) truncated to [min, max]
  lognormal,         // log X ~ normal(mu, sigma)
  triangular,        // min, mode, max
  beta,              // alpha, beta on [min, max] (default [0, 1])
  weibull,           // shape k, scale lambda, location min (default 0): wind speed
  choice,            // values with weights (numbers, or indices of a choice field's names)
};

// Beta shapes allowed: the range its quantile table is verified for (distributions.cpp).
inline constexpr double kBetaShapeMin = 0.01;
inline constexpr double kBetaShapeMax = 1e4;

struct Distribution {
  DistributionKind kind = DistributionKind::fixed;
  double value = 0.0;                // fixed
  double min = 0.0, max = 1.0;       // uniform, truncated_normal, triangular, beta support, weibull location (min)
  double mode = 0.0;                 // triangular
  double mean = 0.0, std = 1.0;      // normal, truncated_normal (parent)
  double mu = 0.0, sigma = 1.0;      // lognormal
  double alpha = 1.0, beta = 1.0;    // beta shapes
  double shape = 2.0, scale = 1.0;   // weibull k, lambda
  std::vector<double> values;        // choice
  std::vector<double> weights;       // choice, normalised to sum 1 by prepare()

  // Precomputed by prepare() (call after setting the parameters, before quantile()).
  double cdf_min_ = 0.0, cdf_max_ = 1.0;  // truncated_normal: Phi (1 - Phi if min > mean) at bounds
  std::vector<double> cumulative_;        // choice: cumulative weights
  std::vector<double> table_;             // beta: tabulated quantile (see distributions.cpp)
};

// Name as written in study files: "fixed", "uniform", "normal", "truncated_normal", "lognormal",
// "triangular", "beta", "weibull", "choice". Returns false for an unknown name.
bool distribution_kind_from_name(const std::string& name, DistributionKind* kind);
const char* distribution_kind_name(DistributionKind kind);

// Checks the parameters and precomputes what quantile() needs. Throws InputError naming
// `field` and the parameter: e.g. "fuel_cell.efficiency: normal std = -0.1: must be > 0".
void prepare(Distribution& d, const std::string& field);

// Inverse CDF at u in (0, 1) (u = 0 or 1 are clamped into the open interval by the caller's
// sampler; quantile never returns NaN or infinity for u in (0, 1)).
double quantile(const Distribution& d, double u);

// The quantiles of a block: x[j] = quantile(d, u[j]) for j < n, the same bits as the scalar
// function for every j (the same IEEE operations per u, the switch outside the loops). The loops
// are vectorised for uniform, normal, truncated_normal, lognormal, triangular and weibull, the
// normal kinds and weibull in stages over chunks of the block (distributions.cpp); beta and choice
// run their kernels one u at a time. x may be u (in place); otherwise the two must not overlap.
void quantile_block(const Distribution& d, const double* u, double* x, std::size_t n);

// Analytic moments (for tests, nominal values and reports).
double mean(const Distribution& d);
double variance(const Distribution& d);
double cdf(const Distribution& d, double x);

// The support: the values a draw can take (a prepared distribution). normal (-inf, inf),
// lognormal (0, inf), weibull [min, inf), uniform, truncated_normal, triangular and beta
// [min, max], fixed [value, value], choice [smallest value, largest value]. A sampled field's
// nominal value must lie in it (the study loader checks it).
FieldRange support(const Distribution& d);

}  // namespace h2vtol
