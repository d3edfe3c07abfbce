#pragma once
// The allowed range of one field of a model's parameter struct, declared once beside the struct
// (kRotorRadiusRange_m in rotor.hpp, ...): the model's validator checks it, and the study's field
// table (engine/study/src/fields.cpp) shows and enforces the same numbers.
namespace h2vtol {

struct FieldRange {
  double min;
  bool min_open;  // true: value > min; false: value >= min
  double max;
  bool max_open;  // true: value < max; false: value <= max
};

// Efficiencies and fractions: (0, 1].
inline constexpr FieldRange kEfficiencyRange{0.0, true, 1.0, false};

}  // namespace h2vtol
