#pragma once
// h2vtol simulate with transition.phase = "back" or "both" (issue 16 item 3): the forward
// transition's report (phase both) and the back-transition and landing's, as text or one JSON
// object {"study", "phase", "success", "forward": {status, success, time_to_cruise_s,
// energy_Wh} (both only), "landing": {...}}.
#include <string>

#include "h2vtol/engine/evaluation/analyses.hpp"
#include "h2vtol/models/back_transition.hpp"
#include "h2vtol/models/failure_flight.hpp"

namespace h2vtol {

std::string landing_report(const FlightDesign& design, const TransitionFlight& flight, bool json);

// h2vtol simulate --fail-rotor (issue 16 item 4, models/failure_flight.hpp): the flight's
// report, then the failure (time, phase, whether a hover trim exists without the rotor), the
// emergency landing where one was flown, and the outcome; or one JSON object {"study", "phase",
// "success", "outcome", "failure": {rotor, happened, time_s, phase, detection_delay_s,
// hover_trim}, "forward": {...} (phase forward, both), "landing": {...} (back, both),
// "emergency_landing": {...} (when flown)}.
std::string failure_report(const FlightDesign& design, const FailureFlight& flight, bool json);

}  // namespace h2vtol
