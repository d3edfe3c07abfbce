#pragma once
// `h2vtol audit`: every number the seed prints in section 13, recomputed from its own formulas.
#include <string>
#include <vector>

#include "h2vtol/engine/study/study.hpp"

namespace h2vtol {

struct AuditRow {
  std::string quantity;
  std::string equation;     // where the seed prints it
  std::string unit;
  double seed_value;        // as printed
  double recomputed;        // from the formulas, every upstream number recomputed
  double from_printed;      // the same formula on the seed's own printed inputs
  double relative_difference;  // (recomputed - seed) / seed
  bool flagged;             // |relative_difference| > 2 %
  std::string note;
};

inline constexpr double kAuditFlagThreshold = 0.02;

// The seed's section 13 example as a study (its stated values, and what 13 itself uses where
// 13.1-13.2.1 are silent). Equal to studies/seed_example.toml.
Study seed_example_study();

std::vector<AuditRow> seed_audit();


}  // namespace h2vtol
