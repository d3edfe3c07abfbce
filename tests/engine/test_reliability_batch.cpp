// The reliability kind's batch form (engine/evaluation/reliability_batch.hpp and
// models/mission_batch.hpp) against its scalar reference: for every sample of a block, the
// outputs, the status and the failure bits of evaluate_block are bit for bit those of evaluate
// (fly_design + judge), over studies that reach every branch of the batch code: failures of each
// criterion, infeasible legs, values out of range, recharging, climbing, per-leg winds, a fixed
// C_L, the Oswald K, a per-litre tank with a volume limit, sized components and the download.
#include <gtest/gtest.h>

#include <bit>
#include <cstring>
#include <limits>
#include <random>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "h2vtol/engine/evaluation/kernels.hpp"
#include "h2vtol/engine/evaluation/reliability_batch.hpp"
#include "h2vtol/engine/evaluation/sample.hpp"
#include "h2vtol/engine/study/study.hpp"

namespace h2vtol {
namespace {

std::string read_file(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

std::string study_file(const char* name) {
  return read_file(std::string(H2VTOL_SOURCE_DIR) + "/studies/" + name);
}

// Replaces the first `from` in `text` by `to` (the test's edits of a study file).
std::string replace(std::string text, const std::string& from, const std::string& to) {
  const size_t at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at != std::string::npos) text.replace(at, from.size(), to);
  return text;
}

struct Counts {
  std::vector<uint64_t> status = std::vector<uint64_t>(kStatusCount, 0);
  uint32_t bits = 0;  // every failure bit seen
};

// Every sample of [0, n) by evaluate_block in blocks of `block` against evaluate (ASSERT: the
// first difference ends the comparison).
void compare(const Study& study, uint64_t n, uint64_t block, Counts& counts) {
  const std::unique_ptr<SampleKernel> kernel = make_kernel(study, n, study.run.seed);
  const auto* reliability = dynamic_cast<const ReliabilityKernel*>(kernel.get());
  EXPECT_NE(reliability, nullptr);
  if (reliability) {
    EXPECT_TRUE(reliability->batched()) << reliability->unbatched_reason();
  }
  const size_t d = kernel->input_fields().size();
  const size_t k_out = kernel->outputs().size();
  std::vector<double> in(d), out(k_out);
  for (uint64_t first = 0; first < n; first += block) {
    const uint64_t m = std::min(block, n - first);
    std::vector<double> inputs(d * m), outputs(k_out * m);
    std::vector<uint8_t> status(m);
    std::vector<uint32_t> failures(m);
    kernel->evaluate_block(first, m, inputs.data(), outputs.data(), m, status.data(),
                           failures.data());
    for (uint64_t j = 0; j < m; ++j) {
      const SampleOutcome r = kernel->evaluate(first + j, in.data(), out.data());
      ++counts.status[static_cast<size_t>(r.status)];
      counts.bits |= r.failures;
      ASSERT_EQ(status[j], static_cast<uint8_t>(r.status)) << "sample " << first + j;
      ASSERT_EQ(failures[j], r.failures) << "sample " << first + j;
      for (size_t k = 0; k < d; ++k) {
        ASSERT_EQ(std::memcmp(&inputs[k * m + j], &in[k], sizeof(double)), 0)
            << "sample " << first + j << " input " << k;
      }
      for (size_t k = 0; k < k_out; ++k) {
        ASSERT_EQ(std::memcmp(&outputs[k * m + j], &out[k], sizeof(double)), 0)
            << "sample " << first + j << " output " << kernel->outputs()[k].name << ": batch "
            << outputs[k * m + j] << ", scalar " << out[k];
      }
    }
  }
}

Counts expect_batch_equals_scalar(const Study& study, uint64_t n, uint64_t block) {
  Counts counts;
  compare(study, n, block, counts);
  return counts;
}

TEST(ReliabilityBatch, BaselineIsBitIdenticalToTheScalarPath) {
  const Study s = load_study(std::string(H2VTOL_SOURCE_DIR) + "/studies/baseline.toml");
  const Counts c = expect_batch_equals_scalar(s, 20000, 4096);
  EXPECT_GT(c.status[static_cast<int>(SampleStatus::success)], 0u);
  EXPECT_GT(c.status[static_cast<int>(SampleStatus::criteria_failed)], 0u);
}

TEST(ReliabilityBatch, EveryBranchIsBitIdenticalToTheScalarPath) {
  // The baseline widened until every criterion fails somewhere: winds above the airspeed
  // (mission_infeasible), low speeds (stall), a small stack (the battery draws in hover and is
  // recharged in cruise and loiter), payloads below 0 (input_out_of_range), a climb, a loiter,
  // a landing transition, parasitic and degraded stack.
  std::string t = study_file("baseline.toml");
  t = replace(t, "samples = 100000", "samples = 30000");
  t = replace(t, "mass_kg = { dist = \"triangular\", min = 1.8, mode = 2.0, max = 2.4, nominal = 2.0 }",
              "mass_kg = { dist = \"uniform\", min = 0.0, max = 6.0, nominal = 2.0 }");
  t = replace(t, "power_W = 20.0", "power_W = { dist = \"uniform\", min = 5.0, max = 60.0, nominal = 20.0 }");
  t = replace(t, "mass_kg = 0.5\nspecific_energy_Wh_kg = 150.0",
              "mass_kg = 0.3\nspecific_energy_Wh_kg = 150.0\nrecharge_power_W = 150.0\nmax_power_W = 1000.0");
  t = replace(t, "rated_power_W = 2000.0", "rated_power_W = 900.0\nparasitic_fraction = 0.05\ndegradation_factor = 0.95");
  t = replace(t, "efficiency = { dist = \"truncated_normal\", mean = 0.55, std = 0.02, min = 0.48, max = 0.60, nominal = 0.55 }",
              "efficiency = { dist = \"uniform\", min = 0.3, max = 0.7, nominal = 0.55 }");
  t = replace(t, "propulsive_efficiency = 0.75", "propulsive_efficiency = { dist = \"uniform\", min = 0.6, max = 0.85, nominal = 0.75 }");
  t = replace(t, "induced_drag_factor = 0.05", "induced_drag_factor = { dist = \"uniform\", min = 0.03, max = 0.08, nominal = 0.05 }\nmax_lift_coefficient = 1.2");
  t = replace(t, "cruise_speed_m_s = 20.0", "cruise_speed_m_s = { dist = \"uniform\", min = 9.0, max = 30.0, nominal = 20.0 }\nclimb_transition_s = 30.0\nclimb_rate_m_s = 2.0\nloiter_s = 120.0\ntransition_landing_s = 30.0");
  t = replace(t, "speed_m_s = { dist = \"weibull\", shape = 2.0, scale = 4.0, nominal = 0.0 }",
              "speed_m_s = { dist = \"weibull\", shape = 1.5, scale = 9.0, nominal = 0.0 }");
  t = replace(t, "[expect]\np_success_min = 0.95", "");
  const Study s = parse_study(t, "stress.toml");
  const Counts c = expect_batch_equals_scalar(s, 30000, 1000);
  for (SampleStatus st : {SampleStatus::success, SampleStatus::criteria_failed,
                          SampleStatus::mission_infeasible}) {
    EXPECT_GT(c.status[static_cast<int>(st)], 0u) << status_name(static_cast<int>(st));
  }
  for (uint32_t bit : {kFailHydrogen, kFailPower, kFailBatteryEnergy, kFailThrustToWeight,
                       kFailStall, kFailWind}) {
    EXPECT_TRUE(c.bits & bit) << "failure bit " << std::countr_zero(bit) << " never reached";
  }
}

TEST(ReliabilityBatch, ArbitraryValuesOutOfRangeAndNotFiniteMatchTheScalarPath) {
  // The batch form fed values no distribution of a valid study draws: each field's nominal
  // times a factor in [-0.5, 2.5] (negative masses and efficiencies above 1: out of range),
  // some NaN and infinite, against StudySampler::apply + fly_design (or out_of_range_sample)
  // per sample, limit state included.
  std::string t = study_file("baseline.toml");
  t = replace(t, "mass_kg = 0.5\nspecific_energy_Wh_kg = 150.0",
              "mass_kg = 0.8\nspecific_energy_Wh_kg = 150.0\nrecharge_power_W = 150.0");
  t = replace(t, "rated_power_W = 2000.0", "rated_power_W = 900.0");
  t = replace(t, "cruise_speed_m_s = 20.0", "cruise_speed_m_s = { dist = \"uniform\", min = 12.0, max = 28.0, nominal = 20.0 }\nloiter_s = 60.0");
  t = replace(t, "power_W = 20.0", "power_W = { dist = \"uniform\", min = 5.0, max = 60.0, nominal = 20.0 }");
  const Study s = parse_study(t, "arbitrary.toml");
  const NominalDesign design = size_nominal(s);
  const std::vector<int> fields = all_sampled_fields(s);
  std::string why;
  const std::unique_ptr<ReliabilityBatch> batch = ReliabilityBatch::make(s, design, fields, &why);
  ASSERT_NE(batch, nullptr) << why;
  const StudySampler sampler(s, fields, 1000, 3);
  const size_t d = fields.size(), n = 5000;
  std::mt19937_64 rng(42);
  std::uniform_real_distribution<double> factor(-0.5, 2.5);
  std::vector<double> values(d * n);
  for (size_t k = 0; k < d; ++k) {
    const SampledField& f = s.sampled[static_cast<size_t>(fields[k])];
    const double base = f.nominal != 0.0 ? f.nominal : 5.0;  // the wind's nominal is 0
    for (size_t j = 0; j < n; ++j) {
      double x = base * factor(rng);
      if (j % 97 == 3) x = std::numeric_limits<double>::quiet_NaN();
      if (j % 89 == 5) x = -std::numeric_limits<double>::infinity();
      values[k * n + j] = x;
    }
  }
  std::vector<double> outputs(kOutputCount * n), g(n), margins(kMarginColumns * n);
  std::vector<uint8_t> status(n);
  std::vector<uint32_t> failures(n);
  batch->evaluate(values.data(), n, n, outputs.data(), status.data(), failures.data(), g.data(),
                  margins.data());
  std::vector<uint64_t> seen(kStatusCount, 0);
  std::vector<double> row(d);
  for (size_t j = 0; j < n; ++j) {
    for (size_t k = 0; k < d; ++k) row[k] = values[k * n + j];
    ModelParams p = design.params;
    const SampleResult r =
        sampler.apply(row.data(), p) ? fly_design(p, design, study_air(p)) : out_of_range_sample();
    ++seen[static_cast<size_t>(r.status)];
    ASSERT_EQ(status[j], static_cast<uint8_t>(r.status)) << "row " << j;
    ASSERT_EQ(failures[j], r.failures) << "row " << j;
    ASSERT_EQ(std::memcmp(&g[j], &r.limit_state, sizeof(double)), 0)
        << "row " << j << ": " << g[j] << " vs " << r.limit_state;
    for (int k = 0; k < kOutputCount; ++k) {
      ASSERT_EQ(std::memcmp(&outputs[static_cast<size_t>(k) * n + j], &r.outputs[k], sizeof(double)), 0)
          << "row " << j << " " << output_name(k) << ": " << outputs[static_cast<size_t>(k) * n + j]
          << " vs " << r.outputs[k];
    }
    for (int k = 0; k < kMarginColumns; ++k) {
      ASSERT_EQ(std::memcmp(&margins[static_cast<size_t>(k) * n + j], &r.margins[static_cast<size_t>(k)], sizeof(double)), 0)
          << "row " << j << " margin " << criterion_name(k) << ": "
          << margins[static_cast<size_t>(k) * n + j] << " vs " << r.margins[static_cast<size_t>(k)];
    }
  }
  EXPECT_GT(seen[static_cast<int>(SampleStatus::input_out_of_range)], 0u);
  EXPECT_GT(seen[static_cast<int>(SampleStatus::success)] +
                seen[static_cast<int>(SampleStatus::criteria_failed)] +
                seen[static_cast<int>(SampleStatus::mission_infeasible)],
            0u);
}

TEST(ReliabilityBatch, PerLegWindsFixedLiftAndOswaldAreBitIdentical) {
  std::string t = study_file("baseline.toml");
  t = replace(t, "samples = 100000", "samples = 10000");
  t = replace(t, "induced_drag_factor = 0.05", "induced_drag_model = \"oswald\"\noswald_efficiency = 0.8");
  t = replace(t, "lift_coefficient_mode = \"required\"", "lift_coefficient_mode = \"fixed\"");
  t = replace(t, "mode = \"head_out_tail_back\"", "mode = \"per_leg\"");
  t = replace(t, "speed_m_s = { dist = \"weibull\", shape = 2.0, scale = 4.0, nominal = 0.0 }",
              "headwind_out_m_s = { dist = \"normal\", mean = 2.0, std = 8.0, nominal = 0.0 }\n"
              "headwind_return_m_s = { dist = \"normal\", mean = -1.0, std = 8.0, nominal = 0.0 }");
  t = replace(t, "[expect]\np_success_min = 0.95", "");
  const Study s = parse_study(t, "per_leg.toml");
  const Counts c = expect_batch_equals_scalar(s, 10000, 777);
  EXPECT_GT(c.status[static_cast<int>(SampleStatus::mission_infeasible)], 0u);
}

TEST(ReliabilityBatch, SizedComponentsPerLitreTankAndDownloadAreBitIdentical) {
  // components.toml (sized stack, battery and motors; per-litre tank with a volume limit;
  // recharging; climb; download on the wing) flown as a reliability study.
  std::string t = study_file("components.toml");
  t = replace(t, "[study]\n", "[study]\nkind = \"reliability\"\nsamples = 8192\nseed = 5\n");
  t = replace(t, "mass_kg = 3.2", "mass_kg = { dist = \"normal\", mean = 3.3, std = 0.3, nominal = 3.2 }");
  t = replace(t, "efficiency = 0.5", "efficiency = { dist = \"uniform\", min = 0.40, max = 0.60, nominal = 0.5 }");
  t = replace(t, "figure_of_merit = 0.7", "figure_of_merit = { dist = \"uniform\", min = 0.6, max = 0.8, nominal = 0.7 }");
  t = replace(t, "zero_lift_drag_coefficient = 0.03", "zero_lift_drag_coefficient = { dist = \"lognormal\", mu = -3.5, sigma = 0.2, nominal = 0.03 }");
  t += "\n[storage.gravimetric_density]\ndist = \"uniform\"\nmin = 0.03\nmax = 0.05\nnominal = 0.04\n";
  const Study s = parse_study(t, "components_reliability.toml");
  expect_batch_equals_scalar(s, 8192, 4096);
}

TEST(ReliabilityBatch, StudiesOutsideTheBatchFormSayWhy) {
  std::string t = study_file("baseline.toml");
  t = replace(t, "radius_m = 0.25", "radius_m = { dist = \"uniform\", min = 0.22, max = 0.28, nominal = 0.25 }");
  const Study s = parse_study(t, "radius.toml");
  const std::unique_ptr<SampleKernel> kernel = make_kernel(s, 1000, 1);
  const auto* reliability = dynamic_cast<const ReliabilityKernel*>(kernel.get());
  ASSERT_NE(reliability, nullptr);
  EXPECT_FALSE(reliability->batched());
  EXPECT_NE(reliability->unbatched_reason().find("rotor.radius_m"), std::string::npos)
      << reliability->unbatched_reason();
  // The sample-by-sample path still fills the columns as evaluate does.
  std::vector<double> inputs(1000 * kernel->input_fields().size());
  std::vector<double> outputs(1000 * kernel->outputs().size());
  std::vector<uint8_t> status(1000);
  std::vector<uint32_t> failures(1000);
  kernel->evaluate_block(0, 1000, inputs.data(), outputs.data(), 1000, status.data(), failures.data());
  std::vector<double> in(kernel->input_fields().size()), out(kernel->outputs().size());
  const SampleOutcome r = kernel->evaluate(999, in.data(), out.data());
  EXPECT_EQ(status[999], static_cast<uint8_t>(r.status));
  EXPECT_EQ(outputs[999], out[0]);
}

}  // namespace
}  // namespace h2vtol
