#include "h2vtol/engine/io/results_file.hpp"

#include <algorithm>

#include "h2vtol/engine/evaluation/motor_failure_cases.hpp"
#include "h2vtol/engine/study/fields.hpp"
#include "h2vtol/models/error.hpp"

namespace h2vtol {
namespace {
// The /failure_modes bits a file lists: the transition's consequence bits only where the study
// flies the transition (outputs.hpp listed_failure_bits), so the other kinds' files keep their
// layout.
std::vector<std::string> listed_bit_names(const Study& study) {
  std::vector<std::string> names;
  const int bits = listed_failure_bits(model_kind(study.run) == StudyKind::transition);
  for (int b = 0; b < bits; ++b) names.emplace_back(failure_bit_name(b));
  return names;
}

}  // namespace

ResultsFile::ResultsFile(std::string path, bool compress, double checkpoint_s)
    : ResultsFile(std::move(path), H5RowLayout{compress, true, false}, checkpoint_s) {}

ResultsFile::ResultsFile(std::string path, const H5RowLayout& layout, double checkpoint_s)
    : path_(std::move(path)), layout_(layout), checkpoint_s_(checkpoint_s) {
  // The names of /status codes and /failure_modes bits (index = code, bit).
  for (int s = 0; s < kStatusCount; ++s) status_names_.emplace_back(status_name(s));
}

ResultsFile::ResultsFile(std::string path, std::unique_ptr<H5ResultWriter> resumed,
                         double checkpoint_s)
    : ResultsFile(std::move(path), resumed->row_layout(), checkpoint_s) {
  writer_ = std::move(resumed);
}

std::unique_ptr<ResultsFile> ResultsFile::resume(const std::string& path, double checkpoint_s) {
  auto writer = std::make_unique<H5ResultWriter>(path, H5ResultWriter::Resume{});
  writer->set_checkpoint_interval(checkpoint_s);
  if (writer->partial().h2vtol_version != H2VTOL_VERSION) {
    throw InputError(partial_path(path) + ": written by h2vtol " +
                     writer->partial().h2vtol_version + ", this is " + H2VTOL_VERSION +
                     ": a run is resumed by the version that started it");
  }
  return std::unique_ptr<ResultsFile>(new ResultsFile(path, std::move(writer), checkpoint_s));
}

ResultsFile::~ResultsFile() = default;

namespace {

void columns_of(const Study& study, const RunLayout& layout,
                std::vector<H5Column>* inputs, std::vector<H5Column>* outputs) {
  *inputs = input_columns(study, layout.input_fields);
  // Every output column of the kernel, also those without summary statistics (a nested
  // design's inner_failures_<mode>, past SampleKernel::summarised_outputs()): the run's rows
  // hold them all, and a resumed run reads them all back (RunResult::outputs has only the
  // summarised ones).
  for (const OutputColumn& o : layout.outputs) outputs->push_back({o.name, o.unit, {}});
}

}  // namespace

std::vector<H5Column> input_columns(const Study& study, const std::vector<int>& fields) {
  std::vector<H5Column> columns;
  for (int k : fields) {
    const SampledField& sf = study.sampled[k];
    H5Column c{sf.path, std::string(sf.field->unit), {}};
    c.extra_string_attrs = {"distribution", distribution_kind_name(sf.distribution.kind)};
    if (sf.field->type == FieldType::choice) {
      std::string names;
      for (size_t i = 0; i < sf.field->choices.size(); ++i) {
        if (i > 0) names += ',';  // (operator+ here trips GCC 12's -Wstringop-overflow under LTO)
        names.append(sf.field->choices[i]);
      }
      c.extra_string_attrs.push_back("choices");
      c.extra_string_attrs.push_back(names);
    }
    columns.push_back(std::move(c));
  }
  return columns;
}

uint64_t ResultsFile::begin(const Study& study, const RunLayout& layout, const RunResult& result) {
  bit_names_ = listed_bit_names(study);
  std::vector<H5Column> inputs, all_outputs;
  columns_of(study, layout, &inputs, &all_outputs);
  input_columns_ = inputs.size();
  output_columns_ = all_outputs.size();
  first_row_ = layout.first_row;
  const bool shard = layout.first_row != 0 || layout.end_row != layout.samples;
  // run --outputs: the columns kept, in the order given (each named once).
  kept_outputs_.clear();
  std::vector<H5Column> outputs;
  for (const std::string& name : stored_rows_.outputs) {
    size_t k = 0;
    while (k < all_outputs.size() && all_outputs[k].name != name) ++k;
    if (k == all_outputs.size()) {
      std::string names;
      for (const H5Column& c : all_outputs) names += (names.empty() ? "" : ", ") + c.name;
      throw InputError("--outputs " + name + ": not an output of " + study.source_path +
                       " (a " + study_kind_name(study.run.kind) + " study; its outputs: " + names + ")");
    }
    if (std::find(kept_outputs_.begin(), kept_outputs_.end(), k) != kept_outputs_.end()) {
      throw InputError("--outputs: " + name + " is named twice");
    }
    kept_outputs_.push_back(k);
    outputs.push_back(all_outputs[k]);
  }
  if (stored_rows_.outputs.empty()) outputs = all_outputs;
  if (writer_) {  // resumed: the file must hold this run's columns
    const PartialRun& p = writer_->partial();
    if (!p.output_columns.empty() || p.failures_only) {
      throw InputError(partial_path(path_) + ": a run with " +
                       (p.failures_only ? "--failures-only" : "--outputs") +
                       " cannot be resumed (its rows do not hold what its summary needs); "
                       "run it again (with --force)");
    }
    if (p.samples != layout.samples || p.chunk != layout.chunk) {
      throw InputError(partial_path(path_) + ": holds a run of " + std::to_string(p.samples) +
                       " samples in chunks of " + std::to_string(p.chunk) + ", not " +
                       std::to_string(layout.samples) + " in chunks of " +
                       std::to_string(layout.chunk));
    }
    if (p.first_row != layout.first_row || p.end_row != layout.end_row) {
      throw InputError(partial_path(path_) + ": holds the rows " + std::to_string(p.first_row) +
                       ":" + std::to_string(p.end_row) + ", not " +
                       std::to_string(layout.first_row) + ":" + std::to_string(layout.end_row));
    }
    writer_->open_columns(inputs, outputs);
    return p.first_row + p.completed_rows;
  }
  // HDF5 chunks of 65536 rows (512 KiB of float64), whatever the block size.
  writer_ = std::make_unique<H5ResultWriter>(path_, layout.end_row - layout.first_row,
                                             uint64_t{1} << 16, layout_, inputs, outputs,
                                             status_names_, bit_names_);
  writer_->set_checkpoint_interval(checkpoint_s_);
  if (stored_rows_.failures_only) writer_->allocate_as_written();
  // What the run is, written first: an interrupted run is resumed from these.
  try {
    writer_->root_string_attribute("h2vtol_version", H2VTOL_VERSION);
    writer_->root_string_attribute("format_version", kResultsFormatVersion);
    writer_->root_string_attribute("study_toml", study_to_toml(study));
    writer_->root_string_attribute("study_name", study.name);
    writer_->root_string_attribute("study_kind", study_kind_name(study.run.kind));
    writer_->root_uint64_attribute("seed", result.seed);
    writer_->root_string_attribute("sampler", sampler_kind_name(study.run.sampler));
    writer_->root_uint64_attribute("samples", result.samples);
    if (study.run.kind == StudyKind::nested) {
      writer_->root_uint64_attribute("inner_samples",
                                     static_cast<uint64_t>(study.run.inner_samples));
    }
    writer_->root_uint64_attribute("chunk", layout.chunk);
    if (shard) {
      writer_->root_uint64_attribute("first_row", layout.first_row);
      writer_->root_uint64_attribute("end_row", layout.end_row);
    }
    if (!stored_rows_.outputs.empty()) {
      std::string names;
      for (const H5Column& c : outputs) names += (names.empty() ? "" : ",") + c.name;
      writer_->root_string_attribute("output_columns", names);
    }
    if (stored_rows_.failures_only) writer_->root_uint64_attribute("failures_only", 1);
    writer_->root_uint64_attribute("complete", 0);
    writer_->root_string_attribute("created_utc", utc_now());
  } catch (const OutputError& e) {
    throw OutputError(path_ + ": " + e.what() + "; nothing was written to it");
  }
  writer_->start();
  index_.clear();
  rows_written_ = 0;
  return layout.first_row;
}

void ResultsFile::block(uint64_t first, uint64_t n, const double* inputs, const double* outputs,
                        const uint8_t* status, const uint32_t* failures) {
  if (kept_outputs_.empty() && !stored_rows_.failures_only) {
    writer_->write_block(first - first_row_, n, inputs, outputs, status, failures);
    return;
  }
  // The rows kept (all, or the failed ones) and the columns kept, gathered column-major.
  std::vector<uint64_t> rows;
  for (uint64_t j = 0; j < n; ++j) {
    if (!stored_rows_.failures_only || status[j] != static_cast<uint8_t>(SampleStatus::success)) {
      rows.push_back(j);
    }
  }
  const uint64_t m = rows.size();
  if (m == 0) return;
  const size_t n_out = kept_outputs_.empty() ? output_columns_ : kept_outputs_.size();
  scratch_in_.resize(input_columns_ * m);
  scratch_out_.resize(n_out * m);
  scratch_status_.resize(m);
  scratch_failures_.resize(m);
  for (uint64_t i = 0; i < m; ++i) {
    const uint64_t j = rows[i];
    for (size_t k = 0; k < input_columns_; ++k) scratch_in_[k * m + i] = inputs[k * n + j];
    for (size_t k = 0; k < n_out; ++k) {
      const size_t src = kept_outputs_.empty() ? k : kept_outputs_[k];
      scratch_out_[k * m + i] = outputs[src * n + j];
    }
    scratch_status_[i] = status[j];
    scratch_failures_[i] = failures[j];
  }
  if (stored_rows_.failures_only) {
    for (uint64_t j : rows) index_.push_back(first + j);
    writer_->write_block(rows_written_, m, scratch_in_.data(), scratch_out_.data(),
                         scratch_status_.data(), scratch_failures_.data());
    rows_written_ += m;
  } else {
    writer_->write_block(first - first_row_, m, scratch_in_.data(), scratch_out_.data(),
                         scratch_status_.data(), scratch_failures_.data());
  }
}

void ResultsFile::read_rows(uint64_t first, uint64_t n, double* inputs, double* outputs,
                            uint8_t* status, uint32_t* failures) {
  writer_->read_rows(first - first_row_, n, inputs, outputs, status, failures);
}

void ResultsFile::continue_at(uint64_t first) { writer_->continue_at(first - first_row_); }

void ResultsFile::as_stored(uint64_t n, double* inputs, double* outputs) const {
  if (!layout_.store_inputs) std::fill_n(inputs, n * input_columns_, 0.0);
  if (layout_.float32_outputs) {
    for (uint64_t j = 0; j < n * output_columns_; ++j) {
      outputs[j] = static_cast<double>(static_cast<float>(outputs[j]));
    }
  }
}

void ResultsFile::suspend(const Study&, const RunResult&) { writer_->suspend(); }

void ResultsFile::finish(const Study& study, const RunResult& result) {
  try {
    if (stored_rows_.failures_only) {
      // Only the failed samples' rows: the datasets shrink to them, /index says which they are.
      writer_->truncate_rows(rows_written_);
      writer_->dataset_u64("/index", index_);
    }
    if (result.adaptive) {
      // study.stop: the run is the samples [0, completed); study.samples was its maximum.
      if (result.completed < result.max_samples && !stored_rows_.failures_only) {
        writer_->truncate_rows(result.completed);
      }
      writer_->root_uint64_attribute("samples", result.completed);
      writer_->root_uint64_attribute("max_samples", result.max_samples);
      writer_->root_uint64_attribute("stop_met", result.stop_met ? 1 : 0);
    }
    write_summary(study, result);
    writer_->root_uint64_attribute("complete", 1);
  } catch (const OutputError& e) {
    throw OutputError(path_ + ": " + e.what() + "; nothing was written to it");
  }
  writer_->commit();
}

void ResultsFile::write_summary(const Study& study, const RunResult& result) {
  const std::vector<std::string>& status_names = status_names_;
  const std::vector<std::string> bit_names = listed_bit_names(study);
  writer_->dataset("/summary/p_success", {result.p_success()},
                  {"units", "-", "meaning",
                   study.run.kind == StudyKind::nested
                       ? "share of all inner flights (every design) that succeeded"
                       : "share of samples with status success"});
  writer_->dataset("/summary/p_success_ci95", {result.p_success_ci95.lo, result.p_success_ci95.hi},
                  {"units", "-", "method", interval_method_name(result.p_success_ci95_method)});
  writer_->dataset("/summary/p_success_ci95_wilson", {result.wilson.lo, result.wilson.hi},
                  {"units", "-", "method", "Wilson score, 95 %, pooled flights as iid"});
  writer_->dataset("/summary/p_success_ci95_clopper_pearson",
                  {result.clopper_pearson.lo, result.clopper_pearson.hi},
                  {"units", "-", "method", "Clopper-Pearson exact, 95 %"});
  writer_->dataset_u64("/summary/trials", {result.trials});
  writer_->dataset_u64("/summary/successes", {result.successes});
  std::vector<uint64_t> status_counts(result.status_counts.begin(), result.status_counts.end());
  const auto listed = static_cast<std::ptrdiff_t>(bit_names.size());
  std::vector<uint64_t> failure_counts(result.failure_counts.begin(),
                                       result.failure_counts.begin() + listed);
  writer_->dataset_u64("/summary/status_counts", status_counts, status_names);
  writer_->dataset_u64("/summary/failure_mode_counts", failure_counts, bit_names);
  std::vector<double> shares, share_ci;
  for (int f = 0; f < static_cast<int>(listed); ++f) {
    shares.push_back(failure_share(result, f));
    const Interval ci = failure_share_interval(result, f);
    share_ci.push_back(ci.lo);
    share_ci.push_back(ci.hi);
  }
  writer_->dataset("/summary/failure_mode_share", shares,
                  {"units", "-", "meaning", "failure_mode_counts / trials (a flight can fail in several modes)"});
  writer_->dataset("/summary/failure_mode_share_ci95", share_ci,
                  {"units", "-", "method", "Wilson score, 95 %", "columns", "lo, hi"}, "", {}, 2);
  if (result.replicates > 1) {
    writer_->dataset_u64("/summary/replicate_trials", result.replicate_trials);
    writer_->dataset_u64("/summary/replicate_successes", result.replicate_successes);
  }
  if (!result.convergence.empty()) {
    std::vector<uint64_t> n;
    std::vector<double> p, p_ci, w, w_ci;
    for (const ConvergencePoint& c : result.convergence) {
      n.push_back(c.samples);
      p.push_back(c.p_success);
      p_ci.push_back(c.p_success_ci95.lo);
      p_ci.push_back(c.p_success_ci95.hi);
      w.push_back(c.watched);
      w_ci.push_back(c.watched_ci95.lo);
      w_ci.push_back(c.watched_ci95.hi);
    }
    writer_->dataset_u64("/convergence/samples", n);
    writer_->dataset("/convergence/p_success", p, {"units", "-"});
    writer_->dataset("/convergence/p_success_ci95", p_ci,
                    {"units", "-", "method", interval_method_name(result.p_success_ci95_method),
                     "columns", "lo, hi"}, "", {}, 2);
    if (!study.stop_output.empty()) {
      const int k = find_output(result, study.stop_output);
      const std::string what = study.run.stop_statistic == StopStatistic::mean
                                   ? "mean" : "quantile " + exact_number_text(study.run.stop_probability);
      const std::string unit = k >= 0 ? result.outputs[static_cast<size_t>(k)].unit : "-";
      writer_->dataset("/convergence/watched", w,
                      {"units", unit, "output", study.stop_output, "statistic", what});
      writer_->dataset("/convergence/watched_ci95", w_ci,
                      {"units", unit, "columns", "lo, hi"}, "", {}, 2);
    }
  }
  if (!result.failure_case_counts.empty()) write_failure_summary(result);
  const std::vector<double> probs(kSummaryQuantiles.begin(), kSummaryQuantiles.end());
  for (size_t k = 0; k < result.outputs.size(); ++k) {
    const OutputStatistics& o = result.outputs[k];
    const std::string g = "/summary/outputs/" + o.name + "/";
    writer_->dataset(g + "count", {static_cast<double>(o.moments.count)}, {"units", "-"});
    writer_->dataset(g + "mean", {o.moments.mean}, {"units", o.unit});
    writer_->dataset(g + "std", {o.moments.std()}, {"units", o.unit});
    writer_->dataset(g + "min", {o.moments.count ? o.moments.min : 0.0}, {"units", o.unit});
    writer_->dataset(g + "max", {o.moments.count ? o.moments.max : 0.0}, {"units", o.unit});
    std::vector<double> q;
    for (double p : probs) q.push_back(o.sketch.quantile(p));
    writer_->dataset(g + "quantiles", q, {"units", o.unit}, "probabilities", probs);
    const Interval mean_ci = output_mean_interval(result, static_cast<int>(k));
    writer_->dataset(g + "mean_ci95", {mean_ci.lo, mean_ci.hi},
                    {"units", o.unit, "method",
                     result.replicates > 1 ? "Student t over the replicates' means, 95 %"
                                           : "Student t, 95 %"});
    std::vector<double> q_ci;
    for (double p : probs) {
      const Interval ci = output_quantile_interval(result, static_cast<int>(k), p);
      q_ci.push_back(ci.lo);
      q_ci.push_back(ci.hi);
    }
    writer_->dataset(g + "quantiles_ci95", q_ci,
                    {"units", o.unit, "method", "order statistics, exact binomial ranks, 95 %",
                     "columns", "lo, hi"}, "probabilities", probs, 2);
  }
}

void check_no_interrupted_run(const std::string& path, bool force) {
  PartialRun p;
  const std::string partial = partial_path(path);
  if (force || !read_partial_run(partial, &p)) return;
  throw InputError(partial + ": holds an interrupted run (" + std::to_string(p.completed_rows) +
                   " of " + std::to_string(p.samples) + " samples done): continue it with "
                   "`h2vtol run --resume " + path + "`, or pass --force to start again");
}

RunResult run_study_to_file(const Study& study, const RunOptions& options, const std::string& path,
                            bool compress, double checkpoint_s) {
  return run_study_to_file(study, options, path, H5RowLayout{compress, true, false}, checkpoint_s);
}

RunResult run_study_to_file(const Study& study, const RunOptions& options, const std::string& path,
                            const H5RowLayout& layout, double checkpoint_s) {
  return run_study_to_file(study, options, path, layout, StoredRows{}, checkpoint_s);
}

RunResult run_study_to_file(const Study& study, const RunOptions& options, const std::string& path,
                            const H5RowLayout& layout, const StoredRows& rows, double checkpoint_s) {
  if (path.empty()) return run_study(study, options);
  ResultsFile file(path, layout, checkpoint_s);
  file.set_stored_rows(rows);
  return run_study(study, options, &file);
}

}  // namespace h2vtol

namespace h2vtol {

// /summary/motor_failure (results/README.md): the cell counts and the cases' shares.
void ResultsFile::write_failure_summary(const RunResult& result) {
  const std::string g = "/summary/motor_failure/";
  const std::string phases = "0 none, 1 hover, 2 transition, 3 cruise";
  const std::string outcomes = "0 continued, 1 landed, 2 lost";
  std::vector<std::string> names;
  for (int rotor = 0; rotor <= kRotorCount; ++rotor) {
    for (int ph = 0; ph < kFailurePhaseCount; ++ph) {
      for (int o = 0; o < kFailureOutcomeCount; ++o) {
        names.push_back("rotor" + std::to_string(rotor) + "_" +
                        failure_phase_name(static_cast<FailurePhase>(ph)) + "_" +
                        failure_outcome_name(static_cast<FailureOutcome>(o)));
      }
    }
  }
  writer_->dataset_u64(g + "cell_counts", result.failure_case_counts, names);
  std::vector<double> rotor, phase, p_loss, p_cont, p_land, ci_loss, ci_cont, ci_land;
  std::vector<uint64_t> flights, cont, land, lost;
  for (const FailureCase& c : failure_cases(result.failure_case_counts)) {
    rotor.push_back(c.rotor);
    phase.push_back(static_cast<int>(c.phase));
    flights.push_back(c.flights);
    cont.push_back(c.continued);
    land.push_back(c.landed);
    lost.push_back(c.lost);
    p_loss.push_back(c.p_loss);
    p_cont.push_back(c.p_continued);
    p_land.push_back(c.p_landed);
    for (auto [v, ci] : {std::pair{&ci_loss, c.p_loss_ci95}, std::pair{&ci_cont, c.p_continued_ci95},
                         std::pair{&ci_land, c.p_landed_ci95}}) {
      v->push_back(ci.lo);
      v->push_back(ci.hi);
    }
  }
  writer_->dataset(g + "rotor", rotor,
                   {"units", "-", "meaning", "failed rotor 1-5; 0 none failed; -1 every failure; -2 every flight"});
  writer_->dataset(g + "phase", phase, {"units", "-", "codes", phases});
  writer_->dataset_u64(g + "flights", flights);
  writer_->dataset_u64(g + "continued", cont);
  writer_->dataset_u64(g + "landed", land);
  writer_->dataset_u64(g + "lost", lost);
  const std::vector<std::string> share{"units", "-", "codes", outcomes};
  writer_->dataset(g + "p_loss", p_loss, share);
  writer_->dataset(g + "p_continued", p_cont, share);
  writer_->dataset(g + "p_landed", p_land, share);
  const std::vector<std::string> wilson{"units", "-", "method", "Wilson score, 95 %", "columns", "lo, hi"};
  writer_->dataset(g + "p_loss_ci95", ci_loss, wilson, "", {}, 2);
  writer_->dataset(g + "p_continued_ci95", ci_cont, wilson, "", {}, 2);
  writer_->dataset(g + "p_landed_ci95", ci_land, wilson, "", {}, 2);
}

}  // namespace h2vtol
