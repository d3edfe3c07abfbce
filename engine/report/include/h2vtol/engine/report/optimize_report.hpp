#pragma once
// Reports of h2vtol optimize: the progress line of an evaluation and the text summary.
#include <string>

#include "h2vtol/engine/exec/optimize.hpp"

namespace h2vtol {

std::string optimize_summary_text(const Study& study, const OptimizeResult& result);
std::string optimize_evaluation_line(const Study& study, const Evaluation& e);

}  // namespace h2vtol
