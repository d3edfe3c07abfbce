#pragma once
// What a --set did that a user may not expect (README "--set"): the rule is that
//   --set path=number          fixes the field: every sample flies the number and the nominal
//                              design is sized at it (a distribution the file gave is dropped);
//   --set path.nominal=number  keeps the distribution and moves only the design value;
//   --set path.param=value     changes one parameter of the field's distribution;
//   --set 'path={dist = ...}'  replaces (or gives) the distribution.
// override_notes(file_study, overrides): one sentence per --set of the first kind on a field the
// file samples (file_study: the study loaded without the overrides), for the CLI to print.
#include <string>
#include <vector>

#include "h2vtol/engine/study/study.hpp"

namespace h2vtol {

std::vector<std::string> override_notes(const Study& file_study, const std::vector<Override>& overrides);

}  // namespace h2vtol
