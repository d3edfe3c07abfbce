// README's headline numbers, held here so that the docs cannot drift: each is recomputed by the
// engine and compared at the precision README prints it. A change of the physics that moves one
// must update README (and this file) in the same commit.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "h2vtol/engine/evaluation/analyses.hpp"
#include "h2vtol/engine/evaluation/design.hpp"
#include "h2vtol/engine/exec/optimize.hpp"
#include "h2vtol/engine/exec/run.hpp"
#include "h2vtol/engine/exec/sensitivity_run.hpp"
#include "h2vtol/engine/study/study.hpp"
#include "h2vtol/engine/uq/statistics.hpp"

namespace h2vtol {
namespace {

const std::string kSeed = std::string(H2VTOL_SOURCE_DIR) + "/studies/seed_example.toml";
const std::string kBaseline = std::string(H2VTOL_SOURCE_DIR) + "/studies/baseline.toml";

// README prints v to `decimals` places: the computed value rounds to it.
void expect_printed(double computed, double printed, int decimals, const char* what) {
  const double half = 0.5 * std::pow(10.0, -decimals);
  EXPECT_LE(std::abs(computed - printed), half * (1 + 1e-9)) << what << ": computed " << computed;
}

constexpr double kRadToDeg = 180.0 / 3.14159265358979323846;

TEST(ReadmeNumbers, SeedExampleSizing) {
  // README: "Seed example: converged in 3 iterations (21.8 -> 9.943 -> 9.783 -> 9.779 kg),
  // P_hover 970 W, P_cruise 245 W, E 251 Wh ... 103 km".
  const SizedDesign d = size_study(load_study(kSeed));
  ASSERT_EQ(d.result.status, SizingStatus::converged);
  EXPECT_EQ(d.result.iterations, 3);
  expect_printed(d.result.masses.total_kg, 9.779, 3, "takeoff mass");
  expect_printed(d.result.mass_history_kg.x[1], 9.943, 3, "iteration 1");
  expect_printed(d.result.mass_history_kg.x[2], 9.783, 3, "iteration 2");
  expect_printed(d.result.mission.hover_power_W, 970, 0, "hover power");
  expect_printed(d.result.mission.cruise_power_W, 245, 0, "cruise power");
  expect_printed(d.result.mission.energy_J / 3600.0, 251, 0, "mission energy");
  expect_printed(d.result.metrics.cruise_range_m / 1000.0, 103, 0, "cruise range");
  EXPECT_TRUE(d.checks.all_ok());
}

TEST(ReadmeNumbers, SeedExampleTrimStabilityAndTransition) {
  const FlightDesign d = size_for_flight(load_study(kSeed));
  // h2vtol trim: hover 996 W (rotors 2-3 at +-0.74 deg of differential tilt, issue 16); cruise
  // alpha 6.20 deg, T 7.25 N; full tilt alpha 6.02 deg, elevator -3.01 deg, 258 W.
  const TrimAnalysis t = analyze_trim(d);
  expect_printed(t.hover_power_W, 996, 0, "hover trim power");
  expect_printed(t.hover.tilt_delta_rad[1] * kRadToDeg, 0.74, 2, "hover differential tilt");
  expect_printed(t.cruise.angle_of_attack_rad * kRadToDeg, 6.20, 2, "cruise alpha");
  expect_printed(t.cruise.thrust_N, 7.25, 2, "cruise thrust");
  expect_printed(t.full_tilt.angle_of_attack_rad * kRadToDeg, 6.02, 2, "full-tilt alpha");
  expect_printed(t.full_tilt.elevator_rad * kRadToDeg, -3.01, 2, "elevator");
  expect_printed(t.full_tilt.power_W, 258, 0, "full-tilt power");
  // h2vtol stability: Z_w -5.02 N s/m, M_q -1.052 N m s, L_p -2.44 N m s; yaw authority 3.58 N m
  // (differential tilt; 0.12 N m from the reaction torques alone before issue 16); the cruise
  // Dutch roll -0.32 +- 2.94i 1/s (damped by the estimated rate damping and the fin's side force).
  const StabilityAnalysis s = analyze_stability(d);
  expect_printed(s.Z_w_N_s_m, -5.02, 2, "Z_w");
  expect_printed(s.M_q_N_m_s, -1.052, 3, "M_q");
  expect_printed(s.L_p_N_m_s, -2.44, 2, "L_p");
  expect_printed(s.authority.max_moment_Nm[2], 3.58, 2, "yaw authority");
  bool dutch_roll = false;  // the pair near 2.94 rad/s, now with a negative real part
  for (const Mode& x : s.cruise_modes) {
    if (std::abs(x.im - 2.94) < 0.01) {
      dutch_roll = true;
      expect_printed(x.re, -0.32, 2, "Dutch roll real part");
    }
  }
  EXPECT_TRUE(dutch_roll);
  // h2vtol simulate: reached cruise in 9.07 s, 2.84 Wh (mean 1127 W), altitude loss 167 mm, max
  // pitch 8.43 deg, 0.09 s saturated.
  const TransitionResult r = simulate_design(d, nullptr, 10);
  EXPECT_TRUE(r.success());
  expect_printed(r.time_to_cruise_s, 9.07, 2, "time to cruise");
  expect_printed(r.energy_J / 3600.0, 2.84, 2, "transition energy");
  expect_printed(r.energy_J / r.time_to_cruise_s, 1127, 0, "mean power");
  expect_printed(r.altitude_loss_m * 1000.0, 167, 0, "altitude loss (mm)");
  expect_printed(r.max_pitch_rad * kRadToDeg, 8.43, 2, "max pitch");
  expect_printed(r.saturation_time_s, 0.09, 2, "time saturated");
}

TEST(ReadmeNumbers, ComponentModelsStudy) {
  // README, "Component models": 9.93 kg; motors 1.08 kg, wing 1.16 kg, stack 0.72 kg rated 430 W,
  // battery 0.25 kg, recharged to its allowed 20 % floor.
  const SizedDesign d =
      size_study(load_study(std::string(H2VTOL_SOURCE_DIR) + "/studies/components.toml"));
  ASSERT_EQ(d.result.status, SizingStatus::converged);
  EXPECT_TRUE(d.checks.all_ok()) << failed_criteria(d.checks);
  expect_printed(d.result.masses.total_kg, 9.93, 2, "takeoff mass");
  expect_printed(d.result.masses.components.motors_kg, 1.08, 2, "motors");
  expect_printed(d.result.masses.components.wing_kg, 1.16, 2, "wing");
  expect_printed(d.result.masses.fuel_cell_kg, 0.72, 2, "stack");
  expect_printed(d.result.aircraft.fuel_cell.rated_power_W, 430, 0, "rating");
  expect_printed(d.result.masses.battery_kg, 0.25, 2, "battery");
  EXPECT_NEAR(d.result.mission.min_state_of_charge, 0.2, 1e-9);
  // The seed example's warning: C_L 0.6 lifts 1.23 x the weight.
  const SizedDesign seed = size_study(load_study(kSeed));
  ASSERT_EQ(design_warnings(seed.result).size(), 1u);
  expect_printed(seed.result.mission.cruise_wing.lift_to_weight, 1.23, 2, "seed L/W");
}

TEST(ReadmeNumbers, BaselineProbabilityOfSuccess) {
  // README: P(success) = 0.99633 (10^8 samples). A 400 000-sample run of the same study (its
  // first 400 000 indices) must agree within its own 99.9 % Wilson interval (half-width
  // 3.29 sqrt(p (1 - p) / n) = 2.7e-4): a statistical check, not the 10^8 number itself.
  const Study s = load_study(kBaseline);
  RunOptions o;
  o.samples = 400000;
  const RunResult r = run_study(s, o);
  const Interval ci = wilson_interval(r.successes, r.trials, 0.999);
  EXPECT_LE(ci.lo, 0.99633) << r.p_success();
  EXPECT_GE(ci.hi, 0.99633) << r.p_success();
  // "its failures are all hydrogen"
  EXPECT_EQ(r.failure_counts[0], r.trials - r.successes);
}

}  // namespace
}  // namespace h2vtol

// ---- Issue 10: the aircraft as built, the published aircraft, the trade-offs, the robust design

namespace h2vtol {
namespace {

const std::string kAircraft = std::string(H2VTOL_SOURCE_DIR) + "/studies/aircraft/";

AsBuiltDesign analyzed(const std::string& name, const std::vector<Override>& sets = {}) {
  return analyze_as_built(load_study(kAircraft + name + ".toml", sets));
}
double ratio(const AsBuiltDesign& d) {
  return predicted_value(d.analysis, d.study.published.quantity) / d.study.published.value;
}

TEST(ReadmeNumbers, PublishedAircraftTable) {
  // README, "Published aircraft": published, predicted, ratio, and the term switched.
  const AsBuiltDesign ion = analyzed("ion_tiger");
  expect_printed(ion.analysis.loiter.endurance_s / 3600.0, 42.5, 1, "Ion Tiger loiter");
  expect_printed(ratio(ion), 1.63, 2, "Ion Tiger ratio");
  expect_printed(ion.analysis.loiter.power_W, 170, 0, "Ion Tiger loiter power");
  expect_printed(ratio(analyzed("ion_tiger", {{"fuel_cell.efficiency", "0.539"}})), 1.76, 2,
                 "Ion Tiger, stack at the published powerplant energy");
  expect_printed(ratio(analyzed("ion_tiger", {{"wing.zero_lift_drag_coefficient", "0.06"}})), 1.22,
                 2, "Ion Tiger, C_D0 doubled");
  expect_printed(ion.analysis.cruise.endurance_s / ion.study.published.value, 1.42, 2,
                 "Ion Tiger at 1.2 V_stall");
  // The model's usable net energy: 7.2 kWh (hydrogen x 0.5 x 0.9 x LHV).
  expect_printed(ion.analysis.built.usable_hydrogen_kg * 0.45 * 33.33, 7.2, 1, "Ion Tiger energy");

  const AsBuiltDesign ptero = analyzed("pterosoar");
  expect_printed(ptero.analysis.cruise.range_m / 1000.0, 784, 0, "Pterosoar range");
  expect_printed(ratio(ptero), 1.56, 2, "Pterosoar ratio");
  expect_printed(ptero.analysis.cruise.power_W, 49, 0, "Pterosoar cruise power");
  const AsBuiltDesign ptero_cd0 = analyzed("pterosoar", {{"wing.zero_lift_drag_coefficient", "0.035"}});
  expect_printed(ptero_cd0.analysis.cruise.power_W, 63, 0, "Pterosoar cruise power at C_D0 0.035");
  expect_printed(ratio(ptero_cd0), 1.22, 2, "Pterosoar ratio at C_D0 0.035");

  const AsBuiltDesign ds30 = analyzed("doosan_ds30");
  expect_printed(ds30.analysis.cruise.endurance_s / 3600.0, 3.28, 2, "DS30 endurance");
  expect_printed(ratio(ds30), 1.64, 2, "DS30 ratio");
  const AsBuiltDesign ds30_pp = analyzed("doosan_ds30", {{"rotor.forward_flight_model", "profile_power"}});
  expect_printed(ds30_pp.analysis.cruise.endurance_s / 3600.0, 2.50, 2, "DS30 profile power");
  expect_printed(ratio(ds30_pp), 1.25, 2, "DS30 ratio, profile power");

  const AsBuiltDesign eo = analyzed("energyor_quad");
  expect_printed(eo.analysis.hover.endurance_s / 3600.0, 1.53, 2, "EnergyOr hover");
  expect_printed(ratio(eo), 0.69, 2, "EnergyOr ratio");
  expect_printed(eo.analysis.hover.power_W, 1170, 0, "EnergyOr hover power");
  expect_printed(eo.analysis.built.hydrogen_kg * 1000.0 / ratio(eo), 179, 0, "EnergyOr H2 needed");
  expect_printed(ratio(analyzed("energyor_quad", {{"rotor.figure_of_merit", "0.75"}})), 0.80, 2,
                 "EnergyOr at FM 0.75");
}

TEST(ReadmeNumbers, TradeOffCentralDifferences) {
  // README, "Design trade-offs": takeoff mass per 1 % of each variable at the components.toml
  // design (9.926 kg), central differences of +-5 %, the closure to 1e-9 kg.
  const std::string study = std::string(H2VTOL_SOURCE_DIR) + "/studies/tradeoffs.toml";
  const std::vector<std::pair<std::string, double>> centre = {
      {"wing.area_m2", 0.8}, {"wing.span_m", 2.0}, {"rotor.radius_m", 0.25},
      {"mission.cruise_speed_m_s", 20.0}};
  auto mass = [&](const std::string& path, double factor) {
    std::vector<Override> sets{{"sizing.tolerance_kg", "1e-9"}};
    char buf[64];
    for (const auto& [p, v] : centre) {
      std::snprintf(buf, sizeof buf, "%.17g", p == path ? v * factor : v);
      sets.push_back({p, buf});
    }
    const SizedDesign d = size_study(load_study(study, sets));
    EXPECT_EQ(d.result.status, SizingStatus::converged);
    EXPECT_TRUE(d.checks.all_ok()) << path << " x " << factor << ": " << failed_criteria(d.checks);
    return d.result.masses.total_kg;
  };
  expect_printed(mass("", 1.0), 9.926, 3, "centre");
  const std::vector<std::pair<std::string, double>> printed = {
      {"wing.area_m2", 23.0}, {"wing.span_m", -6.6}, {"rotor.radius_m", 11.1},
      {"mission.cruise_speed_m_s", 14.3}};
  for (const auto& [path, g_per_percent] : printed) {
    const double slope = (mass(path, 1.05) - mass(path, 0.95)) * 1000.0 / 10.0;
    expect_printed(slope, g_per_percent, 1, path.c_str());
  }
}

TEST(ReadmeNumbers, RobustDesignOptimumIsInterior) {
  // README, "Robust design": the re-posed study's optimum, interior in five of six variables.
  const Study s = load_study(std::string(H2VTOL_SOURCE_DIR) + "/studies/robust_design.toml");
  const OptimizeResult r = optimize_study(s, OptimizeOptions{});
  ASSERT_TRUE(r.feasible) << r.message;
  const Evaluation& best = r.best_evaluation();
  const std::vector<double> printed = {0.300, 0.191, 19.4, 202, 0.341, 0.405};
  const std::vector<int> decimals = {3, 3, 1, 0, 3, 3};
  int interior = 0;
  for (size_t k = 0; k < printed.size(); ++k) {
    const DesignVariable& v = s.optimize.variables[k];
    expect_printed(best.x[k], printed[k], decimals[k], v.path.c_str());
    const double share = (best.x[k] - v.min) / (v.max - v.min);
    if (share > 0.02 && share < 0.98) ++interior;
  }
  EXPECT_EQ(interior, 5);
  expect_printed(best.objective, 8.449, 3, "mean takeoff mass");
  expect_printed(best.nominal_takeoff_mass_kg, 8.283, 3, "nominal takeoff mass");
  expect_printed(best.p_success, 0.99063, 5, "in-sample P(success)");
  ASSERT_TRUE(r.has_check);
  // The pooled out-of-sample check of 4 seeds x 200 000 and its verdict (chance_bound
  // wilson_lower: the design meets the target out of sample).
  EXPECT_EQ(r.check_trials, 800000u);
  expect_printed(static_cast<double>(r.check_successes) / static_cast<double>(r.check_trials),
                 0.99042, 5, "pooled out-of-sample P(success)");
  expect_printed(r.check_wilson.lo, 0.99021, 5, "pooled Wilson lower bound");
  EXPECT_EQ(r.check_verdict, CheckVerdict::demonstrated);
}

TEST(ReadmeNumbers, BaselineSobolIndices) {
  // README "Which uncertainty matters": studies/baseline_sensitivity.toml, the limit state's
  // total indices fuel cell efficiency 0.36, headwind 0.31, parasite drag 0.28, airframe mass
  // 0.06, payload 0.04; the failure indicator's largest total index is the headwind's.
  const Study s = load_study(std::string(H2VTOL_SOURCE_DIR) + "/studies/baseline_sensitivity.toml");
  const SensitivityRunResult r = run_sensitivity(s, RunOptions{});
  auto of = [&](const std::string& output) -> const SobolIndices& {
    for (const SensitivityOutput& o : r.outputs) {
      if (o.name == output) return o.indices;
    }
    throw std::runtime_error(output);
  };
  auto at = [&](const std::string& input) {
    for (size_t k = 0; k < r.inputs.size(); ++k) {
      if (r.inputs[k] == input) return k;
    }
    throw std::runtime_error(input);
  };
  EXPECT_EQ(r.evaluations, 163840u);
  const SobolIndices& g = of("limit_state");
  expect_printed(g.total[at("fuel_cell.efficiency")], 0.36, 2, "ST efficiency");
  expect_printed(g.total[at("wind.speed_m_s")], 0.31, 2, "ST headwind");
  expect_printed(g.total[at("wing.zero_lift_drag_coefficient")], 0.28, 2, "ST drag");
  expect_printed(g.total[at("airframe.mass_kg")], 0.06, 2, "ST airframe");
  expect_printed(g.total[at("payload.mass_kg")], 0.04, 2, "ST payload");
  const SobolIndices& f = of("failure");
  const size_t w = at("wind.speed_m_s");
  for (size_t k = 0; k < f.total.size(); ++k) EXPECT_LE(f.total[k], f.total[w]) << r.inputs[k];
}

}  // namespace
}  // namespace h2vtol
