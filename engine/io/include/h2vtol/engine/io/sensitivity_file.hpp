#pragma once
// The HDF5 file of a sensitivity study (results/README.md "Sensitivity files"): written to
// "<path>.partial" and renamed onto <path> when complete (H5FileWriter).
#include <string>

#include "h2vtol/engine/exec/sensitivity_run.hpp"

namespace h2vtol {

// The version of the layout below (independent of the results file's format_version).
inline constexpr const char* kSensitivityFormatVersion = "1.0";

void write_sensitivity_h5(const std::string& path, const Study& study,
                          const SensitivityRunResult& result);

}  // namespace h2vtol
