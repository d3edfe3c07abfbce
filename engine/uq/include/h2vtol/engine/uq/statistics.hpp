#pragma once
// Mergeable statistics of a stream of samples: moments (Welford / Chan), a relative-error
// quantile sketch, and binomial confidence intervals. Merging partial statistics of sample
// ranges in a fixed order gives the same result whatever the thread count.
#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace h2vtol {

// Count, mean, M2 (sum of squared deviations), min, max; merge by Chan et al.'s formula.
struct Moments {
  uint64_t count = 0;
  double mean = 0.0;
  double m2 = 0.0;
  double min = 0.0;
  double max = 0.0;

  void add(double x);
  void merge(const Moments& other);
  double variance() const;  // sample variance (n - 1); 0 when count < 2
  double std() const;
};

// The moments of x[0..n) at once (a block of a run): two passes, the mean of the sum, then the
// sum of squared deviations, each summed in 32 interleaved partial sums (x[j] into sum
// j mod 32, combined pairwise) -- a fixed association, so the result depends on the values only,
// and a loop the compiler vectorises. The same statistics as n calls of add(), to rounding.
Moments moments_of(const double* x, size_t n);

// Quantile sketch with relative accuracy: a value's bucket is given by the top bits of its
// IEEE-754 representation (exponent and kMantissaBits mantissa bits of |x|), so a bucket spans a
// relative width of 2^-kMantissaBits and a quantile is returned within 2^-10 (~0.1 %) of the
// exact order statistic's value. Zeros are counted exactly; negative and positive values have
// their own dense stores. Each store keeps at most kMaxBuckets magnitudes (32 binades, a factor
// of 4e9): values more than that below the largest magnitude seen are counted in the smallest
// kept bucket (their quantiles lose relative accuracy, nothing else). Memory is bounded
// (2 x 128 KiB) whatever the count; merging in any order gives the same counts.
class QuantileSketch {
 public:
  static constexpr int kMantissaBits = 9;
  static constexpr int64_t kMaxBuckets = int64_t{1} << 14;

  void add(double x);  // NaN and +-inf are ignored (not counted)
  // x[0..n) at once: the keys in one pass, the stores grown once for the block's range, then
  // counted (the same counts as n calls of add(), but where more than 32 binades are folded).
  void add_block(const double* x, size_t n);
  void merge(const QuantileSketch& other);
  // Empties the sketch, keeping its memory (a block of a run reuses its sketches).
  void clear();
  uint64_t count() const;
  // q in [0, 1]; for an empty sketch returns 0. The value v with rank ceil(q n) (q = 0: min,
  // q = 1: max), to within the relative accuracy above, clamped into [min, max].
  double quantile(double q) const;
  // The value of the order statistic of rank r in [1, count()], to within
  // the relative accuracy above: quantile(q) is at_rank(max(1, ceil(q n))).
  double at_rank(uint64_t rank) const;

 private:
  // Counts of magnitude keys (bits of |x| >> 43) over the dense range [lo, lo + size).
  // [first, last]: the keys ever counted since the last clear (first > last: none), so that a
  // merge and a clear touch only those buckets, not the whole store.
  struct Store {
    std::vector<uint64_t> counts;
    int64_t lo = 0;
    int64_t first = INT64_MAX, last = INT64_MIN;
    void add(int64_t mag);
    void merge(const Store& other);
    void cover(int64_t key_lo, int64_t key_hi);
    void fold_below(int64_t new_lo);
    // Counts x[0..n)'s magnitudes, all of this store's sign and none zero, whose keys lie in
    // [k_lo, k_hi] after folding (k_lo >= lo; the range covered).
    void count_magnitudes(const double* x, size_t n, int64_t k_lo, int64_t k_hi);
    void counted(int64_t key) {
      first = std::min(first, key);
      last = std::max(last, key);
    }
    void clear() {
      if (first <= last) {
        std::fill(counts.begin() + (first - lo), counts.begin() + (last - lo + 1), uint64_t{0});
      }
      first = INT64_MAX;
      last = INT64_MIN;
    }
  };
  Store positive_;
  Store negative_;
  uint64_t zeros_ = 0;
  uint64_t count_ = 0;
  double min_ = 0.0, max_ = 0.0;
};

// 95 % (or 1 - alpha) confidence intervals for a binomial proportion k / n.
struct Interval {
  double lo = 0.0;
  double hi = 0.0;
};
Interval wilson_interval(uint64_t successes, uint64_t n, double confidence = 0.95);
Interval clopper_pearson_interval(uint64_t successes, uint64_t n, double confidence = 0.95);

// Student t interval of a mean (central limit theorem): mean +- t_{n-1, 1-alpha/2} s / sqrt(n).
// Fewer than two values: [mean, mean] (no spread to measure; results files hold no infinities).
Interval mean_interval(const Moments& m, double confidence = 0.95);
// The same from R estimates (replicates, designs): their mean +- t_{R-1} s / sqrt(R); fewer
// than two: (-inf, +inf).
Interval t_interval(double mean, double std, uint64_t count, double confidence = 0.95);

// Distribution-free interval of the q-quantile from order statistics: ranks [lo, hi] (1-based)
// such that P(X_(lo) <= xi_q <= X_(hi)) >= confidence for any continuous distribution, from
// B ~ Binomial(n, q): lo the largest rank with P(B <= lo - 1) <= alpha / 2, hi the smallest with
// P(B <= hi - 1) >= 1 - alpha / 2. lo = 0 (no lower bound) or hi = n + 1 (no upper bound) when n
// is too small for the tail.
struct RankInterval {
  uint64_t lo;
  uint64_t hi;
};
RankInterval quantile_rank_interval(uint64_t n, double q, double confidence = 0.95);
// Those order statistics' values in the sketch. An end the sample is too small to bound (rank 0
// or n + 1) is the sample's min / max: finite, but covering with less than `confidence` (an
// empty sketch: [0, 0]).
Interval quantile_interval(const QuantileSketch& sketch, double q, double confidence = 0.95);

// P(B <= k) for B ~ Binomial(n, p) (0 for k < 0, 1 for k >= n).
double binomial_cdf(int64_t k, uint64_t n, double p);

}  // namespace h2vtol
