#pragma once
// Reports of h2vtol optimize: the progress line of an evaluation and the text summary.
#include <string>

#include "h2vtol/engine/exec/optimize.hpp"

namespace h2vtol {

std::string optimize_summary_text(const Study& study, const OptimizeResult& result);
std::string optimize_evaluation_line(const Study& study, const Evaluation& e);
// `optimize --json`: the summary as one JSON object (format "h2vtol-optimize-summary", version
// 1.0; layout in results/README.md); out_path the file written ("" for none).
std::string optimize_summary_json(const Study& study, const OptimizeResult& result,
                                  const std::string& out_path);

}  // namespace h2vtol
