#pragma once
// The summary `h2vtol run` prints.
#include <string>

#include "h2vtol/engine/exec/run.hpp"

namespace h2vtol {

std::string run_summary_text(const Study& study, const RunResult& result);

}  // namespace h2vtol
