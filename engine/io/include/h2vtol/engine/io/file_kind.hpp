#pragma once
// Which of the files h2vtol writes an HDF5 file is (results/README.md lists each format with its
// format_version), checked before it is read: its kind from the root attributes `format`,
// `command` and `study_kind`, its `format_version` against the one this build writes, and that
// it is finished (`complete` = 1 where the kind has it; never a ".partial").
#include <string>

#include "h2vtol/engine/io/h5_reader.hpp"

namespace h2vtol {

enum class H2vtolFileKind {
  run,                 // h2vtol run, Monte Carlo (study_kind reliability, design_space, nested, transition)
  sensitivity,         // h2vtol run of a study.kind = "sensitivity" study
  rare_event,          // h2vtol run with study.estimator form, importance_sampling or subset
  optimize,            // h2vtol optimize
  transition_history,  // h2vtol simulate --out
  run_analysis,        // h2vtol analyze-run
  inputs,              // h2vtol inputs --out
};
const char* h2vtol_file_kind_name(H2vtolFileKind kind);  // "run", "sensitivity", ...

struct H2vtolFileIdentity {
  H2vtolFileKind kind = H2vtolFileKind::run;
  std::string format_version;
  std::string study_kind;  // run: reliability, ...; sensitivity: "sensitivity"; else "" or the file's
  std::string description; // "results file of `h2vtol run` (reliability)"
};

// The kind of `file`. InputError naming the file and what is wrong: a name ending in ".partial"
// (an unfinished run's temporary), no attribute of any h2vtol format (another program's HDF5
// file), a format this build does not know, a format_version other than the one this build
// writes for that kind, or `complete` other than 1 (an interrupted run).
H2vtolFileIdentity identify_h2vtol_file(const H5Reader& file);

}  // namespace h2vtol
