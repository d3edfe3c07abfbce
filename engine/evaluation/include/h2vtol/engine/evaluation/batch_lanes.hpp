#pragma once
// The sampled columns of a slice of samples bound to a batch model's lanes (reliability_batch,
// design_space_batch): each lane reads its sampled column, or a column of its fixed value, or its
// negated column (the return leg's wind), and every sampled value is checked against its field's
// range (fields.cpp FieldSpec::in_range, without branches).
#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <vector>

#include "h2vtol/models/field_range.hpp"

namespace h2vtol {

// A sampled field as a batch model reads it.
struct BatchField {
  int column;            // its column among the sampled values
  FieldRange range;      // a value outside makes the sample input_out_of_range
  int lane = -1;         // the lane it sets, -1: none (no effect in this study)
  bool negated = false;  // wind.speed_m_s on the return leg: a tailwind
};

// Rows [base, base + m) of `values` (column k at values + k stride) bound to the N lanes:
// `lanes[l]` points at m values (into the sampled column, or into lane_store + l slice, which
// holds the fixed value or the negated column); in_range[j] is 1.0 when row base + j has every
// field in its range, else 0.0.
template <std::size_t N>
void bind_lanes(const std::vector<BatchField>& fields, const std::array<double, N>& fixed,
                const double* values, std::size_t stride, std::size_t base, std::size_t m,
                double* lane_store, std::size_t slice, double* in_range,
                std::array<const double*, N>& lanes) {
  for (std::size_t l = 0; l < N; ++l) {
    double* column = lane_store + l * slice;
    std::fill(column, column + m, fixed[l]);
    lanes[l] = column;
  }
  std::fill(in_range, in_range + m, 1.0);
  for (const BatchField& f : fields) {
    const double* x = values + static_cast<std::size_t>(f.column) * stride + base;
    if (!f.negated) {
      const FieldRange r = f.range;
      for (std::size_t j = 0; j < m; ++j) {
        // field_range.hpp contains(), without branches.
        const bool ok = std::isfinite(x[j]) && (r.min_open ? x[j] > r.min : x[j] >= r.min) &&
                        (r.max_open ? x[j] < r.max : x[j] <= r.max);
        in_range[j] = ok ? in_range[j] : 0.0;
      }
    }
    if (f.lane < 0) continue;
    if (f.negated) {
      double* column = lane_store + static_cast<std::size_t>(f.lane) * slice;
      for (std::size_t j = 0; j < m; ++j) column[j] = -x[j];
    } else {
      lanes[static_cast<std::size_t>(f.lane)] = x;
    }
  }
}

}  // namespace h2vtol
