#include "h2vtol/engine/io/file_kind.hpp"

#include "h2vtol/engine/io/history_file.hpp"
#include "h2vtol/engine/io/inputs_file.hpp"
#include "h2vtol/engine/io/optimize_file.hpp"
#include "h2vtol/engine/io/output_path.hpp"
#include "h2vtol/engine/io/rare_event_file.hpp"
#include "h2vtol/engine/io/results_file.hpp"
#include "h2vtol/engine/io/run_analysis_file.hpp"
#include "h2vtol/engine/io/sensitivity_file.hpp"
#include "h2vtol/models/error.hpp"

namespace h2vtol {

const char* h2vtol_file_kind_name(H2vtolFileKind kind) {
  switch (kind) {
    case H2vtolFileKind::run: return "run";
    case H2vtolFileKind::sensitivity: return "sensitivity";
    case H2vtolFileKind::rare_event: return "rare_event";
    case H2vtolFileKind::optimize: return "optimize";
    case H2vtolFileKind::transition_history: return "transition_history";
    case H2vtolFileKind::run_analysis: return "run_analysis";
    case H2vtolFileKind::inputs: return "inputs";
  }
  return "?";
}

H2vtolFileIdentity identify_h2vtol_file(const H5Reader& file) {
  const std::string& path = file.path();
  const std::string partial = partial_path("");
  if (path.size() > partial.size() && path.ends_with(partial)) {
    throw InputError(path + ": the temporary of an unfinished or interrupted run (a \".partial\" "
                            "file); finish it (h2vtol run --resume " +
                     path.substr(0, path.size() - partial.size()) + ") and give the finished file");
  }
  const std::string format = file.string_attribute("/", "format");
  const std::string command = file.string_attribute("/", "command");
  const std::string study_kind = file.string_attribute("/", "study_kind");
  H2vtolFileIdentity id;
  id.format_version = file.string_attribute("/", "format_version");
  id.study_kind = study_kind;
  std::string expected;   // the format_version this build writes for the kind
  bool has_complete = false;  // kinds whose files carry `complete`
  if (!format.empty()) {
    // The kinds named by a root attribute `format`: one row each (results/README.md).
    struct FormatRow {
      const char* format;
      H2vtolFileKind kind;
      const char* version;
      bool has_complete;
      const char* description;
    };
    static const FormatRow kFormats[] = {
        {kTransitionHistoryFormat, H2vtolFileKind::transition_history, kTransitionHistoryFormatVersion, false,
         "transition time history of `h2vtol simulate`"},
        {kRareEventFormat, H2vtolFileKind::rare_event, kRareEventFormatVersion, true, ""},
        {kRunAnalysisFormat, H2vtolFileKind::run_analysis, kRunAnalysisFormatVersion, false,
         "analysis file of `h2vtol analyze-run`"},
        {kInputsFormat, H2vtolFileKind::inputs, kInputsFormatVersion, false, "inputs file of `h2vtol inputs`"},
    };
    const FormatRow* row = nullptr;
    for (const FormatRow& r : kFormats) {
      if (format == r.format) row = &r;
    }
    if (row == nullptr) {
      throw InputError(path + ": a file of format \"" + format + "\", which this h2vtol does not know");
    }
    id.kind = row->kind;
    expected = row->version;
    has_complete = row->has_complete;
    id.description = row->description;
    if (row->kind == H2vtolFileKind::rare_event) {
      id.study_kind = file.string_attribute("/", "kind");
      id.description = "rare-event results file of `h2vtol run` (" + file.string_attribute("/", "estimator") + ")";
    }
  } else if (command == "optimize") {
    id.kind = H2vtolFileKind::optimize;
    expected = kOptimizeFormatVersion;
    id.description = "optimize file of `h2vtol optimize`";
  } else if (command == "run" && study_kind == "sensitivity") {
    id.kind = H2vtolFileKind::sensitivity;
    expected = kSensitivityFormatVersion;
    has_complete = true;
    id.description = "sensitivity file of `h2vtol run` (Sobol indices)";
  } else if (!command.empty() && command != "run") {
    throw InputError(path + ": a file of `h2vtol " + command + "`, which this h2vtol does not know");
  } else if (!study_kind.empty() && file.has_attribute("/", "study_toml") && file.has_attribute("/", "samples")) {
    if (study_kind != "reliability" && study_kind != "design_space" && study_kind != "nested" &&
        study_kind != "transition") {
      throw InputError(path + ": a results file of study_kind \"" + study_kind +
                       "\", which this h2vtol does not know");
    }
    id.kind = H2vtolFileKind::run;
    expected = kResultsFormatVersion;
    has_complete = true;
    id.description = "results file of `h2vtol run` (" + study_kind + ")";
  } else {
    throw InputError(path + ": an HDF5 file, but not one of h2vtol (no root attribute format, "
                            "command or study_kind of the formats in results/README.md)");
  }
  if (id.format_version != expected) {
    throw InputError(path + ": format_version \"" + id.format_version + "\" of a " + id.description +
                     "; this h2vtol reads version " + expected + " (run it again with this h2vtol)");
  }
  if (has_complete) {
    uint64_t complete = 0;
    if (!file.uint64_attribute("/", "complete", &complete) || complete != 1) {
      throw InputError(path + ": an unfinished run (root attribute complete = 0, or none): " +
                       (id.kind == H2vtolFileKind::run ? "finish it with h2vtol run --resume, then report it"
                                                       : "run it again"));
    }
  }
  return id;
}

}  // namespace h2vtol
