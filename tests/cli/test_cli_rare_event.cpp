// `h2vtol run` with study.estimator = form | importance_sampling | subset (studies/baseline_rare.toml,
// P(failure) ~ 5.4e-4): the text report, --json (parsed by Python's json), the HDF5 file and the
// refusals.
#include <gtest/gtest.h>
#include <hdf5.h>

#include <filesystem>
#include <string>

#include "cli_support.hpp"

namespace h2vtol::test {
namespace {

const std::string kRare = std::string(H2VTOL_SOURCE_DIR) + "/studies/baseline_rare.toml";

std::string temp_path(const std::string& name) {
  return ::testing::TempDir() + "h2vtol_rare_event_" + name;
}

TEST(CliRareEvent, FormTextNamesTheLikeliestFailureInPhysicalUnits) {
  const CliRun r = run_cli("run " + kRare + " --no-write --threads 2");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_TRUE(has(r.output, "estimator form")) << r.output;
  EXPECT_TRUE(has(r.output, "P(failure) = ")) << r.output;
  EXPECT_TRUE(has(r.output, "FORM: beta = ")) << r.output;
  EXPECT_TRUE(has(r.output, "Tvedt")) << r.output;
  EXPECT_TRUE(has(r.output, "the likeliest failure: wind.speed_m_s ")) << r.output;
  EXPECT_TRUE(has(r.output, " m/s")) << r.output;
  EXPECT_TRUE(has(r.output, "plain Monte Carlo for a CoV of 0.1")) << r.output;
}

TEST(CliRareEvent, SubsetTextShowsLevels) {
  const CliRun r = run_cli("run " + kRare + " --no-write --set study.estimator=subset");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_TRUE(has(r.output, "95% CI [")) << r.output;
  EXPECT_TRUE(has(r.output, "levels (run 0)")) << r.output;
  EXPECT_TRUE(has(r.output, "Au-Beck")) << r.output;
}

TEST(CliRareEvent, JsonIsOneObjectOnStdout) {
  // stderr dropped: stdout alone must parse.
  const CliRun r = run_cli(
      "run " + kRare + " --no-write --json --set study.estimator=importance_sampling 2>/dev/null | "
      "/usr/bin/python3 -c \"import json,sys; d=json.load(sys.stdin); "
      "assert d['estimator']=='importance_sampling', d; assert 0 < d['probability'] < 1e-2; "
      "assert d['ci95'][0] <= d['probability'] <= d['ci95'][1]; assert d['cov'] <= 0.1; "
      "assert d['form']['criterion']=='margin_hydrogen'; "
      "assert abs(sum(d['form']['importance_factors'])-1) < 1e-9; "
      "assert d['monte_carlo_for_same_cov']['samples'] > d['evaluations']; print('ok')\"");
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_TRUE(has(r.output, "ok")) << r.output;
}

TEST(CliRareEvent, WritesTheFileAndRefusesToOverwriteWithoutForce) {
  const std::string out = temp_path("form.h5");
  std::filesystem::remove(out);
  const CliRun first = run_cli("run " + kRare + " --out " + out);
  ASSERT_EQ(first.exit_code, 0) << first.output;
  EXPECT_TRUE(has(first.output, "wrote " + out)) << first.output;
  const hid_t f = H5Fopen(out.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  ASSERT_GE(f, 0);
  EXPECT_GT(H5Aexists(f, "format_version"), 0);
  EXPECT_GT(H5Lexists(f, "/rare_event/form/design_point_x", H5P_DEFAULT), 0);
  H5Fclose(f);
  const CliRun again = run_cli("run " + kRare + " --out " + out);
  EXPECT_EQ(again.exit_code, 2) << again.output;
  EXPECT_TRUE(has(again.output, "--force")) << again.output;
  const CliRun forced = run_cli("run " + kRare + " --out " + out + " --force");
  EXPECT_EQ(forced.exit_code, 0) << forced.output;
  std::filesystem::remove(out);
}

TEST(CliRareEvent, RefusesTheMonteCarloFlags) {
  for (const char* flag : {"--samples 10", "--chunk 512", "--no-inputs", "--float32"}) {
    const CliRun r = run_cli("run " + kRare + " --no-write " + flag);
    EXPECT_EQ(r.exit_code, 2) << flag << ": " << r.output;
    EXPECT_TRUE(has(r.output, "not with study.estimator = \"form\"")) << r.output;
  }
  // --json is a Monte Carlo run's flag too (issue 15): its summary object, and exit 5 because
  // 10 samples cannot demonstrate the study's expect.p_success_min = 0.99.
  const CliRun json_mc = run_cli("run " + kRare + " --no-write --json --set study.estimator=monte_carlo --samples 10");
  EXPECT_EQ(json_mc.exit_code, 5) << json_mc.output;
  EXPECT_TRUE(has(json_mc.output, "\"format\":\"h2vtol-run-summary\"")) << json_mc.output;
}

}  // namespace
}  // namespace h2vtol::test
