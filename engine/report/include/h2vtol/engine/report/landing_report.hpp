#pragma once
// h2vtol simulate with transition.phase = "back" or "both" (issue 16 item 3): the forward
// transition's report (phase both) and the back-transition and landing's, as text or one JSON
// object {"study", "phase", "success", "forward": {status, success, time_to_cruise_s,
// energy_Wh} (both only), "landing": {...}}.
#include <string>

#include "h2vtol/engine/evaluation/analyses.hpp"
#include "h2vtol/models/back_transition.hpp"

namespace h2vtol {

std::string landing_report(const FlightDesign& design, const TransitionFlight& flight, bool json);

}  // namespace h2vtol
