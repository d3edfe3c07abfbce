// Robust design optimisation (issue 5): the [optimize] section, the estimators over common random
// numbers, the NLopt driver against a grid scan and closed-form optima, infeasible problems, bad
// input, the HDF5 file and the command line.
#include <gtest/gtest.h>
#include <hdf5.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include "h2vtol/engine/evaluation/design.hpp"
#include "h2vtol/engine/exec/optimize.hpp"
#include "h2vtol/engine/io/optimize_file.hpp"
#include "h2vtol/engine/report/optimize_report.hpp"
#include "h2vtol/engine/report/sizing_report.hpp"
#include "h2vtol/engine/study/study.hpp"
#include "optimize_fixture.hpp"
#include "test_support.hpp"

namespace h2vtol {
namespace {

using test::kUncertain;
using test::two_variable_study;

Study parse(const std::string& text) { return parse_study(text, "opt_test.toml"); }

OptimizeOptions quick(int threads = 2) {
  OptimizeOptions o;
  o.threads = threads;
  o.check = false;
  return o;
}

std::string temp_path(const std::string& name) {
  return (std::filesystem::temp_directory_path() / ("h2vtol_opt_" + name)).string();
}

// ---- the [optimize] section ---------------------------------------------------------------------

TEST(OptimizeSpec, ParsesEveryPartAndRoundTripsThroughStudyToToml) {
  const Study s = parse(two_variable_study(kUncertain, 0.9, 0.1, 0.8, R"(
algorithm = "direct_l"
local_algorithm = "sbplx"
multistart = 2
[[optimize.constraints]]
type = "quantile"
output = "hydrogen_used_kg"
probability = 0.95
min = 0.001
max = 0.05
[[optimize.constraints]]
type = "thrust_to_weight"
min = 1.6
[[optimize.constraints]]
type = "stall_speed"
max = 14.0
)"));
  const OptimizeSpec& o = s.optimize;
  ASSERT_TRUE(o.present);
  EXPECT_EQ(o.algorithm, OptimizeAlgorithm::direct_l);
  EXPECT_EQ(o.local_algorithm, OptimizeAlgorithm::sbplx);
  EXPECT_EQ(o.multistart, 2);
  ASSERT_EQ(o.variables.size(), 2u);
  EXPECT_EQ(o.variables[1].path, "mission.reserve_fraction");
  EXPECT_EQ(o.objective.output, static_cast<int>(Output::takeoff_mass_kg));
  // quantile with min and max: two constraints; then p_success (its table comes after the
  // extra ones in the file), T/W and stall.
  std::vector<std::string> names;
  for (const OptimizeConstraint& c : o.constraints) names.push_back(c.name);
  EXPECT_EQ(names, (std::vector<std::string>{"q0.95_hydrogen_used_kg_min", "q0.95_hydrogen_used_kg_max",
                                             "thrust_to_weight_min", "stall_speed_m_s_max",
                                             "p_success_min"}));
  const Study back = parse_study(study_to_toml(s), "roundtrip.toml");
  ASSERT_TRUE(back.optimize.present);
  EXPECT_EQ(back.optimize.algorithm, o.algorithm);
  EXPECT_EQ(back.optimize.multistart, o.multistart);
  ASSERT_EQ(back.optimize.constraints.size(), o.constraints.size());
  for (size_t j = 0; j < o.constraints.size(); ++j) {
    EXPECT_EQ(back.optimize.constraints[j].name, o.constraints[j].name);
    EXPECT_EQ(back.optimize.constraints[j].limit, o.constraints[j].limit);
  }
  ASSERT_EQ(back.optimize.variables.size(), 2u);
  EXPECT_EQ(back.optimize.variables[0].start, 20.0);
  EXPECT_EQ(back.optimize.variables[1].max, 0.8);
}

TEST(OptimizeSpec, StartDefaultsToTheStudysValue) {
  std::string text = two_variable_study(kUncertain, 0.9, 0.1, 0.8);
  text.replace(text.find("start = 20.0\n"), 13, "");
  const Study s = parse(text + "[mission]\ncruise_speed_m_s = 18.5\n");
  EXPECT_EQ(s.optimize.variables[0].start, 18.5);
}

struct BadCase {
  const char* what;
  std::string text;
  const char* must_name;
};

TEST(OptimizeBadInput, ClearErrorsNamingTheKey) {
  const std::string ok = two_variable_study(kUncertain, 0.9, 0.1, 0.8);
  auto with = [&](const std::string& from, const std::string& to) {
    std::string t = ok;
    const size_t at = t.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    return t.replace(at, from.size(), to);
  };
  const std::vector<BadCase> cases = {
      {"bounds reversed", with("min = 12.0\nmax = 28.0", "min = 28.0\nmax = 12.0"),
       "optimize.variables[1].min = 28 is above optimize.variables[1].max = 12: bounds reversed"},
      {"empty range", with("min = 12.0\nmax = 28.0", "min = 12.0\nmax = 12.0"), "optimize.variables[1]"},
      {"unknown algorithm", with("[optimize]\n", "[optimize]\nalgorithm = \"simplex\"\n"),
       "optimize.algorithm = \"simplex\": unknown; must be one of \"cobyla\", \"bobyqa\""},
      {"global polish", with("[optimize]\n", "[optimize]\nlocal_algorithm = \"isres\"\n"),
       "optimize.local_algorithm"},
      {"unknown output", with("output = \"takeoff_mass_kg\"", "output = \"takeoff_weight\""),
       "optimize.objective.output = \"takeoff_weight\": unknown output (allowed: takeoff_mass_kg"},
      {"unknown statistic", with("statistic = \"mean\"", "statistic = \"median\""),
       "optimize.objective.statistic"},
      {"quantile without probability", with("statistic = \"mean\"", "statistic = \"quantile\""),
       "probability"},
      {"unknown field", with("path = \"mission.cruise_speed_m_s\"", "path = \"mission.cruise_speed\""),
       "optimize.variables[1].path = \"mission.cruise_speed\": unknown field (did you mean"},
      {"integer field", with("path = \"mission.cruise_speed_m_s\"", "path = \"rotor.count\""),
       "must be a real field"},
      {"bound outside the field", with("min = 12.0\nmax = 28.0", "min = -1.0\nmax = 28.0"),
       "optimize.variables[1].min = -1: must be in [1, 200] m/s"},
      {"start outside the bounds", with("start = 20.0", "start = 40.0"),
       "optimize.variables[1].start = 40: must be in [12, 28]"},
      {"sampled variable", with("path = \"mission.reserve_fraction\"", "path = \"fuel_cell.efficiency\""),
       "optimize.variables[2].path = \"fuel_cell.efficiency\": the field has a distribution"},
      {"target out of range", with("type = \"p_success\"\nmin = 0.900000", "type = \"p_success\"\nmin = 1.5"),
       "optimize.constraints[1].min = 1.5: must be in (0, 1)"},
      {"unknown constraint", with("type = \"p_success\"", "type = \"range\""), "optimize.constraints[1].type"},
      {"unknown key", with("[optimize]\n", "[optimize]\nbudget = 10\n"),
       "optimize.budget: unknown key"},
      {"not reliability", with("kind = \"reliability\"", "kind = \"design_space\""),
       "optimize: needs study.kind = \"reliability\""},
  };
  for (const BadCase& c : cases) {
    SCOPED_TRACE(c.what);
    try {
      parse(c.text);
      ADD_FAILURE() << "no InputError";
    } catch (const InputError& e) {
      const std::string msg = e.what();
      EXPECT_NE(msg.find("opt_test.toml:"), std::string::npos) << msg;  // the file, with a line
      EXPECT_NE(msg.find(c.must_name), std::string::npos) << msg;
    }
  }
}

TEST(OptimizeBadInput, StudyWithoutOptimizeSectionCannotOptimize) {
  const Study s = load_study(std::string(H2VTOL_SOURCE_DIR) + "/studies/baseline.toml");
  test::expect_input_error_naming([&] { optimize_study(s, quick()); }, "[optimize]");
}

// ---- the estimators -----------------------------------------------------------------------------

TEST(RobustEvaluator, SameDesignSameValuesAtAnyThreadCount) {
  const Study s = parse(two_variable_study(kUncertain, 0.9, 0.1, 0.8));
  const RobustEvaluator one(s, 700, 7, 1), two(s, 700, 7, 2);
  const std::vector<double> x = {17.0, 0.25};
  const Evaluation a = one.evaluate(x), b = two.evaluate(x);
  EXPECT_EQ(a.objective, b.objective);
  EXPECT_EQ(a.successes, b.successes);
  EXPECT_EQ(a.limit_state_quantile, b.limit_state_quantile);
  EXPECT_EQ(a.violations, b.violations);
}

TEST(RobustEvaluator, SmoothChanceConstraintAgreesWithTheIndicator) {
  // Type-7 quantile: Q_{1-t}(g) interpolates order statistics k = floor((N-1)(1-t)) + 1 and
  // k + 1. Q >= 0 then means at most k samples have g < 0, Q < 0 at least k: so
  // p >= 1 - k/N when Q > 0 and p <= 1 - k/N + 1/N... within 1/N of t on either side.
  const Study s = parse(two_variable_study(kUncertain, 0.9, 0.1, 0.8));
  const uint64_t n = 500;
  const RobustEvaluator ev(s, n, 7, 2);
  // The fraction the constraint requires: p* of wilson_lower (the default bound).
  const double p_req = ev.chance().required_p;
  ASSERT_EQ(p_req, wilson_required_level(0.9, static_cast<double>(n)));
  int both_signs = 0;
  for (double r = 0.1; r <= 0.4; r += 0.01) {
    const Evaluation e = ev.evaluate(std::vector<double>{17.0, r});
    ASSERT_EQ(e.status, CandidateStatus::evaluated);
    if (e.limit_state_quantile > 0.0) {
      EXPECT_GE(e.p_success, p_req - 1.0 / n) << r;
    }
    if (e.limit_state_quantile < 0.0) {
      EXPECT_LE(e.p_success, p_req + 1.0 / n) << r;
    }
    both_signs |= e.limit_state_quantile > 0.0 ? 1 : 2;
  }
  EXPECT_EQ(both_signs, 3);  // the scan crosses the constraint
}

TEST(RobustEvaluator, ADesignThatCannotBeSizedIsInfeasibleNotAnError) {
  // The sizing loop's runaway guard at 9.8 kg: the slow, heavily reserved corner of the box
  // (about 10 kg) has no closure below it; the optimiser sees a violation and moves away.
  std::string text = two_variable_study(kUncertain, 0.9, 0.1, 0.8);
  // The loop starts at 9.3 kg fixed + 0.015 kg / 0.04 of tank: below the guard.
  text.replace(text.find("max_iterations = 200\n"), 21,
               "max_iterations = 200\nmax_takeoff_mass_kg = 9.8\ninitial_hydrogen_kg = 0.015\n");
  const Study s = parse(text);
  const RobustEvaluator ev(s, 300, 7, 2);
  const Evaluation heavy = ev.evaluate(std::vector<double>{28.0, 0.8});
  EXPECT_EQ(heavy.status, CandidateStatus::sizing_no_closure);
  EXPECT_FALSE(heavy.feasible);
  EXPECT_EQ(heavy.total_violation, 1e6);
  EXPECT_EQ(heavy.objective, 0.0);  // no NaN
  const Evaluation fine = ev.evaluate(std::vector<double>{17.0, 0.3});
  EXPECT_EQ(fine.status, CandidateStatus::evaluated);
  // Started in the failing corner, COBYLA sees the same penalty everywhere around it and
  // stops; a multistart (Halton points of the box) gives it starts that size, and the search
  // ends feasible with the failures in its history.
  text.replace(text.find("start = 20.0"), 12, "start = 28.0");
  text.replace(text.find("[optimize]\n"), 11, "[optimize]\nmultistart = 2\n");
  const OptimizeResult r = optimize_study(parse(text), quick());
  EXPECT_EQ(r.history.front().status, CandidateStatus::sizing_no_closure);
  EXPECT_TRUE(r.feasible) << r.message;
}

// ---- the optimum --------------------------------------------------------------------------------

TEST(Optimize, TwoVariableOptimumMatchesAGridScanWithTheSameSamples) {
  const Study s = parse(two_variable_study(kUncertain, 0.9, 0.1, 0.8));
  const OptimizeResult r = optimize_study(s, quick());
  ASSERT_TRUE(r.feasible) << r.message;
  const Evaluation& best = r.best_evaluation();

  // The same objective and constraint (same seed, same N: common random numbers) on a grid.
  const RobustEvaluator ev(s, r.inner_samples, r.seed, 2);
  const double dv = 1.0, dr = 0.05;
  double grid_best = INFINITY, grid_v = 0.0, grid_r = 0.0;
  for (int i = 0; i <= 16; ++i) {
    for (int j = 0; j <= 14; ++j) {
      const std::vector<double> x = {12.0 + dv * i, 0.1 + dr * j};
      const Evaluation e = ev.evaluate(x);
      if (e.feasible && e.objective < grid_best) {
        grid_best = e.objective;
        grid_v = x[0];
        grid_r = x[1];
      }
    }
  }
  ASSERT_TRUE(std::isfinite(grid_best));
  // Every grid point is a candidate the optimiser could have found: it does at least as well.
  EXPECT_LE(best.objective, grid_best + 1e-9);
  // The optimum lies within one grid spacing of the grid's best point.
  EXPECT_LE(std::abs(best.x[0] - grid_v), dv) << best.x[0] << " vs " << grid_v;
  EXPECT_LE(std::abs(best.x[1] - grid_r), dr) << best.x[1] << " vs " << grid_r;
  // The constraint is active: the mass grows with the reserve, so the optimum sits on the
  // boundary g_(m+1) = 0 (to the optimiser's tolerance), m the failures wilson_lower allows.
  EXPECT_NEAR(best.limit_state_quantile, 0.0, 1e-5);
}

TEST(Optimize, WithoutUncertaintyTheRobustOptimumIsTheDeterministicOne) {
  // No sampled field: every inner sample is the nominal flight. Success then needs
  // usable - used (1 + L) >= 0 with usable = used (1 + f_reserve) (the sized design), i.e.
  // f_reserve >= L = requirements.landing_reserve_fraction = 0.1; the mass grows with the
  // reserve, so the optimum reserve is 0.1. The optimum speed is the one that minimises the
  // deterministically sized mass at that reserve, found here by golden-section search on
  // size_study (the `h2vtol size` path, independent of the optimiser).
  const Study s = parse(two_variable_study("", 0.99, 0.0, 0.8));
  ASSERT_TRUE(s.sampled.empty());
  const OptimizeResult r = optimize_study(s, quick());
  ASSERT_TRUE(r.feasible) << r.message;
  const Evaluation& best = r.best_evaluation();
  EXPECT_NEAR(best.x[1], 0.1, 1e-4);

  auto sized_mass = [&](double v) {
    Study d = s;
    d.mission.cruise_speed_m_s = v;
    d.mission.reserve_fraction = 0.1;
    const SizedDesign sized = size_study(d);
    EXPECT_EQ(sized.result.status, SizingStatus::converged);
    return sized.result.masses.total_kg;
  };
  double a = 12.0, b = 28.0;
  const double phi = (std::sqrt(5.0) - 1.0) / 2.0;
  for (int k = 0; k < 60; ++k) {
    const double c = b - phi * (b - a), d = a + phi * (b - a);
    if (sized_mass(c) < sized_mass(d)) {
      b = d;
    } else {
      a = c;
    }
  }
  const double v_det = 0.5 * (a + b);
  const double m_det = sized_mass(v_det);
  EXPECT_NEAR(best.objective, m_det, 1e-5);
  // m(V) ~ m* + m''/2 dV^2 with m'' ~ 2.4e-3 kg/(m/s)^2 (a grid scan): 0.3 m/s is 1e-4 kg.
  EXPECT_NEAR(best.x[0], v_det, 0.3);
  // Every sample is the same flight: p is 0 or 1, here 1.
  EXPECT_EQ(best.p_success, 1.0);
}

TEST(Optimize, TighteningTheSuccessTargetNeverMakesTheOptimumLighter) {
  // Q_{1-t}(g) falls as t rises (a lower quantile of the same samples), so the feasible set of
  // a higher target lies inside that of a lower one: the optimum cannot get lighter.
  double previous = 0.0;
  for (const double target : {0.5, 0.8, 0.9, 0.95}) {
    SCOPED_TRACE(target);
    const OptimizeResult r = optimize_study(parse(two_variable_study(kUncertain, target, 0.1, 0.8)), quick());
    ASSERT_TRUE(r.feasible) << r.message;
    const double m = r.best_evaluation().objective;
    EXPECT_GE(m, previous - 1e-7);
    previous = m;
  }
}

TEST(Optimize, InfeasibleProblemEndsWithTheLeastInfeasibleDesign) {
  // A reserve of at most 0.05 is below the landing reserve of 0.1: the nominal flight fails
  // the hydrogen criterion, and only flights that need 5 % less hydrogen than the nominal one
  // (a fuel cell efficiency above ~0.58) succeed, far fewer than 99 %. The violation -Q(g)
  // falls as the reserve grows, so the least infeasible design has the largest reserve.
  const Study s = parse(two_variable_study(kUncertain, 0.99, 0.0, 0.05));
  const OptimizeResult r = optimize_study(s, quick());
  EXPECT_FALSE(r.feasible);
  EXPECT_NE(r.message.find("no feasible design within the bounds"), std::string::npos) << r.message;
  EXPECT_NE(r.message.find("p_success_min"), std::string::npos) << r.message;
  const Evaluation& best = r.best_evaluation();
  EXPECT_EQ(best.status, CandidateStatus::evaluated);
  EXPECT_GT(best.total_violation, 0.0);
  EXPECT_NEAR(best.x[1], 0.05, 1e-3);
  EXPECT_LT(best.p_success, 0.5);
  // Still a report and a file, not a crash.
  const std::string text = optimize_summary_text(s, r);
  EXPECT_NE(text.find("Least infeasible design"), std::string::npos);
}

TEST(Optimize, EveryAlgorithmReachesTheSameOptimum) {
  // Local ones directly (BOBYQA and SBPLX through AUGLAG), global ones with the exact penalty
  // (ISRES natively) followed by the COBYLA polish.
  const OptimizeResult ref = optimize_study(parse(two_variable_study(kUncertain, 0.9, 0.1, 0.8)), quick());
  ASSERT_TRUE(ref.feasible);
  const double f_ref = ref.best_evaluation().objective;
  for (const char* algorithm : {"bobyqa", "sbplx", "direct_l", "isres", "esch", "crs2"}) {
    SCOPED_TRACE(algorithm);
    const Study s = parse(two_variable_study(kUncertain, 0.9, 0.1, 0.8,
                                             std::string("algorithm = \"") + algorithm + "\"\n"));
    const OptimizeResult r = optimize_study(s, quick());
    ASSERT_TRUE(r.feasible) << r.message;
    EXPECT_LE(static_cast<int>(r.history.size()), 300);
    // Within 1 g of COBYLA's optimum (the design-dependent part of the mass is ~50 g).
    EXPECT_NEAR(r.best_evaluation().objective, f_ref, 1e-3);
  }
}

TEST(Optimize, EvaluationBudgetIsRespected) {
  const Study s = parse(two_variable_study(kUncertain, 0.9, 0.1, 0.8));
  OptimizeOptions o = quick();
  o.max_evaluations = 12;
  const OptimizeResult r = optimize_study(s, o);
  EXPECT_LE(r.history.size(), 12u);
  EXPECT_EQ(r.runs.front().termination, "MAXEVAL_REACHED");
}

TEST(Optimize, OutOfSampleCheckUsesAFreshLargerSample) {
  const Study s = parse(two_variable_study(kUncertain, 0.9, 0.1, 0.8));
  OptimizeOptions o = quick();
  o.check = true;
  const OptimizeResult r = optimize_study(s, o);
  ASSERT_TRUE(r.has_check);
  EXPECT_EQ(r.check.evaluation.trials, 2000u);  // optimize.check_samples
  EXPECT_NE(r.check_seed, r.seed);
  EXPECT_EQ(r.check.evaluation.x, r.best_evaluation().x);
  EXPECT_LE(r.check.wilson.lo, r.check.evaluation.p_success);
  EXPECT_GE(r.check.wilson.hi, r.check.evaluation.p_success);
  EXPECT_EQ(r.best_detail.evaluation.successes, r.best_evaluation().successes);
}

TEST(Optimize, CheckRunsOnSeveralIndependentSeedsAndPoolsThem) {
  const Study s = parse(two_variable_study(kUncertain, 0.9, 0.1, 0.8, "check_seeds = 3\n"));
  OptimizeOptions o = quick();
  o.check = true;
  const OptimizeResult r = optimize_study(s, o);
  ASSERT_EQ(r.checks.size(), 3u);
  uint64_t successes = 0, trials = 0;
  for (size_t j = 0; j < r.checks.size(); ++j) {
    EXPECT_EQ(r.checks[j].trials, 2000u);  // each seed: optimize.check_samples
    EXPECT_NE(r.checks[j].seed, r.seed);
    for (size_t i = 0; i < j; ++i) EXPECT_NE(r.checks[i].seed, r.checks[j].seed);
    successes += r.checks[j].successes;
    trials += r.checks[j].trials;
  }
  EXPECT_EQ(r.checks.front().seed, r.check_seed);  // the detailed check is the first seed
  EXPECT_EQ(r.checks.front().successes, r.check.evaluation.successes);
  EXPECT_EQ(r.check_successes, successes);
  EXPECT_EQ(r.check_trials, trials);
  const Interval pooled = wilson_interval(successes, trials);
  EXPECT_EQ(r.check_wilson.lo, pooled.lo);
  // The verdict from the pooled interval against the target 0.9.
  const CheckVerdict expected = pooled.hi < 0.9    ? CheckVerdict::missed
                                : pooled.lo >= 0.9 ? CheckVerdict::demonstrated
                                                   : CheckVerdict::not_demonstrated;
  EXPECT_EQ(r.check_verdict, expected);
}

// ---- the chance constraint's bound (optimize.chance_bound) -------------------------------------

// z of the two-sided 95 % normal interval, Phi^-1(0.975).
constexpr double kZ = 1.959963984540054;

TEST(ChanceBound, WilsonLevelIsTheInverseOfTheWilsonLowerBound) {
  // Wilson: the lower bound L of p_hat solves (p_hat - L)^2 = z^2 L (1 - L) / N, so the level
  // whose bound is the target is p* = t + z sqrt(t (1 - t) / N); successes >= ceil(p* N) is
  // then exactly the set of counts whose wilson_interval lower end reaches t.
  for (const auto& [n, t] : std::vector<std::pair<uint64_t, double>>{
           {500, 0.95}, {1000, 0.99}, {4000, 0.999}, {100000, 0.99}, {381, 0.99}}) {
    SCOPED_TRACE(std::to_string(n) + " " + std::to_string(t));
    const double p_star = wilson_required_level(t, static_cast<double>(n));
    EXPECT_NEAR(p_star, t + kZ * std::sqrt(t * (1.0 - t) / static_cast<double>(n)), 1e-15);
    EXPECT_NEAR(wilson_lower_bound(p_star, static_cast<double>(n)), t, 1e-12);
    const uint64_t k = static_cast<uint64_t>(std::ceil(p_star * static_cast<double>(n)));
    ASSERT_LE(k, n);
    EXPECT_GE(wilson_interval(k, n).lo, t - 1e-12);
    EXPECT_LT(wilson_interval(k - 1, n).lo, t);
    // The level the quantile form constrains: Q_{1 - p*}(g) >= 0.
    // The quantile form constrains g_(m+1), m = N - k the failures allowed: the type 7 quantile
    // at m / (N - 1), at or below the level 1 - p*.
    const ChanceLevel c = chance_level(t, ChanceBound::wilson_lower, n);
    EXPECT_EQ(c.required_p, p_star);
    EXPECT_EQ(c.failures_allowed, static_cast<int64_t>(n - k));
    EXPECT_EQ(c.limit_state_probability, static_cast<double>(n - k) / static_cast<double>(n - 1));
    EXPECT_LE(c.limit_state_probability, 1.0 - p_star + 1e-12);
    EXPECT_TRUE(c.resolvable);
  }
}

// P(Binomial(n, q) <= k) summed term by term in long double (the direct computation).
long double binomial_cdf(uint64_t n, double q, int64_t k) {
  long double sum = 0.0L;
  for (int64_t j = 0; j <= k; ++j) {
    const long double jj = static_cast<long double>(j), nn = static_cast<long double>(n);
    const long double log_term = std::lgamma(nn + 1) - std::lgamma(jj + 1) - std::lgamma(nn - jj + 1) +
                                 jj * std::log(static_cast<long double>(q)) +
                                 (nn - jj) * std::log1p(-static_cast<long double>(q));
    sum += std::exp(log_term);
  }
  return sum;
}

TEST(ChanceBound, OrderStatisticAllowsTheLargestFailureCountWithBinomialCdfAtMostFivePercent) {
  // k = max{k : P(Binomial(N, 1 - t) <= k) <= 0.05}: "at most k of N fail" rejects
  // P(fail) >= 1 - t at 95 %.
  for (const auto& [n, t] : std::vector<std::pair<uint64_t, double>>{
           {300, 0.99}, {1000, 0.99}, {500, 0.95}, {10000, 0.999}, {2000, 0.9}}) {
    SCOPED_TRACE(std::to_string(n) + " " + std::to_string(t));
    const int64_t k = order_statistic_failures(t, n);
    ASSERT_GE(k, 0);
    EXPECT_LE(binomial_cdf(n, 1.0 - t, k), 0.05L);
    EXPECT_GT(binomial_cdf(n, 1.0 - t, k + 1), 0.05L);
    const ChanceLevel c = chance_level(t, ChanceBound::order_statistic, n);
    EXPECT_EQ(c.failures_allowed, k);
    EXPECT_EQ(c.required_p, static_cast<double>(static_cast<int64_t>(n) - k) / static_cast<double>(n));
  }
  // Hand values: N = 1000, t = 0.99 (mean 10 failures): P(F <= 4) = 0.0287, P(F <= 5) = 0.0661.
  EXPECT_EQ(order_statistic_failures(0.99, 1000), 4);
  // Zero failures need t^N <= 0.05: N >= ln 0.05 / ln 0.99 = 298.07, so 298 cannot, 299 can.
  EXPECT_EQ(order_statistic_failures(0.99, 298), -1);
  EXPECT_EQ(order_statistic_failures(0.99, 299), 0);
}

TEST(ChanceBound, SamplesNeededToResolveATarget) {
  // none: the rule of three, N >= 3 / (1 - t).
  EXPECT_EQ(chance_min_samples(0.99, ChanceBound::none), 300u);
  EXPECT_EQ(chance_min_samples(0.9, ChanceBound::none), 30u);  // 3 / (1 - 0.9) rounds to 30.000000000000007
  EXPECT_EQ(chance_min_samples(0.99999, ChanceBound::none), 300000u);
  // wilson_lower: zero failures give L = N / (N + z^2) >= t, N >= z^2 t / (1 - t): 380.3 -> 381 at 0.99.
  for (double t : {0.9, 0.99, 0.999, 0.99999}) {
    const uint64_t n = chance_min_samples(t, ChanceBound::wilson_lower);
    EXPECT_EQ(n, static_cast<uint64_t>(std::ceil(kZ * kZ * t / (1.0 - t)))) << t;
    EXPECT_GE(wilson_interval(n, n).lo, t) << t;
    EXPECT_LT(wilson_interval(n - 1, n - 1).lo, t) << t;
  }
  EXPECT_EQ(chance_min_samples(0.99, ChanceBound::wilson_lower), 381u);
  // order_statistic: t^N <= 0.05.
  EXPECT_EQ(chance_min_samples(0.99, ChanceBound::order_statistic), 299u);
  EXPECT_EQ(chance_min_samples(0.95, ChanceBound::order_statistic), 59u);  // ln 0.05 / ln 0.95 = 58.4
  EXPECT_FALSE(chance_level(0.99, ChanceBound::wilson_lower, 380).resolvable);
  EXPECT_TRUE(chance_level(0.99, ChanceBound::wilson_lower, 381).resolvable);
}

TEST(ChanceBound, UnresolvableTargetIsAnInputErrorSayingHowManySamplesItNeeds) {
  // 0.99999 with N = 500: wilson_lower needs z^2 0.99999 / 1e-5 = 384142.04 -> 384143 samples;
  // none, the rule of three 3 / 1e-5 = 300000.
  for (const auto& [bound, needs] : std::vector<std::pair<std::string, std::string>>{
           {"wilson_lower", "N >= 384143"}, {"none", "N >= 300000"}, {"order_statistic", "N >= 299572"}}) {
    SCOPED_TRACE(bound);
    const Study s = parse(two_variable_study(kUncertain, 0.99999, 0.1, 0.8,
                                             "chance_bound = \"" + bound + "\"\n"));
    try {
      optimize_study(s, quick());
      ADD_FAILURE() << "no InputError";
    } catch (const InputError& e) {
      const std::string msg = e.what();
      EXPECT_NE(msg.find("opt_test.toml:"), std::string::npos) << msg;
      EXPECT_NE(msg.find("optimize.constraints p_success min = 0.99999:"), std::string::npos) << msg;
      EXPECT_NE(msg.find("N = 500 inner samples (optimize.inner_samples / --samples)"), std::string::npos) << msg;
      EXPECT_NE(msg.find(needs), std::string::npos) << msg;
    }
  }
  // ln 0.05 / ln 0.99999 = 299571.7 -> 299572 (the order_statistic case above).
  EXPECT_EQ(chance_min_samples(0.99999, ChanceBound::order_statistic),
            static_cast<uint64_t>(std::ceil(std::log(0.05) / std::log(0.99999))));
}

// The guarantee. One design variable (the hydrogen reserve) against a uniform stack efficiency:
// minimise the mean takeoff mass subject to P(success) >= 0.95 with N = 400 inner samples, over
// 40 inner seeds; each optimum's true P(success) is analytic (below), and 100 000 fresh samples
// confirm it (an estimate alone, standard error 0.0007 from one common sample, turned designs at
// 0.9500-0.9505 into misses). The success probability rises with
// the reserve, so the optimum is the smallest reserve whose in-sample count passes: its true
// P(success) is below 0.95 exactly when the design x_t with true P = 0.95 passes, which for
// wilson_lower happens with P(Binomial(400, 0.95) >= ceil(400 p*)) = 2.6 % (p* = 0.97136, 389 of
// 400), for order_statistic with P(Binomial(400, 0.05) <= k) <= 5 %, and for none with
// P(Binomial(400, 0.95) >= 380) = 56 %.
// The assertion is a binomial test of "the miss rate is at most 5 %": with 40 seeds, 6 or more
// misses have probability 1.4 % under a 5 % miss rate, so at most 5 misses (>= 35 of 40 seeds
// meeting the target) is required; none (about half the seeds miss) must fail it.
// Measured (this build): wilson_lower 38 of 40 (95 %), order_statistic 36 of 40, none 17 of 40
// (12 s).
std::string guarantee_study(const std::string& bound) {
  return R"(
[study]
name = "guarantee"
kind = "reliability"
seed = 1
[wing]
lift_coefficient_mode = "required"
[sizing]
tolerance_kg = 1e-9
max_iterations = 200
[fuel_cell]
efficiency = { dist = "uniform", min = 0.45, max = 0.60, nominal = 0.55 }
[optimize]
inner_samples = 400
max_evaluations = 40
relative_tolerance = 1e-7
chance_bound = ")" + bound + R"("
[optimize.objective]
output = "takeoff_mass_kg"
statistic = "mean"
[[optimize.variables]]
path = "mission.reserve_fraction"
min = 0.0
max = 0.8
start = 0.8
[[optimize.constraints]]
type = "p_success"
min = 0.95
)";
}

int seeds_meeting_the_target(const std::string& bound, int seeds, std::vector<double>& truth) {
  const Study s = parse(guarantee_study(bound));
  int met = 0;
  for (int seed = 1; seed <= seeds; ++seed) {
    OptimizeOptions o = quick();
    o.has_seed = true;
    o.seed = static_cast<uint64_t>(seed);
    const OptimizeResult r = optimize_study(s, o);
    EXPECT_TRUE(r.feasible) << bound << " seed " << seed << ": " << r.message;
    // The true P(success), analytic (test_support.hpp).
    const NominalDesign d = size_nominal(r.best_study);
    truth.push_back(test::uniform_efficiency_p_success(
        d.sizing.mission.hydrogen_kg,
        d.hydrogen_loaded_kg * r.best_study.aircraft.storage.usable_fraction,
        r.best_study.requirements.landing_reserve_fraction, 0.55, 0.45, 0.60));
    // ... which 100 000 fresh samples confirm (within 4.5 standard errors).
    const RobustEvaluator fresh(s, 100000, 1000003, 2, SampleRole::check);
    const double estimate = fresh.evaluate(r.best_evaluation().x).p_success;
    EXPECT_NEAR(estimate, truth.back(), 4.5 * std::sqrt(truth.back() * (1.0 - truth.back()) / 1e5) + 1e-9)
        << bound << " seed " << seed;
    if (truth.back() >= 0.95) ++met;
  }
  return met;
}

TEST(ChanceBound, BoundedOptimaMeetTheTrueTargetInAtLeast95PercentOfSeeds) {
  constexpr int kSeeds = 40;
  constexpr int kMaxMisses = 5;  // P(Binomial(40, 0.05) >= 6) = 0.014
  std::vector<double> wilson_truth, order_truth, none_truth;
  const int wilson = seeds_meeting_the_target("wilson_lower", kSeeds, wilson_truth);
  const int order = seeds_meeting_the_target("order_statistic", kSeeds, order_truth);
  const int none = seeds_meeting_the_target("none", kSeeds, none_truth);
  std::string table = "true P(success): wilson_lower / order_statistic / none\n";
  for (size_t j = 0; j < static_cast<size_t>(kSeeds); ++j) {
    table += std::to_string(wilson_truth[j]) + " / " + std::to_string(order_truth[j]) + " / " +
             std::to_string(none_truth[j]) + "\n";
  }
  EXPECT_GE(wilson, kSeeds - kMaxMisses) << table;
  EXPECT_GE(order, kSeeds - kMaxMisses) << table;
  // The contrast: the in-sample constraint gives no such guarantee.
  EXPECT_LT(none, kSeeds - kMaxMisses) << table;
  std::printf("true P(success) >= 0.95 in %d seeds: wilson_lower %d, order_statistic %d, none %d\n",
              kSeeds, wilson, order, none);
}

// ---- HDF5 and the command line ------------------------------------------------------------------

template <class T>
std::vector<T> read_dataset(hid_t file, const std::string& path, hid_t type) {
  const hid_t d = H5Dopen2(file, path.c_str(), H5P_DEFAULT);
  EXPECT_GE(d, 0) << path;
  if (d < 0) return {};
  const hid_t space = H5Dget_space(d);
  const hssize_t n = H5Sget_simple_extent_npoints(space);
  std::vector<T> v(static_cast<size_t>(n));
  H5Dread(d, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data());
  H5Sclose(space);
  H5Dclose(d);
  return v;
}

TEST(OptimizeFile, HistoryBestAndCheckAreWritten) {
  const Study s = parse(two_variable_study(kUncertain, 0.9, 0.1, 0.8));
  OptimizeOptions o = quick();
  o.check = true;
  const OptimizeResult r = optimize_study(s, o);
  const std::string path = temp_path("file.h5");
  std::filesystem::remove(path);
  write_optimize_h5(path, s, r);
  ASSERT_TRUE(std::filesystem::exists(path));
  EXPECT_FALSE(std::filesystem::exists(path + ".partial"));
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  const hid_t f = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  ASSERT_GE(f, 0);
  const size_t n = r.history.size();
  const auto v = read_dataset<double>(f, "/optimization/history/variables/mission.cruise_speed_m_s", H5T_NATIVE_DOUBLE);
  ASSERT_EQ(v.size(), n);
  for (size_t i = 0; i < n; ++i) EXPECT_EQ(v[i], r.history[i].x[0]);
  EXPECT_EQ(read_dataset<double>(f, "/optimization/history/objective", H5T_NATIVE_DOUBLE).size(), n);
  EXPECT_EQ(read_dataset<double>(f, "/optimization/history/constraints/p_success_min", H5T_NATIVE_DOUBLE).size(), n);
  const auto feasible = read_dataset<uint8_t>(f, "/optimization/history/feasible", H5T_NATIVE_UINT8);
  ASSERT_EQ(feasible.size(), n);
  EXPECT_EQ(feasible[static_cast<size_t>(r.best)], 1);
  EXPECT_EQ(read_dataset<double>(f, "/optimization/best/objective", H5T_NATIVE_DOUBLE),
            std::vector<double>{r.best_evaluation().objective});
  EXPECT_EQ(read_dataset<double>(f, "/optimization/check/p_success_ci95", H5T_NATIVE_DOUBLE).size(), 2u);
  EXPECT_EQ(read_dataset<uint64_t>(f, "/optimization/check/trials", H5T_NATIVE_UINT64),
            std::vector<uint64_t>{2000});
  for (const Evaluation& e : r.history) {
    for (double c : e.violations) EXPECT_TRUE(std::isfinite(c));
    EXPECT_TRUE(std::isfinite(e.objective));
  }
  H5Fclose(f);
  std::filesystem::remove(path);
}

// Review finding (issue 9): a candidate whose values break a relation between fields that only
// the simulated transition checks (cruise speed -> transition.target_airspeed_m_s <= 100 m/s)
// threw through NLopt's C code and aborted the search with exit 2 after 3 evaluations. It is an
// invalid candidate now, and the search goes on.
TEST(Optimize, CandidateThatFailsValidationIsInvalidNotAnAbortedSearch) {
  std::string text = two_variable_study(kUncertain, 0.9, 0.1, 1.0, "algorithm = \"direct_l\"\n");
  text.replace(text.find("max = 28.0"), 10, "max = 150.0");
  Study s = parse_study(text, "opt_test.toml", {parse_override("mission.transition_model=\"simulated\""),
                                                parse_override("transition.step_s=0.01")});
  // One candidate above the limit: invalid, with the validator's message, and no exception.
  const RobustEvaluator evaluator(s, 40, 7, 2);  // 35 resolve the target 0.9 (wilson_lower)
  const std::vector<double> too_fast{120.0, 0.5};
  Evaluation e;
  ASSERT_NO_THROW(e = evaluator.evaluate(too_fast));
  EXPECT_EQ(e.status, CandidateStatus::invalid);
  EXPECT_NE(e.message.find("transition.target_airspeed_m_s = 120"), std::string::npos) << e.message;
  EXPECT_FALSE(e.feasible);
  // The global search over [12, 150] m/s goes on past such candidates to its budget.
  OptimizeOptions o = quick();
  o.inner_samples = 40;
  o.max_evaluations = 12;
  const OptimizeResult r = optimize_study(s, o);
  EXPECT_GE(r.history.size(), 10u);  // the main search's share and the polish (it was 3)
  for (const OptimizeRunRecord& run : r.runs) EXPECT_NE(run.termination, "FORCED_STOP");
  const auto invalid = std::count_if(r.history.begin(), r.history.end(), [](const Evaluation& x) {
    return x.status == CandidateStatus::invalid;
  });
  EXPECT_GE(invalid, 1);
  EXPECT_TRUE(r.best_evaluation().status == CandidateStatus::evaluated);
}

// An exception inside an NLopt callback (here: the progress callback) never unwinds through C: it
// stops the run, the NLopt handle is freed, and it reaches the caller after nlopt_optimize.
TEST(Optimize, ExceptionInsideTheSearchStopsItAndReachesTheCaller) {
  const Study s = parse(two_variable_study(kUncertain, 0.9, 0.1, 1.0));
  for (const char* algorithm : {"cobyla", "bobyqa", "direct_l"}) {
    Study t = s;
    t.optimize.algorithm = algorithm == std::string("cobyla")   ? OptimizeAlgorithm::cobyla
                           : algorithm == std::string("bobyqa") ? OptimizeAlgorithm::bobyqa
                                                                : OptimizeAlgorithm::direct_l;
    OptimizeOptions o = quick();
    o.inner_samples = 50;
    int seen = 0;
    o.on_evaluation = [&seen](const Evaluation&) {
      if (++seen == 3) throw std::runtime_error("stop at 3");
    };
    try {
      optimize_study(t, o);
      ADD_FAILURE() << algorithm << ": no exception";
    } catch (const std::runtime_error& e) {
      EXPECT_STREQ(e.what(), "stop at 3") << algorithm;
    }
    EXPECT_EQ(seen, 3) << algorithm << ": the search went on after the exception";
  }
}

}  // namespace
}  // namespace h2vtol
