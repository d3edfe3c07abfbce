#pragma once
// The HDF5 file of `h2vtol run` with a rare-event estimator (study.estimator = form,
// importance_sampling or subset): the estimate, its interval and CoV, the evaluations, and per
// estimator the design point (FORM/SORM) or the levels (subset). Layout in results/README.md,
// "Rare-event results file". Every stored number is finite: an infinite beta or CoV is stored as
// the largest finite double with its sign and a flag attribute (beta_infinite, cov_infinite) = 1.
#include <string>

#include "h2vtol/engine/exec/rare_event_run.hpp"
#include "h2vtol/engine/study/study.hpp"

namespace h2vtol {

// The format_version of this layout (apart from the Monte Carlo results file's).
inline constexpr const char* kRareEventFormatVersion = "1.0";
// Its root attribute `format`.
inline constexpr const char* kRareEventFormat = "h2vtol-rare-event";

// Writes `out` through "<out>.partial" renamed when complete, under the output's lock
// (output_path.hpp). The caller checks `out` first (check_output_path). Throws OutputError when
// it cannot be written.
void write_rare_event_file(const Study& study, const RareEventRunResult& result,
                           const std::string& out);

}  // namespace h2vtol
