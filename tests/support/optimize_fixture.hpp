#pragma once
// The two-variable robust design problem of the optimizer tests (engine and CLI).
#include <string>

namespace h2vtol::test {

// The seed aircraft with the required-C_L wing (so cruise drag has a minimum in speed), and
// three uncertainties: airframe mass, fuel cell efficiency, Weibull wind. Two design
// variables: cruise speed and hydrogen reserve; minimise the mean takeoff mass subject to
// P(success) >= target.
inline const char* kUncertain = R"(
[airframe]
mass_kg = { dist = "normal", mean = 5.0, std = 0.1, nominal = 5.0 }
[fuel_cell]
efficiency = { dist = "truncated_normal", mean = 0.55, std = 0.02, min = 0.48, max = 0.60, nominal = 0.55 }
[wind]
speed_m_s = { dist = "weibull", shape = 2.0, scale = 3.0, nominal = 0.0 }
)";

inline std::string two_variable_study(const std::string& uncertainty, double target, double reserve_min,
                               double reserve_max, const std::string& extra_optimize = "") {
  return R"(
[study]
name = "opt_test"
kind = "reliability"
seed = 7
[wing]
lift_coefficient_mode = "required"
[sizing]
tolerance_kg = 1e-9
max_iterations = 200
)" + uncertainty + R"(
[optimize]
inner_samples = 500
check_samples = 2000
max_evaluations = 300
relative_tolerance = 1e-6
)" + extra_optimize + R"(
[optimize.objective]
output = "takeoff_mass_kg"
statistic = "mean"
[[optimize.variables]]
path = "mission.cruise_speed_m_s"
min = 12.0
max = 28.0
start = 20.0
[[optimize.variables]]
path = "mission.reserve_fraction"
min = )" + std::to_string(reserve_min) + R"(
max = )" + std::to_string(reserve_max) + R"(
start = )" + std::to_string(reserve_max) + R"(
[[optimize.constraints]]
type = "p_success"
min = )" + std::to_string(target) + "\n";
}

}  // namespace h2vtol::test
