#pragma once
// The transition time history of h2vtol simulate (format "h2vtol-transition", layout in
// results/README.md): recorded by an observer of the simulation, written as HDF5.
#include <array>
#include <string>
#include <vector>

#include "h2vtol/engine/evaluation/design.hpp"
#include "h2vtol/models/back_transition.hpp"
#include "h2vtol/models/failure_flight.hpp"
#include "h2vtol/models/transition.hpp"

namespace h2vtol {

// The root attributes `format` and `format_version` of the time history file.
inline constexpr const char* kTransitionHistoryFormat = "h2vtol-transition";
inline constexpr const char* kTransitionHistoryFormatVersion = "1";

struct TransitionHistory : TransitionObserver {
  std::vector<double> t;
  std::array<std::vector<double>, 12> x;
  std::vector<double> thrust, command, tilt, elevator, power, airspeed;
  std::vector<double> saturated;  // 0 or 1 (float64, as results/README.md documents)
  void record(const TransitionSample& s) override;
};

// Writes the history to `path` through "<path>.partial", renamed only when complete.
// With `flight` (transition.phase "back" or "both"), the root attributes phase and landing_*
// as well; the history then runs through the whole flight. With `failure` (simulate
// --fail-rotor) the root attributes failure_* and, when an emergency landing was flown (its
// history follows the flight's), emergency_*.
void write_transition_history(const std::string& path, const FlightDesign& design,
                              const TransitionResult& result, const TransitionHistory& history,
                              const TransitionFlight* flight = nullptr,
                              const FailureFlight* failure = nullptr);

}  // namespace h2vtol
