#pragma once
// The HDF5 file of h2vtol optimize: the /optimization groups (layout in results/README.md).
#include <string>

#include "h2vtol/engine/exec/optimize.hpp"

namespace h2vtol {

// The format_version of the optimize file (results/README.md).
inline constexpr const char* kOptimizeFormatVersion = "1.0";

// Writes the /optimization groups to `path` through "<path>.partial", renamed onto `path` only
// when complete.
void write_optimize_h5(const std::string& path, const Study& study, const OptimizeResult& result);

}  // namespace h2vtol
