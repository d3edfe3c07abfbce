#pragma once
// `h2vtol report FILE.h5`: the report document (report/html_report.hpp) of any file h2vtol writes
// (results/README.md): a results file of `h2vtol run` of each study kind and layout (inputs
// stored or not, float64 or float32 outputs), a sensitivity file, a rare-event file, an optimize
// file, a transition time history of `h2vtol simulate`, an analysis file of `h2vtol analyze-run`
// and an inputs file of `h2vtol inputs`. The file is checked first (io/file_kind.hpp: its kind,
// format_version and completeness); its rows are read `block_rows` at a time, so the memory held
// is bounded whatever the number of rows (a results file of 10^7 rows is read in passes of
// blocks; scatter plots read chosen rows only).
#include <cstddef>
#include <cstdint>
#include <string>

#include "h2vtol/engine/report/html_report.hpp"

namespace h2vtol {

struct FileReportOptions {
  uint64_t block_rows = 65536;  // rows per read (the results file's HDF5 chunk)
  int histogram_bins = 40;      // bars of an output's histogram
  int cdf_bins = 400;           // bins of its empirical CDF (a multiple of histogram_bins)
  int input_bins = 20;          // equal-count bins of P(failure) versus an input
  size_t scatter_rows = 2000;   // rows of a scatter plot: every s-th row, at most this many ...
  size_t scatter_failures = 1000;  // ... and every f-th failed row, at most this many
  size_t line_points = 1500;    // points of a time history's series at most (every k-th row)
};

// The report of the file `path`. InputError naming the file and what is wrong: missing, not HDF5,
// truncated or damaged, not a file of h2vtol, a format_version this build does not read, or an
// unfinished run (a ".partial", complete = 0).
ReportDoc file_report(const std::string& path, const FileReportOptions& options = {});

}  // namespace h2vtol
