#include "h2vtol/engine/io/run_analysis_file.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>
#include <numeric>
#include <stdexcept>

#include "h2vtol/engine/io/h5_reader.hpp"
#include "h2vtol/engine/io/inputs_file.hpp"
#include "h2vtol/models/error.hpp"

namespace h2vtol {
namespace {

bool ends_with(const std::string& s, const std::string& tail) {
  return s.size() >= tail.size() && s.compare(s.size() - tail.size(), tail.size(), tail) == 0;
}

// A 1-D dataset of `n` values read as float64 (HDF5 converts a float32 column); its "units"
// attribute into *unit.
void read_column(const H5Reader& file, const std::string& path, uint64_t n, double* data,
                 std::string* unit = nullptr) {
  if (file.rows(path) != n || file.shape(path).size() != 1) {
    file.unreadable("/" + path + " (not " + std::to_string(n) + " rows)");
  }
  file.f64_rows(path, 0, n, data);
  if (unit) *unit = file.string_attribute(path, "units");
}

}  // namespace

RunColumns read_run_columns(const std::string& path) {
  if (ends_with(path, ".partial")) {
    throw InputError(path + ": the temporary of an unfinished run; finish it first (h2vtol run "
                            "--resume " + path.substr(0, path.size() - 8) + ")");
  }
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) throw InputError(path + ": no such file");
  if (!std::filesystem::is_regular_file(path, ec)) {
    throw InputError(path + ": not an HDF5 file (a results file of `h2vtol run` is)");
  }
  RunColumns c;
  c.path = path;
  {
    const H5Reader file(path);  // InputError: not HDF5, truncated
    const std::string format = file.string_attribute("/", "format");
    if (!format.empty()) {
      throw InputError(path + ": a file of format " + format +
                       ", not a results file of `h2vtol run`");
    }
    const std::string command = file.string_attribute("/", "command");
    if (!command.empty() && command != "run") {
      throw InputError(path + ": a file of `h2vtol " + command +
                       "`, not a results file of `h2vtol run`");
    }
  }
  c.run = read_stored_run(path);  // InputError naming the file and what is missing
  const H5Reader file(path);
  const std::string version = file.string_attribute("/", "format_version");
  if (version != kAnalyzedResultsFormatVersion) {
    throw InputError(path + ": format_version \"" + version + "\"; analyze-run reads " +
                     kAnalyzedResultsFormatVersion + " (run the study again with this h2vtol)");
  }
  if (c.run.failures_only || c.run.first_row != 0 || c.run.end_row != c.run.samples) {
    throw InputError(path + (c.run.failures_only ? ": holds only the failed samples (run --failures-only)"
                                                 : ": a shard (run --range)") +
                     "; analyze-run needs every sample's row (join shards with h2vtol merge)");
  }
  uint64_t complete = 0;
  if (!file.uint64_attribute("/", "complete", &complete) || complete != 1) {
    throw InputError(path + ": an unfinished run (complete = 0); finish it first (h2vtol run "
                            "--resume " + path + ")");
  }
  const std::string& kind = c.run.study_kind;
  if (kind != "reliability" && kind != "design_space" && kind != "transition" && kind != "nested") {
    throw InputError(path + ": study_kind \"" + kind +
                     "\"; analyze-run reads reliability, design_space, transition and nested runs");
  }
  const uint64_t n = c.run.samples;
  if (n < 4) {
    throw InputError(path + ": " + std::to_string(n) + " rows; the analysis needs 4 at least");
  }
  c.study_name = file.string_attribute("/", "study_name");
  c.inputs_stored = c.run.inputs_stored;

  // Inputs: stored, or drawn again exactly as `h2vtol inputs` draws them.
  std::vector<std::string> names, units;
  std::vector<std::vector<double>> columns;
  if (c.inputs_stored) {
    for (const std::string& name : file.members("inputs")) {
      std::vector<double> v(n);
      std::string unit;
      read_column(file, "inputs/" + name, n, v.data(), &unit);
      names.push_back(name);
      units.push_back(unit);
      columns.push_back(std::move(v));
    }
  } else {
    const StoredInputs stored(path);
    const size_t d = stored.columns().size();
    std::vector<double> all(d * n);
    stored.draw(0, n, all.data());
    for (size_t k = 0; k < d; ++k) {
      names.push_back(stored.columns()[k].name);
      units.push_back(stored.columns()[k].unit);
      columns.emplace_back(all.begin() + static_cast<std::ptrdiff_t>(k * n),
                           all.begin() + static_cast<std::ptrdiff_t>((k + 1) * n));
    }
  }
  if (names.empty()) throw InputError(path + ": the run samples no inputs: nothing to attribute");
  std::vector<size_t> order(names.size());
  std::iota(order.begin(), order.end(), size_t{0});
  std::sort(order.begin(), order.end(), [&](size_t a, size_t b) { return names[a] < names[b]; });
  c.inputs.reserve(names.size() * n);
  for (size_t k : order) {
    c.input_names.push_back(names[k]);
    c.input_units.push_back(units[k]);
    c.inputs.insert(c.inputs.end(), columns[k].begin(), columns[k].end());
  }

  for (const std::string& name : file.members("outputs")) {
    std::vector<double> v(n);
    std::string unit;
    read_column(file, "outputs/" + name, n, v.data(), &unit);
    c.output_names.push_back(name);
    c.output_units.push_back(unit);
    c.outputs.push_back(std::move(v));
  }
  if (c.outputs.empty()) file.unreadable("/outputs (no datasets)");
  for (const char* column : {"status", "failure_modes"}) {
    if (file.rows(column) != n || file.shape(column).size() != 1) {
      file.unreadable("/" + std::string(column) + " (not " + std::to_string(n) + " rows)");
    }
  }
  c.status.resize(n);
  file.u8_rows("status", 0, n, c.status.data());
  c.failure_modes.resize(n);
  file.u32_rows("failure_modes", 0, n, c.failure_modes.data());
  c.failure_bit_names = file.string_array_attribute("failure_modes", "bit_names");
  if (c.failure_bit_names.empty() || c.failure_bit_names.size() > 32) {
    file.unreadable("/failure_modes's attribute bit_names");
  }
  return c;
}

double stored_standardised_difference(double value) {
  if (std::isinf(value)) {
    return value > 0 ? std::numeric_limits<double>::max() : -std::numeric_limits<double>::max();
  }
  return value;
}

namespace {

std::vector<double> lo_hi(const std::vector<Interval>& intervals, bool separating_ends = false) {
  std::vector<double> v;
  v.reserve(2 * intervals.size());
  for (const Interval& i : intervals) {
    v.push_back(separating_ends ? stored_standardised_difference(i.lo) : i.lo);
    v.push_back(separating_ends ? stored_standardised_difference(i.hi) : i.hi);
  }
  return v;
}

std::vector<double> finite_checked(std::vector<double> v, const std::string& what) {
  for (double x : v) {
    if (!std::isfinite(x)) throw std::logic_error("analyze-run: " + what + " is not finite");
  }
  return v;
}

std::vector<int32_t> as_i32(const std::vector<int>& v) { return {v.begin(), v.end()}; }

}  // namespace

void write_run_analysis_file(const RunAnalysis& a, const std::string& out) {
  H5FileWriter w(out);
  w.attr("/", "format", std::string(kRunAnalysisFormat));
  w.attr("/", "format_version", std::string(kRunAnalysisFormatVersion));
  w.attr("/", "h2vtol_version", std::string(H2VTOL_VERSION));
  w.attr("/", "source", a.source);
  w.attr("/", "source_format_version", a.source_format_version);
  w.attr("/", "source_h2vtol_version", a.h2vtol_version);
  w.attr("/", "study_name", a.study_name);
  w.attr("/", "study_kind", a.study_kind);
  w.attr_u64("/", "seed", a.seed);
  w.attr_u64("/", "samples", a.samples);
  w.attr_u64("/", "flown", a.flown);
  w.attr_u64("/", "failures", a.failure.failures);
  w.attr_u64("/", "inputs_stored", a.inputs_stored ? 1 : 0);
  w.attr_u64("/", "bins", static_cast<uint64_t>(a.bins_option));
  w.attr_u64("/", "resamples", static_cast<uint64_t>(a.bootstrap.resamples));
  w.attr_u64("/", "bootstrap_seed", a.bootstrap.seed);
  w.attr("/", "confidence", a.bootstrap.confidence);
  w.attr("/", "created_utc", utc_now());

  w.group("/analysis");
  w.attr("/analysis", "inputs", a.input_names);
  w.attr("/analysis", "units", a.input_units);
  // Joined strings rather than string arrays: either list may be empty (HDF5 has no empty
  // string array attribute that every reader takes).
  std::string analysed, skipped;
  for (const OutputSensitivity& o : a.outputs) analysed += (analysed.empty() ? "" : ",") + o.name;
  for (const SkippedOutput& s : a.skipped) skipped += (skipped.empty() ? "" : "; ") + s.name + ": " + s.reason;
  w.attr("/analysis", "outputs", analysed);
  w.attr("/analysis", "skipped", skipped);

  for (const OutputSensitivity& o : a.outputs) {
    const std::string g = "/analysis/" + o.name;
    w.group(g);
    w.attr(g, "inputs", a.input_names);
    w.attr(g, "units", o.unit);
    w.attr(g, "rows", std::string(o.all_samples ? "all" : "flown"));
    w.attr_u64(g, "samples", o.rows);
    w.attr_u64(g, "rank_deficient", o.regression.rank_deficient ? 1 : 0);
    w.f64(g + "/first_order", finite_checked(o.first_order.first_order, g + "/first_order"));
    w.f64_matrix(g + "/first_order_ci95",
                 finite_checked(lo_hi(o.first_order.first_order_ci), g + "/first_order_ci95"), 2);
    w.f64(g + "/spearman", finite_checked(o.rank.spearman, g + "/spearman"));
    w.f64_matrix(g + "/spearman_ci95", finite_checked(lo_hi(o.rank.spearman_ci), g + "/spearman_ci95"), 2);
    w.f64(g + "/src", finite_checked(o.regression.src, g + "/src"));
    w.f64(g + "/r_squared", finite_checked({o.regression.r_squared}, g + "/r_squared")[0]);
    w.i32(g + "/ranking", as_i32(o.ranking));
    w.i32(g + "/bins", as_i32(o.first_order.bins));
    w.u8(g + "/constant_input", o.first_order.constant_input);
  }

  const std::string f = "/analysis/failure_attribution";
  const FailureAttribution& fa = a.failure;
  w.group(f);
  w.attr(f, "inputs", a.input_names);
  w.attr(f, "units", a.input_units);
  w.attr_u64(f, "contrast", fa.contrast ? 1 : 0);
  w.f64(f + "/failed_mean", finite_checked(fa.failed_mean, f + "/failed_mean"));
  w.f64(f + "/successful_mean", finite_checked(fa.successful_mean, f + "/successful_mean"));
  std::vector<double> diff;
  for (double x : fa.standardised_difference) diff.push_back(stored_standardised_difference(x));
  w.f64(f + "/standardised_difference", finite_checked(diff, f + "/standardised_difference"));
  w.f64_matrix(f + "/standardised_difference_ci95",
               finite_checked(lo_hi(fa.standardised_difference_ci, true), f + "/standardised_difference_ci95"), 2);
  w.u8(f + "/separating", fa.separating);
  w.u8(f + "/constant_input", fa.constant_input);
  w.i32(f + "/ranking", as_i32(fa.ranking));
  w.u64(f + "/failures", static_cast<uint64_t>(fa.failures));
  w.u64(f + "/successes", static_cast<uint64_t>(fa.successes));
  w.f64(f + "/p_fail", a.p_fail());
  w.f64(f + "/p_fail_ci95", finite_checked({a.p_fail_ci95.lo, a.p_fail_ci95.hi}, f + "/p_fail_ci95"),
        {"method", "wilson"});
  w.u64(f + "/failure_mode_counts", a.failure_mode_counts);
  w.attr(f + "/failure_mode_counts", "names", a.failure_mode_names);
  w.commit();
}

std::string default_analysis_path(const std::string& results) {
  if (ends_with(results, ".h5")) return results.substr(0, results.size() - 3) + ".analysis.h5";
  return results + ".analysis.h5";
}

}  // namespace h2vtol
