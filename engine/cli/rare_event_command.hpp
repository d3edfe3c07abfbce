#pragma once
// `h2vtol run STUDY.toml` with study.estimator = form | importance_sampling | subset.
#include <string>

#include "h2vtol/engine/exec/run.hpp"
#include "h2vtol/engine/study/study.hpp"

namespace h2vtol::cli {

struct RareEventCommandFlags {
  std::string out;        // --out ("" : results/<study.name>.h5)
  bool force = false;     // --force
  bool no_write = false;  // --no-write
  bool json = false;      // --json: only the JSON object on stdout
  // Flags of the Monte Carlo path given on the command line (each is refused here by name).
  std::string refused;    // e.g. "--samples, --chunk" ("" when none)
};

// Runs the study's rare-event estimator, prints the report (text or JSON) and writes the file.
// Returns the exit code (0; 5 when the study's [expect] P(success) bounds do not hold).
int run_rare_event_command(const std::string& path, const Study& study, const RunOptions& options,
                           const RareEventCommandFlags& flags);

}  // namespace h2vtol::cli
