// The h2vtol executable: exit codes, JSON keys, and messages for bad input.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <iterator>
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
}

// Issue 15, 7e: bare `h2vtol` prints the help (commands and exit codes), exit 0.
TEST(Cli, BareCommandPrintsTheHelp) {
  const CliRun none = run_cli("");
  EXPECT_EQ(none.exit_code, 0) << none.output;
  EXPECT_TRUE(has(none.output, "simulate")) << none.output;
  EXPECT_TRUE(has(none.output, "Exit codes:")) << none.output;
  EXPECT_EQ(none.output, run_cli("--help").output);
}

// Issue 15, 7d: README's exit codes are the list `h2vtol --help` prints (cli_common.cpp's table),
// character for character: README quotes it in a ```text block that starts "Exit codes:".
TEST(Cli, ReadmeExitCodesAreHelps) {
  std::ifstream in(std::string(H2VTOL_SOURCE_DIR) + "/README.md");
  const std::string readme((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const size_t at = readme.find("```text\nExit codes:\n");
  ASSERT_NE(at, std::string::npos) << "README.md has no ```text block starting \"Exit codes:\"";
  const size_t from = at + std::string("```text\n").size();
  const std::string block = readme.substr(from, readme.find("```", from) - from);
  const CliRun help = run_cli("--help");
  ASSERT_EQ(help.exit_code, 0);
  const size_t list = help.output.find("Exit codes:\n");
  ASSERT_NE(list, std::string::npos) << help.output;
  EXPECT_EQ(block, help.output.substr(list, block.size()));
  // ... and the list ends there (nothing --help prints after it is missing from README).
  std::string rest = help.output.substr(list + block.size());
  rest.erase(std::remove(rest.begin(), rest.end(), '\n'), rest.end());
  EXPECT_EQ(rest, "") << help.output;
  for (const char* code : {"  0 ", "  1 ", "  2 ", "  3 ", "  4 ", "  5 ", "  6 ", "  7 ", "  130 / 143 "}) {
    EXPECT_TRUE(has(block, code)) << code;
  }
}

// Issue 15, 7f: --seed takes every uint64 the results file stores; anything else names the range.
TEST(Cli, SeedTakesTheFullUint64Range) {
  // The seed example as a reliability study (no [expect]; nothing sampled: a warning, exit 0).
  const std::string base = "run " + kSeed + " --set study.kind=reliability --samples 20 --no-write";
  for (const char* ok : {"0", "18446744073709551615", "4294967296"}) {
    const CliRun r = run_cli(base + " --seed " + ok);
    EXPECT_EQ(r.exit_code, 0) << ok << r.output;
  }
  for (const char* bad : {"18446744073709551616", "-1", "abc", "1e3", "99999999999999999999999"}) {
    const CliRun r = run_cli(base + " --seed " + bad);
    EXPECT_EQ(r.exit_code, 2) << bad << r.output;
    EXPECT_TRUE(has(r.output, std::string("--seed ") + bad +
                                  ": must be an integer in [0, 18446744073709551615]")) << r.output;
  }
  const CliRun opt = run_cli("optimize " + std::string(H2VTOL_SOURCE_DIR) +
                             "/studies/robust_design.toml --no-write --seed -5");
  EXPECT_EQ(opt.exit_code, 2) << opt.output;
  EXPECT_TRUE(has(opt.output, "--seed -5: must be an integer in [0, 18446744073709551615]")) << opt.output;
}

// Issue 15, 5: --progress always on a pipe prints whole lines (samples done, rate, ETA), no '\r';
// auto on a pipe prints none; a bad choice is refused.
TEST(Cli, ProgressAlwaysPrintsLinesOnAPipe) {
  const std::string base = "run " + std::string(H2VTOL_SOURCE_DIR) +
                           "/studies/baseline.toml --samples 100000 --no-write --threads 1";
  const CliRun always = run_cli(base + " --progress always");
  ASSERT_EQ(always.exit_code, 0) << always.output;
  EXPECT_TRUE(has(always.output, "h2vtol run: 100000/100000 samples (100.0 %), ")) << always.output;
  EXPECT_TRUE(has(always.output, " samples/s, ETA 0 s\n")) << always.output;
  EXPECT_FALSE(has(always.output, "\r")) << always.output;
  EXPECT_FALSE(has(always.output, " ss")) << always.output;
  // 100000 samples in blocks of 4096: a line at each tenth, at most 11 lines.
  size_t lines = 0;
  for (size_t at = 0; (at = always.output.find("samples (", at)) != std::string::npos; ++at) ++lines;
  EXPECT_GE(lines, 10u) << always.output;
  EXPECT_LE(lines, 11u) << always.output;
  for (const char* quiet : {"", " --progress auto", " --progress never"}) {
    const CliRun r = run_cli(base + quiet);
    ASSERT_EQ(r.exit_code, 0) << r.output;
    EXPECT_FALSE(has(r.output, "samples (")) << quiet << r.output;
  }
  const CliRun bad = run_cli(base + " --progress sometimes");
  EXPECT_EQ(bad.exit_code, 2) << bad.output;
  EXPECT_TRUE(has(bad.output, "--progress")) << bad.output;
}

// Issue 15, 7b and 7c through the executable.
TEST(CliRun, NothingSampledWarnsAndRuns) {
  const std::string path = ::testing::TempDir() + "h2vtol_flat_study.toml";
  std::ofstream(path) << "[study]\nname = \"flat\"\nkind = \"reliability\"\nsamples = 100\n";
  const CliRun r = run_cli("run " + path + " --no-write");
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_TRUE(has(r.output, "warning: " + path + ": study.kind = \"reliability\" samples nothing "
                            "(no field has a distribution): every sample is the same flight")) << r.output;
  EXPECT_TRUE(has(r.output, "P(success) = 1.00000")) << r.output;
}

TEST(CliRun, TransitionStudyWithFourRotorsIsRefusedAsSimulateRefusesIt) {
  const std::string path = ::testing::TempDir() + "h2vtol_four_rotors.toml";
  std::ofstream(path) << "[study]\nname = \"four\"\nkind = \"transition\"\nsamples = 4\n"
                         "[rotor]\ncount = 4\nlayout = \"multirotor\"\n"
                         "[payload]\nmass_kg = { dist = \"uniform\", min = 1.9, max = 2.1 }\n";
  const std::string message =
      path + ":6: rotor.count = 4: the 6-DOF model has the seed's five rotors (rotor.count = 5)";
  for (const std::string& args : {"run " + path + " --no-write", "simulate " + path,
                                  "run " + path + " --no-write --set study.estimator=subset"}) {
    const CliRun r = run_cli(args);
    EXPECT_EQ(r.exit_code, 2) << args << r.output;
    EXPECT_TRUE(has(r.output, message)) << args << r.output;
    EXPECT_FALSE(has(r.output, "input_out_of_range")) << r.output;
  }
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
  // Issue 15, 7h: the keys outside the field table, and a filter.
  for (const char* key : {"expect.p_success_min", "expect.output.statistic", "correlation.rank",
                          "optimize.inner_samples", "optimize.variables.path",
                          "optimize.constraints.type", "<field>.dist", "<field>.nominal",
                          "<field>.shape", "<field>.mode"}) {
    EXPECT_TRUE(has(r.output, key)) << key;
    EXPECT_TRUE(has(j.output, std::string("\"path\":\"") + key + "\"")) << key;
  }
  const CliRun wind = run_cli("fields wind");
  ASSERT_EQ(wind.exit_code, 0) << wind.output;
  EXPECT_TRUE(has(wind.output, "wind.speed_m_s"));
  EXPECT_TRUE(has(wind.output, "transition.turbulence_wind_at_20ft_m_s"));
  EXPECT_FALSE(has(wind.output, "wing.area_m2"));
  EXPECT_FALSE(has(wind.output, "<field>"));
  const CliRun wind_json = run_cli("fields wind --json");
  ASSERT_EQ(wind_json.exit_code, 0);
  EXPECT_TRUE(has(wind_json.output, "\"path\":\"wind.speed_m_s\""));
  EXPECT_FALSE(has(wind_json.output, "wing.area_m2"));
  const CliRun none = run_cli("fields no_such_thing");
  EXPECT_EQ(none.exit_code, 2);
  EXPECT_TRUE(has(none.output, "fields no_such_thing: no field or key path contains")) << none.output;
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

// Issue 15 item 6: a --set that fixes a field the file samples says so on stderr; .nominal does not.
TEST(CliSet, FixingASampledFieldPrintsTheRule) {
  const CliRun fixed = run_cli("run " + kBaseline + " --samples 1024 --no-write --set wind.speed_m_s=8");
  EXPECT_EQ(fixed.exit_code, 0) << fixed.output;
  EXPECT_TRUE(has(fixed.output, "note: --set wind.speed_m_s=8: wind.speed_m_s had a weibull distribution")) << fixed.output;
  const CliRun nominal = run_cli("run " + kBaseline + " --samples 1024 --no-write --set wind.speed_m_s.nominal=8");
  EXPECT_EQ(nominal.exit_code, 0) << nominal.output;
  EXPECT_FALSE(has(nominal.output, "note:")) << nominal.output;
  const CliRun bad = run_cli("run " + kBaseline + " --no-write --set wind.speed_m_s.scal=5");
  EXPECT_EQ(bad.exit_code, 2) << bad.output;
  EXPECT_TRUE(has(bad.output, "unknown key")) << bad.output;
}

}  // namespace
