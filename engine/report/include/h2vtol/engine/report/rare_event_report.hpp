#pragma once
// What `h2vtol run` prints for a rare-event estimator: the text report, and the one JSON object
// of `h2vtol run --json` (keys in results/README.md, "Rare-event results file").
#include <string>

#include "h2vtol/engine/exec/rare_event_run.hpp"

namespace h2vtol {

std::string rare_event_report_text(const Study& study, const RareEventRunResult& result);
std::string rare_event_report_json(const Study& study, const RareEventRunResult& result);

}  // namespace h2vtol
