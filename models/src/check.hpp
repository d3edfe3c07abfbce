#pragma once
// Always-on precondition helpers for the validators: they name the field and print the value;
// the InputError they throw carries the field's path (InputError::field()).
#include <cmath>
#include <sstream>
#include <string>

#include "h2vtol/models/error.hpp"
#include "h2vtol/models/field_range.hpp"

namespace h2vtol::detail {

inline std::string format_value(double value) {
  std::ostringstream out;
  out.precision(10);
  out << value;
  return out.str();
}

// Requires lo <(=) value <(=) hi; lo_open/hi_open pick the strict side. Infinite bounds allowed.
inline void require_range(const char* field, double value, double lo, bool lo_open, double hi,
                          bool hi_open) {
  if (contains(FieldRange{lo, lo_open, hi, hi_open}, value)) return;
  std::string range = std::string(lo_open ? "(" : "[") + format_value(lo) + ", " +
                      (std::isinf(hi) ? std::string("inf") : format_value(hi)) +
                      (hi_open ? ")" : "]");
  throw InputError(field,
                   std::string(field) + " = " + format_value(value) + ": must be in " + range);
}

// The field's declared range (field_range.hpp).
inline void require_range(const char* field, double value, const FieldRange& range) {
  require_range(field, value, range.min, range.min_open, range.max, range.max_open);
}

inline void require_positive(const char* field, double value) {
  require_range(field, value, 0.0, true, INFINITY, true);
}
inline void require_non_negative(const char* field, double value) {
  require_range(field, value, 0.0, false, INFINITY, true);
}
// Efficiencies and fractions in (0, 1].
inline void require_efficiency(const char* field, double value) {
  require_range(field, value, kEfficiencyRange);
}

}  // namespace h2vtol::detail
