#include "h2vtol/engine/io/inputs_file.hpp"

#include <charconv>
#include <cstdio>
#include <cstring>

#include "h2vtol/engine/evaluation/kernels.hpp"
#include "h2vtol/engine/io/h5_reader.hpp"
#include "h2vtol/engine/io/results_file.hpp"
#include "h2vtol/models/error.hpp"

namespace h2vtol {
namespace {

// Rows drawn per pass (bounded memory, whatever the range).
constexpr uint64_t kRowsPerPass = uint64_t{1} << 16;

bool same_bits(const std::vector<double>& a, const std::vector<double>& b) {
  return a.size() == b.size() &&
         (a.empty() || std::memcmp(a.data(), b.data(), a.size() * sizeof(double)) == 0);
}

}  // namespace

StoredInputs::StoredInputs(const std::string& path) : path_(path), run_(read_stored_run(path)) {
  if (run_.h2vtol_version != H2VTOL_VERSION) {
    throw InputError(path + ": written by h2vtol " + run_.h2vtol_version + ", this is " +
                     H2VTOL_VERSION + ": its inputs are drawn again by the version that ran it");
  }
  study_ = std::make_unique<Study>(parse_study(run_.study_toml, path + " (its study_toml)"));
  // The kernel of the run says which fields a row holds (nested: the design stage); its sampler
  // is the one built here, for the N the run was started with.
  const std::unique_ptr<SampleKernel> kernel = make_kernel(*study_, run_.max_samples, run_.seed);
  const std::vector<int> fields = kernel->input_fields();
  sampler_ = std::make_unique<StudySampler>(*study_, fields, run_.max_samples, run_.seed);
  columns_ = input_columns(*study_, fields);
  rows_ = run_.end_row - run_.first_row;
  if (run_.failures_only) {
    const H5Reader file(path);
    rows_ = file.exists("/index") ? file.rows("/index") : 0;
    index_.resize(rows_);
    file.u64_rows("/index", 0, rows_, index_.data());
    for (uint64_t i = 0; i < rows_; ++i) {
      if (index_[i] >= run_.max_samples || (i > 0 && index_[i] <= index_[i - 1])) {
        throw InputError(path + ": /index[" + std::to_string(i) + "] = " + std::to_string(index_[i]) +
                         " is not an increasing sample index below " + std::to_string(run_.max_samples) +
                         " (a damaged file)");
      }
    }
  }
  if (rows_ == 0 || columns_.empty()) return;
  // What the run drew, where the file says: this build must draw the same.
  const size_t d = columns_.size();
  std::vector<double> first(d), last(d);
  draw(0, 1, first.data());
  draw(rows_ - 1, 1, last.data());
  std::vector<double> stored_first = run_.check_first_row, stored_last = run_.check_last_row;
  if (run_.inputs_stored) {
    stored_first.clear();
    stored_last.clear();
    for (const H5Column& c : columns_) {
      stored_first.push_back(read_f64_rows(path, "inputs/" + c.name, 0, 1)[0]);
      stored_last.push_back(read_f64_rows(path, "inputs/" + c.name, rows_ - 1, 1)[0]);
    }
  }
  const bool first_ok = stored_first.empty() || same_bits(first, stored_first);
  const bool last_ok = stored_last.empty() || same_bits(last, stored_last);
  if (!first_ok || !last_ok) {
    throw InputError(path + ": this build does not draw the inputs the run drew (row " +
                     std::to_string(first_ok ? rows_ - 1 : 0) +
                     " differs: another h2vtol build or a damaged file); cannot draw them again");
  }
}

StoredInputs::~StoredInputs() = default;

void StoredInputs::draw(uint64_t first, uint64_t n, double* values) const {
  const size_t d = columns_.size();
  std::vector<double> row(d);
  for (uint64_t j = 0; j < n; ++j) {
    sampler_->draw(sample_of(first + j), row.data());
    for (size_t k = 0; k < d; ++k) values[k * n + j] = row[k];
  }
}

void parse_row_range(const std::string& text, uint64_t samples, const std::string& path,
                     uint64_t* first, uint64_t* end) {
  const size_t colon = text.find(':');
  auto number = [&](const std::string& part, uint64_t fallback) {
    if (part.empty()) return fallback;
    uint64_t v = 0;
    const auto [ptr, ec] = std::from_chars(part.data(), part.data() + part.size(), v);
    if (ec != std::errc() || ptr != part.data() + part.size()) {
      throw InputError("--range " + text + " (" + path + "): \"" + part +
                       "\" is not a row number (START:END)");
    }
    return v;
  };
  if (colon == std::string::npos) {
    throw InputError("--range " + text + " (" + path + "): expected START:END (rows START to END - 1)");
  }
  *first = number(text.substr(0, colon), 0);
  *end = number(text.substr(colon + 1), samples);
  if (*first >= *end) {
    throw InputError("--range " + text + " (" + path + "): START must be below END (rows START to END - 1)");
  }
  if (*end > samples) {
    throw InputError("--range " + text + ": past the end of " + path + ", which has " +
                     std::to_string(samples) + " rows (0 to " + std::to_string(samples - 1) + ")");
  }
}

void write_inputs_csv(const StoredInputs& inputs, uint64_t first, uint64_t end, std::ostream& out) {
  const size_t d = inputs.columns().size();
  out << "index";
  for (const H5Column& c : inputs.columns()) out << ',' << c.name;
  out << '\n';
  std::vector<double> values;
  char buf[32];
  std::string line;
  for (uint64_t at = first; at < end; at += kRowsPerPass) {
    const uint64_t n = std::min(kRowsPerPass, end - at);
    values.assign(d * n, 0.0);
    inputs.draw(at, n, values.data());
    for (uint64_t j = 0; j < n; ++j) {
      line = std::to_string(inputs.sample_of(at + j));
      for (size_t k = 0; k < d; ++k) {
        std::snprintf(buf, sizeof buf, ",%.17g", values[k * n + j]);
        line += buf;
      }
      line += '\n';
      out << line;
    }
  }
  out.flush();
  if (!out) throw OutputError("the CSV could not be written (a closed pipe or a full disk)");
}

void write_inputs_file(const StoredInputs& inputs, uint64_t first, uint64_t end,
                       const std::string& out) {
  const uint64_t n = end - first;
  const size_t d = inputs.columns().size();
  std::vector<double> values(d * n);
  inputs.draw(first, n, values.data());
  H5FileWriter w(out);
  w.attr("/", "format", kInputsFormat);
  w.attr("/", "format_version", kInputsFormatVersion);
  w.attr("/", "h2vtol_version", H2VTOL_VERSION);
  w.attr("/", "source", inputs.path());
  w.attr("/", "study_name", inputs.study().name);
  w.attr("/", "study_toml", inputs.run().study_toml);
  w.attr_u64("/", "seed", inputs.run().seed);
  w.attr_u64("/", "samples", inputs.samples());
  w.attr_u64("/", "first_row", first);
  w.attr_u64("/", "end_row", end);
  std::vector<uint64_t> index(n);
  for (uint64_t j = 0; j < n; ++j) index[j] = inputs.sample_of(first + j);
  w.u64("/index", index, {"units", "-", "meaning", "the sample index of each row"});
  w.group("/inputs");
  for (size_t k = 0; k < d; ++k) {
    const H5Column& c = inputs.columns()[k];
    std::vector<std::string> attrs{"units", c.unit};
    attrs.insert(attrs.end(), c.extra_string_attrs.begin(), c.extra_string_attrs.end());
    w.f64("/inputs/" + c.name,
          std::vector<double>(values.begin() + static_cast<std::ptrdiff_t>(k * n),
                              values.begin() + static_cast<std::ptrdiff_t>((k + 1) * n)),
          attrs);
  }
  w.commit();
}

}  // namespace h2vtol
