#pragma once
// The points of `h2vtol eval --points FILE` (engine/exec/eval_points.hpp):
// - CSV: a header line naming the study's sampled fields (their dotted paths, in any order; every
//   one of them, nothing else), then one line of numbers per point (a choice field: its index).
//   Blank lines and lines starting with '#' are skipped; a field may be quoted ("wind.speed_m_s").
// - HDF5: a results file of `h2vtol run` (its /inputs/<field> columns; a file of run
//   --no-inputs is refused, `h2vtol inputs` draws them again).
// Every refusal is an InputError naming the file, the line or column, and what was expected.
#include <string>
#include <vector>

#include "h2vtol/engine/exec/eval_points.hpp"

namespace h2vtol {

PointColumns read_points(const std::string& path, const std::vector<std::string>& fields);

// The points as CSV text in the same layout (a header, then each value with %.17g: read back,
// they are the same doubles).
std::string points_csv(const PointColumns& points);

}  // namespace h2vtol
