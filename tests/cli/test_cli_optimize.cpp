// h2vtol optimize from the command line: exit codes, files and messages.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "cli_support.hpp"
#include "h2vtol/engine/study/study.hpp"
#include "optimize_fixture.hpp"

namespace h2vtol {
namespace {

using test::CliRun;
using test::kUncertain;
using test::run_cli;
using test::two_variable_study;

std::string temp_path(const std::string& name) {
  return (std::filesystem::temp_directory_path() / ("h2vtol_opt_" + name)).string();
}

std::string write_study(const std::string& name, const std::string& text) {
  const std::string path = temp_path(name);
  FILE* f = std::fopen(path.c_str(), "w");
  std::fputs(text.c_str(), f);
  std::fclose(f);
  return path;
}

TEST(OptimizeCli, ExitCodesFilesAndMessages) {
  const std::string good = write_study("good.toml", two_variable_study(kUncertain, 0.9, 0.1, 0.8));
  const std::string out = temp_path("cli.h5");
  std::filesystem::remove(out);
  CliRun r = run_cli("optimize " + good + " --out " + out + " --max-evaluations 60 --threads 2");
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("eval    1 main"), std::string::npos);  // progress per evaluation
  EXPECT_NE(r.output.find("out-of-sample"), std::string::npos);
  EXPECT_TRUE(std::filesystem::exists(out));
  // Never overwritten without --force.
  const auto before = std::filesystem::last_write_time(out);
  r = run_cli("optimize " + good + " --out " + out + " --quiet");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("--force"), std::string::npos);
  EXPECT_EQ(std::filesystem::last_write_time(out), before);

  // Infeasible: exit 3, the least infeasible design reported and written.
  const std::string infeasible = write_study("infeasible.toml", two_variable_study(kUncertain, 0.99, 0.0, 0.05));
  const std::string out3 = temp_path("cli3.h5");
  std::filesystem::remove(out3);
  r = run_cli("optimize " + infeasible + " --out " + out3 + " --quiet --max-evaluations 80");
  EXPECT_EQ(r.exit_code, 3) << r.output;
  EXPECT_NE(r.output.find("no feasible design within the bounds"), std::string::npos) << r.output;
  EXPECT_TRUE(std::filesystem::exists(out3));

  // Bad input: exit 2 with the file and the key named; nothing written.
  std::string bad_text = two_variable_study(kUncertain, 0.9, 0.1, 0.8);
  bad_text.replace(bad_text.find("[optimize]\n"), 11, "[optimize]\nalgorithm = \"newton\"\n");
  const std::string bad = write_study("bad.toml", bad_text);
  const std::string out2 = temp_path("cli2.h5");
  std::filesystem::remove(out2);
  r = run_cli("optimize " + bad + " --out " + out2);
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("optimize.algorithm = \"newton\""), std::string::npos) << r.output;
  EXPECT_FALSE(std::filesystem::exists(out2));
  // A study without [optimize].
  r = run_cli("optimize " + std::string(H2VTOL_SOURCE_DIR) + "/studies/baseline.toml --no-write");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("[optimize]"), std::string::npos) << r.output;
  for (const std::string& p : {good, infeasible, bad, out, out3}) std::filesystem::remove(p);
}

TEST(OptimizeCli, ACheckThatMissesTheTargetExitsSeven) {
  // With chance_bound = "none" the optimum sits on its in-sample boundary (300 inner samples,
  // the rule-of-three minimum for 0.99), so its true P(success) is below 0.99 for about half of
  // the inner seeds; 4 x 50 000 check samples put the pooled Wilson interval within +-0.0005 of
  // the truth, below the target for such a seed: exit 7. Seeds are tried in order until one
  // misses (each misses with probability about 1/2: ten in a row all pass with 0.1 %).
  const std::string path = write_study(
      "miss.toml", two_variable_study(kUncertain, 0.99, 0.0, 0.8,
                                      "chance_bound = \"none\"\n"));
  bool missed = false;
  for (int seed = 1; seed <= 10 && !missed; ++seed) {
    const CliRun r = run_cli("optimize " + path + " --quiet --no-write --threads 2 --max-evaluations 80 --samples 300 "
                             "--check-samples 50000 --seed " +
                             std::to_string(seed));
    ASSERT_TRUE(r.exit_code == 0 || r.exit_code == 7) << r.output;
    if (r.exit_code == 7) {
      missed = true;
      EXPECT_NE(r.output.find("MISSED, the pooled 95 % interval lies below it (exit 7)"), std::string::npos) << r.output;
      EXPECT_NE(r.output.find("the out-of-sample check missed the target"), std::string::npos) << r.output;
      EXPECT_NE(r.output.find("p_success min = 0.99"), std::string::npos) << r.output;
    } else {
      EXPECT_NE(r.output.find("DEMONSTRATED"), std::string::npos) << r.output;  // or NOT DEMONSTRATED
    }
  }
  EXPECT_TRUE(missed);
  // A target the inner sample cannot resolve: exit 2, the file, the constraint, the samples needed.
  const std::string fine = write_study("fine.toml", two_variable_study(kUncertain, 0.99999, 0.0, 0.8));
  const CliRun r = run_cli("optimize " + fine + " --quiet --no-write --samples 4000");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("fine.toml:"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("optimize.constraints p_success min = 0.99999"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("N = 4000 inner samples (optimize.inner_samples / --samples)"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("it needs N >= 384143"), std::string::npos) << r.output;
  for (const std::string& p : {path, fine}) std::filesystem::remove(p);
}

TEST(OptimizeCli, RobustDesignStudyLoadsAndRunsAsAReliabilityStudy) {
  // The shipped study: its start design is an ordinary reliability study for `h2vtol run`.
  const Study s = load_study(std::string(H2VTOL_SOURCE_DIR) + "/studies/robust_design.toml");
  ASSERT_TRUE(s.optimize.present);
  EXPECT_EQ(s.optimize.variables.size(), 6u);  // wing, rotor, speed, stack, battery, reserve
  EXPECT_EQ(s.optimize.constraints.front().limit, 0.99);
  const CliRun r = run_cli("run " + std::string(H2VTOL_SOURCE_DIR) +
                           "/studies/robust_design.toml --samples 2000 --no-write");
  EXPECT_EQ(r.exit_code, 0) << r.output;
}

}  // namespace
}  // namespace h2vtol
