#pragma once
// The HDF5 results file (layout in results/README.md). Written under the output's lock to
// "<path>.partial" and renamed onto <path> only when complete and on disk (output_path.hpp), so
// a results file is never half-written, shared by two runs, or overwritten by a run that fails.
#include <cstdint>
#include <string>
#include <vector>

#include "h2vtol/engine/io/output_path.hpp"

namespace h2vtol {

struct H5Column {
  std::string name;  // dataset name under its group
  std::string unit;
  std::vector<std::string> extra_string_attrs;  // name=value pairs, flattened: {name, value, ...}
};

// How a results file stores its rows (results/README.md "What a file stores").
struct H5RowLayout {
  bool compress = false;         // shuffle + deflate level 4
  // false (run --no-inputs): /inputs holds the columns' description (attribute stored = 0, the
  // fields, units, distributions, choices) and no datasets: `h2vtol inputs` draws them again.
  bool store_inputs = true;
  bool float32_outputs = false;  // run --float32: /outputs as float32 (rounded to nearest)
};

// The identity of an interrupted run kept in its temporary (root attributes and /progress).
struct PartialRun {
  std::string h2vtol_version;
  std::string study_toml;
  uint64_t samples = 0;
  uint64_t seed = 0;
  uint64_t chunk = 0;           // the run's --chunk (its blocks follow from it)
  uint64_t completed_rows = 0;  // /progress/completed_rows: rows [0, n) are on disk
  bool compressed = false;
  bool inputs_stored = true;     // /inputs attribute stored (absent: 1)
  bool outputs_float32 = false;  // /outputs attribute float32 (absent: 0)
  // Format 1.5: a shard (run --range) holds the rows [first_row, end_row) of the `samples`;
  // run --outputs, --failures-only (root attributes output_columns, failures_only).
  uint64_t first_row = 0, end_row = 0;  // absent: 0, samples
  std::string output_columns;           // "" : every output column
  bool failures_only = false;
};

class H5ResultWriter {
 public:
  // Creates the temporary file with the groups /inputs, /outputs and /progress/completed_rows.
  // The row datasets, /inputs/<inputs[k].name> (float64 [samples]; none when
  // !layout.store_inputs), /outputs/<outputs[k].name> (float64, or float32), /status (uint8) and
  // /failure_modes (uint32), chunked by `chunk`, are created with the first rows written (their
  // first checkpoint): a column whose first rows (at least min(chunk, 1024) of them) all hold one
  // value gets that value as its HDF5 fill value and its chunks allocated when written, and a
  // chunk equal to the fill value is never written (a constant column takes no space; readers
  // see the value); the other columns, when not compressed, are allocated whole then, so that
  // writing their rows changes no HDF5 metadata. Metadata that changed (a chunk allocated) is
  // flushed at the checkpoint, before /progress says the rows are there.
  H5ResultWriter(const std::string& path, uint64_t samples, uint64_t chunk, const H5RowLayout& layout,
                 const std::vector<H5Column>& inputs, const std::vector<H5Column>& outputs,
                 const std::vector<std::string>& status_names,
                 const std::vector<std::string>& failure_bit_names);
  // Opens the temporary of an interrupted run of `path` to continue it (under the output's lock).
  // Throws InputError when there is none or it cannot be resumed (never started, not ours).
  struct Resume {};
  H5ResultWriter(const std::string& path, Resume);
  ~H5ResultWriter();  // removes the temporary file unless commit() or suspend() succeeded
  H5ResultWriter(const H5ResultWriter&) = delete;
  H5ResultWriter& operator=(const H5ResultWriter&) = delete;

  // A resumed file: its identity; open_columns() opens its datasets, which must be exactly
  // these columns of `samples` rows (InputError otherwise).
  const PartialRun& partial() const;
  const H5RowLayout& row_layout() const;
  void open_columns(const std::vector<H5Column>& inputs, const std::vector<H5Column>& outputs);

  // Writes everything so far to disk: the first checkpoint (a new file, after its attributes).
  void start();
  // Besides each full HDF5 chunk, a checkpoint of the rows staged so far once `seconds` have
  // passed since the last one (0: after every block). Default 10 s.
  void set_checkpoint_interval(double seconds);
  // Every column's chunks allocated only as written (as --compress does), before the first rows:
  // a file whose datasets are shrunk at the end (run --failures-only) then takes only the bytes
  // of the rows it keeps.
  void allocate_as_written();

  // Rows [first, first + n): inputs[k * n + j], outputs[k * n + j] (column-major blocks).
  // Blocks must come in row order; rows are staged and written an HDF5 chunk at a time, each
  // chunk followed by /progress/completed_rows (the checkpoint a resume starts from).
  void write_block(uint64_t first, uint64_t n, const double* inputs, const double* outputs,
                   const uint8_t* status, const uint32_t* failures);
  // A resumed file: reads rows back (same layout as write_block; inputs not stored read as 0,
  // float32 outputs as their double value), then continue_at(first) before the first write_block.
  void read_rows(uint64_t first, uint64_t n, double* inputs, double* outputs, uint8_t* status,
                 uint32_t* failures);
  void continue_at(uint64_t first);

  void root_string_attribute(const std::string& name, const std::string& value);
  void root_uint64_attribute(const std::string& name, uint64_t value);  // creates or rewrites
  // A float64 dataset at an absolute path ("/summary/p_success"), groups created as needed,
  // with optional string attributes {name, value, ...} and an optional float64 array attribute.
  // `columns` > 0: a 2-D dataset [values.size() / columns][columns] (row-major).
  void dataset(const std::string& path, const std::vector<double>& values,
               const std::vector<std::string>& string_attrs = {},
               const std::string& array_attr_name = "",
               const std::vector<double>& array_attr = {}, size_t columns = 0);
  void dataset_u64(const std::string& path, const std::vector<uint64_t>& values,
                   const std::vector<std::string>& names_attr = {});

  // An adaptive run that stopped early: writes the staged rows, then shrinks every row dataset
  // to `rows` (<= samples) rows and records them in /progress/completed_rows.
  void truncate_rows(uint64_t rows);
  // Closes the file and renames it onto the final path. Throws on failure.
  void commit();
  // Writes the staged rows and the checkpoint, closes the temporary and keeps it (an
  // interrupted run, resumable). Throws on failure (the temporary is then removed).
  void suspend();

 private:
  struct Impl;
  static void stage_rows(Impl& w, uint64_t n, const double* inputs, const double* outputs,
                         const uint8_t* status, const uint32_t* failures);
  Impl* impl_;
};

// The identity of the interrupted run whose temporary is `partial`, or false when it is not one
// (missing, not HDF5, not a results file of h2vtol run, written before its first checkpoint).
bool read_partial_run(const std::string& partial, PartialRun* run);

// What a results file of h2vtol run (complete or not) ran, from its root attributes and /inputs:
// what `h2vtol inputs` draws its inputs again from.
struct StoredRun {
  std::string h2vtol_version;
  std::string study_toml;
  std::string study_kind;
  uint64_t samples = 0;      // the run's samples (its rows, unless a shard or --failures-only)
  uint64_t first_row = 0, end_row = 0;  // a shard (run --range): its rows; else 0, samples
  bool failures_only = false;           // run --failures-only: rows are the samples of /index
  uint64_t max_samples = 0;  // an adaptive run's maximum (the N its sampler was built for); else samples
  uint64_t seed = 0;
  bool inputs_stored = true;
  // --no-inputs: the inputs of row 0 and of row samples - 1 as the run drew them (empty: none).
  std::vector<double> check_first_row, check_last_row;
};
// Throws InputError naming `path` and what is missing when it is not a results file of h2vtol run.
StoredRun read_stored_run(const std::string& path);
// Rows [first, first + n) of the float64 dataset `dataset` of the file `path` (InputError when
// it cannot be read).
std::vector<double> read_f64_rows(const std::string& path, const std::string& dataset,
                                  uint64_t first, uint64_t n);

// A small HDF5 file written whole (h2vtol optimize, h2vtol simulate): created as
// "<path>.partial", renamed onto <path> by commit(); destroyed before that, it removes the
// temporary file. Paths are absolute ("/optimization/history/x"); groups are created as needed.
// `attrs` are string attributes {name, value, ...}. Plain types: little-endian float64, uint64,
// uint8, int32; variable-length UTF-8 strings.
class H5FileWriter {
 public:
  explicit H5FileWriter(const std::string& path);  // throws InputError when it cannot create it
  ~H5FileWriter();
  H5FileWriter(const H5FileWriter&) = delete;
  H5FileWriter& operator=(const H5FileWriter&) = delete;

  void group(const std::string& path);
  void f64(const std::string& path, const std::vector<double>& v, const std::vector<std::string>& attrs = {});
  void f64(const std::string& path, double v, const std::vector<std::string>& attrs = {});  // scalar
  // Row-major [v.size() / cols x cols].
  void f64_matrix(const std::string& path, const std::vector<double>& v, uint64_t cols,
                  const std::vector<std::string>& attrs = {});
  void u64(const std::string& path, const std::vector<uint64_t>& v, const std::vector<std::string>& attrs = {});
  void u64(const std::string& path, uint64_t v);
  void u8(const std::string& path, const std::vector<uint8_t>& v, const std::vector<std::string>& attrs = {});
  void u8(const std::string& path, uint8_t v);
  void i32(const std::string& path, const std::vector<int32_t>& v);

  // Attributes of an existing object ("/" for the root).
  void attr(const std::string& object, const std::string& name, const std::string& value);
  void attr(const std::string& object, const std::string& name, const std::vector<std::string>& values);
  void attr(const std::string& object, const std::string& name, double value);
  void attr_u64(const std::string& object, const std::string& name, uint64_t value);

  // An adaptive run that stopped early: writes the staged rows, then shrinks every row dataset
  // to `rows` (<= samples) rows and records them in /progress/completed_rows.
  void truncate_rows(uint64_t rows);
  // Closes the file and renames it onto the final path. Throws on failure.
  void commit();

 private:
  struct Impl;
  Impl* impl_;
};


// The current time, "2026-12-14T05:05:00Z" (the created_utc attribute).
std::string utc_now();

}  // namespace h2vtol
