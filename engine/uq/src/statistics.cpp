// Mergeable statistics: Welford / Chan moments, the IEEE-754 bucket quantile sketch, and the
// Wilson and Clopper-Pearson binomial intervals.
#include "h2vtol/engine/uq/statistics.hpp"

#include <cstdint>

#include "math_policy.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <limits>
#include <sstream>
#include <string>

#include <boost/math/distributions/normal.hpp>
#include <boost/math/distributions/students_t.hpp>
#include <boost/math/special_functions/beta.hpp>

#include "h2vtol/models/error.hpp"

namespace h2vtol {

// ---------------------------------------------------------------------------------------------
// Moments
// ---------------------------------------------------------------------------------------------

// Welford (1962): delta = x - mean_{n-1}; mean_n = mean_{n-1} + delta / n;
// M2_n = M2_{n-1} + delta (x - mean_n).
void Moments::add(double x) {
  ++count;
  if (count == 1) {
    mean = x;
    m2 = 0.0;
    min = x;
    max = x;
    return;
  }
  const double delta = x - mean;
  mean += delta / static_cast<double>(count);
  m2 += delta * (x - mean);
  min = std::min(min, x);
  max = std::max(max, x);
}

// Chan, Golub & LeVeque (1979): n = na + nb, delta = mb - ma, mean = ma + delta nb / n,
// M2 = M2a + M2b + delta^2 na nb / n. An empty side is a no-op (a copy when this side is empty).
void Moments::merge(const Moments& other) {
  if (other.count == 0) return;
  if (count == 0) {
    *this = other;
    return;
  }
  const double na = static_cast<double>(count);
  const double nb = static_cast<double>(other.count);
  const double n = na + nb;
  const double delta = other.mean - mean;
  mean += delta * (nb / n);
  m2 += other.m2 + delta * delta * (na * nb / n);
  count += other.count;
  min = std::min(min, other.min);
  max = std::max(max, other.max);
}

Moments moments_of(const double* x, size_t n) {
  Moments m;
  if (n == 0) return m;
  // 32 partial sums: four independent vector chains of eight, so the adds' latency does not
  // set the pace; combined pairwise in a fixed tree.
  constexpr size_t kLanes = 32;
  auto combine8 = [](const double* a) {
    return ((a[0] + a[1]) + (a[2] + a[3])) + ((a[4] + a[5]) + (a[6] + a[7]));
  };
  auto combine = [&](const double* a) {
    return (combine8(a) + combine8(a + 8)) + (combine8(a + 16) + combine8(a + 24));
  };
  double sum[kLanes] = {};
  double lo[kLanes], hi[kLanes];
  for (size_t l = 0; l < kLanes; ++l) lo[l] = hi[l] = x[0];
  const size_t whole = n / kLanes * kLanes;
  for (size_t j = 0; j < whole; j += kLanes) {
    for (size_t l = 0; l < kLanes; ++l) {
      const double v = x[j + l];
      sum[l] += v;
      lo[l] = v < lo[l] ? v : lo[l];
      hi[l] = hi[l] < v ? v : hi[l];
    }
  }
  for (size_t j = whole; j < n; ++j) {
    const size_t l = j - whole;
    sum[l] += x[j];
    lo[l] = x[j] < lo[l] ? x[j] : lo[l];
    hi[l] = hi[l] < x[j] ? x[j] : hi[l];
  }
  m.count = n;
  m.min = lo[0];
  m.max = hi[0];
  for (size_t l = 1; l < kLanes; ++l) {
    m.min = std::min(m.min, lo[l]);
    m.max = std::max(m.max, hi[l]);
  }
  if (m.min == m.max) {  // one value (a constant column): exact
    m.mean = m.min;
    m.m2 = 0.0;
    return m;
  }
  // The corrected two-pass algorithm (Chan, Golub and LeVeque 1983, eq. 1.7): with the first
  // mean m0, mean = m0 + sum (x - m0) / n and M2 = sum (x - m0)^2 - (sum (x - m0))^2 / n, which
  // removes the first pass's rounding from both.
  const double m0 = combine(sum) / static_cast<double>(n);
  double dev[kLanes] = {};
  double sq[kLanes] = {};
  for (size_t j = 0; j < whole; j += kLanes) {
    for (size_t l = 0; l < kLanes; ++l) {
      const double d = x[j + l] - m0;
      dev[l] += d;
      sq[l] += d * d;
    }
  }
  for (size_t j = whole; j < n; ++j) {
    const double d = x[j] - m0;
    dev[j - whole] += d;
    sq[j - whole] += d * d;
  }
  const double s1 = combine(dev);
  m.mean = m0 + s1 / static_cast<double>(n);
  m.m2 = std::max(0.0, combine(sq) - s1 * s1 / static_cast<double>(n));
  return m;
}

double Moments::variance() const {
  return count < 2 ? 0.0 : m2 / static_cast<double>(count - 1);
}

double Moments::std() const { return std::sqrt(variance()); }

// ---------------------------------------------------------------------------------------------
// QuantileSketch
// ---------------------------------------------------------------------------------------------
namespace {

// A double's bits: 1 sign, 11 exponent, 52 mantissa. The bucket keeps the exponent and the top
// kMantissaBits mantissa bits of |x|: mag = (bits & ~sign) >> (52 - kMantissaBits), an integer
// that increases with |x| (IEEE-754 orders non-negative doubles like their bits). mag = 0 holds
// +-0 and the subnormals below 2^-1031: the zero bucket.
constexpr int kDropBits = 52 - QuantileSketch::kMantissaBits;  // 43
constexpr uint64_t kSignBit = uint64_t{1} << 63;
constexpr uint64_t kExponentMask = uint64_t{0x7FF} << 52;
// First allocation: two binades (1024 buckets, 8 KiB) around the first value.
constexpr int64_t kInitialSpan = int64_t{2} << QuantileSketch::kMantissaBits;

// The midpoint of magnitude bucket `mag`. Within a binade a double's value is linear in its
// mantissa bits, so the bucket [mag << 43, (mag + 1) << 43) has its midpoint at the bits
// (mag << 43) | (1 << 42): exact, and finite even for the top bucket.
inline double bucket_midpoint(int64_t mag) {
  return std::bit_cast<double>((static_cast<uint64_t>(mag) << kDropBits) |
                               (uint64_t{1} << (kDropBits - 1)));
}

}  // namespace

void QuantileSketch::Store::fold_below(int64_t new_lo) {
  // Counts of magnitudes below new_lo go to the bucket new_lo (the smallest kept), in place.
  const int64_t size = static_cast<int64_t>(counts.size());
  if (new_lo <= lo || size == 0) return;
  const int64_t shift = std::min(new_lo - lo, size);
  uint64_t folded = 0;
  for (int64_t k = 0; k < shift; ++k) folded += counts[static_cast<size_t>(k)];
  for (int64_t k = shift; k < size; ++k) {
    counts[static_cast<size_t>(k - shift)] = counts[static_cast<size_t>(k)];
  }
  counts.resize(static_cast<size_t>(std::max<int64_t>(size - shift, 1)));
  if (size - shift <= 0) counts[0] = 0;
  counts[0] += folded;
  lo = new_lo;
  if (first <= last) {  // what was below new_lo now counts in its bucket
    first = std::max(first, new_lo);
    last = std::max(last, new_lo);
  }
}

void QuantileSketch::Store::cover(int64_t key_lo, int64_t key_hi) {
  // Makes the dense range include [key_lo, key_hi] (growing by doubling), keeping at most
  // kMaxBuckets magnitudes below the largest one seen: smaller ones fold into the lowest bucket.
  const int64_t size = static_cast<int64_t>(counts.size());
  // The largest key counted is `last` (counts only grow between clears; a fold moves them up).
  const int64_t highest = first <= last ? std::max(key_hi, last) : key_hi;
  const int64_t floor = std::max<int64_t>(1, highest - kMaxBuckets + 1);
  key_lo = std::max(key_lo, floor);
  if (size > 0 && lo < floor) fold_below(floor);
  const int64_t cur = static_cast<int64_t>(counts.size());
  int64_t new_lo = lo, new_hi = lo + cur;  // [new_lo, new_hi)
  if (cur == 0) {
    new_lo = key_lo;
    new_hi = std::max(key_hi + 1, key_lo + kInitialSpan);
  } else {
    if (key_lo < new_lo) new_lo = std::max(floor, std::min(key_lo, new_lo - cur));
    if (key_hi >= new_hi) new_hi = std::max(key_hi + 1, new_hi + cur);
  }
  const int64_t top = int64_t{2047} << QuantileSketch::kMantissaBits;  // first non-finite key
  new_hi = std::min(new_hi, top);
  if (new_lo != lo || new_hi != lo + cur) {
    std::vector<uint64_t> grown(static_cast<size_t>(new_hi - new_lo), 0);
    for (int64_t k = 0; k < cur; ++k) {
      grown[static_cast<size_t>(lo + k - new_lo)] = counts[static_cast<size_t>(k)];
    }
    counts.swap(grown);
    lo = new_lo;
  }
}

void QuantileSketch::Store::add(int64_t mag) {
  int64_t index = mag - lo;
  if (static_cast<uint64_t>(index) >= counts.size()) [[unlikely]] {
    cover(mag, mag);
    index = std::max<int64_t>(mag, lo) - lo;  // a folded magnitude counts in the lowest bucket
  }
  ++counts[static_cast<size_t>(index)];
  counted(lo + index);
}

void QuantileSketch::Store::merge(const Store& other) {
  // Only the other store's counted keys [first, last].
  if (other.first > other.last) return;
  cover(other.first, other.last);
  // Keys below this store's range fold into its lowest bucket; the rest add bucket by bucket
  // (a loop GCC vectorises). The counted range grows to the other's, folded.
  int64_t k = other.first;
  for (; k < lo && k <= other.last; ++k) counts[0] += other.counts[static_cast<size_t>(k - other.lo)];
  if (k <= other.last) {
    const uint64_t* from = other.counts.data() + (k - other.lo);
    uint64_t* to = counts.data() + (k - lo);
    const int64_t m = other.last - k + 1;
    for (int64_t i = 0; i < m; ++i) to[i] += from[i];
  }
  counted(std::max(other.first, lo));
  counted(other.last);
}

// Ignores NaN and +-inf (callers never pass them; they would have no bucket and no order).
void QuantileSketch::add(double x) {
  const uint64_t bits = std::bit_cast<uint64_t>(x);
  if ((bits & kExponentMask) == kExponentMask) [[unlikely]]
    return;
  const int64_t mag = static_cast<int64_t>((bits & ~kSignBit) >> kDropBits);
  if (mag == 0) {
    ++zeros_;
  } else if (bits & kSignBit) {
    negative_.add(mag);
  } else {
    positive_.add(mag);
  }
  if (count_ == 0) {
    min_ = x;
    max_ = x;
  } else {
    min_ = std::min(min_, x);
    max_ = std::max(max_, x);
  }
  ++count_;
}

// Counts keys [k_lo, k_hi] (k_lo >= lo, inside the store) of the block's magnitudes, each folded
// up to at least k_lo (keys below the store's range count in its lowest bucket). A narrow range
// is counted in four interleaved histograms of 32-bit counts, so that runs of equal keys (a
// narrow output's values share a few buckets) do not wait on each other's increments.
void QuantileSketch::Store::count_magnitudes(const double* x, size_t n, int64_t k_lo,
                                             int64_t k_hi) {
  const int64_t width = k_hi - k_lo + 1;
  uint64_t* base = counts.data() + (k_lo - lo);
  if (width == 1) {
    base[0] += n;
    return;
  }
  constexpr int64_t kNarrow = 1024;
  constexpr size_t kStep = 4096;  // keys staged per pass (8 KiB of uint16)
  if (width > kNarrow) {
    for (size_t j = 0; j < n; ++j) {
      const int64_t mag = static_cast<int64_t>((std::bit_cast<uint64_t>(x[j]) & ~kSignBit) >> kDropBits);
      ++base[(mag > k_lo ? mag : k_lo) - k_lo];
    }
    return;
  }
  uint32_t hist[4][kNarrow];
  for (auto& h : hist) std::fill(h, h + width, uint32_t{0});
  uint16_t keys[kStep];
  for (size_t start = 0; start < n; start += kStep) {
    const size_t m = std::min(kStep, n - start);
    const double* y = x + start;
    for (size_t j = 0; j < m; ++j) {  // vectorised
      const int64_t mag = static_cast<int64_t>((std::bit_cast<uint64_t>(y[j]) & ~kSignBit) >> kDropBits);
      keys[j] = static_cast<uint16_t>((mag > k_lo ? mag : k_lo) - k_lo);
    }
    size_t j = 0;
    for (; j + 4 <= m; j += 4) {
      ++hist[0][keys[j]];
      ++hist[1][keys[j + 1]];
      ++hist[2][keys[j + 2]];
      ++hist[3][keys[j + 3]];
    }
    for (; j < m; ++j) ++hist[0][keys[j]];
    // 32-bit counts hold at most kStep increments each per pass: folded into the store.
    for (int64_t k = 0; k < width; ++k) {
      base[k] += static_cast<uint64_t>(hist[0][k]) + hist[1][k] + hist[2][k] + hist[3][k];
      hist[0][k] = hist[1][k] = hist[2][k] = hist[3][k] = 0;
    }
  }
}

void QuantileSketch::add_block(const double* x, size_t n) {
  if (n == 0) return;
  // Pass 1 (vectorised): the range of the magnitudes of each sign, the zeros, the values that
  // are not finite (they send the block through add(), which skips them).
  // Written with masks (all ones or zero) rather than conditions, so that GCC vectorises it: a
  // key that is not of the sign takes INT64_MAX for the smallest and 0 for the largest (keys of
  // nonzero magnitudes are >= 1, so a largest key of 0 means none of that sign).
  int64_t pos_lo = INT64_MAX, pos_hi = 0, neg_lo = INT64_MAX, neg_hi = 0;
  int64_t bad = 0, zeros = 0, plus_zeros = 0, minus_zeros = 0;
  int64_t lo_key = INT64_MAX, hi_key = INT64_MIN;
  for (size_t j = 0; j < n; ++j) {
    const int64_t bits = std::bit_cast<int64_t>(x[j]);
    const int64_t mag = (bits & INT64_MAX) >> kDropBits;
    const int64_t negative_sign = bits >> 63;                // -1 for a negative sign, else 0
    const int64_t zero = -static_cast<int64_t>(mag == 0);   // -1 for the zero bucket
    const int64_t exponent = bits & static_cast<int64_t>(kExponentMask);
    bad += static_cast<int64_t>(exponent == static_cast<int64_t>(kExponentMask));
    zeros -= zero;
    plus_zeros += static_cast<int64_t>(bits == 0);
    minus_zeros += static_cast<int64_t>(bits == INT64_MIN);
    const int64_t is_positive = ~(negative_sign | zero), is_negative = negative_sign & ~zero;
    const int64_t p_lo = mag | (~is_positive & INT64_MAX), n_lo = mag | (~is_negative & INT64_MAX);
    const int64_t p_hi = mag & is_positive, n_hi = mag & is_negative;
    // The value's order as an integer: IEEE-754 orders doubles of one sign like their magnitude
    // bits, so the bits with the sign applied order all finite doubles (+0 and -0 both 0).
    const int64_t ordered = ((bits & INT64_MAX) ^ negative_sign) - negative_sign;
    lo_key = ordered < lo_key ? ordered : lo_key;
    hi_key = ordered > hi_key ? ordered : hi_key;
    pos_lo = p_lo < pos_lo ? p_lo : pos_lo;
    pos_hi = p_hi > pos_hi ? p_hi : pos_hi;
    neg_lo = n_lo < neg_lo ? n_lo : neg_lo;
    neg_hi = n_hi > neg_hi ? n_hi : neg_hi;
  }
  if (pos_hi == 0) pos_hi = -1;  // none: as the stores' code below expects
  if (neg_hi == 0) neg_hi = -1;
  if (bad != 0) {
    for (size_t j = 0; j < n; ++j) add(x[j]);
    return;
  }
  // The extremes from their order keys; a zero extreme has the sign of the zeros present. With
  // both +0 and -0 in the block, the sequential scan of add() (v < lo ? v : lo keeps the first of
  // equal values) decides which: the block is scanned again in order.
  auto value_of = [&](int64_t key) {
    if (key > 0) return std::bit_cast<double>(key);
    if (key < 0) return -std::bit_cast<double>(-key);
    return plus_zeros > 0 ? 0.0 : -0.0;
  };
  double lo = value_of(lo_key), hi = value_of(hi_key);
  if (plus_zeros > 0 && minus_zeros > 0 && (lo_key == 0 || hi_key == 0)) {
    lo = hi = x[0];
    for (size_t j = 1; j < n; ++j) {
      lo = x[j] < lo ? x[j] : lo;
      hi = hi < x[j] ? x[j] : hi;
    }
  }
  zeros_ += static_cast<uint64_t>(zeros);
  if (pos_hi >= 0) positive_.cover(pos_lo, pos_hi);
  if (neg_hi >= 0) negative_.cover(neg_lo, neg_hi);
  // Pass 2: count. One sign without zeros (the usual output) goes straight to its store.
  if (neg_hi < 0 && zeros == 0) {
    positive_.count_magnitudes(x, n, std::max(pos_lo, positive_.lo), pos_hi);
  } else if (pos_hi < 0 && zeros == 0) {
    negative_.count_magnitudes(x, n, std::max(neg_lo, negative_.lo), neg_hi);
  } else if (pos_hi >= 0 || neg_hi >= 0) {
    for (size_t j = 0; j < n; ++j) {
      const uint64_t bits = std::bit_cast<uint64_t>(x[j]);
      const int64_t mag = static_cast<int64_t>((bits & ~kSignBit) >> kDropBits);
      if (mag == 0) continue;
      Store& s = (bits & kSignBit) ? negative_ : positive_;
      ++s.counts[static_cast<size_t>(std::max<int64_t>(mag, s.lo) - s.lo)];
    }
  }
  if (pos_hi >= 0) {
    positive_.counted(std::max(pos_lo, positive_.lo));
    positive_.counted(pos_hi);
  }
  if (neg_hi >= 0) {
    negative_.counted(std::max(neg_lo, negative_.lo));
    negative_.counted(neg_hi);
  }
  if (count_ == 0) {
    min_ = lo;
    max_ = hi;
  } else {
    min_ = std::min(min_, lo);
    max_ = std::max(max_, hi);
  }
  count_ += n;
}

void QuantileSketch::merge(const QuantileSketch& other) {
  if (other.count_ == 0) return;
  if (count_ == 0) {
    *this = other;
    return;
  }
  positive_.merge(other.positive_);
  negative_.merge(other.negative_);
  zeros_ += other.zeros_;
  count_ += other.count_;
  min_ = std::min(min_, other.min_);
  max_ = std::max(max_, other.max_);
}

void QuantileSketch::clear() {
  positive_.clear();
  negative_.clear();
  zeros_ = 0;
  count_ = 0;
  min_ = max_ = 0.0;
}

uint64_t QuantileSketch::count() const { return count_; }

double QuantileSketch::quantile(double q) const {
  if (!(q >= 0.0 && q <= 1.0)) {
    std::ostringstream msg;
    msg << "quantile q = " << q << ": must be in [0, 1]";
    throw InputError(msg.str());
  }
  if (count_ == 0) return 0.0;
  if (q == 0.0) return min_;
  if (q == 1.0) return max_;
  // Rank r = max(1, ceil(q n)), at most n.
  const double n = static_cast<double>(count_);
  return at_rank(std::min(count_, std::max<uint64_t>(1, static_cast<uint64_t>(std::ceil(q * n)))));
}

double QuantileSketch::at_rank(uint64_t rank) const {
  if (count_ == 0) return 0.0;
  rank = std::clamp<uint64_t>(rank, 1, count_);
  // Walk negatives (largest magnitude first), zeros, then positives. The result depends on the
  // counts only, so merged and concatenated sketches agree bitwise.
  uint64_t cumulative = 0;
  for (size_t i = negative_.counts.size(); i-- > 0;) {
    cumulative += negative_.counts[i];
    if (cumulative >= rank) {
      return std::clamp(-bucket_midpoint(negative_.lo + static_cast<int64_t>(i)), min_, max_);
    }
  }
  cumulative += zeros_;
  if (cumulative >= rank) return std::clamp(0.0, min_, max_);
  for (size_t i = 0; i < positive_.counts.size(); ++i) {
    cumulative += positive_.counts[i];
    if (cumulative >= rank) {
      return std::clamp(bucket_midpoint(positive_.lo + static_cast<int64_t>(i)), min_, max_);
    }
  }
  return max_;  // unreachable: the counts sum to count_ >= rank
}

// ---------------------------------------------------------------------------------------------
// Binomial intervals
// ---------------------------------------------------------------------------------------------
namespace {

// Clopper-Pearson: Boost.Math's ibeta_inv in double (errors still throw: they would be bugs).
using DoublePolicy = boost::math::policies::policy<boost::math::policies::promote_double<false>>;

void check_binomial(uint64_t successes, uint64_t n, double confidence, const char* what) {
  if (successes > n) {
    std::ostringstream msg;
    msg << what << ": successes = " << successes << " > n = " << n;
    throw InputError(msg.str());
  }
  if (!(confidence > 0.0 && confidence < 1.0)) {
    std::ostringstream msg;
    msg << what << ": confidence = " << confidence << ": must be in (0, 1)";
    throw InputError(msg.str());
  }
}

}  // namespace

// Wilson (1927): with p = k / n and z = Phi^-1(1 - alpha / 2),
// centre = (p + z^2 / (2n)) / (1 + z^2 / n),
// half = z / (1 + z^2 / n) sqrt(p (1 - p) / n + z^2 / (4 n^2)).
// The endpoints lie in [0, 1] analytically; std::clamp only removes rounding (~1e-17).
Interval wilson_interval(uint64_t successes, uint64_t n, double confidence) {
  check_binomial(successes, n, confidence, "wilson_interval");
  if (n == 0) return {0.0, 1.0};
  const double alpha = 1.0 - confidence;
  const double z = detail::normal_quantile(1.0 - alpha / 2.0);
  const double nn = static_cast<double>(n);
  const double p = static_cast<double>(successes) / nn;
  const double z2 = z * z;
  const double denom = 1.0 + z2 / nn;
  const double centre = (p + z2 / (2.0 * nn)) / denom;
  const double half = z / denom * std::sqrt(p * (1.0 - p) / nn + z2 / (4.0 * nn * nn));
  return {successes == 0 ? 0.0 : std::clamp(centre - half, 0.0, 1.0),
          successes == n ? 1.0 : std::clamp(centre + half, 0.0, 1.0)};
}

// Clopper & Pearson (1934): lo = B^-1(alpha / 2; k, n - k + 1) (0 when k = 0),
// hi = B^-1(1 - alpha / 2; k + 1, n - k) (1 when k = n), B^-1 the inverse regularised
// incomplete beta function; equivalently P(X >= k | lo) = P(X <= k | hi) = alpha / 2.
Interval clopper_pearson_interval(uint64_t successes, uint64_t n, double confidence) {
  check_binomial(successes, n, confidence, "clopper_pearson_interval");
  if (n == 0) return {0.0, 1.0};
  const double alpha = 1.0 - confidence;
  const double k = static_cast<double>(successes);
  const double nn = static_cast<double>(n);
  const double lo = successes == 0 ? 0.0 : boost::math::ibeta_inv(k, nn - k + 1.0, alpha / 2.0, DoublePolicy());
  const double hi =
      successes == n ? 1.0 : boost::math::ibeta_inv(k + 1.0, nn - k, 1.0 - alpha / 2.0, DoublePolicy());
  return {lo, hi};
}

// ---------------------------------------------------------------------------------------------
// Intervals of means and quantiles
// ---------------------------------------------------------------------------------------------

Interval t_interval(double mean, double std, uint64_t count, double confidence) {
  constexpr double kInf = std::numeric_limits<double>::infinity();
  if (count < 2) return {-kInf, kInf};
  const double nn = static_cast<double>(count);
  const boost::math::students_t_distribution<double, DoublePolicy> t(nn - 1.0);
  const double half = boost::math::quantile(t, 1.0 - (1.0 - confidence) / 2.0) * std / std::sqrt(nn);
  return {mean - half, mean + half};
}

Interval mean_interval(const Moments& m, double confidence) {
  if (m.count < 2) return {m.mean, m.mean};  // results files hold no infinities: see the header
  return t_interval(m.mean, m.std(), m.count, confidence);
}

// P(B <= k) = I_{1-p}(n - k, k + 1) = 1 - I_p(k + 1, n - k) (the regularised incomplete beta).
double binomial_cdf(int64_t k, uint64_t n, double p) {
  if (k < 0) return 0.0;
  if (static_cast<uint64_t>(k) >= n) return 1.0;
  if (p <= 0.0) return 1.0;
  if (p >= 1.0) return 0.0;
  const double kk = static_cast<double>(k);
  return boost::math::ibetac(kk + 1.0, static_cast<double>(n) - kk, p, DoublePolicy());
}

RankInterval quantile_rank_interval(uint64_t n, double q, double confidence) {
  const double tail = (1.0 - confidence) / 2.0;
  const double nn = static_cast<double>(n);
  // Start both searches at the normal approximation n q -+ z sqrt(n q (1 - q)), then step to
  // the exact ranks (a few steps: the approximation is within a few ranks).
  const double z = detail::normal_quantile(1.0 - tail);
  const double sd = std::sqrt(nn * q * (1.0 - q));
  auto clamp_rank = [&](double r) {
    return static_cast<int64_t>(std::clamp(std::floor(r), 0.0, nn + 1.0));
  };
  // lo: the largest l in [0, n] with P(B <= l - 1) <= tail.
  int64_t lo = clamp_rank(nn * q - z * sd);
  while (lo > 0 && binomial_cdf(lo - 1, n, q) > tail) --lo;
  while (lo < static_cast<int64_t>(n) && binomial_cdf(lo, n, q) <= tail) ++lo;
  // hi: the smallest u in [1, n + 1] with P(B <= u - 1) >= 1 - tail.
  int64_t hi = std::max<int64_t>(1, clamp_rank(nn * q + z * sd + 1.0));
  while (hi <= static_cast<int64_t>(n) && binomial_cdf(hi - 1, n, q) < 1.0 - tail) ++hi;
  while (hi > 1 && binomial_cdf(hi - 2, n, q) >= 1.0 - tail) --hi;
  return {static_cast<uint64_t>(lo), static_cast<uint64_t>(hi)};
}

Interval quantile_interval(const QuantileSketch& sketch, double q, double confidence) {
  const uint64_t n = sketch.count();
  if (n == 0) return {0.0, 0.0};
  const RankInterval r = quantile_rank_interval(n, q, confidence);
  return {sketch.at_rank(std::max<uint64_t>(r.lo, 1)), sketch.at_rank(std::min(r.hi, n))};
}

}  // namespace h2vtol
