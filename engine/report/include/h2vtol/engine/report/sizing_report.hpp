#pragma once
// Reports of a sized design: readable text and one JSON object (h2vtol size).
#include <string>

#include "h2vtol/engine/evaluation/design.hpp"

namespace h2vtol {

std::string sizing_report_text(const SizedDesign& design);
std::string sizing_report_json(const SizedDesign& design);

}  // namespace h2vtol
