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

const std::string kSeed = std::string(H2VTOL_SOURCE_DIR) + "/studies/seed_example.toml";
const std::string kTransition = std::string(H2VTOL_SOURCE_DIR) + "/studies/transition.toml";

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
  // The transition's outputs, then the limit state (summarised over every sample).
  ASSERT_EQ(a.outputs.size(), static_cast<size_t>(kTransitionOutputCount) + 1);
  EXPECT_EQ(a.outputs[1].name, "time_to_cruise_s");
  EXPECT_EQ(a.outputs.back().name, "limit_state");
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
  calm.push_back({"transition.saturation_criterion", "limit"});  // a diagnostic by default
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
