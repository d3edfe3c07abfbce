#pragma once
// The one declarative table of study fields: path, unit, range, default, meaning. The loader,
// the validator, `h2vtol fields` (and later the HDF5 units attributes and the samplers) read it.
// A field that lands in a model's parameter struct takes its range from the model (a FieldRange
// declared beside the struct, which the model's validator checks) and its default from the
// struct's in-class default; only the engine's own fields declare theirs in the table.
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "h2vtol/engine/study/study.hpp"
#include "h2vtol/models/field_range.hpp"

namespace h2vtol {

enum class FieldType { real, integer, choice, text };

struct FieldSpec {
  std::string_view path;     // dotted path, "wing.area_m2"
  FieldType type;
  std::string_view unit;     // "m2", "-", "W", ...
  FieldRange range;          // real/integer range (ignored for choice/text)
  double default_number;     // real/integer default
  std::string_view default_text;  // choice/text default
  std::vector<std::string_view> choices;  // allowed names (choice)
  std::string_view meaning;
  // Accessors (exactly one pair is set, by type). Numeric and choice fields live in ModelParams.
  double (*get_real)(const ModelParams&) = nullptr;
  void (*set_real)(ModelParams&, double) = nullptr;
  int (*get_choice)(const ModelParams&) = nullptr;  // integer fields and choice indices
  void (*set_choice)(ModelParams&, int) = nullptr;
  const std::string& (*get_text)(const Study&) = nullptr;
  void (*set_text)(Study&, std::string) = nullptr;

  bool in_range(double value) const;
  // Whether a study may give this field a distribution (real, integer -- with a choice of
  // integers -- and choice fields; not the study's own settings or the sizing loop's controls).
  bool can_vary() const;
  std::string range_text() const;   // "(0, 1]", "one of: a, b"
  std::string default_string() const;
  std::string value_string(const Study& study) const;  // current value as TOML-ish text
};

std::span<const FieldSpec> study_fields();

// "[0.01, 1000]", "(0, inf)": a range as the messages and `h2vtol fields` show it.
std::string range_text(const FieldRange& range);

// A key of a study file outside the field table: [expect], [[expect.output]], [[correlation]],
// [optimize] and its tables, and the keys of a distribution table ("<field>.dist", ...).
// `h2vtol fields` lists them after the fields (section_keys.cpp).
struct SectionKey {
  std::string_view path;     // "optimize.inner_samples", "<field>.nominal"
  std::string_view unit;
  std::string_view range;    // allowed values, as text
  std::string_view default_text;
  std::string_view meaning;
};
std::span<const SectionKey> section_keys();

// nullptr when unknown.
const FieldSpec* find_field(std::string_view path);

// The closest known path (for "did you mean"), or "" when none is close.
std::string closest_field(std::string_view path);

}  // namespace h2vtol
