// The counter-based generator of the samplers (numerics/philox.hpp, engine/uq/sampler.cpp):
// Philox4x32 known answers, a statistical battery on the Monte Carlo uniforms, the block API
// (Sampler::uniforms_block, StudySampler::draw_block) bit-identical to the per-sample one, and
// a run's samples the same at 1 and 2 threads. Every test draws from fixed seeds, so its outcome
// is deterministic; each critical value is derived in a comment.
#include <gtest/gtest.h>
#include <hdf5.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <string>
#include <vector>

#include "h2vtol/engine/evaluation/study_sampler.hpp"
#include "h2vtol/engine/exec/run.hpp"
#include "h2vtol/engine/io/results_file.hpp"
#include "h2vtol/engine/study/study.hpp"
#include "h2vtol/engine/uq/copula.hpp"
#include "h2vtol/engine/uq/sampler.hpp"
#include "h2vtol/numerics/philox.hpp"

namespace h2vtol {
namespace {

// --- Philox4x32 known answers ---------------------------------------------------------------

struct Kat {
  std::array<uint32_t, 4> counter;
  std::array<uint32_t, 2> key;
  std::array<uint32_t, 4> expected;
};

// Random123 (D. E. Shaw Research), tests/kat_vectors, the "philox4x32 10" and "philox4x32 7"
// lines (columns: counter, key, expected): counter and key all zeros, all ones, and the hex
// digits of pi (243f6a88 85a308d3 13198a2e 03707344 | a4093822 299f31d0).
TEST(Philox, Philox4x32_10MatchesRandom123KnownAnswers) {
  const Kat kats[] = {
      {{0, 0, 0, 0}, {0, 0}, {0x6627e8d5, 0xe169c58d, 0xbc57ac4c, 0x9b00dbd8}},
      {{0xffffffff, 0xffffffff, 0xffffffff, 0xffffffff}, {0xffffffff, 0xffffffff},
       {0x408f276d, 0x41c83b0e, 0xa20bc7c6, 0x6d5451fd}},
      {{0x243f6a88, 0x85a308d3, 0x13198a2e, 0x03707344}, {0xa4093822, 0x299f31d0},
       {0xd16cfe09, 0x94fdcceb, 0x5001e420, 0x24126ea1}},
  };
  for (const Kat& k : kats) EXPECT_EQ(philox4x32_10(k.counter, k.key), k.expected);
}

TEST(Philox, Philox4x32_7MatchesRandom123KnownAnswers) {
  const Kat kats[] = {
      {{0, 0, 0, 0}, {0, 0}, {0x5f6fb709, 0x0d893f64, 0x4f121f81, 0x4f730a48}},
      {{0xffffffff, 0xffffffff, 0xffffffff, 0xffffffff}, {0xffffffff, 0xffffffff},
       {0x5207ddc2, 0x45165e59, 0x4d8ee751, 0x8c52f662}},
      {{0x243f6a88, 0x85a308d3, 0x13198a2e, 0x03707344}, {0xa4093822, 0x299f31d0},
       {0x4dfccaba, 0x190a87f0, 0xc47362ba, 0xb6b5242a}},
  };
  for (const Kat& k : kats) {
    const Philox4x32Block r = philox4x32<7>({k.counter[0], k.counter[1], k.counter[2], k.counter[3]},
                                            k.key[0], k.key[1]);
    EXPECT_EQ((std::array<uint32_t, 4>{r.w0, r.w1, r.w2, r.w3}), k.expected);
  }
}

TEST(Philox, WideFormIsPhilox4x32_10) {
  // philox4x32_10_wide (64-bit lanes, garbage high halves) against philox4x32<10>: the three
  // known answers, then 10^5 counters and keys from a Weyl sequence (every bit pattern class).
  EXPECT_EQ(philox4x32_10_wide({0, 0, 0, 0}, 0, 0).w0, 0x6627e8d5u);
  const Philox4x32Block pi = philox4x32_10_wide({0x243f6a88, 0x85a308d3, 0x13198a2e, 0x03707344},
                                                0xa4093822, 0x299f31d0);
  EXPECT_EQ((std::array<uint32_t, 4>{pi.w0, pi.w1, pi.w2, pi.w3}),
            (std::array<uint32_t, 4>{0xd16cfe09, 0x94fdcceb, 0x5001e420, 0x24126ea1}));
  uint64_t x = 0;
  for (int k = 0; k < 100000; ++k) {
    x += 0x9e3779b97f4a7c15ULL;
    const uint64_t y = x * 0xbf58476d1ce4e5b9ULL;
    const Philox4x32Block c{static_cast<uint32_t>(x), static_cast<uint32_t>(x >> 32),
                            static_cast<uint32_t>(y), static_cast<uint32_t>(y >> 32)};
    const uint32_t k0 = static_cast<uint32_t>(y >> 16), k1 = static_cast<uint32_t>(x >> 16);
    const Philox4x32Block a = philox4x32<10>(c, k0, k1), b = philox4x32_10_wide(c, k0, k1);
    ASSERT_TRUE(a.w0 == b.w0 && a.w1 == b.w1 && a.w2 == b.w2 && a.w3 == b.w3) << "counter " << k;
  }
}

TEST(Philox, Unit53IsTheIntegerFormula) {
  // ((a >> 5) 2^26 + (b >> 6)) 2^-53, at the ends and at pseudo-random words.
  auto integer_formula = [](uint32_t a, uint32_t b) {
    return static_cast<double>((uint64_t{a >> 5} << 26) | (b >> 6)) * 0x1p-53;
  };
  EXPECT_EQ(philox_unit53(0, 0), 0.0);
  EXPECT_EQ(philox_unit53(0xffffffffu, 0xffffffffu), 1.0 - 0x1p-53);  // (2^53 - 1) 2^-53
  EXPECT_EQ(philox_unit53(0, 0x40u), 0x1p-53);                      // b >> 6 = 1
  for (uint32_t i = 0; i < 100000; ++i) {
    const std::array<uint32_t, 4> w = philox4x32_10({i, 0, 0, 0}, {7, 9});
    ASSERT_EQ(philox_unit53(w[0], w[1]), integer_formula(w[0], w[1]));
    ASSERT_EQ(philox_unit53(w[2], w[3]), integer_formula(w[2], w[3]));
  }
}

TEST(Philox, MonteCarloUniformIsPhiloxOfTheDocumentedCounter) {
  // Sampler::uniforms (sampler.hpp): dimension d of sample i under seed s is the 53-bit
  // uniform of the words (2k: w0, w1; 2k + 1: w2, w3), k = d / 2, of Philox4x32-10 of the
  // counter (i low 32, i high 32, k, stream 1) and the key (s low 32, s high 32), kept inside
  // [2^-53, 1 - 2^-53].
  const uint64_t seed = 0x0123456789abcdefULL;
  const Sampler s(SamplerKind::monte_carlo, seed, 1000, 5, 1);
  for (uint64_t i : {uint64_t{0}, uint64_t{1}, uint64_t{999}, (uint64_t{7} << 32) + 5}) {
    double u[5];
    s.uniforms(i, u);
    for (int d = 0; d < 5; ++d) {
      const std::array<uint32_t, 4> w = philox4x32_10(
          {static_cast<uint32_t>(i), static_cast<uint32_t>(i >> 32), static_cast<uint32_t>(d / 2), 1u},
          {static_cast<uint32_t>(seed), static_cast<uint32_t>(seed >> 32)});
      const double expected = d % 2 == 0 ? philox_unit53(w[0], w[1]) : philox_unit53(w[2], w[3]);
      EXPECT_EQ(u[d], std::clamp(expected, 0x1p-53, 1.0 - 0x1p-53)) << "sample " << i << " dimension " << d;
    }
  }
}

// --- A statistical battery on the Monte Carlo uniforms --------------------------------------
//
// 125 000 samples x 8 dimensions = 10^6 uniforms of seed 20261214 (baseline.toml's). Critical
// values at a tail probability of 1e-4: for chi-square with k degrees of freedom the
// Wilson-Hilferty approximation chi2_p = k (1 - 2 / (9k) +- z sqrt(2 / (9k)))^3, z = 3.7190
// (the standard normal 1 - 1e-4 quantile), accurate to well under 1 % at k ~ 1000.

constexpr uint64_t kBatterySamples = 125000;
constexpr int kBatteryDims = 8;

const std::vector<double>& battery_block() {
  static const std::vector<double> u = [] {
    const Sampler s(SamplerKind::monte_carlo, 20261214, kBatterySamples, kBatteryDims, 1);
    std::vector<double> block(kBatterySamples * kBatteryDims);
    s.uniforms_block(0, kBatterySamples, block.data(), kBatterySamples);
    return block;
  }();
  return u;
}
// Dimension d of sample i.
double battery(int d, uint64_t i) { return battery_block()[static_cast<size_t>(d) * kBatterySamples + i]; }

TEST(CounterRng, EveryUniformIsInsideTheOpenUnitInterval) {
  for (double x : battery_block()) {
    ASSERT_GE(x, 0x1p-53);
    ASSERT_LE(x, 1.0 - 0x1p-53);
  }
}

TEST(CounterRng, ChiSquareOnAThousandBins) {
  // 10^6 uniforms in 1000 equal bins, 1000 expected in each: X^2 = sum (O - E)^2 / E is
  // chi-square on 999 degrees of freedom, inside [841.2, 1173.9] with probability 1 - 2e-4
  // (Wilson-Hilferty, above). Also each dimension alone (125 000 in 1000 bins, E = 125).
  const std::vector<double>& u = battery_block();
  auto chi2 = [](const double* x, size_t n) {
    std::vector<double> bins(1000, 0.0);
    for (size_t k = 0; k < n; ++k) bins[static_cast<size_t>(x[k] * 1000.0)] += 1.0;
    const double e = static_cast<double>(n) / 1000.0;
    double s = 0.0;
    for (double o : bins) s += (o - e) * (o - e) / e;
    return s;
  };
  const double all = chi2(u.data(), u.size());
  EXPECT_GT(all, 841.2);
  EXPECT_LT(all, 1173.9);
  RecordProperty("chi2_1000_bins", std::to_string(all));
  for (int d = 0; d < kBatteryDims; ++d) {
    const double x = chi2(u.data() + static_cast<size_t>(d) * kBatterySamples, kBatterySamples);
    // 8 tests: probability 1.6e-3 that any one leaves [841.2, 1173.9] by chance.
    EXPECT_GT(x, 841.2) << "dimension " << d;
    EXPECT_LT(x, 1173.9) << "dimension " << d;
  }
}

TEST(CounterRng, KolmogorovSmirnov) {
  // D = sup |F_n(x) - x| over the 10^6 sorted uniforms; sqrt(n) D is asymptotically
  // Kolmogorov-distributed, P(K > x) ~ 2 exp(-2 x^2), so P(K > 2.2253) = 1e-4
  // (x = sqrt(ln(2e4) / 2)).
  std::vector<double> x = battery_block();
  std::sort(x.begin(), x.end());
  const double n = static_cast<double>(x.size());
  double d = 0.0;
  for (size_t k = 0; k < x.size(); ++k) {
    d = std::max({d, static_cast<double>(k + 1) / n - x[k], x[k] - static_cast<double>(k) / n});
  }
  EXPECT_LT(std::sqrt(n) * d, 2.2253);
  RecordProperty("ks_sqrt_n_d", std::to_string(std::sqrt(n) * d));
}

// Pearson correlation of n pairs (x(k), y(k)).
template <class X, class Y>
double correlation(size_t n, X x, Y y) {
  double mx = 0, my = 0;
  for (size_t k = 0; k < n; ++k) {
    mx += x(k);
    my += y(k);
  }
  mx /= static_cast<double>(n);
  my /= static_cast<double>(n);
  double sxy = 0, sxx = 0, syy = 0;
  for (size_t k = 0; k < n; ++k) {
    sxy += (x(k) - mx) * (y(k) - my);
    sxx += (x(k) - mx) * (x(k) - mx);
    syy += (y(k) - my) * (y(k) - my);
  }
  return sxy / std::sqrt(sxx * syy);
}

TEST(CounterRng, NoSerialCorrelationAcrossSamplesOrDimensions) {
  // The sample correlation of n independent pairs has sd 1 / sqrt(n) (n = 124 999 consecutive
  // index pairs: 0.0028; n = 125 000 dimension pairs: 0.0028); each must lie within 5 sd of 0.
  // Consecutive indices differ in the counter's first word only; dimensions 2k, 2k + 1 share a
  // Philox call (different words), 2k + 1, 2k + 2 differ in the third counter word.
  const size_t n = kBatterySamples;
  const double limit = 5.0 / std::sqrt(static_cast<double>(n - 1));
  for (int d = 0; d < kBatteryDims; ++d) {
    const double r = correlation(n - 1, [&](size_t k) { return battery(d, k); },
                                 [&](size_t k) { return battery(d, k + 1); });
    EXPECT_LT(std::abs(r), limit) << "dimension " << d << ", samples i and i + 1";
  }
  for (int d = 0; d + 1 < kBatteryDims; ++d) {
    const double r = correlation(n, [&](size_t k) { return battery(d, k); },
                                 [&](size_t k) { return battery(d + 1, k); });
    EXPECT_LT(std::abs(r), limit) << "dimensions " << d << " and " << d + 1;
  }
}

TEST(CounterRng, PairsChiSquareOnA32By32Grid) {
  // Non-overlapping pairs (u_{2m}, u_{2m+1}) of consecutive sample indices, and the pairs
  // (u_d, u_{d+1}) of one sample, in 32 x 32 equal cells: X^2 on 1023 degrees of freedom,
  // inside [863.2, 1199.9] with probability 1 - 2e-4 (Wilson-Hilferty, above).
  auto chi2 = [](size_t n, auto x, auto y) {
    std::vector<double> cells(1024, 0.0);
    for (size_t k = 0; k < n; ++k) {
      cells[static_cast<size_t>(x(k) * 32.0) * 32 + static_cast<size_t>(y(k) * 32.0)] += 1.0;
    }
    const double e = static_cast<double>(n) / 1024.0;
    double s = 0.0;
    for (double o : cells) s += (o - e) * (o - e) / e;
    return s;
  };
  // 8 dimensions x 62 500 index pairs = 500 000 pairs, 488 per cell.
  std::vector<double> xs, ys;
  for (int d = 0; d < kBatteryDims; ++d) {
    for (uint64_t m = 0; 2 * m + 1 < kBatterySamples; ++m) {
      xs.push_back(battery(d, 2 * m));
      ys.push_back(battery(d, 2 * m + 1));
    }
  }
  const double across = chi2(xs.size(), [&](size_t k) { return xs[k]; }, [&](size_t k) { return ys[k]; });
  EXPECT_GT(across, 863.2);
  EXPECT_LT(across, 1199.9);
  // Dimensions (0, 1), (2, 3), ... share a Philox call; (1, 2), (3, 4), ... do not: 4 and 3
  // pairs of 125 000 samples each, 122 per cell.
  for (int d = 0; d + 1 < kBatteryDims; ++d) {
    const double within = chi2(kBatterySamples, [&](size_t k) { return battery(d, k); },
                               [&](size_t k) { return battery(d + 1, k); });
    EXPECT_GT(within, 863.2) << "dimensions " << d << ", " << d + 1;
    EXPECT_LT(within, 1199.9) << "dimensions " << d << ", " << d + 1;
  }
  RecordProperty("pairs_chi2_across_samples", std::to_string(across));
}

TEST(CounterRng, EachOfThe53BitsIsSetHalfTheTime) {
  // u 2^53 is the 53-bit integer (exact: every u is a multiple of 2^-53; the clamp to 2^-53 is
  // hit with probability 2^-53). Bit b is set in binomial(10^6, 1/2) of them: mean 500 000, sd
  // sqrt(10^6) / 2 = 500; within 5 sd (probability 5.7e-7 each to leave, 3e-5 for all 53).
  std::array<double, 53> set{};
  for (double x : battery_block()) {
    const uint64_t v = static_cast<uint64_t>(std::ldexp(x, 53));
    for (int b = 0; b < 53; ++b) set[static_cast<size_t>(b)] += static_cast<double>((v >> b) & 1u);
  }
  const double n = static_cast<double>(battery_block().size());
  for (int b = 0; b < 53; ++b) {
    EXPECT_NEAR(set[static_cast<size_t>(b)], n / 2.0, 5.0 * std::sqrt(n) / 2.0) << "bit " << b;
  }
}

// --- The block API --------------------------------------------------------------------------

// uniforms_block(first, n, u, stride) against uniforms(first + j) for each j, bit for bit, with
// a padded stride whose padding must stay untouched.
void expect_block_matches(const Sampler& s, uint64_t first, uint64_t n, const std::string& what) {
  const int dims = s.dimensions();
  const size_t stride = static_cast<size_t>(n) + 3;
  constexpr double kPad = -7.0;
  std::vector<double> block(stride * static_cast<size_t>(dims), kPad);
  s.uniforms_block(first, n, block.data(), stride);
  std::vector<double> u(static_cast<size_t>(dims));
  for (uint64_t j = 0; j < n; ++j) {
    s.uniforms(first + j, u.data());
    for (int d = 0; d < dims; ++d) {
      const double b = block[static_cast<size_t>(d) * stride + j];
      // Bit for bit: compare the representations.
      ASSERT_EQ(std::memcmp(&b, &u[static_cast<size_t>(d)], sizeof(double)), 0)
          << what << ": first " << first << " n " << n << " sample " << first + j << " dimension " << d
          << ": block " << b << ", per sample " << u[static_cast<size_t>(d)];
    }
  }
  for (int d = 0; d < dims; ++d) {
    for (size_t j = static_cast<size_t>(n); j < stride; ++j) {
      ASSERT_EQ(block[static_cast<size_t>(d) * stride + j], kPad) << what << ": padding overwritten";
    }
  }
}

TEST(SamplerBlock, UniformsBlockIsBitIdenticalToUniforms) {
  // N = 16 384 samples in R = 8 replicates (Latin hypercube strata of 2048); 5 dimensions (an
  // odd count: the last Philox call's second uniform unused) and 8; independent and with a
  // Gaussian copula on dimensions {0, 2, 3} (Iman-Conover for the Latin hypercube).
  constexpr uint64_t kN = 16384, kR = 8;
  Eigen::MatrixXd c = Eigen::MatrixXd::Identity(3, 3);
  c(0, 1) = c(1, 0) = spearman_to_pearson(0.6);
  c(0, 2) = c(2, 0) = spearman_to_pearson(-0.3);
  c(1, 2) = c(2, 1) = spearman_to_pearson(0.2);
  const std::vector<std::pair<uint64_t, uint64_t>> blocks = {
      {0, 1}, {0, 7}, {0, 1000}, {0, 4096}, {3, 1}, {5, 7}, {1001, 1000}, {777, 4096}, {kN - 7, 7}};
  for (SamplerKind kind : {SamplerKind::monte_carlo, SamplerKind::latin_hypercube, SamplerKind::sobol}) {
    for (int dims : {5, 8}) {
      for (bool correlated : {false, true}) {
        const Sampler s(kind, 99, kN, dims, kR, correlated ? GaussianCopula({0, 2, 3}, c) : GaussianCopula());
        const std::string what = "kind " + std::to_string(static_cast<int>(kind)) + ", " +
                                 std::to_string(dims) + " dimensions" + (correlated ? ", correlated" : "");
        for (const auto& [first, n] : blocks) expect_block_matches(s, first, n, what);
      }
    }
  }
}

TEST(SamplerBlock, MonteCarloBlockAcrossThe32BitWrapOfTheIndex) {
  // Indices 2^32 - 5 .. 2^32 + 994: the counter's low word wraps and its high word steps inside
  // the block (uniforms_block splits it there); and far indices, 2^40 + 3.
  const Sampler s(SamplerKind::monte_carlo, 4, 1000, 7, 1);
  expect_block_matches(s, (uint64_t{1} << 32) - 5, 1000, "monte_carlo at the wrap");
  expect_block_matches(s, (uint64_t{1} << 40) + 3, 4096, "monte_carlo at 2^40");
}

TEST(SamplerBlock, LatinHypercubeBlockWithManyReplicatesAndOddStrata) {
  // The vectorised Latin hypercube block (Sampler::latin_hypercube_block): replicates whose
  // (replicate, dimension) Feistel keys are too many to keep (2^18 x 5 > 2^20: computed per
  // point), strata counts just above a power of two (most first Feistel passes land at or above
  // n and walk on), a single stratum, and blocks longer than its 512-sample chunks.
  expect_block_matches(Sampler(SamplerKind::latin_hypercube, 21, uint64_t{1} << 19, 5, uint64_t{1} << 18),
                       12345, 3000, "latin_hypercube, 2^18 replicates");
  expect_block_matches(Sampler(SamplerKind::latin_hypercube, 22, 1025 * 3, 7, 3), 0, 1025 * 3,
                       "latin_hypercube, 1025 strata");
  expect_block_matches(Sampler(SamplerKind::latin_hypercube, 23, 1, 3, 1), 0, 1,
                       "latin_hypercube, 1 stratum");
  expect_block_matches(Sampler(SamplerKind::latin_hypercube, 24, 100000, 11, 8), 51234, 4096,
                       "latin_hypercube, 11 dimensions");
}

TEST(SamplerBlock, SobolBlocksReadInAnyOrderMatch) {
  // The Sobol block reads sequence points one after the other from its thread's engine, which
  // an earlier block or sample left anywhere: blocks drawn backwards, overlapping and after
  // single samples must still match uniforms(). R = 1 (consecutive samples are consecutive
  // points) and R = 3.
  for (uint64_t r : {uint64_t{1}, uint64_t{3}}) {
    const Sampler s(SamplerKind::sobol, 17, 1 << 14, 6, r);
    double u[6];
    for (uint64_t first : {9000u, 4000u, 4100u, 0u, 1u, 2u}) {
      s.uniforms(first + 50, u);
      expect_block_matches(s, first, 300, "sobol R = " + std::to_string(r));
    }
  }
}

Study correlated_study(const char* sampler) {
  return parse_study(std::string("[study]\nname = \"t\"\nkind = \"reliability\"\nsampler = \"") + sampler +
                         "\"\n"
                         "[fuel_cell]\nefficiency = { dist = \"uniform\", min = 0.5, max = 0.6 }\n"
                         "[rotor]\nfigure_of_merit = { dist = \"truncated_normal\", mean = 0.74, std = 0.02, "
                         "min = 0.66, max = 0.80 }\n"
                         "[airframe]\nmass_kg = { dist = \"triangular\", min = 1.8, mode = 2.0, max = 2.4 }\n"
                         "[wind]\nspeed_m_s = { dist = \"weibull\", shape = 2.0, scale = 4.0 }\n"
                         "[[correlation]]\nfields = [\"fuel_cell.efficiency\", \"rotor.figure_of_merit\"]\n"
                         "rank = 0.6\n",
                     "block.toml");
}

TEST(SamplerBlock, DrawBlockIsBitIdenticalToDraw) {
  for (const char* sampler : {"monte_carlo", "latin_hypercube", "sobol"}) {
    const Study study = correlated_study(sampler);
    std::vector<int> all;
    for (size_t k = 0; k < study.sampled.size(); ++k) all.push_back(static_cast<int>(k));
    const StudySampler s(study, all, 8000, 31);
    const size_t dims = all.size();
    for (const auto& [first, n] : std::vector<std::pair<uint64_t, uint64_t>>{{0, 1}, {13, 7}, {100, 1000}, {3001, 4096}}) {
      const size_t stride = static_cast<size_t>(n) + 1;
      std::vector<double> block(stride * dims);
      s.draw_block(first, n, block.data(), stride);
      std::vector<double> v(dims);
      for (uint64_t j = 0; j < n; ++j) {
        s.draw(first + j, v.data());
        for (size_t k = 0; k < dims; ++k) {
          const double b = block[k * stride + j];
          ASSERT_EQ(std::memcmp(&b, &v[k], sizeof(double)), 0)
              << sampler << ": sample " << first + j << " field " << k << ": " << b << " vs " << v[k];
        }
      }
    }
  }
}

// --- A run's samples at 1 and 2 threads -----------------------------------------------------

std::vector<double> read_doubles(const std::string& file, const std::string& path) {
  const hid_t f = H5Fopen(file.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  EXPECT_GE(f, 0) << file;
  const hid_t d = H5Dopen2(f, path.c_str(), H5P_DEFAULT);
  EXPECT_GE(d, 0) << path;
  const hid_t space = H5Dget_space(d);
  std::vector<double> out(static_cast<size_t>(H5Sget_simple_extent_npoints(space)));
  H5Dread(d, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, out.data());
  H5Sclose(space);
  H5Dclose(d);
  H5Fclose(f);
  return out;
}

TEST(CounterRng, RunSamplesAreTheSameAtOneAndTwoThreadsAndEqualTheBlockDraw) {
  // baseline.toml (monte_carlo, correlated fields) and the same under sobol: the /inputs of a
  // 3000-sample run at 1 thread (chunk 1000) and at 2 (chunk 777) are equal, and equal to
  // StudySampler::draw_block over all 3000 samples with the run's seed.
  for (const char* sampler : {"monte_carlo", "sobol"}) {
    const Study s = load_study(std::string(H2VTOL_SOURCE_DIR) + "/studies/baseline.toml",
                               {Override{"study.sampler", sampler}});
    const std::string a = (std::filesystem::path(::testing::TempDir()) / "h2vtol_crng_a.h5").string();
    const std::string b = (std::filesystem::path(::testing::TempDir()) / "h2vtol_crng_b.h5").string();
    std::filesystem::remove(a);
    std::filesystem::remove(b);
    RunOptions o1;
    o1.samples = 3000;
    o1.threads = 1;
    o1.chunk = 1000;
    RunOptions o2 = o1;
    o2.threads = 2;
    o2.chunk = 777;
    const RunResult ra = run_study_to_file(s, o1, a);
    run_study_to_file(s, o2, b);
    std::vector<int> all;
    for (size_t k = 0; k < s.sampled.size(); ++k) all.push_back(static_cast<int>(k));
    const StudySampler drawn(s, all, o1.samples, ra.seed);
    std::vector<double> block(all.size() * o1.samples);
    drawn.draw_block(0, o1.samples, block.data(), o1.samples);
    for (size_t k = 0; k < s.sampled.size(); ++k) {
      const std::string path = "/inputs/" + s.sampled[k].path;
      const std::vector<double> xa = read_doubles(a, path);
      EXPECT_EQ(xa, read_doubles(b, path)) << sampler << " " << path;
      ASSERT_EQ(xa.size(), o1.samples);
      EXPECT_TRUE(std::equal(xa.begin(), xa.end(), block.begin() + static_cast<std::ptrdiff_t>(k * o1.samples)))
          << sampler << " " << path;
    }
  }
}

}  // namespace
}  // namespace h2vtol
