// The 6-DOF side of a study (engine): the flight model built from the study fields, the trim,
// stability and simulate reports and commands, the HDF5 time history, the transition Monte
// Carlo kind, and the mission's simulated-transition switch.
#include <gtest/gtest.h>
#include <hdf5.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <string>

#include "h2vtol/engine/evaluation/audit.hpp"
#include "h2vtol/engine/evaluation/design.hpp"
#include "h2vtol/engine/exec/run.hpp"
#include "h2vtol/models/error.hpp"
#include "h2vtol/models/mass.hpp"
#include "test_support.hpp"

namespace h2vtol {
namespace {

using test::CliRun;
using test::run_cli;

const std::string kSeed = std::string(H2VTOL_SOURCE_DIR) + "/studies/seed_example.toml";
const std::string kTransition = std::string(H2VTOL_SOURCE_DIR) + "/studies/transition.toml";

bool has(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

TEST(FlightModel, BuiltFromTheStudyFields) {
  Study s = seed_example_study();
  s.flight.cg_offset_x_m = 0.05;
  s.flight.inertia_scale = 1.2;
  const AircraftDynamicsParams m = flight_model(s, 9.0);
  // r_i are measured from the CG: rotor 1 at x_f - dx (seed 2.3).
  EXPECT_DOUBLE_EQ(m.geometry.rotors[0].position_m.x(), 0.6 - 0.05);
  EXPECT_DOUBLE_EQ(m.geometry.rotors[3].position_m.x(), -0.05);
  EXPECT_DOUBLE_EQ(m.geometry.rotors[3].position_m.y(), -0.8);
  // eq. (2) times the scale.
  const Eigen::Matrix3d I = diagonal_inertia_tensor(9.0, s.aircraft.inertia) * 1.2;
  EXPECT_NEAR((m.body.inertia_kg_m2 - I).norm(), 0.0, 1e-12);
  // c-bar defaults to S / b; C_La is eq. (15) from the aspect ratio 2^2 / 0.8 = 5.
  EXPECT_DOUBLE_EQ(m.aero.mean_chord_m, 0.8 / 2.0);
  EXPECT_NEAR(m.aero.lift_slope_per_rad, 2 * 3.14159265358979323846 / (1 + 2.0 / 5.0), 1e-12);
  EXPECT_NEAR(m.aero.elevator_max_rad, 25.0 * 3.14159265358979323846 / 180.0, 1e-15);
  EXPECT_DOUBLE_EQ(m.max_thrust_N, 36.0);
  const TransitionParams t = transition_params(s, 1);
  EXPECT_DOUBLE_EQ(t.target_airspeed_m_s, s.mission.cruise_speed_m_s);  // 0 -> mission speed
  s.aircraft.rotor.count = 4;
  EXPECT_THROW(flight_model(s, 9.0), InputError);
}

TEST(FlightCli, TrimReportsHoverCruiseAndTheCorridor) {
  const CliRun r = run_cli("trim " + kSeed + " --json");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  for (const char* key : {"\"hover\"", "\"cruise\"", "\"full_tilt\"", "\"corridor\"", "\"elevator_deg\""}) {
    EXPECT_TRUE(has(r.output, key)) << key;
  }
  EXPECT_FALSE(has(r.output, "nan"));
  // Without the elevator the pitch-stable wing cannot trim at full tilt (the seed's model).
  const CliRun no_tail = run_cli("trim " + kSeed + " --set aero.elevator_pitch_moment_per_rad=0");
  EXPECT_EQ(no_tail.exit_code, 4) << no_tail.output;
  EXPECT_TRUE(has(no_tail.output, "full tilt with moments and the elevator: infeasible")) << no_tail.output;
}

TEST(FlightCli, StabilityHasNegativeHoverDampingAndTheMotorOutCases) {
  const CliRun r = run_cli("stability " + kSeed + " --json");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_TRUE(has(r.output, "\"Z_w_N_s_m\":-")) << r.output;
  EXPECT_TRUE(has(r.output, "\"M_q_N_m_s\":-"));
  EXPECT_TRUE(has(r.output, "\"L_p_N_m_s\":-"));
  EXPECT_TRUE(has(r.output, "\"failed_rotor\":5"));
  const CliRun text = run_cli("stability " + kSeed);
  EXPECT_TRUE(has(text.output, "all negative: damped")) << text.output;
  EXPECT_TRUE(has(text.output, "rotor 1: no hover trim")) << text.output;
}

double read_attr(hid_t f, const char* name) {
  double v = NAN;
  const hid_t a = H5Aopen(f, name, H5P_DEFAULT);
  H5Aread(a, H5T_NATIVE_DOUBLE, &v);
  H5Aclose(a);
  return v;
}

std::vector<hsize_t> dims_of(hid_t f, const char* path) {
  const hid_t d = H5Dopen2(f, path, H5P_DEFAULT);
  if (d < 0) return {};
  const hid_t sp = H5Dget_space(d);
  hsize_t dims[2] = {0, 0};
  const int rank = H5Sget_simple_extent_dims(sp, dims, nullptr);
  H5Sclose(sp);
  H5Dclose(d);
  return std::vector<hsize_t>(dims, dims + rank);
}

TEST(FlightCli, SimulateWritesTheTimeHistory) {
  const std::string out = (std::filesystem::temp_directory_path() / "h2vtol_test_simulate.h5").string();
  std::filesystem::remove(out);
  const CliRun r = run_cli("simulate " + kSeed + " --out " + out + " --every 20 --set transition.step_s=0.005");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_TRUE(has(r.output, "reached_cruise (success)")) << r.output;
  const hid_t f = H5Fopen(out.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  ASSERT_GE(f, 0);
  const std::vector<hsize_t> t = dims_of(f, "/time_s");
  ASSERT_EQ(t.size(), 1u);
  EXPECT_GT(t[0], 50u);
  EXPECT_EQ(dims_of(f, "/thrust_N"), (std::vector<hsize_t>{t[0], 5}));
  EXPECT_EQ(dims_of(f, "/tilt_rad"), (std::vector<hsize_t>{t[0], 3}));
  for (const char* name : {"/state/u", "/state/theta", "/state/z_N", "/power_W", "/elevator_rad"}) {
    EXPECT_EQ(dims_of(f, name), (std::vector<hsize_t>{t[0]})) << name;
  }
  EXPECT_EQ(H5Aexists_by_name(f, "/state/theta", "units", H5P_DEFAULT), 1);
  EXPECT_EQ(read_attr(f, "success"), 1.0);
  H5Fclose(f);
  // No overwrite without --force; the file is left as it was.
  const auto size = std::filesystem::file_size(out);
  const CliRun again = run_cli("simulate " + kSeed + " --out " + out);
  EXPECT_EQ(again.exit_code, 2);
  EXPECT_TRUE(has(again.output, "--force")) << again.output;
  EXPECT_EQ(std::filesystem::file_size(out), size);
  // Bad input names the field and writes nothing.
  const std::string bad = out + ".bad.h5";
  const CliRun b = run_cli("simulate " + kSeed + " --out " + bad + " --set transition.duration_s=-1");
  EXPECT_EQ(b.exit_code, 2);
  EXPECT_TRUE(has(b.output, "transition.duration_s")) << b.output;
  EXPECT_FALSE(std::filesystem::exists(bad));
  EXPECT_FALSE(std::filesystem::exists(bad + ".partial"));
  const CliRun late = run_cli("simulate " + kSeed + " --set transition.max_time_s=4");
  EXPECT_EQ(late.exit_code, 2);
  EXPECT_TRUE(has(late.output, "transition.max_time_s")) << late.output;
  std::filesystem::remove(out);
}

TEST(TransitionStudy, MonteCarloIsDeterministicAcrossThreads) {
  std::vector<Override> o = {{"transition.step_s", "0.01"}, {"study.samples", "12"}};
  const Study s = load_study(kTransition, o);
  RunOptions one, two;
  one.threads = 1;
  two.threads = 2;
  const RunResult a = run_study(s, one);
  const RunResult b = run_study(s, two);
  EXPECT_EQ(a.trials, 12u);
  EXPECT_EQ(a.successes, b.successes);
  ASSERT_EQ(a.outputs.size(), static_cast<size_t>(kTransitionOutputCount));
  EXPECT_EQ(a.outputs[1].name, "time_to_cruise_s");
  for (size_t k = 0; k < a.outputs.size(); ++k) {
    EXPECT_EQ(a.outputs[k].moments.mean, b.outputs[k].moments.mean) << a.outputs[k].name;
  }
  // Every failure is a transition criterion.
  uint64_t other = 0;
  for (int bit = 0; bit < 9; ++bit) other += a.failure_counts[static_cast<size_t>(bit)];
  EXPECT_EQ(other, 0u);
  EXPECT_EQ(a.successes + a.status_counts[static_cast<int>(SampleStatus::criteria_failed)], 12u);
}

TEST(TransitionStudy, CalmAirSucceedsAndAShortTransitionFails) {
  // Only the nominal values: every sample is the calm-air transition that succeeds.
  std::vector<Override> calm = {{"transition.step_s", "0.01"}, {"study.samples", "4"},
                                {"transition.wind_speed_m_s", "0"}, {"transition.gust_amplitude_m_s", "0"},
                                {"transition.turbulence_wind_at_20ft_m_s", "0"},
                                {"geometry.cg_offset_x_m", "0"}, {"geometry.cg_offset_y_m", "0"}};
  EXPECT_EQ(run_study(load_study(kTransition, calm), {}).successes, 4u);
  calm.push_back({"transition.duration_s", "1"});
  const RunResult r = run_study(load_study(kTransition, calm), {});
  EXPECT_EQ(r.successes, 0u);
  EXPECT_EQ(r.failure_counts[11], 4u);  // transition_saturation
  EXPECT_EQ(failure_bit_name(11), "transition_saturation");
}

TEST(MissionSwitch, SimulatedTransitionSetsSegmentTwo) {
  Study s = seed_example_study();
  s.flight.step_s = 0.005;
  const SizedDesign hover = size_study(s);
  s.flight.transition_model = TransitionModel::simulated;
  TransitionResult last;
  int passes = 0;
  const SizedDesign sim = size_with_simulated_transition(s, &last, &passes);
  ASSERT_EQ(sim.result.status, SizingStatus::converged);
  EXPECT_GE(passes, 1);
  // Segment 2 is flown for the simulated time at its mean power E / t.
  const SegmentResult& seg = sim.result.mission.segments[static_cast<int>(Segment::climb_transition)];
  EXPECT_NEAR(seg.duration_s, last.time_to_cruise_s, 1e-12);
  EXPECT_NEAR(seg.power_W, last.energy_J / last.time_to_cruise_s, 1e-9 * seg.power_W);
  // The last simulation was flown at (within the sizing tolerance of) the final mass.
  EXPECT_GT(last.energy_J, 0.0);
  EXPECT_NE(sim.result.masses.total_kg, hover.result.masses.total_kg);
  // size_study dispatches on the switch, and the design-space kinds refuse it.
  EXPECT_EQ(size_study(s).result.masses.total_kg, sim.result.masses.total_kg);
  Study ds = s;
  ds.run.kind = StudyKind::design_space;
  EXPECT_THROW(run_study(ds, {}), InputError);
}

}  // namespace
}  // namespace h2vtol

namespace h2vtol {
namespace {

TEST(FlightCli, ADesignThatDoesNotSizeExitsThree) {
  const CliRun r = run_cli("trim " + kSeed + " --set sizing.max_iterations=1");
  EXPECT_EQ(r.exit_code, 3) << r.output;
  EXPECT_TRUE(has(r.output, "does not size")) << r.output;
}

}  // namespace
}  // namespace h2vtol
