// The h2vtol executable: exit codes, JSON keys, and messages for bad input.
#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <string>

#include "cli_support.hpp"

namespace {

using h2vtol::test::CliRun;
using h2vtol::test::run_cli;

const std::string kSeed = std::string(H2VTOL_SOURCE_DIR) + "/studies/seed_example.toml";

using h2vtol::test::has;

TEST(Cli, SizeJsonHasEveryRequiredKeyAndNoNonFinite) {
  const CliRun r = run_cli("size " + kSeed + " --json");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  for (const char* key :
       {"status", "iterations", "takeoff_mass_kg", "hydrogen_mass_kg", "tank_mass_kg",
        "hover_power_W", "cruise_power_W", "mission_energy_Wh", "wing_loading_N_m2",
        "disk_loading_N_m2", "thrust_to_weight", "hover_endurance_min", "cruise_range_km",
        "mass_history_kg"}) {
    EXPECT_TRUE(has(r.output, std::string("\"") + key + "\":")) << key;
  }
  EXPECT_TRUE(has(r.output, "\"status\":\"converged\""));
  EXPECT_FALSE(has(r.output, "nan")) << r.output;
  EXPECT_FALSE(has(r.output, "null")) << r.output;
  // One JSON object on one line.
  EXPECT_EQ(r.output.front(), '{');
  EXPECT_EQ(r.output.find('\n'), r.output.size() - 1);
}

TEST(Cli, SizeTextReportHasItsSections) {
  const CliRun r = run_cli("size " + kSeed);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  for (const char* section : {"Mass breakdown", "Mission segments", "Hydrogen", "Metrics",
                              "Iteration history", "m_total^(0) = 21.80000 kg"}) {
    EXPECT_TRUE(has(r.output, section)) << section;
  }
}

TEST(Cli, SetOverridesAField) {
  const CliRun a = run_cli("size " + kSeed + " --json --set payload.mass_kg=3");
  const CliRun b = run_cli("size " + kSeed + " --json");
  ASSERT_EQ(a.exit_code, 0) << a.output;
  ASSERT_EQ(b.exit_code, 0) << b.output;
  // The override reaches the mass breakdown (and nothing else sets the payload).
  EXPECT_TRUE(has(a.output, "\"payload\":3,")) << a.output;
  EXPECT_TRUE(has(b.output, "\"payload\":2,")) << b.output;
}

TEST(Cli, BadSetValueExitsNonZeroNamingTheField) {
  const CliRun r = run_cli("size " + kSeed + " --set wing.area_m2=-1");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_TRUE(has(r.output, "wing.area_m2 = -1: must be in [0.01, 1000] m2")) << r.output;
}

TEST(Cli, UnknownKeyInAFileExitsNonZeroWithFileAndLine) {
  const std::string path = ::testing::TempDir() + "h2vtol_bad_study.toml";
  std::ofstream(path) << "[wing]\narea_m2 = 0.8\nspan = 2.0\n";
  const CliRun r = run_cli("size " + path);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_TRUE(has(r.output, path + ":3: unknown field 'wing.span'")) << r.output;
}

TEST(Cli, MissingFileExitsNonZero) {
  const CliRun r = run_cli("size /nonexistent.toml");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_TRUE(has(r.output, "/nonexistent.toml: cannot open")) << r.output;
}

TEST(Cli, UnknownFlagExitsNonZero) {
  const CliRun flag = run_cli("size " + kSeed + " --frobnicate");
  EXPECT_EQ(flag.exit_code, 2);
  EXPECT_TRUE(has(flag.output, "The following argument was not expected: --frobnicate")) << flag.output;
  const CliRun none = run_cli("");
  EXPECT_EQ(none.exit_code, 2);
  EXPECT_TRUE(has(none.output, "A subcommand is required")) << none.output;
}

TEST(Cli, RunawayDesignReportsNoClosureWithExit3AndFiniteNumbers) {
  // GD = 0.0005: every kg of hydrogen brings 2 kg of tank; with a stack rated high enough that
  // the battery does not cap the hydrogen, the mass grows without bound: no closure below
  // sizing.max_takeoff_mass_kg.
  const CliRun r = run_cli("size " + kSeed +
                    " --json --set storage.preset=custom --set storage.gravimetric_density=0.0005"
                    " --set fuel_cell.rated_power_W=1e6");
  EXPECT_EQ(r.exit_code, 3) << r.output;
  EXPECT_TRUE(has(r.output, "\"status\":\"no_closure\"")) << r.output;
  EXPECT_FALSE(has(r.output, "nan"));
  EXPECT_FALSE(has(r.output, "null"));
}

TEST(Cli, HeadwindAboveAirspeedIsInfeasibleNotACrash) {
  const CliRun r = run_cli("size " + kSeed + " --json --set wind.speed_m_s=25");
  EXPECT_EQ(r.exit_code, 3) << r.output;
  EXPECT_TRUE(has(r.output, "\"status\":\"infeasible\"")) << r.output;
  EXPECT_TRUE(has(r.output, "headwind_out_at_or_above_airspeed")) << r.output;
  EXPECT_FALSE(has(r.output, "nan"));
  EXPECT_FALSE(has(r.output, "null"));
}

TEST(Cli, FailedDesignCheckExits4) {
  // GD = 0.0005 with the 2 kW stack: the sizing converges (the stack's rating caps the hydrogen,
  // the battery takes the rest) at a mass whose hover power the battery cannot cover.
  const CliRun r = run_cli("size " + kSeed +
                       " --json --set storage.preset=custom --set storage.gravimetric_density=0.0005");
  EXPECT_EQ(r.exit_code, 4) << r.output;
  EXPECT_TRUE(has(r.output, "\"status\":\"converged\"")) << r.output;
  EXPECT_TRUE(has(r.output, "\"battery\":false")) << r.output;
  EXPECT_TRUE(has(r.output, "\"all\":false")) << r.output;
}

const std::string kBaseline = std::string(H2VTOL_SOURCE_DIR) + "/studies/baseline.toml";

TEST(CliRun, WritesNeverOverwritesWithoutForce) {
  const std::string out = ::testing::TempDir() + "h2vtol_cli_run.h5";
  std::remove(out.c_str());
  const CliRun a = run_cli("run " + kBaseline + " --samples 2000 --out " + out);
  ASSERT_EQ(a.exit_code, 0) << a.output;
  EXPECT_TRUE(has(a.output, "P(success) = ")) << a.output;
  EXPECT_TRUE(has(a.output, "expectations of")) << a.output;
  const CliRun b = run_cli("run " + kBaseline + " --samples 2000 --out " + out);
  EXPECT_EQ(b.exit_code, 2);
  EXPECT_TRUE(has(b.output, out + ": exists; use --force")) << b.output;
  EXPECT_EQ(run_cli("run " + kBaseline + " --samples 2000 --force --out " + out).exit_code, 0);
  std::remove(out.c_str());
}

TEST(CliRun, FailedExpectationExits5) {
  // With no design reserve the landing reserve cannot be met: P(success) ~ 0 < 0.95.
  const CliRun r = run_cli("run " + kBaseline + " --samples 2000 --no-write --set mission.reserve_fraction=0");
  EXPECT_EQ(r.exit_code, 5) << r.output;
  EXPECT_TRUE(has(r.output, "expect.p_success_min = 0.95 not demonstrated")) << r.output;
}

TEST(CliRun, BadStudyWritesNothing) {
  const std::string study = ::testing::TempDir() + "h2vtol_bad_mc.toml";
  const std::string out = ::testing::TempDir() + "h2vtol_bad_mc.h5";
  std::remove(out.c_str());
  std::ofstream(study) << "[study]\nkind = \"reliability\"\n[fuel_cell]\n"
                          "efficiency = { dist = \"uniform\", min = 0.6, max = 0.5 }\n";
  const CliRun r = run_cli("run " + study + " --out " + out);
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_TRUE(has(r.output, "fuel_cell.efficiency")) << r.output;
  std::ifstream check(out);
  EXPECT_FALSE(check.good());
}

TEST(CliRun, BadFlagsAreRejected) {
  const CliRun threads = run_cli("run " + kBaseline + " --threads 0 --no-write");
  EXPECT_EQ(threads.exit_code, 2) << threads.output;
  EXPECT_TRUE(has(threads.output, "--threads")) << threads.output;
  const CliRun samples = run_cli("run " + kBaseline + " --samples -5 --no-write");
  EXPECT_EQ(samples.exit_code, 2) << samples.output;
  EXPECT_TRUE(has(samples.output, "--samples")) << samples.output;
  const CliRun out = run_cli("run " + kBaseline + " --out /nonexistent/dir/x.h5");
  EXPECT_EQ(out.exit_code, 2) << out.output;
  EXPECT_TRUE(has(out.output, "/nonexistent/dir/x.h5: the folder /nonexistent/dir does not exist"))
      << out.output;
}

TEST(CliRun, NestedAndDesignSpaceStudiesRun) {
  const CliRun n = run_cli("run " + std::string(H2VTOL_SOURCE_DIR) +
                       "/studies/nested.toml --samples 4 --set study.inner_samples=50 --no-write");
  EXPECT_EQ(n.exit_code, 0) << n.output;
  EXPECT_TRUE(has(n.output, "p_success")) << n.output;
  const CliRun d = run_cli("run " + std::string(H2VTOL_SOURCE_DIR) +
                       "/studies/design_space.toml --samples 512 --no-write");
  EXPECT_EQ(d.exit_code, 0) << d.output;
}

TEST(Cli, PeakPowerAboveStackPlusBatteryFailsThePowerCheck) {
  // Hover needs 970 W; a 500 W stack plus a battery limited to 100 W gives 600 W. The battery's
  // energy (470 W x 300 s = 39 Wh) is within its 75 Wh: only the power check fails.
  const CliRun r = run_cli("size " + kSeed +
                       " --json --set fuel_cell.rated_power_W=500 --set battery.max_power_W=100");
  EXPECT_EQ(r.exit_code, 4) << r.output;
  EXPECT_TRUE(has(r.output, "\"power\":false")) << r.output;
  EXPECT_TRUE(has(r.output, "\"battery\":true")) << r.output;
}

TEST(Cli, FieldsPrintsTheTable) {
  const CliRun r = run_cli("fields");
  ASSERT_EQ(r.exit_code, 0);
  for (const char* p : {"wing.area_m2", "storage.gravimetric_density", "sizing.relaxation",
                        "fuel_cell.polarization.preset"}) {
    EXPECT_TRUE(has(r.output, p)) << p;
  }
  const CliRun j = run_cli("fields --json");
  ASSERT_EQ(j.exit_code, 0);
  EXPECT_TRUE(has(j.output, "\"path\":\"wing.area_m2\""));
}

TEST(Cli, AuditPrintsTheTableAndJson) {
  const CliRun r = run_cli("audit");
  ASSERT_EQ(r.exit_code, 0);
  EXPECT_TRUE(has(r.output, "DIFFERS"));
  EXPECT_TRUE(has(r.output, "eq. 86") || has(r.output, "eq. 85-86"));
  const CliRun j = run_cli("audit --json");
  ASSERT_EQ(j.exit_code, 0);
  EXPECT_TRUE(has(j.output, "\"rows\":["));
  EXPECT_TRUE(has(j.output, "\"flagged\":true"));
}

}  // namespace
#include "cli_support.hpp"

// ---- h2vtol analyze: the aircraft as built -------------------------------------------------

namespace {

using h2vtol::test::json_number;

const std::string kComponents = std::string(H2VTOL_SOURCE_DIR) + "/studies/components.toml";

TEST(CliAnalyze, SizedDesignAnalysedAsBuiltFliesExactlyItsDesignedReserve) {
  const std::string built = ::testing::TempDir() + "h2vtol_components_as_built.toml";
  std::remove(built.c_str());
  // The closure to 1e-10 kg, so the hydrogen loaded is the mission's with its reserve exactly.
  const CliRun s = run_cli("size " + kComponents +
                           " --set sizing.tolerance_kg=1e-10 --json --as-built " + built);
  ASSERT_EQ(s.exit_code, 0) << s.output;
  const CliRun a = run_cli("analyze " + built + " --json");
  ASSERT_EQ(a.exit_code, 0) << a.output;
  EXPECT_TRUE(has(a.output, "\"fails\":\"\"")) << a.output;
  EXPECT_NEAR(json_number(a.output, "takeoff_mass_kg"), json_number(s.output, "takeoff_mass_kg"),
              1e-8);
  EXPECT_NEAR(json_number(a.output, "reserve_achieved"), 0.3, 1e-7);  // mission.reserve_fraction
  EXPECT_NEAR(json_number(a.output, "battery_min_state_of_charge"),
              json_number(s.output, "battery_min_state_of_charge"), 1e-7);
  EXPECT_FALSE(has(a.output, "null")) << a.output;
  // The file is not overwritten without --force.
  const CliRun again = run_cli("size " + kComponents + " --as-built " + built);
  EXPECT_EQ(again.exit_code, 2) << again.output;
  EXPECT_TRUE(has(again.output, built)) << again.output;
}

TEST(CliAnalyze, TextReportHasItsSections) {
  const std::string built = ::testing::TempDir() + "h2vtol_components_as_built_text.toml";
  std::remove(built.c_str());
  ASSERT_EQ(run_cli("size " + kComponents + " --as-built " + built).exit_code, 0);
  const CliRun a = run_cli("analyze " + built);
  ASSERT_EQ(a.exit_code, 0) << a.output;
  for (const char* section :
       {"Aircraft as built", "Mission as built", "Endurance and range", "best range",
        "Endurance against airspeed", "Payload against range", "tank full"}) {
    EXPECT_TRUE(has(a.output, section)) << section;
  }
}

TEST(CliAnalyze, AReliabilityStudyFliesTheAircraftAsBuiltAsItsNominal) {
  const std::string built = ::testing::TempDir() + "h2vtol_baseline_as_built.toml";
  std::remove(built.c_str());
  ASSERT_EQ(run_cli("size " + kBaseline + " --as-built " + built).exit_code, 0);
  const CliRun sized = run_cli("run " + kBaseline + " --samples 20000 --no-write");
  const CliRun as_built = run_cli("run " + built + " --samples 20000 --no-write");
  ASSERT_EQ(sized.exit_code, 0) << sized.output;
  ASSERT_EQ(as_built.exit_code, 0) << as_built.output;
  EXPECT_TRUE(has(as_built.output, "hydrogen loaded (as built)")) << as_built.output;
  // The same aircraft: the same probability and failure count (outputs agree to rounding).
  auto line = [](const std::string& out, const std::string& start) {
    const size_t at = out.find(start);
    return at == std::string::npos ? std::string() : out.substr(at, out.find('\n', at) - at);
  };
  EXPECT_EQ(line(sized.output, "P(success) = "), line(as_built.output, "P(success) = "));
  EXPECT_FALSE(line(sized.output, "P(success) = ").empty());
  EXPECT_EQ(line(sized.output, "status: "), line(as_built.output, "status: "));
}

TEST(CliAnalyze, BadAircraftExitTwoNamingTheField) {
  // The seed example gives neither the hydrogen nor a tank volume.
  const CliRun none = run_cli("analyze " + kSeed);
  EXPECT_EQ(none.exit_code, 2) << none.output;
  EXPECT_TRUE(has(none.output, "as_built.hydrogen_kg = 0 (a full tank) needs the tank's volume"))
      << none.output;
  const CliRun over = run_cli("analyze " + kSeed +
                              " --set storage.tank_volume_L=10 --set as_built.hydrogen_kg=5");
  EXPECT_EQ(over.exit_code, 2) << over.output;
  EXPECT_TRUE(has(over.output, "as_built.hydrogen_kg = 5: more than the tank holds")) << over.output;
  const CliRun sizing = run_cli("analyze " + kComponents + " --set storage.tank_volume_L=1");
  EXPECT_EQ(sizing.exit_code, 2) << sizing.output;
  EXPECT_TRUE(has(sizing.output, "fuel_cell.sizing: an aircraft as built has its stack")) << sizing.output;
  const CliRun nested = run_cli("size " + kSeed + " --set study.kind=design_space --set study.nominal_design=as_built");
  EXPECT_EQ(nested.exit_code, 2) << nested.output;
  EXPECT_TRUE(has(nested.output, "study.nominal_design = \"as_built\"")) << nested.output;
}

}  // namespace
