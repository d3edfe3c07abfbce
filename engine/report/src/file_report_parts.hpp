#pragma once
// What the readers of file_report.cpp (one per file kind) share: number text with intervals and
// the per-kind entry points.
#include <cstdint>
#include <string>
#include <vector>

#include "h2vtol/engine/io/file_kind.hpp"
#include "h2vtol/engine/io/h5_reader.hpp"
#include "h2vtol/engine/report/file_report.hpp"
#include "h2vtol/engine/report/svg_plot.hpp"

namespace h2vtol::report_detail {

// "name (unit)", or the name alone for a unit "-" or "".
std::string axis_label(const std::string& name, const std::string& unit);
// A number, 6 significant digits ("0.99633", "1.2e-05"); "-0" as "0".
std::string num(double v);
// "v [lo, hi]".
std::string with_ci(double v, double lo, double hi);
// A probability: %.3e below 1e-3 (a rare failure), else 6 significant digits.
std::string prob(double p);
// "p [lo, hi]", the three in the style of p (%.3e when 0 < p < 1e-3).
std::string prob_ci(double p, double lo, double hi);
// An unsigned count with thin grouping ("1 000 000").
std::string count(uint64_t n);
// "3 of 8 (37.5 %)".
std::string share_text(uint64_t k, uint64_t n);

// The facts every report starts with: the file, its kind and format_version, h2vtol_version,
// created_utc, the study's name.
void common_facts(const H5Reader& file, const H2vtolFileIdentity& id, ReportDoc& doc);

// A series of a time history or an evaluation index thinned to at most `points` (every k-th, the
// last kept).
std::vector<size_t> thinned(size_t n, size_t points);

// The readers, one per kind.
void run_report(const H5Reader& file, const H2vtolFileIdentity& id, const FileReportOptions& o, ReportDoc& doc);
void optimize_report(const H5Reader& file, const FileReportOptions& o, ReportDoc& doc);
void transition_history_report(const H5Reader& file, const FileReportOptions& o, ReportDoc& doc);
void sensitivity_file_report(const H5Reader& file, ReportDoc& doc);
void rare_event_file_report(const H5Reader& file, ReportDoc& doc);
void run_analysis_file_report(const H5Reader& file, ReportDoc& doc);
void inputs_file_report(const H5Reader& file, const FileReportOptions& o, ReportDoc& doc);

// One column's histogram (histogram_bins bars) and empirical CDF (cdf_bins bins) over
// [lo, hi] from counts in cdf_bins fine bins; markers on both (the CDF's with their bands).
std::vector<ReportFigure> histogram_and_cdf(const std::string& name, const std::string& unit,
                                            const HistogramData& fine, int histogram_bins,
                                            const std::vector<PlotMarker>& markers,
                                            const std::string& rows_note);
// The fine bin of x in [lo, hi] (clamped into the end bins).
size_t fine_bin(double x, double lo, double hi, size_t bins);

}  // namespace h2vtol::report_detail
