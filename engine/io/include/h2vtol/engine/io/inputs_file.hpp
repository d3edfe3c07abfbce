#pragma once
// `h2vtol inputs`: the sampled inputs of a results file's rows drawn again from the study and
// seed it stores (sample i's inputs depend only on the study, the seed, i and, for a Latin
// hypercube, N), bit for bit what a run that stores its inputs writes. For a file of
// `h2vtol run --no-inputs` (results/README.md), and a check of any results file.
#include <cstdint>
#include <memory>
#include <ostream>
#include <string>
#include <vector>

#include "h2vtol/engine/evaluation/study_sampler.hpp"
#include "h2vtol/engine/io/h5file.hpp"
#include "h2vtol/engine/study/study.hpp"

namespace h2vtol {

// The root attributes `format` and `format_version` of the file of `h2vtol inputs --out`.
inline constexpr const char* kInputsFormat = "h2vtol-inputs";
inline constexpr const char* kInputsFormatVersion = "1";

class StoredInputs {
 public:
  // Reads the run of the results file `path` and builds its sampler. Throws InputError naming
  // the file when it is not a results file of h2vtol run, has no study, or when this build does
  // not draw the inputs the run stored (its check rows, or its stored columns, differ).
  explicit StoredInputs(const std::string& path);
  ~StoredInputs();

  const std::string& path() const { return path_; }
  const StoredRun& run() const { return run_; }
  const Study& study() const { return *study_; }
  // The file's rows (a shard, run --range: end_row - first_row; --failures-only: /index's).
  uint64_t samples() const { return rows_; }
  // The sample index of row `row` (first_row + row; --failures-only: /index[row]).
  uint64_t sample_of(uint64_t row) const {
    return index_.empty() ? run_.first_row + row : index_[row];
  }
  // The input columns in the order a run stores them (the kernel's input fields).
  const std::vector<H5Column>& columns() const { return columns_; }
  // values[k * n + j]: column k of row first + j (sample sample_of(first + j); a choice field:
  // its index).
  void draw(uint64_t first, uint64_t n, double* values) const;

 private:
  std::string path_;
  StoredRun run_;
  std::unique_ptr<Study> study_;  // the sampler refers to it
  std::unique_ptr<StudySampler> sampler_;
  std::vector<H5Column> columns_;
  uint64_t rows_ = 0;
  std::vector<uint64_t> index_;  // --failures-only: /index
};

// Parses --range "START:END" (END exclusive; either may be empty: 0, samples) against a file of
// `samples` rows. Throws InputError naming --range and `path`.
void parse_row_range(const std::string& text, uint64_t samples, const std::string& path,
                     uint64_t* first, uint64_t* end);

// Rows [first, end) as CSV: a header "index,<field>,..." then one line per row, every value
// printed with 17 significant digits (it reads back to the same double).
void write_inputs_csv(const StoredInputs& inputs, uint64_t first, uint64_t end, std::ostream& out);

// Rows [first, end) as an HDF5 file (layout in results/README.md, "h2vtol-inputs"): /index
// (uint64) and /inputs/<field> (float64) with the results file's attributes.
void write_inputs_file(const StoredInputs& inputs, uint64_t first, uint64_t end,
                       const std::string& out);

}  // namespace h2vtol
