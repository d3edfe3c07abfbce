#pragma once
// Reports of the 6-DOF analyses (h2vtol trim, stability, simulate): readable text or one JSON
// object (with a trailing newline).
#include <string>

#include "h2vtol/engine/evaluation/analyses.hpp"

namespace h2vtol {

std::string trim_report(const FlightDesign& design, const TrimAnalysis& trim, bool json);
std::string stability_report(const FlightDesign& design, const StabilityAnalysis& stability,
                             bool json);
std::string transition_report(const FlightDesign& design, const TransitionResult& result,
                              bool json);

}  // namespace h2vtol
