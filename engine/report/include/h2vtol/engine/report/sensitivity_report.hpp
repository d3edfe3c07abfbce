#pragma once
// What `h2vtol run` prints for a sensitivity study: the indices ranked with their intervals, as
// text or one JSON object (--json; keys in results/README.md "Sensitivity files").
#include <string>

#include "h2vtol/engine/exec/sensitivity_run.hpp"

namespace h2vtol {

// The inputs of an output by total index, largest first (ties: the study's order).
std::vector<int> rank_by_total(const SobolIndices& indices);

std::string sensitivity_report_text(const Study& study, const SensitivityRunResult& result);
std::string sensitivity_report_json(const Study& study, const SensitivityRunResult& result,
                                    const std::string& file);

}  // namespace h2vtol
