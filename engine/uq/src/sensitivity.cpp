// Global sensitivity estimators: the Saltelli scheme with bootstrap intervals, and the
// given-data measures (binning, Spearman, SRC, failure attribution). See sensitivity.hpp.
#include "h2vtol/engine/uq/sensitivity.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <sstream>
#include <string>

#include <Eigen/Dense>
#include <boost/math/distributions/students_t.hpp>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include "h2vtol/models/error.hpp"
#include "h2vtol/numerics/philox.hpp"
#include "math_policy.hpp"

namespace h2vtol {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// Philox counter streams (the last counter word) of the bootstrap row draws: distinct per
// estimator, so that the Saltelli and the binning resamples of one seed are independent.
constexpr std::uint32_t kStreamSaltelliBootstrap = 0x53a17e11u;
constexpr std::uint32_t kStreamBinningBootstrap = 0xb1220001u;

// ---------------------------------------------------------------------------------------------
// Checks
// ---------------------------------------------------------------------------------------------

void require_finite(const double* v, std::size_t count, const char* name) {
  for (std::size_t k = 0; k < count; ++k) {
    if (!std::isfinite(v[k])) {
      std::ostringstream msg;
      msg << "sensitivity: " << name << "[" << k << "] = " << v[k] << ": values must be finite";
      throw InputError(msg.str());
    }
  }
}

// n below 2^32: bootstrap rows are 32-bit indices.
void require_shape(std::size_t n, int d, std::size_t min_n, const char* what) {
  if (n < min_n || n > std::size_t{0xffffffffu} || d < 1) {
    std::ostringstream msg;
    msg << "sensitivity: " << what << " with n = " << n << " samples and d = " << d
        << " inputs: needs " << min_n << " <= n < 2^32 and d >= 1";
    throw InputError(msg.str());
  }
}

void require_confidence(double confidence, const char* field) {
  if (!(confidence > 0.0 && confidence < 1.0)) {
    std::ostringstream msg;
    msg << field << " = " << confidence << ": must be in (0, 1)";
    throw InputError(field, msg.str());
  }
}

// ---------------------------------------------------------------------------------------------
// Bootstrap rows
// ---------------------------------------------------------------------------------------------

// The n row indices of bootstrap resample r into rows[0 .. n): row j is floor(w n / 2^64) of the
// 64-bit word w = (w0 2^32 + w1) (j even) or (w2 2^32 + w3) (j odd) of Philox4x32-10 of the
// counter (j/2 low 32 bits, j/2 high 32 bits, r, stream) under the key (seed low, seed high) --
// the counters of sampler.cpp's sample_words with r in place of the dimension pair. The
// multiply-shift map (D. Lemire, "Fast random integer generation in an interval", ACM TOMACS 29
// (2019)) without its rejection step is biased by at most n / 2^64 per row: nothing measurable.
void bootstrap_rows(std::uint64_t seed, std::uint32_t stream, std::uint32_t r, std::size_t n,
                    std::uint32_t* rows) {
  const auto k0 = static_cast<std::uint32_t>(seed);
  const auto k1 = static_cast<std::uint32_t>(seed >> 32);
  // floor((hi 2^32 + lo) n / 2^64) for n < 2^32, in 64-bit arithmetic: hi n + floor(lo n / 2^32)
  // <= (2^32 - 1)^2 + 2^32 - 1 < 2^64, and dropping lo n's fraction changes no floor.
  const std::uint64_t nn = n;
  const auto scaled = [nn](std::uint32_t hi, std::uint32_t lo) {
    return static_cast<std::uint32_t>((hi * nn + ((lo * nn) >> 32)) >> 32);
  };
  for (std::size_t j = 0; j < n; j += 2) {
    const std::uint64_t pair = j / 2;
    const Philox4x32Block w = philox4x32<10>(
        {static_cast<std::uint32_t>(pair), static_cast<std::uint32_t>(pair >> 32), r, stream}, k0,
        k1);
    rows[j] = scaled(w.w0, w.w1);
    if (j + 1 < n) rows[j + 1] = scaled(w.w2, w.w3);
  }
}

// The type-7 quantile (Hyndman and Fan 1996: h = (B - 1) p, linear between the order statistics
// around h) of sorted[0 .. count).
double sorted_quantile(const double* sorted, std::size_t count, double p) {
  const double h = static_cast<double>(count - 1) * p;
  const auto lo = static_cast<std::size_t>(std::floor(h));
  const std::size_t hi = std::min(lo + 1, count - 1);
  return sorted[lo] + (h - static_cast<double>(lo)) * (sorted[hi] - sorted[lo]);
}

// Percentile intervals of `columns` estimates from B resamples: estimates[r * columns + c].
std::vector<Interval> percentile_intervals(const std::vector<double>& estimates, int columns,
                                           int resamples, double confidence) {
  std::vector<Interval> out(static_cast<std::size_t>(columns));
  std::vector<double> column(static_cast<std::size_t>(resamples));
  const double tail = (1.0 - confidence) / 2.0;
  for (int c = 0; c < columns; ++c) {
    for (int r = 0; r < resamples; ++r) {
      column[static_cast<std::size_t>(r)] =
          estimates[static_cast<std::size_t>(r) * static_cast<std::size_t>(columns) +
                    static_cast<std::size_t>(c)];
    }
    std::sort(column.begin(), column.end());
    out[static_cast<std::size_t>(c)] = {sorted_quantile(column.data(), column.size(), tail),
                                        sorted_quantile(column.data(), column.size(), 1.0 - tail)};
  }
  return out;
}

// Runs estimate(r, rows, out) for r < B in parallel, each resample's rows drawn by
// bootstrap_rows and its `columns` estimates written to its own slot: the result does not
// depend on the thread count or the partition.
template <class Estimate>
std::vector<double> run_resamples(const BootstrapOptions& options, std::uint32_t stream,
                                  std::size_t n, int columns, const Estimate& estimate) {
  const auto b = static_cast<std::size_t>(options.resamples);
  const auto cols = static_cast<std::size_t>(columns);
  std::vector<double> estimates(b * cols, 0.0);
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, b), [&](const tbb::blocked_range<std::size_t>& range) {
    std::vector<std::uint32_t> rows(n);
    for (std::size_t r = range.begin(); r != range.end(); ++r) {
      bootstrap_rows(options.seed, stream, static_cast<std::uint32_t>(r), n, rows.data());
      estimate(rows.data(), estimates.data() + r * cols);
    }
  });
  return estimates;
}

// ---------------------------------------------------------------------------------------------
// Saltelli estimators
// ---------------------------------------------------------------------------------------------

// S_i and ST_i (sensitivity.hpp) over rows[0 .. n) of the design (rows == nullptr: 0 .. n - 1),
// values g already centred on the full sample's pooled mean (the resample's own mean m is then
// subtracted again, exactly as if centred on it). Writes first[i], total[i]; returns V (<= 0:
// the indices are set 0).
double saltelli_estimate(const double* g_a, const double* g_b, const double* g_ab, std::size_t n,
                         int d, const std::uint32_t* rows, double* first, double* total) {
  const auto row = [rows](std::size_t j) { return rows == nullptr ? j : std::size_t{rows[j]}; };
  double sum = 0.0;
  for (std::size_t j = 0; j < n; ++j) sum += g_a[row(j)] + g_b[row(j)];
  const double nn = static_cast<double>(n);
  const double m = sum / (2.0 * nn);
  double ss = 0.0;
  for (std::size_t j = 0; j < n; ++j) {
    const double da = g_a[row(j)] - m, db = g_b[row(j)] - m;
    ss += da * da + db * db;
  }
  const double v = ss / (2.0 * nn);  // Saltelli 2010: V over the 2N values of A and B
  for (int i = 0; i < d; ++i) {
    const double* g_abi = g_ab + static_cast<std::size_t>(i) * n;
    double s1 = 0.0, st = 0.0;
    for (std::size_t j = 0; j < n; ++j) {
      const std::size_t k = row(j);
      const double step = g_abi[k] - g_a[k];
      s1 += (g_b[k] - m) * step;  // Saltelli 2010 table 2 (b): f_B (f_ABi - f_A)
      st += step * step;          // Jansen 1999: (f_A - f_ABi)^2
    }
    first[i] = v > 0.0 ? s1 / nn / v : 0.0;
    total[i] = v > 0.0 ? st / (2.0 * nn) / v : 0.0;
  }
  return v;
}

// ---------------------------------------------------------------------------------------------
// Ranks, moments
// ---------------------------------------------------------------------------------------------

// The permutation that sorts v[0 .. n) ascending (ties by index: stable, deterministic).
std::vector<std::uint32_t> sort_order(const double* v, std::size_t n) {
  std::vector<std::uint32_t> order(n);
  std::iota(order.begin(), order.end(), 0u);
  std::stable_sort(order.begin(), order.end(),
                   [v](std::uint32_t a, std::uint32_t b) { return v[a] < v[b]; });
  return order;
}

// Ranks 1 .. n of v, ties given their average rank.
std::vector<double> average_ranks(const double* v, std::size_t n) {
  const std::vector<std::uint32_t> order = sort_order(v, n);
  std::vector<double> rank(n);
  std::size_t k = 0;
  while (k < n) {
    std::size_t e = k + 1;
    while (e < n && v[order[e]] == v[order[k]]) ++e;
    const double average = 0.5 * static_cast<double>(k + 1 + e);  // mean of ranks k+1 .. e
    for (std::size_t q = k; q < e; ++q) rank[order[q]] = average;
    k = e;
  }
  return rank;
}

bool is_constant(const double* v, std::size_t n) {
  const auto [lo, hi] = std::minmax_element(v, v + n);
  return *lo == *hi;
}

double mean_of(const double* v, std::size_t n) {
  double s = 0.0;
  for (std::size_t j = 0; j < n; ++j) s += v[j];
  return s / static_cast<double>(n);
}

// Pearson's correlation of a and b (two-pass); 0 if either has no spread.
double pearson(const double* a, const double* b, std::size_t n) {
  const double ma = mean_of(a, n), mb = mean_of(b, n);
  double saa = 0.0, sbb = 0.0, sab = 0.0;
  for (std::size_t j = 0; j < n; ++j) {
    const double da = a[j] - ma, db = b[j] - mb;
    saa += da * da;
    sbb += db * db;
    sab += da * db;
  }
  if (!(saa > 0.0 && sbb > 0.0)) return 0.0;
  return std::clamp(sab / std::sqrt(saa * sbb), -1.0, 1.0);  // |r| <= 1 (Cauchy-Schwarz; rounding)
}

// ---------------------------------------------------------------------------------------------
// Binning
// ---------------------------------------------------------------------------------------------

// The bias-corrected correlation ratio (sensitivity.hpp) from per-bin counts, sums and sums of
// squares of centred y; 0 when SS_t <= 0 or fewer than 2 bins are occupied or n - M < 1. If
// `raw` is given, the uncorrected ratio SS_b / SS_t (0 in the same cases) goes there.
double corrected_correlation_ratio(const double* count, const double* sum, const double* sumsq,
                                   int bins, double total_count, double* raw = nullptr) {
  double total_sum = 0.0, total_sumsq = 0.0, between = 0.0, within = 0.0;
  int occupied = 0;
  for (int b = 0; b < bins; ++b) {
    if (count[b] <= 0.0) continue;
    ++occupied;
    total_sum += sum[b];
    total_sumsq += sumsq[b];
    const double mean_b = sum[b] / count[b];
    between += sum[b] * mean_b;                  // n_b ybar_b^2
    within += std::max(0.0, sumsq[b] - sum[b] * mean_b);  // sum (y - ybar_b)^2, >= 0
  }
  const double ss_t = total_sumsq - total_sum * total_sum / total_count;
  const double ss_b = between - total_sum * total_sum / total_count;
  const double m = static_cast<double>(occupied);
  if (raw != nullptr) *raw = 0.0;
  if (!(ss_t > 0.0) || occupied < 2 || total_count - m < 1.0) return 0.0;
  if (raw != nullptr) *raw = ss_b / ss_t;
  return (ss_b - (m - 1.0) * within / (total_count - m)) / ss_t;
}

}  // namespace

void validate(const BootstrapOptions& options) {
  if (options.resamples < 1 || options.resamples > 1000000) {
    throw InputError("sensitivity.bootstrap.resamples",
                     "sensitivity.bootstrap.resamples = " + std::to_string(options.resamples) +
                         ": must be in [1, 1000000]");
  }
  require_confidence(options.confidence, "sensitivity.bootstrap.confidence");
}

void saltelli_rows(const double* ab_point, int d, double* rows) {
  const auto du = static_cast<std::size_t>(d);
  const double* a = ab_point;
  const double* b = ab_point + du;
  std::copy(a, a + du, rows);
  std::copy(b, b + du, rows + du);
  for (std::size_t i = 0; i < du; ++i) {
    double* row = rows + (2 + i) * du;
    std::copy(a, a + du, row);
    row[i] = b[i];  // A_B^i: column i from B
  }
}

SobolIndices saltelli_indices(const double* f_a, const double* f_b, const double* f_ab,
                              std::size_t n, int d, const BootstrapOptions& options) {
  validate(options);
  require_shape(n, d, 2, "saltelli_indices");
  const auto du = static_cast<std::size_t>(d);
  require_finite(f_a, n, "f_a");
  require_finite(f_b, n, "f_b");
  require_finite(f_ab, n * du, "f_ab");

  SobolIndices out;
  out.base_samples = n;
  out.evaluations = saltelli_evaluations(n, d);
  out.resamples = options.resamples;
  out.first_order.assign(du, 0.0);
  out.total.assign(du, 0.0);
  out.first_order_ci.assign(du, Interval{0.0, 0.0});
  out.total_ci.assign(du, Interval{0.0, 0.0});

  double lo = f_a[0], hi = f_a[0], sum = 0.0;
  for (std::size_t j = 0; j < n; ++j) {
    lo = std::min({lo, f_a[j], f_b[j]});
    hi = std::max({hi, f_a[j], f_b[j]});
    sum += f_a[j] + f_b[j];
  }
  const double c = sum / (2.0 * static_cast<double>(n));
  out.mean = c;
  if (lo == hi) {
    out.mean = lo;
    out.constant = true;
    return out;
  }
  // Centred copies (g = f - c): the sums below then carry no large common offset.
  std::vector<double> g_a(n), g_b(n), g_ab(n * du);
  for (std::size_t j = 0; j < n; ++j) {
    g_a[j] = f_a[j] - c;
    g_b[j] = f_b[j] - c;
  }
  for (std::size_t k = 0; k < n * du; ++k) g_ab[k] = f_ab[k] - c;

  out.variance = saltelli_estimate(g_a.data(), g_b.data(), g_ab.data(), n, d, nullptr,
                                   out.first_order.data(), out.total.data());
  if (!(out.variance > 0.0)) {  // only by rounding of values a few ulps apart
    out.variance = 0.0;
    out.constant = true;
    std::fill(out.first_order.begin(), out.first_order.end(), 0.0);
    std::fill(out.total.begin(), out.total.end(), 0.0);
    return out;
  }

  // Each resample: S_0 .. S_{d-1}, ST_0 .. ST_{d-1} in its slot.
  const std::vector<double> estimates =
      run_resamples(options, kStreamSaltelliBootstrap, n, 2 * d,
                    [&](const std::uint32_t* rows, double* slot) {
                      saltelli_estimate(g_a.data(), g_b.data(), g_ab.data(), n, d, rows, slot,
                                        slot + du);
                    });
  const std::vector<Interval> ci =
      percentile_intervals(estimates, 2 * d, options.resamples, options.confidence);
  std::copy(ci.begin(), ci.begin() + d, out.first_order_ci.begin());
  std::copy(ci.begin() + d, ci.end(), out.total_ci.begin());
  return out;
}

BinnedFirstOrder binned_first_order(const double* x, std::size_t n, int d, const double* y,
                                    const BinningOptions& options) {
  validate(options.bootstrap);
  if (options.bins < 0 || options.bins == 1) {
    throw InputError("sensitivity.bins", "sensitivity.bins = " + std::to_string(options.bins) +
                                             ": must be 0 (floor(sqrt(n))) or >= 2");
  }
  require_shape(n, d, 4, "binned_first_order");
  const auto du = static_cast<std::size_t>(d);
  require_finite(x, n * du, "x");
  require_finite(y, n, "y");

  BinnedFirstOrder out;
  out.first_order.assign(du, 0.0);
  out.first_order_ci.assign(du, Interval{0.0, 0.0});
  out.bins.assign(du, 0);
  out.constant_input.assign(du, 0);
  out.resamples = options.bootstrap.resamples;
  out.constant_output = is_constant(y, n);

  // M: floor(sqrt(n)) or as asked, at most n / 2, at least 2 (n >= 4).
  const std::size_t asked =
      options.bins > 0 ? static_cast<std::size_t>(options.bins)
                       : static_cast<std::size_t>(std::floor(std::sqrt(static_cast<double>(n))));
  const std::size_t m = std::clamp<std::size_t>(asked, 2, n / 2);

  // bin[i n + j]: the bin of sample j for input i (ties with the bin of their first member,
  // bins renumbered 0 .. bins_i - 1 in order).
  std::vector<std::uint32_t> bin(n * du, 0);
  for (std::size_t i = 0; i < du; ++i) {
    const double* xi = x + i * n;
    if (is_constant(xi, n)) {
      out.constant_input[i] = 1;
      out.bins[i] = 1;
      continue;
    }
    const std::vector<std::uint32_t> order = sort_order(xi, n);
    std::uint32_t* bi = bin.data() + i * n;
    std::uint32_t label = 0;
    std::size_t last_cut = 0;  // the equal-count bin of the current label's first member
    for (std::size_t k = 0; k < n; ++k) {
      const std::size_t cut = k * m / n;  // equal-count bins: floor(k M / n)
      const bool tie = k > 0 && xi[order[k]] == xi[order[k - 1]];
      if (k > 0 && !tie && cut != last_cut) {
        ++label;
        last_cut = cut;
      }
      bi[order[k]] = label;
    }
    out.bins[i] = static_cast<int>(label + 1);
  }
  if (out.constant_output) return out;

  const double ybar = mean_of(y, n);
  std::vector<double> g(n);
  for (std::size_t j = 0; j < n; ++j) g[j] = y[j] - ybar;

  // S_i of every non-constant input over rows[0 .. n) (nullptr: all rows once) into s[i]; the
  // uncorrected ratios into raw[i] if raw != nullptr.
  const auto estimate_raw = [&](const std::uint32_t* rows, double* s, double* raw) {
    std::vector<double> count(m), sum(m), sumsq(m);
    for (std::size_t i = 0; i < du; ++i) {
      if (out.constant_input[i]) {
        s[i] = 0.0;
        if (raw != nullptr) raw[i] = 0.0;
        continue;
      }
      const std::uint32_t* bi = bin.data() + i * n;
      const auto bins_i = static_cast<std::size_t>(out.bins[i]);
      std::fill(count.begin(), count.begin() + static_cast<std::ptrdiff_t>(bins_i), 0.0);
      std::fill(sum.begin(), sum.begin() + static_cast<std::ptrdiff_t>(bins_i), 0.0);
      std::fill(sumsq.begin(), sumsq.begin() + static_cast<std::ptrdiff_t>(bins_i), 0.0);
      for (std::size_t j = 0; j < n; ++j) {
        const std::size_t k = rows == nullptr ? j : rows[j];
        const std::uint32_t b = bi[k];
        count[b] += 1.0;
        sum[b] += g[k];
        sumsq[b] += g[k] * g[k];
      }
      s[i] = corrected_correlation_ratio(count.data(), sum.data(), sumsq.data(), out.bins[i],
                                         static_cast<double>(n), raw == nullptr ? nullptr : raw + i);
    }
  };
  std::vector<double> raw(du, 0.0);
  estimate_raw(nullptr, out.first_order.data(), raw.data());
  const std::vector<double> estimates = run_resamples(
      options.bootstrap, kStreamBinningBootstrap, n, d,
      [&](const std::uint32_t* rows, double* s) { estimate_raw(rows, s, nullptr); });
  out.first_order_ci =
      percentile_intervals(estimates, d, options.bootstrap.resamples, options.bootstrap.confidence);
  // In the bootstrap world (the empirical distribution, bins fixed) the index is the sample's
  // uncorrected ratio SS_b / SS_t, which the corrected resampled estimates centre on, not the
  // corrected estimate S_i: the resampled distribution is moved by the correction
  // delta_i = SS_b / SS_t - S_i = (M - 1) SS_w / ((n - M) SS_t). The interval is the percentile
  // interval moved back by delta_i (S_i* - SS_b / SS_t standing for S_i - S_i^true).
  for (std::size_t i = 0; i < du; ++i) {
    if (out.constant_input[i]) {
      out.first_order_ci[i] = {0.0, 0.0};
      continue;
    }
    const double delta = raw[i] - out.first_order[i];
    out.first_order_ci[i] = {out.first_order_ci[i].lo - delta, out.first_order_ci[i].hi - delta};
  }
  return out;
}

RankCorrelations spearman_correlations(const double* x, std::size_t n, int d, const double* y,
                                       double confidence) {
  require_confidence(confidence, "sensitivity.confidence");
  require_shape(n, d, 2, "spearman_correlations");
  const auto du = static_cast<std::size_t>(d);
  require_finite(x, n * du, "x");
  require_finite(y, n, "y");

  RankCorrelations out;
  out.spearman.assign(du, 0.0);
  out.spearman_ci.assign(du, Interval{0.0, 0.0});
  out.constant_input.assign(du, 0);
  out.constant_output = is_constant(y, n);
  for (std::size_t i = 0; i < du; ++i) out.constant_input[i] = is_constant(x + i * n, n) ? 1 : 0;
  if (out.constant_output) return out;

  const std::vector<double> ry = average_ranks(y, n);
  // Fisher z: atanh(rho_S) is nearly normal with variance 1.06 / (n - 3) (Fieller, Hartley and
  // Pearson 1957, for n >= 10 or so).
  const double z = detail::normal_quantile(0.5 + confidence / 2.0);
  for (std::size_t i = 0; i < du; ++i) {
    if (out.constant_input[i]) continue;
    const std::vector<double> rx = average_ranks(x + i * n, n);
    const double rho = pearson(rx.data(), ry.data(), n);
    out.spearman[i] = rho;
    if (n <= 3) {
      out.spearman_ci[i] = {-1.0, 1.0};
    } else if (std::fabs(rho) >= 1.0) {
      out.spearman_ci[i] = {rho, rho};
    } else {
      const double half = z * std::sqrt(1.06 / static_cast<double>(n - 3));
      out.spearman_ci[i] = {std::tanh(std::atanh(rho) - half), std::tanh(std::atanh(rho) + half)};
    }
  }
  return out;
}

RegressionCoefficients standardised_regression(const double* x, std::size_t n, int d,
                                               const double* y) {
  require_shape(n, d, 2, "standardised_regression");
  const auto du = static_cast<std::size_t>(d);
  require_finite(x, n * du, "x");
  require_finite(y, n, "y");

  RegressionCoefficients out;
  out.src.assign(du, 0.0);
  out.constant_input.assign(du, 0);
  out.constant_output = is_constant(y, n);
  std::vector<std::size_t> used;
  for (std::size_t i = 0; i < du; ++i) {
    if (is_constant(x + i * n, n)) {
      out.constant_input[i] = 1;
    } else {
      used.push_back(i);
    }
  }
  if (out.constant_output || used.empty()) return out;

  // z = (v - mean) / s with the sample standard deviation s (divisor n - 1): then the regression
  // of z_y on the z_x has no intercept and its coefficients are the SRC.
  const auto standardise = [n](const double* v, double* z) {
    const double mean = mean_of(v, n);
    double ss = 0.0;
    for (std::size_t j = 0; j < n; ++j) ss += (v[j] - mean) * (v[j] - mean);
    const double s = std::sqrt(ss / static_cast<double>(n - 1));
    for (std::size_t j = 0; j < n; ++j) z[j] = (v[j] - mean) / s;
  };
  const auto rows = static_cast<Eigen::Index>(n);
  Eigen::MatrixXd zx(rows, static_cast<Eigen::Index>(used.size()));
  Eigen::VectorXd zy(rows);
  for (std::size_t k = 0; k < used.size(); ++k) {
    standardise(x + used[k] * n, zx.col(static_cast<Eigen::Index>(k)).data());
  }
  standardise(y, zy.data());
  const Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(zx);
  out.rank_deficient = qr.rank() < zx.cols();
  const Eigen::VectorXd beta = qr.solve(zy);
  for (std::size_t k = 0; k < used.size(); ++k) {
    out.src[used[k]] = beta(static_cast<Eigen::Index>(k));
  }
  const double ss_t = zy.squaredNorm();  // n - 1
  const double ss_res = (zy - zx * beta).squaredNorm();
  // R^2 of a least-squares fit with intercept lies in [0, 1]; the clamp only removes rounding.
  out.r_squared = std::clamp(1.0 - ss_res / ss_t, 0.0, 1.0);
  return out;
}

FailureAttribution failure_attribution(const double* x, std::size_t n, int d,
                                       const std::uint8_t* failed, double confidence) {
  require_confidence(confidence, "sensitivity.confidence");
  require_shape(n, d, 2, "failure_attribution");
  const auto du = static_cast<std::size_t>(d);
  require_finite(x, n * du, "x");

  FailureAttribution out;
  for (std::size_t j = 0; j < n; ++j) (failed[j] != 0 ? out.failures : out.successes) += 1;
  out.contrast = out.failures > 0 && out.successes > 0;
  out.failed_mean.assign(du, 0.0);
  out.successful_mean.assign(du, 0.0);
  out.standardised_difference.assign(du, 0.0);
  out.standardised_difference_ci.assign(du, Interval{0.0, 0.0});
  out.separating.assign(du, 0);
  out.constant_input.assign(du, 0);
  out.ranking.resize(du);
  std::iota(out.ranking.begin(), out.ranking.end(), 0);

  const double nf = static_cast<double>(out.failures), ns = static_cast<double>(out.successes);
  const double tail = 0.5 + confidence / 2.0;
  for (std::size_t i = 0; i < du; ++i) {
    const double* xi = x + i * n;
    out.constant_input[i] = is_constant(xi, n) ? 1 : 0;
    // Two passes per group: means, then sums of squared deviations.
    double sum_f = 0.0, sum_s = 0.0;
    for (std::size_t j = 0; j < n; ++j) (failed[j] != 0 ? sum_f : sum_s) += xi[j];
    const double mean_f = out.failures > 0 ? sum_f / nf : 0.0;
    const double mean_s = out.successes > 0 ? sum_s / ns : 0.0;
    out.failed_mean[i] = mean_f;
    out.successful_mean[i] = mean_s;
    if (!out.contrast || out.constant_input[i]) continue;
    double ss_f = 0.0, ss_s = 0.0;
    for (std::size_t j = 0; j < n; ++j) {
      if (failed[j] != 0) {
        ss_f += (xi[j] - mean_f) * (xi[j] - mean_f);
      } else {
        ss_s += (xi[j] - mean_s) * (xi[j] - mean_s);
      }
    }
    const double diff = mean_f - mean_s;
    const double df_pooled = nf + ns - 2.0;
    const double s_p = df_pooled > 0.0 ? std::sqrt((ss_f + ss_s) / df_pooled) : 0.0;
    if (!(s_p > 0.0)) {
      // Each group at one value (or one sample each): the input separates the groups if their
      // values differ (the input is not constant, so they do).
      out.separating[i] = 1;
      const double inf = diff > 0.0 ? kInf : -kInf;
      out.standardised_difference[i] = inf;
      out.standardised_difference_ci[i] = {inf, inf};
      continue;
    }
    double se = 0.0, df = 0.0;
    if (out.failures >= 2 && out.successes >= 2) {
      // Welch: se^2 = s_f^2/n_f + s_s^2/n_s, nu = se^4 / (a^2/(n_f-1) + b^2/(n_s-1)).
      const double a = ss_f / (nf - 1.0) / nf, b = ss_s / (ns - 1.0) / ns;
      se = std::sqrt(a + b);
      const double denom = a * a / (nf - 1.0) + b * b / (ns - 1.0);
      df = denom > 0.0 ? (a + b) * (a + b) / denom : df_pooled;
    } else {
      se = s_p * std::sqrt(1.0 / nf + 1.0 / ns);  // pooled (Student) form
      df = df_pooled;
    }
    out.standardised_difference[i] = diff / s_p;
    if (se > 0.0) {
      const boost::math::students_t_distribution<double, detail::FastPolicy> t(df);
      const double half = boost::math::quantile(t, tail) * se;
      out.standardised_difference_ci[i] = {(diff - half) / s_p, (diff + half) / s_p};
    } else {
      out.standardised_difference_ci[i] = {diff / s_p, diff / s_p};
    }
  }
  std::stable_sort(out.ranking.begin(), out.ranking.end(), [&](int a, int b) {
    return std::fabs(out.standardised_difference[static_cast<std::size_t>(a)]) >
           std::fabs(out.standardised_difference[static_cast<std::size_t>(b)]);
  });
  return out;
}

}  // namespace h2vtol
