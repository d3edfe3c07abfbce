// run_rare_event on the baseline study made rare (studies/baseline_rare.toml: the baseline with
// mission.reserve_fraction = 0.5; a larger requirements.landing_reserve_fraction makes failures
// more likely, not rarer, see that file). Plain Monte Carlo of the same study, 4 000 000
// samples: P(failure) = 5.42e-4 [5.20e-4, 5.66e-4] (CoV sqrt((1 - p) / (p N)) = 2.1 %).
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <numeric>

#include "h2vtol/engine/exec/rare_event_run.hpp"
#include "h2vtol/engine/exec/run.hpp"
#include "h2vtol/engine/study/study.hpp"

namespace h2vtol {
namespace {

const std::string kRare = std::string(H2VTOL_SOURCE_DIR) + "/studies/baseline_rare.toml";
const std::string kTransition = std::string(H2VTOL_SOURCE_DIR) + "/studies/transition.toml";

Study rare_study(const char* estimator) {
  return load_study(kRare, {{"study.estimator", estimator}});
}

struct MonteCarloReference {
  double p = 0.0;
  double half_width = 0.0;
};

// The same study by plain Monte Carlo (run_study), P(failure) and its Wilson half width.
const MonteCarloReference& monte_carlo_reference() {
  static const MonteCarloReference ref = [] {
    RunOptions o;
    o.samples = 4000000;
    o.threads = 2;
    const RunResult r = run_study(rare_study("monte_carlo"), o);
    MonteCarloReference m;
    m.p = 1.0 - r.p_success();
    m.half_width = 0.5 * (r.wilson.hi - r.wilson.lo);
    return m;
  }();
  return ref;
}

RunOptions two_threads() {
  RunOptions o;
  o.threads = 2;
  return o;
}

TEST(RareEventRun, FormSormAgreeWithMonteCarlo) {
  const MonteCarloReference& mc = monte_carlo_reference();
  ASSERT_GT(mc.p, 3e-4);
  ASSERT_LT(mc.p, 1e-3);
  const RareEventRunResult r = run_rare_event(rare_study("form"), two_threads());
  ASSERT_EQ(r.status, RareEventStatus::converged) << r.message;
  EXPECT_EQ(r.form_criterion, "margin_hydrogen");
  // SORM (Tvedt) is an approximation without an interval: within MC's interval widened by 5 %
  // of P for the approximation.
  EXPECT_NEAR(r.probability, mc.p, mc.half_width + 0.05 * mc.p);
  // FORM alone (Phi(-beta), a plane) misses the curvature: within a factor 1.5.
  EXPECT_GT(r.sorm.form.estimate, mc.p / 1.5);
  EXPECT_LT(r.sorm.form.estimate, mc.p * 1.5);
  const std::vector<double>& f = r.sorm.form.importance_factors;
  EXPECT_NEAR(std::accumulate(f.begin(), f.end(), 0.0), 1.0, 1e-12);
  EXPECT_NEAR(r.sorm.form.g_at_design_point, 0.0, 1e-6);
  // The likeliest failure is a strong headwind: wind.speed_m_s ranks first.
  ASSERT_FALSE(r.importance_ranking.empty());
  EXPECT_EQ(r.input_names[static_cast<size_t>(r.importance_ranking[0])], "wind.speed_m_s");
  EXPECT_EQ(r.design_point_x.size(), r.input_names.size());
  EXPECT_TRUE(r.has_monte_carlo_equivalent);
  // N = (1 - p) / (p 0.1^2) for FORM's comparison at a 10 % CoV.
  EXPECT_NEAR(r.monte_carlo_samples_for_same_cov, (1 - r.probability) / (r.probability * 0.01), 1e-6 * r.monte_carlo_samples_for_same_cov);
}

TEST(RareEventRun, ImportanceSamplingAgreesWithMonteCarlo) {
  const MonteCarloReference& mc = monte_carlo_reference();
  const RareEventRunResult r = run_rare_event(rare_study("importance_sampling"), two_threads());
  ASSERT_EQ(r.status, RareEventStatus::converged) << r.message;
  EXPECT_LE(r.cov, 0.1);
  EXPECT_NEAR(r.probability, mc.p, mc.half_width + 0.5 * (r.ci95.hi - r.ci95.lo));
  EXPECT_EQ(r.evaluations, r.sorm.evaluations + r.importance.evaluations + 17);  // 17: the probe
}

TEST(RareEventRun, SubsetAgreesWithMonteCarlo) {
  const MonteCarloReference& mc = monte_carlo_reference();
  const RareEventRunResult r = run_rare_event(rare_study("subset"), two_threads());
  ASSERT_EQ(r.status, RareEventStatus::converged) << r.message;
  EXPECT_NEAR(r.probability, mc.p, mc.half_width + 0.5 * (r.ci95.hi - r.ci95.lo));
  EXPECT_EQ(r.subset.runs.size(), 10u);
  EXPECT_GT(r.subset.spread_cov, 0.0);
  EXPECT_GE(r.subset.mean_reported_cov_upper, r.subset.mean_reported_cov);
}

bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

TEST(RareEventRun, BitIdenticalAtOneAndTwoThreads) {
  for (const char* estimator : {"form", "importance_sampling", "subset"}) {
    RunOptions one, two;
    one.threads = 1;
    two.threads = 2;
    const RareEventRunResult a = run_rare_event(rare_study(estimator), one);
    const RareEventRunResult b = run_rare_event(rare_study(estimator), two);
    EXPECT_TRUE(same_bits(a.probability, b.probability)) << estimator;
    EXPECT_TRUE(same_bits(a.cov, b.cov)) << estimator;
    EXPECT_TRUE(same_bits(a.ci95.lo, b.ci95.lo) && same_bits(a.ci95.hi, b.ci95.hi)) << estimator;
    EXPECT_EQ(a.evaluations, b.evaluations) << estimator;
    EXPECT_EQ(a.sorm.form.design_point, b.sorm.form.design_point) << estimator;
  }
}

TEST(RareEventRun, SeedOverrideChangesTheSampling) {
  RunOptions o = two_threads();
  o.has_seed = true;
  o.seed = 7;
  const RareEventRunResult a = run_rare_event(rare_study("subset"), o);
  const RareEventRunResult b = run_rare_event(rare_study("subset"), two_threads());
  EXPECT_EQ(a.seed, 7u);
  EXPECT_FALSE(same_bits(a.probability, b.probability));
}

// The study_toml attribute of the rare-event file (study_to_toml) parses back to the study.
TEST(RareEventRun, StudyTomlOfARareEventStudyReparses) {
  const Study s = rare_study("subset");
  const Study back = parse_study(study_to_toml(s), "roundtrip.toml");
  EXPECT_EQ(back.run.estimator, Estimator::subset);
  EXPECT_EQ(back.run.rare_event.samples_per_level, s.run.rare_event.samples_per_level);
  EXPECT_EQ(back.sampled.size(), s.sampled.size());
}

TEST(RareEventRun, PointIndexIsAHashOfTheBits) {
  const double u[2] = {0.5, -1.0}, v[2] = {0.5, -1.0}, w[2] = {0.5, std::nextafter(-1.0, 0.0)};
  EXPECT_EQ(rare_event_point_index(u, 2), rare_event_point_index(v, 2));
  EXPECT_NE(rare_event_point_index(u, 2), rare_event_point_index(w, 2));
  EXPECT_LT(rare_event_point_index(u, 2), uint64_t{1} << 63);
  // h = 0x243f6a8885a308d3, h = splitmix64(h ^ bits(u_k)) for each k, index h >> 1: computed
  // by an independent Python implementation of Vigna's splitmix64 finaliser.
  EXPECT_EQ(rare_event_point_index(u, 2), 0xacb76c62410c1ddull);
}

// The end-of-run guard: a non-finite estimate becomes the not_finite status with a message that
// keeps the estimator's own status; nothing non-finite is left.
TEST(RareEventRun, NonFiniteEstimateIsAStatusNotAZero) {
  RareEventRunResult r;
  r.estimator = Estimator::subset;
  r.status = RareEventStatus::converged;
  r.probability = std::numeric_limits<double>::quiet_NaN();
  r.ci95 = {0.1, 0.2};
  r.cov = 0.1;
  finish_rare_event_result(r);
  EXPECT_EQ(r.status, RareEventStatus::not_finite);
  EXPECT_NE(r.message.find("not finite"), std::string::npos) << r.message;
  EXPECT_NE(r.message.find("converged"), std::string::npos) << r.message;
  EXPECT_EQ(r.probability, 0.0);
  EXPECT_EQ(r.ci95.lo, 0.0);
  EXPECT_EQ(r.ci95.hi, 1.0);
  EXPECT_TRUE(r.cov_infinite);
  EXPECT_TRUE(std::isfinite(r.cov));
  EXPECT_FALSE(r.has_monte_carlo_equivalent);

  RareEventRunResult q;  // an interval end that is infinite
  q.estimator = Estimator::importance_sampling;
  q.probability = 1e-5;
  q.ci95 = {1e-6, std::numeric_limits<double>::infinity()};
  q.cov = 0.2;
  finish_rare_event_result(q);
  EXPECT_EQ(q.status, RareEventStatus::not_finite);

  RareEventRunResult f;  // a finite estimate is kept, with its Monte Carlo equivalent
  f.estimator = Estimator::importance_sampling;
  f.probability = 1e-5;
  f.ci95 = {0.8e-5, 1.2e-5};
  f.cov = 0.1;
  f.evaluations_per_second = 1e6;
  finish_rare_event_result(f);
  EXPECT_EQ(f.status, RareEventStatus::converged);
  EXPECT_EQ(f.probability, 1e-5);
  EXPECT_TRUE(f.has_monte_carlo_equivalent);
  // N = (1 - p) / (p cov^2) = (1 - 1e-5) / (1e-5 * 0.01) = 9 999 900.
  EXPECT_NEAR(f.monte_carlo_samples_for_same_cov, 9999900.0, 1e-3);
}

// The transition kind (6-DOF flights): FORM with two HL-RF iterations per failure mode, on a
// coarse step, one turbulence realisation for every point: it runs and every number is finite.
TEST(RareEventRun, TransitionFormRunsAndIsFinite) {
  Study s = load_study(kTransition, {{"transition.step_s", "0.01"}, {"study.estimator", "form"}});
  s.sampled.resize(2);  // the first two sampled fields only: few evaluations
  s.correlations.clear();
  const RareEventRunResult r = run_rare_event(s, two_threads(), 2);
  EXPECT_EQ(r.kind, StudyKind::transition);
  EXPECT_TRUE(std::isfinite(r.probability));
  EXPECT_TRUE(std::isfinite(r.cov));
  EXPECT_TRUE(std::isfinite(r.sorm.form.beta));
  for (const double x : r.design_point_x) EXPECT_TRUE(std::isfinite(x));
  EXPECT_GT(r.evaluations, 0u);
  EXPECT_LT(r.evaluations, 400u);
}

// COBYLA on the same two fields (the first two sampled: payload mass and the CG's x offset) with
// the saturation limit at 2 s: the saturation margin is step-like in them, and COBYLA
// (maxeval 10 x 8 per mode) ends on the failure side of it, a converged design point with
// finite values, the importance factors alpha^2 = (u*_i / |u*|)^2 summing to 1.
TEST(RareEventRun, TransitionFormByCobylaConverges) {
  Study s = load_study(kTransition, {{"transition.step_s", "0.01"}, {"study.estimator", "form"},
                                     {"rare_event.form_method", "cobyla"},
                                     {"transition.saturation_criterion", "limit"}});
  s.sampled.resize(2);
  s.correlations.clear();
  const RareEventRunResult r = run_rare_event(s, two_threads(), 8);
  ASSERT_EQ(r.sorm.form.status, RareEventStatus::converged) << r.sorm.form.message;
  EXPECT_LE(r.sorm.form.g_at_design_point, 0.0);
  EXPECT_TRUE(std::isfinite(r.sorm.form.beta));
  double sum = 0.0;
  for (size_t i = 0; i < r.sorm.form.design_point.size(); ++i) {
    const double a = r.sorm.form.design_point[i] / std::fabs(r.sorm.form.beta);
    EXPECT_NEAR(r.sorm.form.importance_factors[i], a * a, 1e-12);
    sum += r.sorm.form.importance_factors[i];
  }
  EXPECT_NEAR(sum, 1.0, 1e-12);
  for (const double x : r.design_point_x) EXPECT_TRUE(std::isfinite(x));
}

}  // namespace
}  // namespace h2vtol
