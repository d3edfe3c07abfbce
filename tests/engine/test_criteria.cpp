// The success criteria (engine/evaluation/criteria.hpp), each made to bind alone and checked
// through its three consumers: `h2vtol run` (the failure bits of every sample), `h2vtol size`
// (the design checks) and `h2vtol optimize` (the limit state, negative exactly when a sample
// fails). The levers come from the seed example (9.78 kg, hover 970 W, C_L,max 1.4,
// T/W 5 x 36 N / (9.78 kg g) = 1.88, hydrogen sized with a 40 % reserve), flown at the default
// C_L from L = W (0.49 in cruise).
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "h2vtol/engine/evaluation/criteria.hpp"
#include "h2vtol/engine/evaluation/design.hpp"
#include "h2vtol/engine/exec/optimize.hpp"
#include "h2vtol/engine/exec/run.hpp"
#include "h2vtol/engine/study/study.hpp"

namespace h2vtol {
namespace {

struct Case {
  const char* name;
  Criterion criterion;
  uint32_t bit;
  std::vector<std::string> sets;  // --set overrides that make it bind
  // The sampled field (its spread is too small to matter, unless it is the lever itself).
  std::string sampled = "[avionics]\nmass_kg = { dist = \"uniform\", min = 0.3, max = 0.30001, nominal = 0.3 }\n";
  bool size_sizes = true;  // `h2vtol size` converges (the ground speed case is infeasible)
};

std::vector<Case> cases() {
  std::vector<Case> c;
  // Landing hydrogen: 60 % asked at landing, 40 % carried as reserve (eq. 58).
  c.push_back({"hydrogen", Criterion::hydrogen, kFailHydrogen,
               {"requirements.landing_reserve_fraction=0.6"}});
  // Peak power: hover 970 W > 800 W stack + 100 W battery.
  c.push_back({"power", Criterion::power, kFailPower,
               {"fuel_cell.rated_power_W=800", "battery.max_power_W=100"}});
  // Battery energy: (970 - 800) W over 2 min of hover > 0.01 kg x 150 Wh/kg = 1.5 Wh.
  c.push_back({"battery_energy", Criterion::battery_energy, kFailBatteryEnergy,
               {"fuel_cell.rated_power_W=800", "battery.mass_kg=0.01"}});
  // Thrust-to-weight 1.88 < 2.5.
  c.push_back({"thrust_to_weight", Criterion::thrust_to_weight, kFailThrustToWeight,
               {"requirements.min_thrust_to_weight=2.5"}});
  // Cruise at the seed's fixed C_L 0.6 > C_L,max 0.5; the loiter hovers.
  c.push_back({"cruise_stall", Criterion::cruise_stall, kFailStall,
               {"wing.max_lift_coefficient=0.5", "wing.lift_coefficient_mode=\"fixed\""}});
  // Loiter at V_Pmin needs C_L = sqrt(3 C_D0 / K) = sqrt(3 x 0.025 / 0.05) = 1.22 > 1.0; cruise
  // flies at 0.6.
  c.push_back({"loiter_stall", Criterion::loiter_stall, kFailStall,
               {"wing.max_lift_coefficient=1.0", "mission.loiter_s=600",
                "mission.loiter_mode=\"cruise_min_power\""}});
  // Ground speed: a headwind of 20-20.5 m/s at 20 m/s airspeed (the nominal design is sized in
  // still air; `size` with a 20 m/s headwind is infeasible).
  // Tank volume: the 17.5 g of hydrogen sized at 350 bar and 15 C (24.0 kg/m^3) need 0.73 L > 0.5 L.
  c.push_back({"tank_volume", Criterion::tank_volume, kFailTankVolume, {"storage.max_volume_L=0.5"}});
  // Rotor clearance: rotors 2 and 4 are |x_r| = 0.45 m apart, less than a diameter (0.5 m).
  c.push_back({"rotor_clearance", Criterion::rotor_clearance, kFailRotorClearance,
               {"geometry.rear_rotor_x_m=-0.45"}});
  Case wind{"ground_speed", Criterion::ground_speed, kFailWind, {}};
  // A nominal must lie in its distribution's support (issue 15): a normal of 20.25 +- 0.05 m/s
  // truncated to [0, 20.5], whose draws are all 20-20.5 m/s (20 is 5 std below the mean).
  wind.sampled = "[wind]\nspeed_m_s = { dist = \"truncated_normal\", mean = 20.25, std = 0.05, "
                 "min = 0.0, max = 20.5, nominal = 0.0 }\n";
  wind.size_sizes = false;
  c.push_back(wind);
  return c;
}

std::string study_text(const Case& c) {
  return "[study]\nname = \"criteria\"\nkind = \"reliability\"\nsamples = 200\nseed = 3\n" + c.sampled +
         R"([optimize]
inner_samples = 200
check_samples = 200
[optimize.objective]
output = "takeoff_mass_kg"
[[optimize.variables]]
path = "payload.mass_kg"
min = 1.9
max = 2.1
start = 2.0
[[optimize.constraints]]
type = "p_success"
min = 0.5
)";
}

Study study_of(const Case& c, bool with_lever) {
  std::vector<Override> o;
  if (with_lever) {
    for (const std::string& s : c.sets) o.push_back(parse_override(s));
  }
  return parse_study(study_text(c), std::string(c.name) + ".toml", o);
}

TEST(Criteria, EachCriterionBindsAloneThroughRunSizeAndOptimize) {
  for (const Case& c : cases()) {
    SCOPED_TRACE(c.name);
    const Study control = study_of(c, false);
    const Study s = study_of(c, true);

    // h2vtol run: every sample fails, with this criterion's bit alone.
    const RunResult r = run_study(s, {});
    EXPECT_EQ(r.successes, 0u);
    for (int bit = 0; bit < kFailureBitCount; ++bit) {
      EXPECT_EQ(r.failure_counts[bit], (1u << bit) == c.bit ? r.samples : 0u)
          << failure_bit_name(bit);
    }
    if (c.size_sizes) {
      // The control (same study without the lever) succeeds everywhere, except the ground speed
      // case whose headwind is the sampled field itself.
      EXPECT_EQ(run_study(control, {}).successes, control.run.samples);
    }

    // h2vtol size: the design check of this criterion alone fails (the headwind case: the
    // design cannot be sized, and the ground-speed check says why).
    Study sized_study = s;
    if (!c.size_sizes) sized_study.mission.wind.speed_m_s = 20.0;
    const SizedDesign d = size_study(sized_study);
    EXPECT_EQ(d.result.status == SizingStatus::converged, c.size_sizes);
    const CriteriaResult& k = d.checks.criteria;
    EXPECT_FALSE(d.checks.all_ok());
    if (!c.size_sizes) {
      // Not flown: the design stays at the loop's start (21.8 kg), where only the ground speed
      // and the thrust-to-weight ratio have a margin.
      EXPECT_EQ(d.result.status, SizingStatus::infeasible);
      EXPECT_FALSE(k.mission_flown);
      EXPECT_FALSE(d.checks.ground_speed_ok);
      EXPECT_TRUE(k.failures & kFailWind);
    } else {
    for (int j = 0; j < kCriterionCount; ++j) {
      const bool binds = static_cast<Criterion>(j) == c.criterion;
      EXPECT_EQ(k.margin[j] < 0.0, binds) << criterion_name(j) << " margin " << k.margin[j];
    }
    EXPECT_EQ(k.failures, c.bit);
    const bool checks[kCriterionCount] = {d.checks.hydrogen_ok,      d.checks.power_ok,
                                          d.checks.battery_ok,       d.checks.thrust_to_weight_ok,
                                          d.checks.cruise_stall_ok,  d.checks.loiter_stall_ok,
                                          d.checks.ground_speed_ok,  d.checks.fuel_cell_curve_ok,
                                          d.checks.tank_volume_ok,   d.checks.rotor_clearance_ok};
    for (int j = 0; j < kCriterionCount; ++j) {
      EXPECT_EQ(checks[j], static_cast<Criterion>(j) != c.criterion) << criterion_name(j);
    }
      const SizedDesign ok = size_study(control);
      EXPECT_TRUE(ok.checks.all_ok());
      EXPECT_GT(ok.checks.criteria.limit_state(), 0.0);
    }

    // h2vtol optimize: the limit state of every sample is negative (its median too), the
    // indicator estimate is 0, and the candidate violates the chance constraint (no sample can
    // fly its mission into the headwind: no objective either).
    const RobustEvaluator evaluator(s, 200, 3, 2);
    const Evaluation e = evaluator.evaluate(std::vector<double>{2.0});
    EXPECT_EQ(e.status, c.size_sizes ? CandidateStatus::evaluated : CandidateStatus::nothing_flew);
    EXPECT_EQ(e.successes, 0u);
    EXPECT_LT(e.limit_state_quantile, 0.0);
    EXPECT_FALSE(e.feasible);
    if (c.size_sizes) {
      const Evaluation ok = RobustEvaluator(control, 200, 3, 2).evaluate(std::vector<double>{2.0});
      EXPECT_EQ(ok.successes, 200u);
      EXPECT_GT(ok.limit_state_quantile, 0.0);
      EXPECT_TRUE(ok.feasible);
    }
  }
}

// The fuel cell curve has no continuous margin: a failing sample gets -kMarginlessFailure. The
// loader refuses a stack rating above the curve's maximum, so the lever is an as-built cell area
// (sampled) far below the nominal 120 cm2: 500 W rated, 10 cells of ~50 cm2 give ~240 W.
TEST(Criteria, FuelCellCurveBindsAloneInTheSamples) {
  Case c{"fuel_cell_curve", Criterion::fuel_cell_curve, kFailFuelCellCurve,
         {"fuel_cell.model=\"polarization\"", "fuel_cell.cell_count=10",
          "fuel_cell.rated_power_W=500"}};
  // The nominal 120 cm2 in the support (issue 15): 50.5 +- 0.1 cm2 truncated to [50, 120].
  c.sampled = "[fuel_cell]\ncell_area_cm2 = { dist = \"truncated_normal\", mean = 50.5, std = 0.1, "
              "min = 50.0, max = 120.0, nominal = 120.0 }\n";
  const Study s = study_of(c, true);
  const RunResult r = run_study(s, {});
  EXPECT_EQ(r.successes, 0u);
  EXPECT_EQ(r.failure_counts[8], r.samples);  // fuel_cell_curve
  const Evaluation e = RobustEvaluator(s, 200, 3, 2).evaluate(std::vector<double>{2.0});
  ASSERT_EQ(e.status, CandidateStatus::evaluated);
  EXPECT_EQ(e.successes, 0u);
  EXPECT_LT(e.limit_state_quantile, 0.0);
  // The design checks of the same aircraft as built (the loader's check bypassed on purpose).
  Study built = s;
  built.aircraft.fuel_cell.cell_area_cm2 = 50.0;
  const SizedDesign d = size_study(built);
  EXPECT_FALSE(d.checks.fuel_cell_curve_ok);
  EXPECT_EQ(d.checks.criteria.margin[static_cast<int>(Criterion::fuel_cell_curve)], -kMarginlessFailure);
}

// By construction: a bit is set exactly when its criterion's margin is < 0, and the limit state
// is the smallest margin (1 when none applies).
TEST(Criteria, FailureBitsAreTheNegativeMarginsAndTheLimitStateIsTheirMinimum) {
  const Study base = parse_study("[study]\nkind = \"sizing\"\n", "c.toml");
  for (double tw_min : {0.0, 1.5, 1.88, 2.5}) {
    for (double landing : {0.1, 0.4, 0.6}) {
      Study s = base;
      s.requirements.min_thrust_to_weight = tw_min;
      s.requirements.landing_reserve_fraction = landing;
      const SizedDesign d = size_study(s);
      const CriteriaResult& k = d.checks.criteria;
      uint32_t bits = 0;
      double smallest = std::numeric_limits<double>::infinity();
      for (int j = 0; j < kCriterionCount; ++j) {
        if (k.margin[j] < 0.0) bits |= criterion_failure_bit(static_cast<Criterion>(j));
        smallest = std::min(smallest, k.margin[j]);
      }
      EXPECT_EQ(k.failures, bits);
      EXPECT_EQ(k.limit_state(), smallest);
      EXPECT_EQ(k.limit_state() < 0.0, k.failures != 0);
      // T/W margin (eq. 82): (5 x 36 / (m g) - min) / min, g = 9.81 m/s2 (constants.hpp).
      const double tw = 5 * 36.0 / (d.result.masses.total_kg * 9.81);
      if (tw_min > 0.0) {
        EXPECT_NEAR(k.margin[static_cast<int>(Criterion::thrust_to_weight)], (tw - tw_min) / tw_min, 1e-12);
      } else {
        EXPECT_TRUE(std::isinf(k.margin[static_cast<int>(Criterion::thrust_to_weight)]));
      }
    }
  }
}

}  // namespace
}  // namespace h2vtol
