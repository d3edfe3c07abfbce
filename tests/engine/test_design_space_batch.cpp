// The design-space kind's batch form (engine/evaluation/design_space_batch.hpp and
// models/sizing_batch.hpp) against its scalar reference: for every sample of a block, the
// outputs, the status and the failure bits of evaluate_block are bit for bit those of evaluate
// (StudySampler::apply + size_design), over studies that reach every sizing status (converged,
// no closure and the bracketed closure of size_aircraft's fallback, infeasible, inputs out of
// range) and the failure bits; rows of arbitrary values (negative, NaN, infinite, huge) against
// size_design directly, limit state included; and the studies the batch form does not cover.
#include <gtest/gtest.h>

#include <bit>
#include <cstring>
#include <fstream>
#include <limits>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "h2vtol/engine/evaluation/design_space_batch.hpp"
#include "h2vtol/engine/evaluation/kernels.hpp"
#include "h2vtol/engine/evaluation/sample.hpp"
#include "h2vtol/engine/evaluation/study_sampler.hpp"
#include "h2vtol/engine/study/study.hpp"
#include "h2vtol/models/storage.hpp"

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

// Whether the study's design-space samples take the batch form (and why not).
bool batched(const Study& study, std::string* why) {
  return DesignSpaceBatch::make(study, all_sampled_fields(study),
                                gas_kg_per_L(study.aircraft.storage), why) != nullptr;
}

// Every sample of [0, n) by evaluate_block in blocks of `block` against evaluate (ASSERT: the
// first difference ends the comparison).
void compare(const Study& study, uint64_t n, uint64_t block, Counts& counts) {
  const std::unique_ptr<SampleKernel> kernel = make_kernel(study, n, study.run.seed);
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

// The kernel's evaluate is StudySampler::apply + size_design with the study's gas density given
// once; size_design without it must give the same bits (the reference of the reference).
void expect_gas_density_overload_identical(const Study& s, uint64_t n) {
  const std::vector<int> fields = all_sampled_fields(s);
  const StudySampler sampler(s, fields, n, s.run.seed);
  const double rho_L = gas_kg_per_L(s.aircraft.storage);
  std::vector<double> v(fields.size());
  for (uint64_t i = 0; i < n; ++i) {
    sampler.draw(i, v.data());
    ModelParams p = s;
    if (!sampler.apply(v.data(), p)) continue;
    const SampleResult a = size_design(p, study_air(p));
    const SampleResult b = size_design(p, study_air(p), rho_L);
    ASSERT_EQ(a.status, b.status) << i;
    ASSERT_EQ(a.failures, b.failures) << i;
    ASSERT_EQ(std::memcmp(&a.limit_state, &b.limit_state, sizeof(double)), 0) << i;
    ASSERT_EQ(std::memcmp(a.outputs.data(), b.outputs.data(), sizeof(double) * kOutputCount), 0)
        << i;
  }
}

TEST(DesignSpaceBatch, DesignSpaceStudyIsBitIdenticalToTheScalarPath) {
  const Study s = load_study(std::string(H2VTOL_SOURCE_DIR) + "/studies/design_space.toml");
  std::string why;
  EXPECT_TRUE(batched(s, &why)) << why;
  const Counts c = expect_batch_equals_scalar(s, 20000, 4096);
  EXPECT_GT(c.status[static_cast<int>(SampleStatus::success)], 0u);
  EXPECT_GT(c.status[static_cast<int>(SampleStatus::criteria_failed)], 0u);
  // Blocks that are not a multiple of the batch's sub-blocks or of the vector width.
  expect_batch_equals_scalar(s, 3000, 1000);
  expect_batch_equals_scalar(s, 40, 7);
  expect_gas_density_overload_identical(s, 2000);
}

// design_space.toml widened until the sizing reaches every status: a heavy, inefficient corner
// whose fixed point runs away (size_aircraft's fallback: a bracketed closure or none), a
// max_iterations of 6 (the fallback again), winds at and above the airspeed (infeasible),
// rotors that overlap, a tank volume limit, a small stack and
// battery (power and battery energy), low speeds (stall), a landing reserve above the mission's
// (hydrogen). (A study's distributions cannot put samples out of range: the loader refuses
// them; the arbitrary rows below reach input_out_of_range.)
std::string stress_study(const char* landing_reserve) {
  std::string t = study_file("design_space.toml");
  t = replace(t, "samples = 100000", "samples = 30000");
  t = replace(t, "mass_kg = { dist = \"uniform\", min = 4.5, max = 6.0 }",
              "mass_kg = { dist = \"uniform\", min = 3.0, max = 40.0 }");
  t = replace(t, "mass_kg = { dist = \"choice\", values = [1.0, 2.0, 3.0], weights = [0.25, 0.5, 0.25] }",
              "mass_kg = { dist = \"uniform\", min = 0.0, max = 4.0 }");
  t = replace(t, "efficiency = { dist = \"uniform\", min = 0.50, max = 0.60 }",
              "efficiency = { dist = \"uniform\", min = 0.2, max = 0.6 }");
  t = replace(t, "rated_power_W = 2000.0", "rated_power_W = 1200.0");
  t = replace(t, "gravimetric_density = { dist = \"uniform\", min = 0.03, max = 0.06 }",
              "gravimetric_density = { dist = \"uniform\", min = 0.01, max = 0.06 }\nmax_volume_L = 25.0");
  t = replace(t, "radius_m = { dist = \"uniform\", min = 0.20, max = 0.32 }",
              "radius_m = { dist = \"uniform\", min = 0.15, max = 0.55 }");
  t = replace(t, "cruise_speed_m_s = { dist = \"uniform\", min = 15.0, max = 28.0 }",
              "cruise_speed_m_s = { dist = \"uniform\", min = 8.0, max = 30.0 }");
  t = replace(t, "[sizing]", "[sizing]\nmax_iterations = 6\nmax_takeoff_mass_kg = 120.0");
  t += "\n[wind]\nspeed_m_s = { dist = \"uniform\", min = 0.0, max = 12.0 }\n";
  t += std::string("\n[requirements]\nlanding_reserve_fraction = ") + landing_reserve + "\n";
  return t;
}

TEST(DesignSpaceBatch, EveryStatusAndFailureBitIsBitIdenticalToTheScalarPath) {
  const Study s = parse_study(stress_study("0.1"), "stress.toml");
  std::string why;
  EXPECT_TRUE(batched(s, &why)) << why;
  const Counts c = expect_batch_equals_scalar(s, 30000, 4096);
  for (SampleStatus st :
       {SampleStatus::success, SampleStatus::criteria_failed, SampleStatus::mission_infeasible,
        SampleStatus::sizing_no_closure}) {
    EXPECT_GT(c.status[static_cast<int>(st)], 0u) << status_name(static_cast<int>(st));
  }
  for (uint32_t bit : {kFailPower, kFailBatteryEnergy, kFailThrustToWeight, kFailStall, kFailWind,
                       kFailTankVolume, kFailRotorClearance, kFailSizing}) {
    EXPECT_TRUE(c.bits & bit) << "failure bit " << std::countr_zero(bit) << " never reached";
  }
  // A landing reserve above the mission's: the hydrogen criterion fails.
  const Study h = parse_study(stress_study("0.5"), "stress_hydrogen.toml");
  const Counts ch = expect_batch_equals_scalar(h, 5000, 1000);
  EXPECT_TRUE(ch.bits & kFailHydrogen);
}

TEST(DesignSpaceBatch, PerLitreTankRechargeClimbAndPerLegWindsAreBitIdentical) {
  std::string t = study_file("design_space.toml");
  t = replace(t, "samples = 100000", "samples = 10000");
  t = replace(t, "preset = \"custom\"\ngravimetric_density = { dist = \"uniform\", min = 0.03, max = 0.06 }",
              "preset = \"compressed_700bar\"\ntank_model = \"per_litre\"\nusable_fraction = 0.95\n"
              "max_volume_L = 30.0\ngravimetric_density = { dist = \"uniform\", min = 0.03, max = 0.05 }");
  t = replace(t, "rated_power_W = 2000.0", "rated_power_W = 1100.0\nparasitic_fraction = 0.05");
  t = replace(t, "[storage]", "[battery]\nmass_kg = 0.4\nrecharge_power_W = 80.0\nmax_power_W = 1500.0\n\n[storage]");
  t = replace(t, "takeoff_hover_s = 300.0",
              "takeoff_hover_s = 240.0\nclimb_transition_s = 30.0\nclimb_rate_m_s = 2.0\nloiter_s = 120.0\n"
              "transition_landing_s = 30.0");
  t = replace(t, "[sizing]", "[wind]\nmode = \"per_leg\"\n"
              "headwind_out_m_s = { dist = \"normal\", mean = 2.0, std = 6.0 }\n"
              "headwind_return_m_s = { dist = \"normal\", mean = -1.0, std = 6.0 }\n\n[sizing]\nrelaxation = 0.8");
  const Study s = parse_study(t, "per_litre.toml");
  std::string why;
  EXPECT_TRUE(batched(s, &why)) << why;
  const Counts c = expect_batch_equals_scalar(s, 10000, 4096);
  EXPECT_GT(c.status[static_cast<int>(SampleStatus::success)] +
                c.status[static_cast<int>(SampleStatus::criteria_failed)],
            0u);
  EXPECT_GT(c.status[static_cast<int>(SampleStatus::mission_infeasible)], 0u);
  expect_gas_density_overload_identical(s, 1000);
}

TEST(DesignSpaceBatch, ArbitraryValuesOutOfRangeAndNotFiniteMatchSizeDesign) {
  // The batch form fed values no distribution of a valid study draws: each field's value at the
  // study's centre times a factor in [-0.5, 2.5], some NaN, infinite or huge, against
  // StudySampler::apply + size_design (or out_of_range_sample) per row, limit state included;
  // the rows it hands back are sized by size_design, as the kernel does.
  const Study s = load_study(std::string(H2VTOL_SOURCE_DIR) + "/studies/design_space.toml");
  const std::vector<int> fields = all_sampled_fields(s);
  std::string why;
  const std::unique_ptr<DesignSpaceBatch> batch =
      DesignSpaceBatch::make(s, fields, gas_kg_per_L(s.aircraft.storage), &why);
  ASSERT_NE(batch, nullptr) << why;
  const StudySampler sampler(s, fields, 1000, 3);
  const size_t d = fields.size(), n = 6000;
  std::vector<double> centre(d);
  {
    const StudySampler mid(s, fields, 16, 1);
    mid.draw(0, centre.data());  // one draw: a value inside each field's range
  }
  std::mt19937_64 rng(42);
  std::uniform_real_distribution<double> factor(-0.5, 2.5);
  std::vector<double> values(d * n);
  for (size_t k = 0; k < d; ++k) {
    for (size_t j = 0; j < n; ++j) {
      double x = centre[k] * factor(rng);
      if (j % 97 == 3) x = std::numeric_limits<double>::quiet_NaN();
      if (j % 89 == 5) x = -std::numeric_limits<double>::infinity();
      if (j % 83 == 7) x = std::numeric_limits<double>::infinity();
      if (j % 79 == 11) x = 1e300;
      if (j % 73 == 13) x = std::numeric_limits<double>::denorm_min();
      values[k * n + j] = x;
    }
  }
  std::vector<double> outputs(kOutputCount * n), g(n), margins(kMarginColumns * n);
  std::vector<uint8_t> status(n);
  std::vector<uint32_t> failures(n);
  std::vector<uint32_t> scalar;
  batch->evaluate(values.data(), n, n, outputs.data(), status.data(), failures.data(), g.data(),
                  margins.data(), &scalar);
  std::vector<bool> handed_back(n, false);
  for (uint32_t j : scalar) handed_back[j] = true;
  std::vector<uint64_t> seen(kStatusCount, 0);
  std::vector<double> row(d);
  size_t batched_rows = 0;
  for (size_t j = 0; j < n; ++j) {
    for (size_t k = 0; k < d; ++k) row[k] = values[k * n + j];
    ModelParams p = s;
    const SampleResult r =
        sampler.apply(row.data(), p) ? size_design(p, study_air(p)) : out_of_range_sample();
    ++seen[static_cast<size_t>(r.status)];
    if (handed_back[j]) continue;
    ++batched_rows;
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
  EXPECT_GT(batched_rows, n / 2);
  EXPECT_GT(seen[static_cast<int>(SampleStatus::input_out_of_range)], 0u);
  EXPECT_GT(seen[static_cast<int>(SampleStatus::success)] +
                seen[static_cast<int>(SampleStatus::criteria_failed)],
            0u);
}

TEST(DesignSpaceBatch, StudiesOutsideTheBatchFormSayWhyAndMatchTheScalarPath) {
  // tradeoffs.toml: component models (the stack, battery and motors sized in the loop).
  const Study tradeoffs = load_study(std::string(H2VTOL_SOURCE_DIR) + "/studies/tradeoffs.toml");
  std::string why;
  EXPECT_FALSE(batched(tradeoffs, &why));
  EXPECT_NE(why.find("component model"), std::string::npos) << why;
  expect_batch_equals_scalar(tradeoffs, 600, 256);

  // components.toml (a sizing study) as a design space: component models too.
  std::string c = study_file("components.toml");
  c = replace(c, "[study]\n", "[study]\nkind = \"design_space\"\nsamples = 500\nseed = 5\n");
  c = replace(c, "mass_kg = 3.2", "mass_kg = { dist = \"uniform\", min = 3.0, max = 3.6 }");
  const Study components = parse_study(c, "components_design_space.toml");
  EXPECT_FALSE(batched(components, &why));
  expect_batch_equals_scalar(components, 500, 128);

  // A sampled storage pressure (the gas density per sample), a sampled atmosphere, a field with
  // no lane (the reserve), the wing area with the Oswald K: sample by sample.
  std::string base = study_file("design_space.toml");
  base = replace(base, "samples = 100000", "samples = 2000");
  for (const auto& [from, to] : std::vector<std::pair<std::string, std::string>>{
           {"preset = \"custom\"", "preset = \"custom\"\npressure_bar = { dist = \"uniform\", min = 300.0, max = 700.0 }"},
           {"[sizing]", "[atmosphere]\nisa_offset_K = { dist = \"uniform\", min = -10.0, max = 10.0 }\n\n[sizing]"},
           {"reserve_fraction = 0.4", "reserve_fraction = { dist = \"uniform\", min = 0.2, max = 0.5 }"},
           {"induced_drag_factor = 0.05", "induced_drag_model = \"oswald\""}}) {
    const Study s = parse_study(replace(base, from, to), "unbatched.toml");
    expect_batch_equals_scalar(s, 2000, 512);
  }
}

}  // namespace
}  // namespace h2vtol
