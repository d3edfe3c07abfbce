#pragma once
// The [optimize] table's parser, for the study loader (toml++ stays out of the public headers).
#include <string>
#include <toml++/toml.h>

#include "h2vtol/engine/study/optimize_spec.hpp"

namespace h2vtol {

// Parses the [optimize] table of `source` into `spec` (spec.present = true). Throws InputError
// with "source:line: optimize.<key>: ..." for unknown keys, wrong types and values out of range.
void parse_optimize_table(const toml::node& node, const std::string& source, OptimizeSpec& spec);

}  // namespace h2vtol
