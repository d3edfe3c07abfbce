#pragma once
// Reports of a sized design: readable text and one JSON object (h2vtol size).
#include <string>

#include "h2vtol/engine/study.hpp"
#include "h2vtol/models/sizing.hpp"

namespace h2vtol {

// Design checks a designer reads next to the sizing status.
struct DesignChecks {
  bool thrust_to_weight_ok;  // T_max / W >= requirements.min_thrust_to_weight (seed 12.4)
  bool cruise_stall_ok;      // cruise C_L (fixed or required) <= C_L,max
  bool loiter_stall_ok;
  bool battery_ok;           // battery capacity covers the energy above the fuel cell rating
  bool power_ok;             // peak power <= fuel cell rating + battery.max_power_W
  bool fuel_cell_curve_ok;   // every segment under the polarization curve's maximum

  bool all_ok() const {
    return thrust_to_weight_ok && cruise_stall_ok && loiter_stall_ok && battery_ok && power_ok &&
           fuel_cell_curve_ok;
  }
};

DesignChecks check_design(const Study& study, const SizingResult& result);

struct SizedDesign {
  Study study;
  SizingResult result;
  DesignChecks checks;
};

// Sizes the study's aircraft (size_aircraft) and checks the design.
SizedDesign size_study(const Study& study);

std::string sizing_report_text(const SizedDesign& design);
std::string sizing_report_json(const SizedDesign& design);

// printf into a std::string (the reports' number formatting; at most 1023 characters).
std::string format_printf(const char* format, ...) __attribute__((format(printf, 1, 2)));

}  // namespace h2vtol
