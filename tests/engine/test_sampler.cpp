// Samplers (engine/uq/sampler.hpp): scrambled Sobol nets, unbiasedness, randomised-QMC variance,
// replicate Student t intervals, Iman-Conover Latin hypercubes, 53-bit uniforms, bad input.
// Every test draws from fixed seeds, so its outcome is deterministic; each tolerance is stated
// with the formula it comes from.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <string>
#include <vector>

#include "h2vtol/engine/evaluation/study_sampler.hpp"
#include "h2vtol/engine/study/study.hpp"
#include "h2vtol/engine/uq/copula.hpp"
#include "h2vtol/engine/uq/iman_conover.hpp"
#include "h2vtol/engine/uq/sampler.hpp"
#include "h2vtol/models/error.hpp"

namespace h2vtol {
namespace {

// f(u) = prod_d (1 + (u_d - 1/2)): E f = prod_d E(1 + (u_d - 1/2)) = 1 for independent uniform
// u_d; Var f = (1 + 1/12)^D - 1 (E(1 + (u - 1/2))^2 = 1 + 1/12). Smooth, with all interactions.
double product_integrand(const double* u, int d) {
  double f = 1.0;
  for (int k = 0; k < d; ++k) f *= 1.0 + (u[k] - 0.5);
  return f;
}

struct Estimate {
  double mean = 0;                       // over all N samples
  std::vector<double> replicate_means;   // over the samples i with i % R == r
};

Estimate estimate(const Sampler& s, uint64_t n) {
  const int d = s.dimensions();
  const uint64_t r = s.replicates();
  std::vector<double> u(static_cast<size_t>(d));
  std::vector<double> sum(r, 0.0);
  std::vector<uint64_t> count(r, 0);
  double total = 0.0;
  for (uint64_t i = 0; i < n; ++i) {
    s.uniforms(i, u.data());
    const double f = product_integrand(u.data(), d);
    total += f;
    sum[i % r] += f;
    ++count[i % r];
  }
  Estimate e;
  e.mean = total / static_cast<double>(n);
  for (uint64_t k = 0; k < r; ++k) e.replicate_means.push_back(sum[k] / static_cast<double>(count[k]));
  return e;
}

double variance(const std::vector<double>& x) {
  const double m = std::accumulate(x.begin(), x.end(), 0.0) / static_cast<double>(x.size());
  double s = 0.0;
  for (double v : x) s += (v - m) * (v - m);
  return s / static_cast<double>(x.size() - 1);
}

// Pearson correlation of two columns.
double pearson(const std::vector<double>& x, const std::vector<double>& y) {
  const double n = static_cast<double>(x.size());
  const double mx = std::accumulate(x.begin(), x.end(), 0.0) / n;
  const double my = std::accumulate(y.begin(), y.end(), 0.0) / n;
  double sxy = 0, sxx = 0, syy = 0;
  for (size_t k = 0; k < x.size(); ++k) {
    sxy += (x[k] - mx) * (y[k] - my);
    sxx += (x[k] - mx) * (x[k] - mx);
    syy += (y[k] - my) * (y[k] - my);
  }
  return sxy / std::sqrt(sxx * syy);
}

TEST(Sampler, ScrambledSobolReplicatesAreNetsInEveryDimension) {
  // Each replicate's first 2^m points (the first R 2^m samples) of a scrambled Sobol sequence
  // whose sample 0 is the sequence's first point: every 1-D projection of a (t, m, s)-net in
  // base 2 hits each of the 2^m strata [k / 2^m, (k + 1) / 2^m) exactly once, and Owen
  // scrambling maps strata onto strata.
  constexpr int kDims = 10;
  constexpr uint64_t kR = 8;
  for (uint64_t seed : {1u, 77u}) {
    const Sampler s(SamplerKind::sobol, seed, kR << 10, kDims, kR);
    ASSERT_EQ(s.replicates(), kR);
    std::vector<double> points((kR << 10) * kDims);
    for (uint64_t i = 0; i < (kR << 10); ++i) s.uniforms(i, points.data() + i * kDims);
    for (int m = 1; m <= 10; ++m) {
      const uint64_t strata = uint64_t{1} << m;
      for (uint64_t r = 0; r < kR; ++r) {
        for (int d = 0; d < kDims; ++d) {
          std::vector<int> hits(strata, 0);
          for (uint64_t j = 0; j < strata; ++j) {
            const double u = points[(j * kR + r) * kDims + static_cast<uint64_t>(d)];
            ++hits[static_cast<size_t>(std::floor(u * static_cast<double>(strata)))];
          }
          for (uint64_t k = 0; k < strata; ++k) {
            ASSERT_EQ(hits[k], 1) << "seed " << seed << " m " << m << " replicate " << r
                                  << " dimension " << d << " stratum " << k;
          }
        }
      }
    }
  }
}

TEST(Sampler, SobolPointDependsOnlyOnSeedAndIndex) {
  // Not on N (Sobol's points are a prefix of one sequence) nor on the drawing order.
  const Sampler a(SamplerKind::sobol, 5, 1000, 4, 8), b(SamplerKind::sobol, 5, 64000, 4, 8);
  double ua[4], ub[4], uc[4];
  a.uniforms(999, ua);
  a.uniforms(3, uc);
  b.uniforms(999, ub);
  for (int d = 0; d < 4; ++d) EXPECT_EQ(ua[d], ub[d]);
  EXPECT_NE(ua[0], uc[0]);
  const Sampler c(SamplerKind::sobol, 6, 1000, 4, 8);
  c.uniforms(999, uc);
  EXPECT_NE(ua[0], uc[0]);
}

TEST(Sampler, ReplicateCounts) {
  EXPECT_EQ(Sampler(SamplerKind::monte_carlo, 1, 100, 3, 8).replicates(), 1u);
  EXPECT_EQ(Sampler(SamplerKind::sobol, 1, 100, 3, 8).replicates(), 8u);
  EXPECT_EQ(Sampler(SamplerKind::sobol, 1, 5, 3, 8).replicates(), 5u);  // none left empty
  EXPECT_EQ(Sampler(SamplerKind::latin_hypercube, 1, 96, 3, 8).replicates(), 8u);
}

TEST(Sampler, EstimatesAreUnbiasedAcrossSeeds) {
  // The mean over 200 seeds of the N = 256 estimate of E f = 1 (5 dimensions): each estimate is
  // unbiased, so the mean of 200 lies within 4 of its standard errors sd / sqrt(200), sd the
  // spread of the 200 estimates.
  constexpr int kSeeds = 200;
  for (SamplerKind kind : {SamplerKind::monte_carlo, SamplerKind::latin_hypercube, SamplerKind::sobol}) {
    std::vector<double> est;
    for (int seed = 1; seed <= kSeeds; ++seed) {
      const Sampler s(kind, static_cast<uint64_t>(seed), 256, 5, 8);
      est.push_back(estimate(s, 256).mean);
    }
    const double mean = std::accumulate(est.begin(), est.end(), 0.0) / kSeeds;
    const double se = std::sqrt(variance(est) / kSeeds);
    EXPECT_NEAR(mean, 1.0, 4.0 * se) << "sampler " << static_cast<int>(kind) << " se " << se;
    EXPECT_GT(se, 0.0);
  }
}

TEST(Sampler, RandomisedQuasiMonteCarloBeatsMonteCarloOnASmoothIntegrand) {
  // Variance over 60 seeds of the N = 1024 estimate of E f (5 dimensions). Monte Carlo:
  // Var f / N = ((13/12)^5 - 1) / 1024 = 4.8e-4. Latin hypercube removes the additive part
  // sum_d (u_d - 1/2), variance 5/12 of the 0.494, leaving about 0.08 / 0.494 = 0.16 of it
  // (Stein 1987); scrambled Sobol converges as N^-3/2 in standard error for smooth f (Owen 1997),
  // far below.
  constexpr int kSeeds = 60;
  auto var_of = [&](SamplerKind kind) {
    std::vector<double> est;
    for (int seed = 1; seed <= kSeeds; ++seed) {
      const Sampler s(kind, static_cast<uint64_t>(seed) + 1000, 1024, 5, 8);
      est.push_back(estimate(s, 1024).mean);
    }
    return variance(est);
  };
  const double mc = var_of(SamplerKind::monte_carlo);
  const double lhs = var_of(SamplerKind::latin_hypercube);
  const double sobol = var_of(SamplerKind::sobol);
  const double expected_mc = (std::pow(13.0 / 12.0, 5) - 1.0) / 1024.0;
  // The sample variance of 60 estimates: relative sd sqrt(2 / 59) = 0.18; 3 of them.
  EXPECT_NEAR(mc / expected_mc, 1.0, 0.55) << mc;
  EXPECT_LT(lhs / mc, 0.35) << "lhs " << lhs << " mc " << mc;
  EXPECT_LT(sobol / mc, 0.02) << "sobol " << sobol << " mc " << mc;
  RecordProperty("lhs_over_mc", std::to_string(lhs / mc));
  RecordProperty("sobol_over_mc", std::to_string(sobol / mc));
}

TEST(Sampler, ReplicateStudentIntervalCovers95PercentOfSeeds) {
  // For R = 8 replicates of n = 32 points: mean of the replicate means +- t_{7, 0.975} s / sqrt(8),
  // t_{7, 0.975} = 2.364624 (s: the replicate means' sample sd). Over 400 seeds, the fraction of
  // intervals holding E f = 1 is binomial(400, 0.95)/400, sd sqrt(0.95 0.05 / 400) = 0.011: it
  // lies in [0.91, 0.98] (-3.6 and +2.7 sd) for a correct interval. A bad one -- e.g. the iid
  // interval from the samples' own spread, several times too wide for RQMC -- covers ~100 %.
  constexpr double kT7 = 2.364624;
  constexpr int kSeeds = 400;
  for (SamplerKind kind : {SamplerKind::sobol, SamplerKind::latin_hypercube}) {
    int covered = 0;
    int covered_iid = 0;
    for (int seed = 1; seed <= kSeeds; ++seed) {
      const Sampler s(kind, static_cast<uint64_t>(seed) + 5000, 256, 5, 8);
      const Estimate e = estimate(s, 256);
      ASSERT_EQ(e.replicate_means.size(), 8u);
      const double m = std::accumulate(e.replicate_means.begin(), e.replicate_means.end(), 0.0) / 8.0;
      EXPECT_NEAR(m, e.mean, 1e-12);  // equal replicate sizes
      const double half = kT7 * std::sqrt(variance(e.replicate_means) / 8.0);
      if (std::abs(m - 1.0) <= half) ++covered;
      // The iid interval: 1.96 sqrt(Var f / N), Var f known.
      if (std::abs(m - 1.0) <= 1.96 * std::sqrt((std::pow(13.0 / 12.0, 5) - 1.0) / 256.0)) ++covered_iid;
    }
    const double rate = static_cast<double>(covered) / kSeeds;
    EXPECT_GE(rate, 0.91) << static_cast<int>(kind);
    EXPECT_LE(rate, 0.98) << static_cast<int>(kind);
    EXPECT_EQ(covered_iid, kSeeds) << static_cast<int>(kind);  // the iid interval overcovers
    RecordProperty(kind == SamplerKind::sobol ? "sobol_coverage" : "lhs_coverage", std::to_string(rate));
  }
}

// A Latin hypercube's strata per replicate and dimension, and the Spearman correlation of each
// replicate's correlated pairs: with one point per stratum the ranks are the strata, so the
// Spearman correlation is the Pearson correlation of the strata.
void check_iman_conover(const std::vector<std::vector<double>>& rank, uint64_t n, uint64_t replicates,
                        uint64_t seed, double tolerance, double* worst_error) {
  const int m = static_cast<int>(rank.size());
  Eigen::MatrixXd normal_scores = Eigen::MatrixXd::Identity(m, m);
  for (int a = 0; a < m; ++a) {
    for (int b = 0; b < m; ++b) {
      if (a != b) normal_scores(a, b) = spearman_to_pearson(rank[static_cast<size_t>(a)][static_cast<size_t>(b)]);
    }
  }
  // Correlated dimensions 1, 3, ... of a 2m + 1 dimensional point: the others independent.
  const int dims = 2 * m + 1;
  std::vector<int> positions;
  for (int a = 0; a < m; ++a) positions.push_back(2 * a + 1);
  const Sampler s(SamplerKind::latin_hypercube, seed, n * replicates, dims, replicates,
                  GaussianCopula(positions, normal_scores));
  std::vector<double> u(static_cast<size_t>(dims));
  for (uint64_t r = 0; r < replicates; ++r) {
    std::vector<std::vector<double>> strata(static_cast<size_t>(dims));
    for (uint64_t j = 0; j < n; ++j) {
      s.uniforms(j * replicates + r, u.data());
      for (int d = 0; d < dims; ++d) {
        strata[static_cast<size_t>(d)].push_back(std::floor(u[static_cast<size_t>(d)] * static_cast<double>(n)));
      }
    }
    for (int d = 0; d < dims; ++d) {
      std::vector<int> hits(n, 0);
      for (double k : strata[static_cast<size_t>(d)]) ++hits[static_cast<size_t>(k)];
      for (uint64_t k = 0; k < n; ++k) ASSERT_EQ(hits[k], 1) << "replicate " << r << " dimension " << d << " stratum " << k;
    }
    for (int a = 0; a < m; ++a) {
      for (int b = 0; b < m; ++b) {
        const double rho = pearson(strata[static_cast<size_t>(positions[a])], strata[static_cast<size_t>(positions[b])]);
        const double target = rank[static_cast<size_t>(a)][static_cast<size_t>(b)];
        EXPECT_NEAR(rho, a == b ? 1.0 : target, tolerance) << "replicate " << r << " pair " << a << ", " << b;
        *worst_error = std::max(*worst_error, std::abs(rho - (a == b ? 1.0 : target)));
      }
      // An independent dimension stays uncorrelated: sd of a rank correlation of independent
      // columns is 1 / sqrt(n - 1) = 0.022 at n = 2000; 5 of them (Iman-Conover leaves it alone).
      if (n >= 1000) {
        EXPECT_NEAR(pearson(strata[static_cast<size_t>(positions[a])], strata[0]), 0.0, 0.11);
      }
    }
  }
}

TEST(Sampler, ImanConoverKeepsEveryStratumAndReachesTheRankCorrelation) {
  // n = 2000 points per replicate, 4 replicates. The rearranged scores S* have sample
  // correlation exactly C = 2 sin(pi rho_s / 6) and are close to jointly normal (each column a
  // combination of independent permutations of normal scores), whose Spearman correlation is
  // (6 / pi) asin(C / 2) = rho_s; what is left is the sampling error of the ranks about the
  // scores, of order (1 - rho^2) / sqrt(n) = 0.017 at rho_s = 0.5 and n = 2000 at most, much
  // less in fact (0.009 at worst for these seeds): |rho_s - target| < 0.015 for every pair of
  // every replicate. That also tells the Spearman-to-Pearson map from its omission: targeting
  // C = rho_s itself would give (6 / pi) asin(rho_s / 2), off by 0.017 at 0.5 and at -0.7.
  double worst = 0.0;
  check_iman_conover({{1, 0.5}, {0.5, 1}}, 2000, 4, 11, 0.015, &worst);
  check_iman_conover({{1, -0.7}, {-0.7, 1}}, 2000, 4, 12, 0.015, &worst);
  check_iman_conover({{1, 0.6, -0.3}, {0.6, 1, 0.2}, {-0.3, 0.2, 1}}, 2000, 4, 13, 0.015, &worst);
  RecordProperty("iman_conover_worst_error", std::to_string(worst));
  // Small replicates still stratify exactly (n = 2 skips the sample-correlation correction);
  // only the strata are checked (tolerance 2: with 2 or 3 points a rank correlation is +-1 or
  // +-1/2).
  double ignored = 0.0;
  check_iman_conover({{1, 0.5}, {0.5, 1}}, 2, 8, 14, 2.0, &ignored);
  check_iman_conover({{1, 0.5}, {0.5, 1}}, 3, 8, 15, 2.0, &ignored);
}

TEST(Sampler, GaussianCopulaRankCorrelationUnderSobol) {
  // Sobol keeps the Gaussian copula: Spearman correlation (6 / pi) asin(r / 2) = rho_s for
  // r = 2 sin(pi rho_s / 6). Uniform margins: Spearman ~ Pearson of the uniforms at N = 2^14
  // (the ranks of N uniforms differ from N u by O(sqrt(N)) each); tolerance 0.01.
  Eigen::MatrixXd c(2, 2);
  c << 1, spearman_to_pearson(0.6), spearman_to_pearson(0.6), 1;
  const Sampler s(SamplerKind::sobol, 3, 1 << 14, 3, 8, GaussianCopula({0, 2}, c));
  std::vector<double> x, y;
  double u[3];
  for (uint64_t i = 0; i < (1u << 14); ++i) {
    s.uniforms(i, u);
    x.push_back(u[0]);
    y.push_back(u[2]);
  }
  EXPECT_NEAR(pearson(x, y), 0.6, 0.01);
}

TEST(Sampler, UniformsCarry53Bits) {
  // A uniform with 53 random bits is a multiple of 2^-32 with probability 2^-21; 32-bit
  // uniforms (the Sobol integers alone, or one 32-bit Philox word) always are. Of 3000 draws per
  // sampler, none may be, nor a multiple of 2^-45 (probability 2^-8 each: expected 12 of 3000,
  // at most 60 allowed).
  for (SamplerKind kind : {SamplerKind::monte_carlo, SamplerKind::latin_hypercube, SamplerKind::sobol}) {
    const Sampler s(kind, 9, 1000, 3, 8);
    int multiples32 = 0, multiples45 = 0;
    double u[3];
    for (uint64_t i = 0; i < 1000; ++i) {
      s.uniforms(i, u);
      for (double x : u) {
        ASSERT_GT(x, 0.0);
        ASSERT_LT(x, 1.0);
        if (std::ldexp(x, 32) == std::floor(std::ldexp(x, 32))) ++multiples32;
        if (std::ldexp(x, 45) == std::floor(std::ldexp(x, 45))) ++multiples45;
      }
    }
    EXPECT_EQ(multiples32, 0) << static_cast<int>(kind);
    EXPECT_LE(multiples45, 60) << static_cast<int>(kind);
  }
}

TEST(Sampler, LatinHypercubeReplicatesAreEachALatinHypercube) {
  // Sample i is point i / R of replicate i % R: each replicate's n = N / R points hit each of
  // the n strata of every dimension once; the whole N samples do not (8 independent designs).
  const uint64_t n = 125, r = 8;
  const Sampler s(SamplerKind::latin_hypercube, 21, n * r, 4, r);
  std::vector<std::vector<int>> hits(r * 4, std::vector<int>(n, 0));
  double u[4];
  for (uint64_t i = 0; i < n * r; ++i) {
    s.uniforms(i, u);
    for (int d = 0; d < 4; ++d) ++hits[(i % r) * 4 + static_cast<uint64_t>(d)][static_cast<size_t>(u[d] * n)];
  }
  for (const auto& h : hits) {
    for (int c : h) ASSERT_EQ(c, 1);
  }
}

TEST(Sampler, LatinHypercubeNeedsAMultipleOfTheReplicates) {
  try {
    const Sampler s(SamplerKind::latin_hypercube, 1, 1001, 3, 8);
    ADD_FAILURE() << "1001 samples in 8 replicates accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "study.samples");
    EXPECT_NE(std::string(e.what()).find("study.replicates = 8 needs study.samples"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("multiple of 8 (got 1001)"), std::string::npos) << e.what();
  }
  EXPECT_THROW(Sampler(SamplerKind::latin_hypercube, 1, 8, 3, 8), InputError);  // 1 point each
  EXPECT_NO_THROW(Sampler(SamplerKind::latin_hypercube, 1, 1001, 3, 1));
  EXPECT_NO_THROW(Sampler(SamplerKind::sobol, 1, 1001, 3, 8));
  EXPECT_NO_THROW(Sampler(SamplerKind::monte_carlo, 1, 1001, 3, 8));

  // Through a study: the message names its file.
  const Study study = parse_study(
      "[study]\nname = \"t\"\nkind = \"reliability\"\nsampler = \"latin_hypercube\"\nsamples = 1001\n"
      "[fuel_cell]\nefficiency = { dist = \"uniform\", min = 0.5, max = 0.6 }\n",
      "lhs.toml");
  try {
    const StudySampler s(study, {0}, 1001, 1);
    ADD_FAILURE() << "1001 samples in 8 replicates accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()).rfind("lhs.toml: study.sampler = \"latin_hypercube\" with study.replicates = 8", 0), 0u)
        << e.what();
  }
  // A nested study's inner sampler asks for one replicate.
  EXPECT_EQ(StudySampler(study, {0}, 1001, 1, 1).replicates(), 1u);
  EXPECT_EQ(StudySampler(study, {0}, 1000, 1).replicates(), 8u);
}

TEST(Sampler, StudyLatinHypercubeWithACorrelationKeepsItsStrata) {
  // A study's correlated fields under latin_hypercube: Iman-Conover, not the Gaussian copula
  // after the strata (which would leave about 37 % of them empty, e^-1 of a Poisson
  // occupancy). N = 8000 in R = 8 replicates of n = 1000: each replicate's values hit each of
  // its n strata once; rank correlation 0.6 within 0.02 = (1 - 0.6^2) / sqrt(1000), the
  // sampling sd of an iid rank correlation (Iman-Conover's is smaller).
  const Study study = parse_study(
      "[study]\nname = \"t\"\nkind = \"reliability\"\nsampler = \"latin_hypercube\"\n"
      "[fuel_cell]\nefficiency = { dist = \"uniform\", min = 0.5, max = 0.6 }\n"
      "[rotor]\nfigure_of_merit = { dist = \"uniform\", min = 0.7, max = 0.8 }\n"
      "[[correlation]]\nfields = [\"fuel_cell.efficiency\", \"rotor.figure_of_merit\"]\nrank = 0.6\n",
      "ic.toml");
  const uint64_t n = 1000, r = 8;
  const StudySampler s(study, {0, 1}, n * r, 4);
  ASSERT_EQ(s.replicates(), r);
  for (uint64_t q = 0; q < r; ++q) {
    std::vector<double> x, y;
    std::vector<int> hx(n, 0), hy(n, 0);
    for (uint64_t j = 0; j < n; ++j) {
      double v[2];
      s.draw(j * r + q, v);
      x.push_back(std::floor((v[0] - 0.5) / 0.1 * static_cast<double>(n)));
      y.push_back(std::floor((v[1] - 0.7) / 0.1 * static_cast<double>(n)));
      ++hx[static_cast<size_t>(std::clamp(x.back(), 0.0, static_cast<double>(n - 1)))];
      ++hy[static_cast<size_t>(std::clamp(y.back(), 0.0, static_cast<double>(n - 1)))];
    }
    for (uint64_t k = 0; k < n; ++k) {
      ASSERT_EQ(hx[k], 1) << "replicate " << q << " stratum " << k;
      ASSERT_EQ(hy[k], 1) << "replicate " << q << " stratum " << k;
    }
    EXPECT_NEAR(pearson(x, y), 0.6, 0.02) << "replicate " << q;
  }
}

TEST(Sampler, LatinHypercubeStratumTableIsCapped) {
  Eigen::MatrixXd c = Eigen::MatrixXd::Identity(2, 2);
  c(0, 1) = c(1, 0) = 0.5;
  EXPECT_THROW(Sampler(SamplerKind::latin_hypercube, 1, Sampler::kMaxStratumTable / 2 + 8, 2, 8,
                       GaussianCopula({0, 1}, c)),
               InputError);
  const Study study = parse_study(
      "[study]\nname = \"t\"\nkind = \"reliability\"\nsampler = \"latin_hypercube\"\n"
      "[fuel_cell]\nefficiency = { dist = \"uniform\", min = 0.5, max = 0.6 }\n"
      "[rotor]\nfigure_of_merit = { dist = \"uniform\", min = 0.7, max = 0.8 }\n"
      "[[correlation]]\nfields = [\"fuel_cell.efficiency\", \"rotor.figure_of_merit\"]\nrank = 0.6\n",
      "big.toml");
  try {
    const StudySampler s(study, {0, 1}, uint64_t{1} << 27, 1);
    ADD_FAILURE() << "a 2^28-entry stratum table accepted";
  } catch (const InputError& e) {
    const std::string what = e.what();
    EXPECT_EQ(what.rfind("big.toml: ", 0), 0u) << what;
    for (const char* part : {"study.samples", "fuel_cell.efficiency", "rotor.figure_of_merit"}) {
      EXPECT_NE(what.find(part), std::string::npos) << what;
    }
  }
}

}  // namespace
}  // namespace h2vtol
