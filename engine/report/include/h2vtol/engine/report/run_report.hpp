#pragma once
// The summary `h2vtol run` prints.
#include <string>

#include "h2vtol/engine/exec/run.hpp"

namespace h2vtol {

std::string run_summary_text(const Study& study, const RunResult& result);

// `run --json`: the same summary as one JSON object (format "h2vtol-run-summary", version 1.0;
// layout in results/README.md), the file written (out_path, "" for none) in "file". Numbers
// that are not finite are null; counts and the seed are exact integers.
std::string run_summary_json(const Study& study, const RunResult& result, const std::string& out_path);

}  // namespace h2vtol
