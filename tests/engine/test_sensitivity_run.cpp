// study.kind = "sensitivity" end to end (exec/sensitivity_run.hpp): the Saltelli design through
// each base kind's model. The estimators themselves are tested on closed forms in
// test_sensitivity.cpp; here: the design's rows reach the model as the Saltelli scheme says
// (indices that must be exactly 0 are, an additive output's indices follow its inputs'
// variances), determinism, and the refusals.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <string>
#include <vector>

#include "h2vtol/engine/exec/run.hpp"
#include "h2vtol/engine/exec/sensitivity_run.hpp"
#include "h2vtol/engine/study/study.hpp"
#include "h2vtol/models/error.hpp"

namespace h2vtol {
namespace {

const std::string kStudies = std::string(H2VTOL_SOURCE_DIR) + "/studies/";

Study baseline_sensitivity(int samples) {
  return load_study(kStudies + "baseline.toml",
                    {{"study.kind", "sensitivity"}, {"study.samples", std::to_string(samples)}});
}

const SensitivityOutput& output(const SensitivityRunResult& r, const std::string& name) {
  for (const SensitivityOutput& o : r.outputs) {
    if (o.name == name) return o;
  }
  throw std::runtime_error("no output " + name);
}

int input(const SensitivityRunResult& r, const std::string& name) {
  for (size_t k = 0; k < r.inputs.size(); ++k) {
    if (r.inputs[k] == name) return static_cast<int>(k);
  }
  throw std::runtime_error("no input " + name);
}

TEST(SensitivityRun, BaselineTakeoffMassIndicesFollowTheMassVariances) {
  const Study s = baseline_sensitivity(4096);
  EXPECT_EQ(s.run.sampler, SamplerKind::monte_carlo);  // baseline.toml names its sampler
  RunOptions o;
  const SensitivityRunResult r = run_sensitivity(s, o);
  ASSERT_EQ(r.inputs.size(), s.sampled.size());
  const uint64_t d = r.inputs.size();
  EXPECT_EQ(r.evaluations, 4096 * (d + 2));
  // The takeoff mass (eq. 66 with the as-built values) is airframe + payload + the tank as built
  // (the loaded hydrogen / GD, eq. 59) + fixed masses: the efficiencies, the drag and the wind
  // do not enter it, so f(A_B^i) = f(A) to the bit for them and both estimators are exactly 0
  // (Saltelli: f_B (f_ABi - f_A) = 0; Jansen: (f_A - f_ABi)^2 = 0).
  const SobolIndices& m = output(r, "takeoff_mass_kg").indices;
  for (const char* none : {"fuel_cell.efficiency", "rotor.figure_of_merit", "rotor.motor_efficiency",
                           "wing.zero_lift_drag_coefficient", "wind.speed_m_s"}) {
    const size_t i = static_cast<size_t>(input(r, none));
    EXPECT_EQ(m.first_order[i], 0.0) << none;
    EXPECT_EQ(m.total[i], 0.0) << none;
  }
  // The mass is additive in its inputs, so S_i = ST_i = V_i / V: airframe normal, std 0.15
  // (V = 0.0225 kg^2); payload triangular (1.8, 2.0, 2.4): V = (a^2 + b^2 + c^2 - ab - ac - bc)
  // / 18 = 0.28 / 18 = 0.015556 kg^2; V the design's variance of the mass (its estimate: a
  // relative error ~ sqrt(2 / 2N) = 1.6 %). Tolerance 0.03: a few bootstrap half-widths (about
  // 0.02 at N = 4096) plus the variance's error.
  const size_t a = static_cast<size_t>(input(r, "airframe.mass_kg"));
  const size_t p = static_cast<size_t>(input(r, "payload.mass_kg"));
  EXPECT_NEAR(m.first_order[a], 0.0225 / m.variance, 0.03);
  EXPECT_NEAR(m.first_order[p], 0.28 / 18.0 / m.variance, 0.03);
  EXPECT_NEAR(m.total[a], m.first_order[a], 0.02);
  EXPECT_NEAR(m.total[p], m.first_order[p], 0.02);
  double sum = 0.0;
  for (double v : m.first_order) sum += v;
  EXPECT_NEAR(sum, 1.0, 0.03);
  // The limit state and the failure indicator are analysed too, every index finite.
  for (const char* name : {"limit_state", "failure"}) {
    const SobolIndices& g = output(r, name).indices;
    ASSERT_EQ(g.first_order.size(), d) << name;
    for (size_t i = 0; i < d; ++i) {
      EXPECT_TRUE(std::isfinite(g.first_order[i]) && std::isfinite(g.total[i])) << name;
      EXPECT_LE(g.first_order_ci[i].lo, g.first_order_ci[i].hi) << name;
    }
  }
  // The headwind drives the baseline's failures (the trip time grows without bound in the
  // Weibull tail): the largest total index of the failure indicator.
  const SobolIndices& f = output(r, "failure").indices;
  const size_t w = static_cast<size_t>(input(r, "wind.speed_m_s"));
  for (size_t i = 0; i < d; ++i) EXPECT_LE(f.total[i], f.total[w]) << r.inputs[i];
  EXPECT_GT(r.failures_a, 0u);
  EXPECT_LE(r.p_failure_a_ci95.lo, r.p_failure_a);
  EXPECT_GE(r.p_failure_a_ci95.hi, r.p_failure_a);
}

TEST(SensitivityRun, BitIdenticalAtOneAndTwoThreads) {
  const Study s = baseline_sensitivity(1500);  // not a multiple of the block: a short last one
  RunOptions one, two;
  one.threads = 1;
  two.threads = 2;
  const SensitivityRunResult a = run_sensitivity(s, one);
  const SensitivityRunResult b = run_sensitivity(s, two);
  ASSERT_EQ(a.outputs.size(), b.outputs.size());
  for (size_t k = 0; k < a.outputs.size(); ++k) {
    const SobolIndices& x = a.outputs[k].indices;
    const SobolIndices& y = b.outputs[k].indices;
    const size_t d = x.first_order.size();
    EXPECT_EQ(std::memcmp(x.first_order.data(), y.first_order.data(), d * sizeof(double)), 0);
    EXPECT_EQ(std::memcmp(x.total.data(), y.total.data(), d * sizeof(double)), 0);
    EXPECT_EQ(std::memcmp(x.first_order_ci.data(), y.first_order_ci.data(), d * sizeof(Interval)), 0);
    EXPECT_EQ(std::memcmp(x.total_ci.data(), y.total_ci.data(), d * sizeof(Interval)), 0);
  }
  EXPECT_EQ(a.failures_a, b.failures_a);
}

TEST(SensitivityRun, DesignSpaceAndTransitionBases) {
  // design_space: each row sized; the rotor radius sets the disk loading and so the hover power
  // and the mass closure: it leads the limit state's total index (studies/design_space.toml).
  {
    const Study s = load_study(kStudies + "design_space.toml",
                               {{"study.kind", "sensitivity"}, {"sensitivity.base", "design_space"},
                                {"study.samples", "1024"}, {"sensitivity.bootstrap", "200"}});
    const SensitivityRunResult r = run_sensitivity(s, RunOptions{});
    EXPECT_EQ(r.base, StudyKind::design_space);
    const SobolIndices& g = output(r, "limit_state").indices;
    const size_t radius = static_cast<size_t>(input(r, "rotor.radius_m"));
    for (size_t i = 0; i < g.total.size(); ++i) EXPECT_LE(g.total[i], g.total[radius]) << r.inputs[i];
  }
  // transition: a few 6-DOF flights per row kind (coarse steps), finite indices.
  {
    const Study s = load_study(kStudies + "transition.toml",
                               {{"study.kind", "sensitivity"}, {"sensitivity.base", "transition"},
                                {"study.samples", "4"}, {"transition.step_s", "0.01"},
                                {"sensitivity.bootstrap", "100"}});
    const SensitivityRunResult r = run_sensitivity(s, RunOptions{});
    EXPECT_EQ(r.evaluations, 4 * (r.inputs.size() + 2));
    for (const SensitivityOutput& o : r.outputs) {
      for (size_t i = 0; i < o.indices.total.size(); ++i) {
        EXPECT_TRUE(std::isfinite(o.indices.first_order[i]) && std::isfinite(o.indices.total[i]))
            << o.name;
      }
    }
  }
}

TEST(SensitivityRun, RefusalsNameTheReason) {
  auto message = [](const std::string& toml_tail, std::vector<Override> o) {
    try {
      load_study(kStudies + "baseline.toml", o);
      (void)toml_tail;
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  // An estimator of a failure probability is not a sensitivity analysis.
  EXPECT_NE(message("", {{"study.kind", "sensitivity"}, {"study.estimator", "form"}})
                .find("study.estimator"),
            std::string::npos);
  // Correlated inputs: the indices would mix partners' effects.
  try {
    parse_study(
        "[study]\nkind = \"sensitivity\"\nsamples = 16\n"
        "[fuel_cell]\nefficiency = { dist = \"uniform\", min = 0.5, max = 0.6 }\n"
        "[rotor]\nfigure_of_merit = { dist = \"uniform\", min = 0.7, max = 0.8 }\n"
        "[[correlation]]\nfields = [\"fuel_cell.efficiency\", \"rotor.figure_of_merit\"]\nrank = 0.6\n",
        "corr.toml");
    ADD_FAILURE() << "a correlated sensitivity study was accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("corr.toml"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("independent"), std::string::npos) << e.what();
  }
  // Nothing sampled.
  EXPECT_THROW(parse_study("[study]\nkind = \"sensitivity\"\nsamples = 16\n", "none.toml"), InputError);
  // run_study is not the entry of a sensitivity study.
  EXPECT_THROW(run_study(baseline_sensitivity(16), RunOptions{}), InputError);
  // The sampler is Sobol unless the file names one.
  const Study plain = parse_study(
      "[study]\nkind = \"sensitivity\"\nsamples = 16\n"
      "[fuel_cell]\nefficiency = { dist = \"uniform\", min = 0.5, max = 0.6 }\n",
      "plain.toml");
  EXPECT_EQ(plain.run.sampler, SamplerKind::sobol);
  const Study lhs = load_study(kStudies + "baseline.toml",
                               {{"study.kind", "sensitivity"}, {"study.sampler", "latin_hypercube"}});
  EXPECT_EQ(lhs.run.sampler, SamplerKind::latin_hypercube);
}

}  // namespace
}  // namespace h2vtol
