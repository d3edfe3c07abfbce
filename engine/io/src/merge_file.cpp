#include "h2vtol/engine/io/merge_file.hpp"

#include <algorithm>
#include <filesystem>
#include <memory>

#include "h2vtol/engine/evaluation/study_sampler.hpp"
#include "h2vtol/engine/io/h5file.hpp"
#include "h2vtol/engine/io/h5_reader.hpp"
#include "h2vtol/engine/io/results_file.hpp"
#include "h2vtol/models/error.hpp"

namespace h2vtol {
namespace {

// What a shard is, from its root attributes.
struct Shard {
  std::string path;
  std::unique_ptr<H5Reader> file;
  std::string h2vtol_version, format_version, study_toml, sampler, output_columns;
  uint64_t seed = 0, samples = 0, chunk = 0, first_row = 0, end_row = 0;
  bool inputs_stored = true, float32 = false, failures_only = false, compressed = false;
};

Shard open_shard(const std::string& path) {
  Shard s;
  s.path = path;
  s.file = std::make_unique<H5Reader>(path);
  const H5Reader& f = *s.file;
  uint64_t complete = 0;
  if (!f.string_attribute("/", "study_toml", &s.study_toml) || !f.uint64_attribute("/", "samples", &s.samples) ||
      !f.uint64_attribute("/", "seed", &s.seed) || !f.exists("/status")) {
    throw InputError(path + ": not a results file of `h2vtol run` (no study_toml, samples, seed "
                     "or /status): merge joins the files of `h2vtol run --range`");
  }
  if (!f.uint64_attribute("/", "complete", &complete) || complete != 1) {
    throw InputError(path + ": an incomplete run (root attribute complete = 0): finish it with "
                     "`h2vtol run --resume` before merging");
  }
  if (!f.uint64_attribute("/", "first_row", &s.first_row) || !f.uint64_attribute("/", "end_row", &s.end_row)) {
    throw InputError(path + ": not a shard (no first_row / end_row root attributes: the file of a "
                     "whole run); merge joins the files of `h2vtol run --range START:END`");
  }
  f.string_attribute("/", "h2vtol_version", &s.h2vtol_version);
  f.string_attribute("/", "format_version", &s.format_version);
  f.string_attribute("/", "sampler", &s.sampler);
  f.uint64_attribute("/", "chunk", &s.chunk);
  f.string_attribute("/", "output_columns", &s.output_columns);
  uint64_t flag = 0;
  s.failures_only = f.uint64_attribute("/", "failures_only", &flag) && flag != 0;
  if (f.uint64_attribute("/inputs", "stored", &flag)) s.inputs_stored = flag != 0;
  if (f.uint64_attribute("/outputs", "float32", &flag)) s.float32 = flag != 0;
  // Rows that cannot give the run's summary back: refused (run the shard again without them).
  if (s.failures_only) {
    throw InputError(path + ": written with --failures-only (it holds only the failed samples' "
                     "rows, from which the summary cannot be made again); merge needs every row");
  }
  if (!s.output_columns.empty()) {
    throw InputError(path + ": written with --outputs " + s.output_columns + " (the other outputs' "
                     "columns, which the summary needs, are not stored); merge needs every column");
  }
  if (s.float32) {
    throw InputError(path + ": written with --float32 (its summary is of the unrounded outputs, "
                     "which the file no longer holds); merge needs float64 outputs");
  }
  s.compressed = f.filtered("/status");
  const uint64_t rows = f.rows("/status");
  if (s.first_row >= s.end_row || s.end_row > s.samples || rows != s.end_row - s.first_row) {
    throw InputError(path + ": rows " + std::to_string(s.first_row) + ":" + std::to_string(s.end_row) +
                     " of " + std::to_string(s.samples) + " samples, but /status has " +
                     std::to_string(rows) + " rows (a damaged file)");
  }
  return s;
}

// Refuses shards that are not of the same run, naming both files and the attribute.
void check_same(const Shard& a, const Shard& b) {
  auto differ = [&](const char* what, const std::string& va, const std::string& vb) {
    throw InputError("merge: " + a.path + " and " + b.path + " are not shards of one run: " + what +
                     " differs (" + va + " vs " + vb + ")");
  };
  if (a.study_toml != b.study_toml) differ("study_toml", "the study in " + a.path, "the study in " + b.path);
  if (a.seed != b.seed) differ("seed", std::to_string(a.seed), std::to_string(b.seed));
  if (a.samples != b.samples) differ("samples", std::to_string(a.samples), std::to_string(b.samples));
  if (a.sampler != b.sampler) differ("sampler", a.sampler, b.sampler);
  if (a.chunk != b.chunk) differ("chunk", std::to_string(a.chunk), std::to_string(b.chunk));
  if (a.h2vtol_version != b.h2vtol_version) differ("h2vtol_version", a.h2vtol_version, b.h2vtol_version);
  if (a.format_version != b.format_version) differ("format_version", a.format_version, b.format_version);
  auto layout = [](const Shard& s) {
    return std::string(s.inputs_stored ? "inputs stored" : "--no-inputs") +
           (s.compressed ? ", --compress" : "");
  };
  if (layout(a) != layout(b)) differ("the row layout", layout(a), layout(b));
}

// The run's rows read back from the shards (each row from the one shard that holds it) and
// copied, in the order the run re-reduces them, into the merged file.
class MergeSink final : public RunSink {
 public:
  MergeSink(std::string out, std::vector<Shard>& shards) : out_path_(std::move(out)), shards_(shards) {}

  uint64_t begin(const Study& study, const RunLayout& layout, const RunResult& result) override {
    const Shard& s = shards_.front();
    out_ = std::make_unique<ResultsFile>(out_path_, H5RowLayout{s.compressed, s.inputs_stored, false});
    out_->begin(study, layout, result);
    samples_ = layout.samples;
    for (const H5Column& c : input_columns(study, layout.input_fields)) input_names_.push_back("/inputs/" + c.name);
    for (const OutputColumn& o : layout.outputs) output_names_.push_back("/outputs/" + o.name);
    // --no-inputs: the merged file's check rows are the inputs drawn again (h2vtol inputs).
    if (!s.inputs_stored && !layout.input_fields.empty()) {
      sampler_ = std::make_unique<StudySampler>(study, layout.input_fields, layout.samples, result.seed);
    }
    return layout.samples;  // every row is held: the run re-reduces them all
  }

  void read_rows(uint64_t first, uint64_t n, double* inputs, double* outputs, uint8_t* status,
                 uint32_t* failures) override {
    const size_t d = input_names_.size(), k_out = output_names_.size();
    std::vector<double> column;
    uint64_t done = 0;
    while (done < n) {
      const uint64_t at = first + done;
      const Shard& s = shard_of(at);
      const uint64_t m = std::min(n - done, s.end_row - at);
      const uint64_t row = at - s.first_row;
      column.resize(m);
      for (size_t k = 0; k < d; ++k) {
        if (s.inputs_stored) {
          s.file->f64_rows(input_names_[k], row, m, column.data());
        } else {
          std::fill(column.begin(), column.end(), 0.0);
        }
        std::copy(column.begin(), column.end(), inputs + k * n + done);
      }
      for (size_t k = 0; k < k_out; ++k) {
        s.file->f64_rows(output_names_[k], row, m, column.data());
        std::copy(column.begin(), column.end(), outputs + k * n + done);
      }
      s.file->u8_rows("/status", row, m, status + done);
      s.file->u32_rows("/failure_modes", row, m, failures + done);
      done += m;
    }
    // The rows in order (the check of the last row, read first, is not one of them).
    if (first != next_copy_) return;
    const double* in = inputs;
    if (sampler_) {
      drawn_.assign(d * n, 0.0);
      std::vector<double> r(d);
      for (uint64_t j = 0; j < n; ++j) {
        sampler_->draw(first + j, r.data());
        for (size_t k = 0; k < d; ++k) drawn_[k * n + j] = r[k];
      }
      in = drawn_.data();
    }
    out_->block(first, n, in, outputs, status, failures);
    next_copy_ = first + n;
  }

  void block(uint64_t first, uint64_t n, const double* inputs, const double* outputs,
             const uint8_t* status, const uint32_t* failures) override {
    out_->block(first, n, inputs, outputs, status, failures);
  }
  void continue_at(uint64_t) override {}
  void finish(const Study& study, const RunResult& result) override {
    if (next_copy_ != samples_) {
      throw InputError("merge: internal: rows " + std::to_string(next_copy_) + " to " +
                       std::to_string(samples_) + " were not copied");
    }
    out_->finish(study, result);
  }
  void suspend(const Study& study, const RunResult& result) override { out_->suspend(study, result); }
  void as_stored(uint64_t n, double* inputs, double* outputs) const override {
    out_->as_stored(n, inputs, outputs);
  }

 private:
  const Shard& shard_of(uint64_t row) const {
    for (const Shard& s : shards_) {
      if (row >= s.first_row && row < s.end_row) return s;
    }
    throw InputError("merge: no shard holds sample " + std::to_string(row));
  }
  std::string out_path_;
  std::vector<Shard>& shards_;
  std::unique_ptr<ResultsFile> out_;
  std::unique_ptr<StudySampler> sampler_;
  std::vector<std::string> input_names_, output_names_;
  std::vector<double> drawn_;
  uint64_t samples_ = 0, next_copy_ = 0;
};

}  // namespace

MergeResult merge_results(const std::string& out, const std::vector<std::string>& shard_paths,
                          int threads) {
  if (shard_paths.empty()) throw InputError("merge: no shard files given");
  std::error_code ec;
  for (const std::string& p : shard_paths) {
    if (std::filesystem::exists(out, ec) && std::filesystem::equivalent(out, p, ec)) {
      throw InputError("merge: the output " + out + " is also one of the shards");
    }
  }
  std::vector<Shard> shards;
  for (const std::string& p : shard_paths) shards.push_back(open_shard(p));
  for (size_t i = 1; i < shards.size(); ++i) check_same(shards.front(), shards[i]);
  std::sort(shards.begin(), shards.end(),
            [](const Shard& a, const Shard& b) { return a.first_row < b.first_row; });
  // Every sample once: the ranges, in order, start at 0, follow each other and end at samples.
  uint64_t at = 0;
  const Shard* previous = nullptr;
  for (const Shard& s : shards) {
    const std::string range = std::to_string(s.first_row) + ":" + std::to_string(s.end_row);
    if (s.first_row < at) {
      throw InputError("merge: " + s.path + " (samples " + range + ") overlaps " + previous->path +
                       " (samples " + std::to_string(previous->first_row) + ":" +
                       std::to_string(previous->end_row) + ")");
    }
    if (s.first_row > at) {
      throw InputError("merge: samples " + std::to_string(at) + ":" + std::to_string(s.first_row) +
                       " are missing (no shard holds them; " + s.path + " starts at " +
                       std::to_string(s.first_row) + ")");
    }
    at = s.end_row;
    previous = &s;
  }
  const uint64_t samples = shards.front().samples;
  if (at != samples) {
    throw InputError("merge: samples " + std::to_string(at) + ":" + std::to_string(samples) +
                     " are missing (the last shard, " + previous->path + ", ends at " +
                     std::to_string(at) + " of " + std::to_string(samples) + ")");
  }
  MergeResult m{parse_study(shards.front().study_toml, shards.front().path + " (its study_toml)"), {}};
  RunOptions options;
  options.samples = samples;
  options.has_seed = true;
  options.seed = shards.front().seed;
  options.chunk = shards.front().chunk;
  options.threads = threads;
  MergeSink sink(out, shards);
  m.result = run_study(m.study, options, &sink);
  return m;
}

}  // namespace h2vtol
