#include "h2vtol/engine/io/h5file.hpp"

#include <hdf5.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <memory>
#include <ctime>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <stdexcept>

#include "h2vtol/engine/io/output_path.hpp"
#include "h2vtol/models/error.hpp"

namespace h2vtol {
namespace {

// HDF5 prints its error stack per thread unless told not to; the writers report errors
// themselves, from whichever thread (a run's blocks are written from TBB's workers).
// Before the library's first use, its exit handler is turned off: after a failed close (a full
// disk) the handler would close the file again at exit and crash (exit 139); every file we keep
// is closed by its writer, one that failed is removed.
void quiet_hdf5() {
  static const bool no_atexit = [] {
    H5dont_atexit();
    return true;
  }();
  (void)no_atexit;
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
}

// A failed HDF5 call while writing is an environment failure (disk full, I/O error).
void check(herr_t status, const std::string& what) {
  if (status < 0) throw OutputError("HDF5: " + what + " failed (disk full or I/O error?)");
}
hid_t checked(hid_t id, const std::string& what) {
  if (id < 0) throw OutputError("HDF5: " + what + " failed (disk full or I/O error?)");
  return id;
}

// Creates `temp` exclusively (a stale one left by a killed run is removed first: the caller holds
// the output's lock).
hid_t create_exclusive(const std::string& temp, const std::string& path,
                       hid_t fapl = H5P_DEFAULT) {
  quiet_hdf5();
  std::remove(temp.c_str());
  errno = 0;
  const hid_t f = H5Fcreate(temp.c_str(), H5F_ACC_EXCL, H5P_DEFAULT, fapl);
  if (f < 0) throw output_error(path, "cannot create " + temp);
  return f;
}

hid_t string_type() {
  hid_t t = H5Tcopy(H5T_C_S1);
  H5Tset_size(t, H5T_VARIABLE);
  H5Tset_cset(t, H5T_CSET_UTF8);
  return t;
}

void string_attribute(hid_t object, const std::string& name, const std::string& value) {
  const hid_t type = string_type();
  const hid_t space = H5Screate(H5S_SCALAR);
  const hid_t attr = checked(H5Acreate2(object, name.c_str(), type, space, H5P_DEFAULT, H5P_DEFAULT),
                             "attribute " + name);
  const char* text = value.c_str();
  check(H5Awrite(attr, type, &text), "attribute " + name);
  H5Aclose(attr);
  H5Sclose(space);
  H5Tclose(type);
}

void string_array_attribute(hid_t object, const std::string& name,
                            const std::vector<std::string>& values) {
  const hid_t type = string_type();
  const hsize_t n = values.size();
  const hid_t space = H5Screate_simple(1, &n, nullptr);
  const hid_t attr = checked(H5Acreate2(object, name.c_str(), type, space, H5P_DEFAULT, H5P_DEFAULT),
                             "attribute " + name);
  std::vector<const char*> ptrs;
  for (const std::string& v : values) ptrs.push_back(v.c_str());
  check(H5Awrite(attr, type, ptrs.data()), "attribute " + name);
  H5Aclose(attr);
  H5Sclose(space);
  H5Tclose(type);
}

void double_array_attribute(hid_t object, const std::string& name, const std::vector<double>& v) {
  const hsize_t n = v.size();
  const hid_t space = H5Screate_simple(1, &n, nullptr);
  const hid_t attr = checked(
      H5Acreate2(object, name.c_str(), H5T_IEEE_F64LE, space, H5P_DEFAULT, H5P_DEFAULT), name);
  check(H5Awrite(attr, H5T_NATIVE_DOUBLE, v.data()), "attribute " + name);
  H5Aclose(attr);
  H5Sclose(space);
}

// The file access of a results file: no sieve buffer, so that each raw write (a chunk of rows,
// then the checkpoint) reaches the file in the order it is made; the metadata cache never evicts
// (a compressed file's chunks, a constant column's, are allocated as they are written), so HDF5
// metadata reaches the file only at the checkpoints' flushes.
hid_t results_fapl() {
  const hid_t fapl = H5Pcreate(H5P_FILE_ACCESS);
  H5Pset_sieve_buf_size(fapl, 0);
  {
    H5AC_cache_config_t config{};
    config.version = H5AC__CURR_CACHE_CONFIG_VERSION;
    if (H5Pget_mdc_config(fapl, &config) >= 0) {
      config.evictions_enabled = false;
      config.incr_mode = H5C_incr__off;
      config.flash_incr_mode = H5C_flash_incr__off;
      config.decr_mode = H5C_decr__off;
      H5Pset_mdc_config(fapl, &config);
    }
  }
  return fapl;
}

// A root attribute of an open file: a string, or false when it is missing or not a string.
bool read_string_attribute(hid_t file, const char* name, std::string* value) {
  if (H5Aexists(file, name) <= 0) return false;
  const hid_t attr = H5Aopen(file, name, H5P_DEFAULT);
  if (attr < 0) return false;
  const hid_t ftype = H5Aget_type(attr);
  bool ok = H5Tget_class(ftype) == H5T_STRING && H5Tis_variable_str(ftype) > 0;
  if (ok) {
    const hid_t type = string_type();
    char* text = nullptr;
    ok = H5Aread(attr, type, &text) >= 0 && text != nullptr;
    if (ok) *value = text;
    if (text) H5free_memory(text);
    H5Tclose(type);
  }
  H5Tclose(ftype);
  H5Aclose(attr);
  return ok;
}

bool read_uint64_attribute(hid_t file, const char* name, uint64_t* value) {
  if (H5Aexists(file, name) <= 0) return false;
  const hid_t attr = H5Aopen(file, name, H5P_DEFAULT);
  if (attr < 0) return false;
  const hid_t ftype = H5Aget_type(attr);
  const hid_t space = H5Aget_space(attr);
  const bool ok = H5Tget_class(ftype) == H5T_INTEGER && H5Sget_simple_extent_npoints(space) == 1 &&
                  H5Aread(attr, H5T_NATIVE_UINT64, value) >= 0;
  H5Sclose(space);
  H5Tclose(ftype);
  H5Aclose(attr);
  return ok;
}

// /progress/completed_rows of an open results file, or false.
bool read_progress(hid_t file, uint64_t* rows) {
  if (H5Lexists(file, "progress", H5P_DEFAULT) <= 0 ||
      H5Lexists(file, "progress/completed_rows", H5P_DEFAULT) <= 0) {
    return false;
  }
  const hid_t d = H5Dopen2(file, "progress/completed_rows", H5P_DEFAULT);
  if (d < 0) return false;
  const hid_t space = H5Dget_space(d);
  const bool ok = H5Sget_simple_extent_npoints(space) == 1 &&
                  H5Dread(d, H5T_NATIVE_UINT64, H5S_ALL, H5S_ALL, H5P_DEFAULT, rows) >= 0;
  H5Sclose(space);
  H5Dclose(d);
  return ok;
}

}  // namespace

bool read_partial_run(const std::string& partial, PartialRun* run) {
  quiet_hdf5();
  std::error_code ec;
  if (!std::filesystem::is_regular_file(partial, ec)) return false;
  if (H5Fis_hdf5(partial.c_str()) <= 0) return false;
  const hid_t fapl = results_fapl();
  const hid_t file = H5Fopen(partial.c_str(), H5F_ACC_RDONLY, fapl);
  H5Pclose(fapl);
  if (file < 0) return false;
  PartialRun r;
  uint64_t complete = 1;
  bool ok = read_string_attribute(file, "h2vtol_version", &r.h2vtol_version) &&
            read_string_attribute(file, "study_toml", &r.study_toml) &&
            read_uint64_attribute(file, "samples", &r.samples) &&
            read_uint64_attribute(file, "seed", &r.seed) &&
            read_uint64_attribute(file, "chunk", &r.chunk) &&
            read_uint64_attribute(file, "complete", &complete) && complete == 0 &&
            read_progress(file, &r.completed_rows) && r.completed_rows <= r.samples &&
            H5Lexists(file, "status", H5P_DEFAULT) > 0;
  if (ok) {
    const hid_t d = H5Dopen2(file, "status", H5P_DEFAULT);
    ok = d >= 0;
    if (ok) {
      const hid_t dcpl = H5Dget_create_plist(d);
      r.compressed = H5Pget_nfilters(dcpl) > 0;
      H5Pclose(dcpl);
      H5Dclose(d);
    }
    // Format 1.3: run --no-inputs, --float32 (attributes of the groups; absent before).
    uint64_t flag = 0;
    const hid_t gi = H5Lexists(file, "inputs", H5P_DEFAULT) > 0 ? H5Gopen2(file, "inputs", H5P_DEFAULT) : -1;
    if (gi >= 0) {
      if (read_uint64_attribute(gi, "stored", &flag)) r.inputs_stored = flag != 0;
      H5Gclose(gi);
    }
    const hid_t go = H5Lexists(file, "outputs", H5P_DEFAULT) > 0 ? H5Gopen2(file, "outputs", H5P_DEFAULT) : -1;
    if (go >= 0) {
      if (read_uint64_attribute(go, "float32", &flag)) r.outputs_float32 = flag != 0;
      H5Gclose(go);
    }    // Format 1.5: shards, --outputs, --failures-only.
    if (!read_uint64_attribute(file, "first_row", &r.first_row)) r.first_row = 0;
    if (!read_uint64_attribute(file, "end_row", &r.end_row)) r.end_row = r.samples;
    read_string_attribute(file, "output_columns", &r.output_columns);
    if (read_uint64_attribute(file, "failures_only", &flag)) r.failures_only = flag != 0;
    ok = r.first_row < r.end_row && r.end_row <= r.samples &&
         r.completed_rows <= r.end_row - r.first_row;
  }
  H5Fclose(file);
  if (ok) *run = std::move(r);
  return ok;
}

namespace {
// A float64 array attribute of `object`, or false.
bool read_double_array_attribute(hid_t object, const char* name, std::vector<double>* values) {
  if (H5Aexists(object, name) <= 0) return false;
  const hid_t attr = H5Aopen(object, name, H5P_DEFAULT);
  if (attr < 0) return false;
  const hid_t ftype = H5Aget_type(attr);
  const hid_t space = H5Aget_space(attr);
  const hssize_t n = H5Sget_simple_extent_npoints(space);
  bool ok = H5Tget_class(ftype) == H5T_FLOAT && n >= 0;
  if (ok) {
    values->assign(static_cast<size_t>(n), 0.0);
    ok = n == 0 || H5Aread(attr, H5T_NATIVE_DOUBLE, values->data()) >= 0;
  }
  H5Sclose(space);
  H5Tclose(ftype);
  H5Aclose(attr);
  return ok;
}
}  // namespace

StoredRun read_stored_run(const std::string& path) {
  quiet_hdf5();
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) throw InputError(path + ": no such file");
  if (!std::filesystem::is_regular_file(path, ec) || H5Fis_hdf5(path.c_str()) <= 0) {
    throw InputError(path + ": not an HDF5 file (a results file of `h2vtol run` is)");
  }
  const hid_t file = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  if (file < 0) throw InputError(path + ": cannot open it (a damaged HDF5 file?)");
  StoredRun r;
  std::string missing;
  auto need = [&](bool ok, const char* name) {
    if (!ok && missing.empty()) missing = name;
  };
  need(read_string_attribute(file, "h2vtol_version", &r.h2vtol_version), "h2vtol_version");
  need(read_string_attribute(file, "study_toml", &r.study_toml), "study_toml");
  need(read_string_attribute(file, "study_kind", &r.study_kind), "study_kind");
  need(read_uint64_attribute(file, "samples", &r.samples), "samples");
  need(read_uint64_attribute(file, "seed", &r.seed), "seed");
  if (!read_uint64_attribute(file, "max_samples", &r.max_samples)) r.max_samples = r.samples;
  if (!read_uint64_attribute(file, "first_row", &r.first_row)) r.first_row = 0;
  if (!read_uint64_attribute(file, "end_row", &r.end_row)) r.end_row = r.samples;
  uint64_t failures_only = 0;
  r.failures_only = read_uint64_attribute(file, "failures_only", &failures_only) && failures_only != 0;
  const hid_t gi = H5Lexists(file, "inputs", H5P_DEFAULT) > 0 ? H5Gopen2(file, "inputs", H5P_DEFAULT) : -1;
  need(gi >= 0, "/inputs");
  if (gi >= 0) {
    uint64_t stored = 1;
    if (read_uint64_attribute(gi, "stored", &stored)) r.inputs_stored = stored != 0;
    read_double_array_attribute(gi, "check_first_row", &r.check_first_row);
    read_double_array_attribute(gi, "check_last_row", &r.check_last_row);
    H5Gclose(gi);
  }
  H5Fclose(file);
  if (!missing.empty()) {
    throw InputError(path + ": has no " + missing + (missing[0] == '/' ? " group" : " attribute") +
                     ": not a results file of `h2vtol run`");
  }
  return r;
}

std::vector<double> read_f64_rows(const std::string& path, const std::string& dataset,
                                  uint64_t first, uint64_t n) {
  quiet_hdf5();
  const hid_t file = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  if (file < 0) throw InputError(path + ": cannot open it");
  const hid_t d = H5Lexists(file, dataset.c_str(), H5P_DEFAULT) > 0 ? H5Dopen2(file, dataset.c_str(), H5P_DEFAULT) : -1;
  std::vector<double> v(n);
  bool ok = d >= 0;
  if (ok) {
    const hid_t file_space = H5Dget_space(d);
    const hsize_t start = first, count = n;
    ok = H5Sget_simple_extent_ndims(file_space) == 1 &&
         static_cast<uint64_t>(H5Sget_simple_extent_npoints(file_space)) >= first + n &&
         H5Sselect_hyperslab(file_space, H5S_SELECT_SET, &start, nullptr, &count, nullptr) >= 0;
    const hid_t mem_space = H5Screate_simple(1, &count, nullptr);
    ok = ok && H5Dread(d, H5T_NATIVE_DOUBLE, mem_space, file_space, H5P_DEFAULT, v.data()) >= 0;
    H5Sclose(mem_space);
    H5Sclose(file_space);
    H5Dclose(d);
  }
  H5Fclose(file);
  if (!ok) throw InputError(path + ": cannot read rows of " + dataset);
  return v;
}

namespace {

// One row dataset of a results file: created with the first rows written (Impl::create_columns).
struct RowColumn {
  std::string path;              // "inputs/x", "outputs/y", "status", "failure_modes"
  hid_t file_type = -1;
  hid_t mem_type = -1;           // as staged for the write (float32 outputs: converted first)
  size_t bytes = 0;              // of one value in memory
  std::vector<std::string> string_attrs;  // {name, value, ...}
  std::string names_attr;        // code_names / bit_names (a string array), or ""
  std::vector<std::string> names;
  hid_t id = -1;
  // Chunks allocated when first written, HDF5 fill value `fill` (its bytes): a chunk whose rows
  // all equal it is never written. Else (uncompressed) allocated whole at creation.
  bool late = false;
  unsigned char fill[8] = {};
};

// Whether the n values at `data` (each `bytes` long) all equal `value` bit for bit.
bool all_equal(const unsigned char* data, uint64_t n, size_t bytes, const unsigned char* value) {
  for (uint64_t j = 0; j < n; ++j) {
    if (std::memcmp(data + j * bytes, value, bytes) != 0) return false;
  }
  return true;
}

// A column is stored as constant only when its first rows are at least this many (or the whole
// first HDF5 chunk): a checkpoint of a slow study after its first few rows says little.
constexpr uint64_t kConstantDecisionRows = 1024;

}  // namespace

struct H5ResultWriter::Impl {
  std::unique_ptr<OutputLock> lock;
  std::string final_path;
  std::string temp_path;
  hid_t file = -1;
  H5RowLayout layout;
  size_t n_inputs = 0;             // input columns of a row (stored or not)
  std::vector<RowColumn> columns;  // stored inputs, outputs, status, failure_modes (in order)
  size_t first_output = 0, status_col = 0;  // indices into columns
  bool created = false;            // the row datasets exist (a resumed file: always)
  bool metadata_dirty = false;     // a late chunk was written since the last flush
  bool as_written = false;         // allocate_as_written(): every column late
  hid_t progress = -1;  // /progress/completed_rows
  uint64_t samples = 0;
  bool committed = false;
  bool kept = false;     // suspended, or a resumed file: never removed
  PartialRun partial;    // a resumed file
  uint64_t window_first = UINT64_MAX;  // rows staged for read_rows (a resumed file)
  double checkpoint_s = 10.0;
  std::chrono::steady_clock::time_point last_checkpoint = std::chrono::steady_clock::now();
  // Rows are staged and written one HDF5 chunk at a time (blocks arrive in row order), so the
  // number of H5Dwrite calls does not depend on the run's block size.
  uint64_t stage_rows = 0;    // capacity in rows (= the dataset chunk)
  uint64_t staged_first = 0;  // row of staged[0]
  uint64_t staged = 0;        // rows staged
  std::vector<std::vector<double>> stage_in, stage_out;
  std::vector<uint8_t> stage_status;
  std::vector<uint32_t> stage_failures;
  std::vector<float> stage_f32;  // one float32 output column, converted for its write
  // --no-inputs: the inputs of row 0 and of the last row seen (attributes check_first_row,
  // check_last_row of /inputs, which `h2vtol inputs` compares with what it draws).
  std::vector<double> last_inputs;
  uint64_t last_input_row = UINT64_MAX;

  // Column k's staged values as written (a float32 output converted into stage_f32).
  const unsigned char* staged_data(size_t k) {
    if (k < first_output) return reinterpret_cast<const unsigned char*>(stage_in[k].data());
    if (k < status_col) {
      const std::vector<double>& v = stage_out[k - first_output];
      if (!layout.float32_outputs) return reinterpret_cast<const unsigned char*>(v.data());
      for (uint64_t j = 0; j < staged; ++j) stage_f32[j] = static_cast<float>(v[j]);
      return reinterpret_cast<const unsigned char*>(stage_f32.data());
    }
    if (k == status_col) return stage_status.data();
    return reinterpret_cast<const unsigned char*>(stage_failures.data());
  }

  void flush() {
    if (!created) create_columns();
    if (staged == 0) return;
    for (size_t k = 0; k < columns.size(); ++k) {
      RowColumn& c = columns[k];
      const unsigned char* data = staged_data(k);
      if (c.late) {
        // Rows equal to the fill value: the chunk holds them already (allocated or not).
        if (all_equal(data, staged, c.bytes, c.fill)) continue;
        metadata_dirty = true;
      }
      write_rows(c.id, c.mem_type, staged_first, staged, data);
    }
    staged_first += staged;
    staged = 0;
    checkpoint();
  }

  // Rows [0, staged_first) are in the file: /progress/completed_rows says so, after them (and
  // after the metadata of chunks they allocated: flushed first, so the file is whole on disk).
  void checkpoint() {
    if (metadata_dirty) {
      check(H5Fflush(file, H5F_SCOPE_LOCAL), "flush");
      metadata_dirty = false;
    }
    check(H5Dwrite(progress, H5T_NATIVE_UINT64, H5S_ALL, H5S_ALL, H5P_DEFAULT, &staged_first),
          "write /progress");
    last_checkpoint = std::chrono::steady_clock::now();
  }
  bool checkpoint_due() const {
    return staged > 0 && std::chrono::duration<double>(std::chrono::steady_clock::now() -
                                                       last_checkpoint).count() >= checkpoint_s;
  }

  // Rows [first, first + n) of `dataset` into `data`.
  void read_rows(hid_t dataset, hid_t mem_type, uint64_t first, uint64_t n, void* data) {
    const hid_t file_space = H5Dget_space(dataset);
    const hsize_t start = first, count = n;
    H5Sselect_hyperslab(file_space, H5S_SELECT_SET, &start, nullptr, &count, nullptr);
    const hid_t mem_space = H5Screate_simple(1, &count, nullptr);
    const herr_t rc = H5Dread(dataset, mem_type, mem_space, file_space, H5P_DEFAULT, data);
    H5Sclose(mem_space);
    H5Sclose(file_space);
    if (rc < 0) {
      throw InputError(temp_path + ": cannot read its stored rows (a damaged file); cannot resume");
    }
  }

  hid_t group(const std::string& path) {
    // Creates intermediate groups as needed.
    hid_t lcpl = H5Pcreate(H5P_LINK_CREATE);
    H5Pset_create_intermediate_group(lcpl, 1);
    hid_t g = H5Gcreate2(file, path.c_str(), lcpl, H5P_DEFAULT, H5P_DEFAULT);
    H5Pclose(lcpl);
    return checked(g, "group " + path);
  }

  void add_column(std::string path, hid_t file_type, hid_t mem_type, size_t bytes,
                  std::vector<std::string> string_attrs, std::string names_attr = "",
                  std::vector<std::string> names = {}) {
    RowColumn c;
    c.path = std::move(path);
    c.file_type = file_type;
    c.mem_type = mem_type;
    c.bytes = bytes;
    c.string_attrs = std::move(string_attrs);
    c.names_attr = std::move(names_attr);
    c.names = std::move(names);
    columns.push_back(std::move(c));
  }

  // The row datasets, decided by the rows staged now (the first rows of the run).
  void create_columns() {
    const uint64_t decide = std::min(stage_rows, kConstantDecisionRows);
    for (size_t k = 0; k < columns.size(); ++k) {
      RowColumn& c = columns[k];
      const unsigned char* data = staged_data(k);
      const bool constant = staged >= decide && all_equal(data, staged, c.bytes, data);
      c.late = layout.compress || as_written || constant;
      if (c.late && staged > 0) std::memcpy(c.fill, data, c.bytes);
      c.id = column(c.path, c.file_type, c.mem_type, c.late ? c.fill : nullptr);
      for (size_t a = 0; a + 1 < c.string_attrs.size(); a += 2) {
        string_attribute(c.id, c.string_attrs[a], c.string_attrs[a + 1]);
      }
      if (!c.names_attr.empty()) string_array_attribute(c.id, c.names_attr, c.names);
    }
    if (!layout.store_inputs && staged_first == 0 && staged > 0) {
      std::vector<double> first(n_inputs);
      for (size_t k = 0; k < n_inputs; ++k) first[k] = stage_in[k][0];
      const hid_t g = checked(H5Gopen2(file, "inputs", H5P_DEFAULT), "group inputs");
      double_array_attribute(g, "check_first_row", first);
      H5Gclose(g);
    }
    created = true;
    // The datasets reach the disk before any row or checkpoint that refers to them.
    check(H5Fflush(file, H5F_SCOPE_LOCAL), "flush");
  }

  // `fill`: the fill value (in mem_type), chunks allocated as written; null: allocated now.
  hid_t column(const std::string& path, hid_t file_type, hid_t mem_type, const void* fill) {
    const hsize_t dims = samples;
    const hid_t space = H5Screate_simple(1, &dims, nullptr);
    const hid_t dcpl = H5Pcreate(H5P_DATASET_CREATE);
    const hsize_t c = std::max<hsize_t>(1, std::min<hsize_t>(stage_rows, samples));
    H5Pset_chunk(dcpl, 1, &c);
    if (layout.compress) {
      H5Pset_shuffle(dcpl);
      H5Pset_deflate(dcpl, 4);
    }
    if (fill != nullptr) {
      H5Pset_fill_value(dcpl, mem_type, fill);
      H5Pset_alloc_time(dcpl, H5D_ALLOC_TIME_INCR);
      H5Pset_fill_time(dcpl, H5D_FILL_TIME_IFSET);
    } else if (!layout.compress) {
      // Every chunk allocated now (the file's space, not its bytes: nothing is written until the
      // rows are), so writing rows later changes no metadata.
      H5Pset_alloc_time(dcpl, H5D_ALLOC_TIME_EARLY);
      H5Pset_fill_time(dcpl, H5D_FILL_TIME_NEVER);
    }
    // Whole chunks are written once each, in order: no chunk cache, HDF5 writes them through.
    const hid_t dapl = H5Pcreate(H5P_DATASET_ACCESS);
    H5Pset_chunk_cache(dapl, 0, 0, 1.0);
    const hid_t d = H5Dcreate2(file, path.c_str(), file_type, space, H5P_DEFAULT, dcpl, dapl);
    H5Pclose(dapl);
    H5Pclose(dcpl);
    H5Sclose(space);
    return checked(d, "dataset " + path);
  }

  void write_rows(hid_t dataset, hid_t mem_type, uint64_t first, uint64_t n, const void* data) {
    const hid_t file_space = H5Dget_space(dataset);
    const hsize_t start = first, count = n;
    H5Sselect_hyperslab(file_space, H5S_SELECT_SET, &start, nullptr, &count, nullptr);
    const hid_t mem_space = H5Screate_simple(1, &count, nullptr);
    const herr_t rc = H5Dwrite(dataset, mem_type, mem_space, file_space, H5P_DEFAULT, data);
    H5Sclose(mem_space);
    H5Sclose(file_space);
    check(rc, "write");
  }

  void size_stage() {
    const size_t rows = static_cast<size_t>(stage_rows);
    stage_in.assign(n_inputs, std::vector<double>(rows));
    stage_out.assign(status_col - first_output, std::vector<double>(rows));
    stage_status.assign(rows, 0);
    stage_failures.assign(rows, 0);
    stage_f32.assign(layout.float32_outputs ? rows : 0, 0.0f);
  }

  // A column that is stored as its fill value alone: attribute constant = 1 (the finished file).
  void mark_constant_columns() {
    for (RowColumn& c : columns) {
      if (!c.late || c.id < 0 || H5Dget_storage_size(c.id) != 0 || H5Aexists(c.id, "constant") > 0) {
        continue;
      }
      const hid_t space = H5Screate(H5S_SCALAR);
      const hid_t a = checked(H5Acreate2(c.id, "constant", H5T_STD_U64LE, space, H5P_DEFAULT,
                                         H5P_DEFAULT), "attribute constant");
      const uint64_t one = 1;
      check(H5Awrite(a, H5T_NATIVE_UINT64, &one), "attribute constant");
      H5Aclose(a);
      H5Sclose(space);
    }
  }

  // Closes every object and the file; false when a close failed (the data did not reach the
  // file: never renamed then).
  bool close_all() {
    bool ok = true;
    for (RowColumn& c : columns) {
      if (c.id >= 0) ok = H5Dclose(c.id) >= 0 && ok;
      c.id = -1;
    }
    if (progress >= 0) ok = H5Dclose(progress) >= 0 && ok;
    progress = -1;
    if (file >= 0) ok = H5Fclose(file) >= 0 && ok;
    file = -1;
    return ok;
  }
};

namespace {
std::vector<std::string> flat_attrs(const H5Column& c) {
  std::vector<std::string> a{"units", c.unit};
  a.insert(a.end(), c.extra_string_attrs.begin(), c.extra_string_attrs.end());
  return a;
}
// The attribute `name` of c.extra_string_attrs, or "".
std::string extra_attr(const H5Column& c, const std::string& name) {
  for (size_t k = 0; k + 1 < c.extra_string_attrs.size(); k += 2) {
    if (c.extra_string_attrs[k] == name) return c.extra_string_attrs[k + 1];
  }
  return "";
}
void uint64_attribute(hid_t object, const std::string& name, uint64_t value) {
  const hid_t space = H5Screate(H5S_SCALAR);
  const hid_t attr = checked(
      H5Aexists(object, name.c_str()) > 0
          ? H5Aopen(object, name.c_str(), H5P_DEFAULT)
          : H5Acreate2(object, name.c_str(), H5T_STD_U64LE, space, H5P_DEFAULT, H5P_DEFAULT),
      name);
  check(H5Awrite(attr, H5T_NATIVE_UINT64, &value), "attribute " + name);
  H5Aclose(attr);
  H5Sclose(space);
}
}  // namespace

H5ResultWriter::H5ResultWriter(const std::string& path, uint64_t samples, uint64_t chunk,
                               const H5RowLayout& layout, const std::vector<H5Column>& inputs,
                               const std::vector<H5Column>& outputs,
                               const std::vector<std::string>& status_names,
                               const std::vector<std::string>& failure_bit_names)
    : impl_(new Impl) {
  impl_->final_path = path;
  impl_->temp_path = partial_path(path);
  impl_->samples = samples;
  impl_->layout = layout;
  try {
    impl_->lock = std::make_unique<OutputLock>(path);
    const hid_t fapl = results_fapl();
    try {
      impl_->file = create_exclusive(impl_->temp_path, path, fapl);
    } catch (...) {
      H5Pclose(fapl);
      throw;
    }
    H5Pclose(fapl);
  } catch (...) {
    delete impl_;
    throw;
  }
  try {
    Impl& w = *impl_;
    w.stage_rows = std::max<uint64_t>(1, std::min<uint64_t>(chunk, samples));
    w.n_inputs = inputs.size();
    const hid_t gi = w.group("inputs");
    uint64_attribute(gi, "stored", layout.store_inputs ? 1 : 0);
    if (layout.store_inputs) {
      for (const H5Column& c : inputs) {
        w.add_column("inputs/" + c.name, H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, sizeof(double),
                     flat_attrs(c));
      }
    } else {
      // The columns described, in order, without their values.
      std::vector<std::string> names, units, distributions, choices;
      for (const H5Column& c : inputs) {
        names.push_back(c.name);
        units.push_back(c.unit);
        distributions.push_back(extra_attr(c, "distribution"));
        choices.push_back(extra_attr(c, "choices"));
      }
      string_array_attribute(gi, "fields", names);
      string_array_attribute(gi, "units", units);
      string_array_attribute(gi, "distributions", distributions);
      string_array_attribute(gi, "choices", choices);
    }
    H5Gclose(gi);
    w.first_output = w.columns.size();
    const hid_t go = w.group("outputs");
    uint64_attribute(go, "float32", layout.float32_outputs ? 1 : 0);
    H5Gclose(go);
    for (const H5Column& c : outputs) {
      if (layout.float32_outputs) {
        w.add_column("outputs/" + c.name, H5T_IEEE_F32LE, H5T_NATIVE_FLOAT, sizeof(float), flat_attrs(c));
      } else {
        w.add_column("outputs/" + c.name, H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, sizeof(double), flat_attrs(c));
      }
    }
    w.status_col = w.columns.size();
    w.add_column("status", H5T_STD_U8LE, H5T_NATIVE_UINT8, 1, {"units", "-"}, "code_names",
                 status_names);
    w.add_column("failure_modes", H5T_STD_U32LE, H5T_NATIVE_UINT32, 4, {"units", "-"},
                 "bit_names", failure_bit_names);
    {
      // The checkpoint: a scalar, contiguous and allocated now (its writes are raw writes).
      const hid_t gp = w.group("progress");
      const hid_t space = H5Screate(H5S_SCALAR);
      const hid_t dcpl = H5Pcreate(H5P_DATASET_CREATE);
      H5Pset_layout(dcpl, H5D_CONTIGUOUS);
      H5Pset_alloc_time(dcpl, H5D_ALLOC_TIME_EARLY);
      w.progress = checked(H5Dcreate2(gp, "completed_rows", H5T_STD_U64LE, space,
                                      H5P_DEFAULT, dcpl, H5P_DEFAULT),
                           "dataset /progress/completed_rows");
      H5Pclose(dcpl);
      H5Sclose(space);
      H5Gclose(gp);
      string_attribute(w.progress, "units", "-");
      string_attribute(w.progress, "meaning",
                       "rows [0, completed_rows) are written; samples when the run is complete");
      w.checkpoint();
    }
    w.size_stage();
  } catch (...) {
    impl_->close_all();
    std::remove(impl_->temp_path.c_str());
    delete impl_;
    throw;
  }
}

H5ResultWriter::H5ResultWriter(const std::string& path, Resume) : impl_(new Impl) {
  impl_->final_path = path;
  impl_->temp_path = partial_path(path);
  try {
    impl_->lock = std::make_unique<OutputLock>(path);
    if (!read_partial_run(impl_->temp_path, &impl_->partial)) {
      std::error_code ec;
      throw InputError(std::filesystem::exists(impl_->temp_path, ec)
                           ? impl_->temp_path + ": not an interrupted run of h2vtol run (not HDF5, "
                             "complete, or stopped before its first checkpoint); cannot resume"
                           : "no interrupted run of " + path + ": " + impl_->temp_path +
                                 " does not exist");
    }
    impl_->samples = impl_->partial.end_row - impl_->partial.first_row;  // its rows (a shard's)
    impl_->layout.compress = impl_->partial.compressed;
    impl_->layout.store_inputs = impl_->partial.inputs_stored;
    impl_->layout.float32_outputs = impl_->partial.outputs_float32;
    impl_->created = true;
    impl_->kept = true;  // from here on the interrupted run is never removed by a failure
    quiet_hdf5();
    const hid_t fapl = results_fapl();
    errno = 0;
    impl_->file = H5Fopen(impl_->temp_path.c_str(), H5F_ACC_RDWR, fapl);
    H5Pclose(fapl);
    if (impl_->file < 0) throw output_error(impl_->temp_path, "cannot open it for writing");
    impl_->progress = H5Dopen2(impl_->file, "progress/completed_rows", H5P_DEFAULT);
    if (impl_->progress < 0) throw InputError(impl_->temp_path + ": no /progress/completed_rows");
  } catch (...) {
    impl_->close_all();
    delete impl_;
    throw;
  }
}

const PartialRun& H5ResultWriter::partial() const { return impl_->partial; }
const H5RowLayout& H5ResultWriter::row_layout() const { return impl_->layout; }

void H5ResultWriter::open_columns(const std::vector<H5Column>& inputs,
                                  const std::vector<H5Column>& outputs) {
  Impl& w = *impl_;
  quiet_hdf5();
  const hid_t dapl = H5Pcreate(H5P_DATASET_ACCESS);
  H5Pset_chunk_cache(dapl, 0, 0, 1.0);
  // Opens column `path`, which must have `samples` rows of a float (of `float_bytes`) or integer
  // type, and restores how it was created (late, its fill value).
  auto open = [&](const std::string& path, hid_t mem_type, size_t bytes, bool is_float) {
    const std::string where = w.temp_path + ": dataset " + path;
    const hid_t d = H5Lexists(w.file, path.c_str(), H5P_DEFAULT) > 0
                        ? H5Dopen2(w.file, path.c_str(), dapl)
                        : -1;
    if (d < 0) throw InputError(where + " is missing; the file does not hold this study's run");
    const hid_t space = H5Dget_space(d);
    const bool rows_ok = H5Sget_simple_extent_ndims(space) == 1 &&
                         H5Sget_simple_extent_npoints(space) == static_cast<hssize_t>(w.samples);
    H5Sclose(space);
    const hid_t type = H5Dget_type(d);
    const bool type_ok = (H5Tget_class(type) == H5T_FLOAT) == is_float && H5Tget_size(type) == bytes;
    H5Tclose(type);
    if (!rows_ok || !type_ok) {
      H5Dclose(d);
      throw InputError(where + (rows_ok ? " is not of the type this run stores"
                                        : " does not have " + std::to_string(w.samples) + " rows"));
    }
    RowColumn c;
    c.path = path;
    c.mem_type = mem_type;
    c.bytes = bytes;
    c.id = d;
    const hid_t dcpl = H5Dget_create_plist(d);
    H5D_alloc_time_t alloc{};
    H5D_fill_value_t defined{};
    c.late = H5Pget_alloc_time(dcpl, &alloc) >= 0 && alloc != H5D_ALLOC_TIME_EARLY &&
             H5Pfill_value_defined(dcpl, &defined) >= 0 && defined != H5D_FILL_VALUE_UNDEFINED &&
             H5Pget_fill_value(dcpl, mem_type, c.fill) >= 0;
    H5Pclose(dcpl);
    w.columns.push_back(std::move(c));
  };
  auto count_links = [&](const char* group) {
    H5G_info_t info{};
    return H5Gget_info_by_name(w.file, group, &info, H5P_DEFAULT) >= 0 ? info.nlinks : hsize_t{0};
  };
  try {
    const size_t stored_inputs = w.layout.store_inputs ? inputs.size() : 0;
    if (count_links("inputs") != stored_inputs || count_links("outputs") != outputs.size()) {
      throw InputError(w.temp_path + ": its columns are not this study's (" +
                       std::to_string(count_links("inputs")) + " inputs, " +
                       std::to_string(count_links("outputs")) + " outputs)");
    }
    w.n_inputs = inputs.size();
    for (size_t k = 0; k < stored_inputs; ++k) {
      open("inputs/" + inputs[k].name, H5T_NATIVE_DOUBLE, sizeof(double), true);
    }
    w.first_output = w.columns.size();
    for (const H5Column& c : outputs) {
      if (w.layout.float32_outputs) {
        open("outputs/" + c.name, H5T_NATIVE_FLOAT, sizeof(float), true);
      } else {
        open("outputs/" + c.name, H5T_NATIVE_DOUBLE, sizeof(double), true);
      }
    }
    w.status_col = w.columns.size();
    open("status", H5T_NATIVE_UINT8, 1, false);
    open("failure_modes", H5T_NATIVE_UINT32, 4, false);
    const hid_t dcpl = H5Dget_create_plist(w.columns[w.status_col].id);
    hsize_t chunk = 0;
    const bool chunked = H5Pget_layout(dcpl) == H5D_CHUNKED && H5Pget_chunk(dcpl, 1, &chunk) == 1;
    H5Pclose(dcpl);
    if (!chunked || chunk == 0) throw InputError(w.temp_path + ": /status is not chunked");
    w.stage_rows = chunk;
  } catch (...) {
    H5Pclose(dapl);
    throw;
  }
  H5Pclose(dapl);
  w.size_stage();
}

void H5ResultWriter::start() {
  quiet_hdf5();
  try {
    check(H5Fflush(impl_->file, H5F_SCOPE_GLOBAL), "flush");
  } catch (const OutputError& e) {
    throw OutputError(impl_->final_path + ": " + e.what() + "; nothing was written to it");
  }
}

void H5ResultWriter::set_checkpoint_interval(double seconds) { impl_->checkpoint_s = seconds; }
void H5ResultWriter::allocate_as_written() { impl_->as_written = true; }

void H5ResultWriter::read_rows(uint64_t first, uint64_t n, double* inputs, double* outputs,
                               uint8_t* status, uint32_t* failures) {
  Impl& w = *impl_;
  quiet_hdf5();
  if (first + n > w.samples) throw std::logic_error("read_rows past the end");
  // Whole HDF5 chunks are read into the staging buffers (unused until continue_at), so that a
  // compressed chunk is decompressed once, whatever the run's block size.
  const size_t stored_inputs = w.first_output;
  const size_t n_outputs = w.status_col - w.first_output;
  uint64_t done = 0;
  while (done < n) {
    const uint64_t row = first + done;
    const uint64_t window = row / w.stage_rows * w.stage_rows;
    const uint64_t window_rows = std::min(w.stage_rows, w.samples - window);
    if (w.window_first != window) {
      w.window_first = UINT64_MAX;
      for (size_t k = 0; k < stored_inputs; ++k) {
        w.read_rows(w.columns[k].id, H5T_NATIVE_DOUBLE, window, window_rows, w.stage_in[k].data());
      }
      for (size_t k = 0; k < n_outputs; ++k) {
        w.read_rows(w.columns[w.first_output + k].id, H5T_NATIVE_DOUBLE, window, window_rows,
                    w.stage_out[k].data());
      }
      w.read_rows(w.columns[w.status_col].id, H5T_NATIVE_UINT8, window, window_rows, w.stage_status.data());
      w.read_rows(w.columns[w.status_col + 1].id, H5T_NATIVE_UINT32, window, window_rows,
                  w.stage_failures.data());
      w.window_first = window;
    }
    const uint64_t at = row - window;
    const uint64_t take = std::min(n - done, window_rows - at);
    const auto off = static_cast<std::ptrdiff_t>(at);
    for (size_t k = 0; k < w.n_inputs; ++k) {
      if (k < stored_inputs) {
        std::copy_n(w.stage_in[k].begin() + off, take, inputs + k * n + done);
      } else {
        std::fill_n(inputs + k * n + done, take, 0.0);
      }
    }
    for (size_t k = 0; k < n_outputs; ++k) {
      std::copy_n(w.stage_out[k].begin() + off, take, outputs + k * n + done);
    }
    std::copy_n(w.stage_status.begin() + off, take, status + done);
    std::copy_n(w.stage_failures.begin() + off, take, failures + done);
    done += take;
  }
}

void H5ResultWriter::continue_at(uint64_t first) {
  impl_->window_first = UINT64_MAX;
  impl_->staged_first = first;
  impl_->staged = 0;
}

void H5ResultWriter::suspend() {
  Impl& w = *impl_;
  quiet_hdf5();
  try {
    w.flush();
    w.checkpoint();
    if (!w.close_all()) throw OutputError("HDF5: close failed (disk full or I/O error?)");
    flush_to_disk(w.temp_path);
  } catch (const OutputError& e) {
    w.close_all();
    if (!w.kept) std::remove(w.temp_path.c_str());
    w.committed = true;
    throw OutputError(w.final_path + ": the interrupted run could not be saved: " + e.what());
  }
  w.kept = true;
}

H5ResultWriter::~H5ResultWriter() {
  if (!impl_->committed) {
    impl_->close_all();
    if (!impl_->kept) std::remove(impl_->temp_path.c_str());
  }
  delete impl_;
}

void H5ResultWriter::write_block(uint64_t first, uint64_t n, const double* inputs,
                                 const double* outputs, const uint8_t* status,
                                 const uint32_t* failures) {
  Impl& w = *impl_;
  quiet_hdf5();
  if (first != w.staged_first + w.staged) throw std::logic_error("HDF5 blocks out of order");
  try {
    if (!w.layout.store_inputs && n > 0 && w.n_inputs > 0) {
      w.last_inputs.resize(w.n_inputs);
      for (size_t k = 0; k < w.n_inputs; ++k) w.last_inputs[k] = inputs[k * n + n - 1];
      w.last_input_row = first + n - 1;
    }
    stage_rows(w, n, inputs, outputs, status, failures);
    if (w.checkpoint_due()) w.flush();
  } catch (const OutputError& e) {
    throw OutputError(w.final_path + ": " + e.what() + "; nothing was written to it");
  }
}

void H5ResultWriter::stage_rows(Impl& w, uint64_t n, const double* inputs, const double* outputs,
                                const uint8_t* status, const uint32_t* failures) {
  uint64_t done = 0;
  const size_t n_outputs = w.status_col - w.first_output;
  while (done < n) {
    // Staged up to the end of the current HDF5 chunk (a resumed run may start inside one).
    const uint64_t pos = w.staged_first + w.staged;
    const uint64_t end = std::min(w.samples, (pos / w.stage_rows + 1) * w.stage_rows);
    const uint64_t take = std::min(n - done, end - pos);
    const auto at = static_cast<std::ptrdiff_t>(w.staged);
    for (size_t k = 0; k < w.n_inputs; ++k) {
      std::copy_n(inputs + k * n + done, take, w.stage_in[k].begin() + at);
    }
    for (size_t k = 0; k < n_outputs; ++k) {
      std::copy_n(outputs + k * n + done, take, w.stage_out[k].begin() + at);
    }
    std::copy_n(status + done, take, w.stage_status.begin() + at);
    std::copy_n(failures + done, take, w.stage_failures.begin() + at);
    w.staged += take;
    done += take;
    if (w.staged_first + w.staged == end) w.flush();
  }
}

void H5ResultWriter::root_string_attribute(const std::string& name, const std::string& value) {
  string_attribute(impl_->file, name, value);
}

void H5ResultWriter::root_uint64_attribute(const std::string& name, uint64_t value) {
  uint64_attribute(impl_->file, name, value);
}

void H5ResultWriter::dataset(const std::string& path, const std::vector<double>& values,
                             const std::vector<std::string>& string_attrs,
                             const std::string& array_attr_name,
                             const std::vector<double>& array_attr, size_t columns) {
  hid_t lcpl = H5Pcreate(H5P_LINK_CREATE);
  H5Pset_create_intermediate_group(lcpl, 1);
  const hsize_t n = values.size();
  const hsize_t dims2[2] = {columns ? n / columns : 0, columns};
  const hid_t space = columns > 0 ? H5Screate_simple(2, dims2, nullptr)
                      : n == 1    ? H5Screate(H5S_SCALAR)
                                  : H5Screate_simple(1, &n, nullptr);
  const hid_t d = checked(H5Dcreate2(impl_->file, path.c_str(), H5T_IEEE_F64LE, space, lcpl,
                                     H5P_DEFAULT, H5P_DEFAULT),
                          "dataset " + path);
  check(H5Dwrite(d, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, values.data()), path);
  for (size_t k = 0; k + 1 < string_attrs.size(); k += 2) {
    string_attribute(d, string_attrs[k], string_attrs[k + 1]);
  }
  if (!array_attr_name.empty()) double_array_attribute(d, array_attr_name, array_attr);
  H5Dclose(d);
  H5Sclose(space);
  H5Pclose(lcpl);
}

void H5ResultWriter::dataset_u64(const std::string& path, const std::vector<uint64_t>& values,
                                 const std::vector<std::string>& names_attr) {
  hid_t lcpl = H5Pcreate(H5P_LINK_CREATE);
  H5Pset_create_intermediate_group(lcpl, 1);
  const hsize_t n = values.size();
  const hid_t space = H5Screate_simple(1, &n, nullptr);
  const hid_t d = checked(H5Dcreate2(impl_->file, path.c_str(), H5T_STD_U64LE, space, lcpl,
                                     H5P_DEFAULT, H5P_DEFAULT),
                          "dataset " + path);
  check(H5Dwrite(d, H5T_NATIVE_UINT64, H5S_ALL, H5S_ALL, H5P_DEFAULT, values.data()), path);
  if (!names_attr.empty()) string_array_attribute(d, "names", names_attr);
  H5Dclose(d);
  H5Sclose(space);
  H5Pclose(lcpl);
}

void H5ResultWriter::truncate_rows(uint64_t rows) {
  quiet_hdf5();
  impl_->flush();
  const hsize_t dims = rows;
  for (const RowColumn& c : impl_->columns) check(H5Dset_extent(c.id, &dims), "shrink a row dataset");
  impl_->samples = rows;
  impl_->staged_first = rows;
  impl_->metadata_dirty = true;
  impl_->checkpoint();
}

void H5ResultWriter::commit() {
  quiet_hdf5();
  Impl& w = *impl_;
  try {
    w.flush();
    w.mark_constant_columns();
    if (!w.layout.store_inputs && w.last_input_row + 1 == w.samples) {
      const hid_t g = checked(H5Gopen2(w.file, "inputs", H5P_DEFAULT), "group inputs");
      double_array_attribute(g, "check_last_row", w.last_inputs);
      H5Gclose(g);
    }
  } catch (const OutputError& e) {
    throw OutputError(w.final_path + ": " + e.what() + "; nothing was written to it");
  }
  w.committed = true;  // from here the temporary is this function's to remove
  if (!w.close_all()) {
    if (!w.kept) std::remove(w.temp_path.c_str());
    errno = 0;
    throw OutputError(w.final_path + ": the results file could not be closed (disk full or "
                      "I/O error); nothing was written to " + w.final_path);
  }
  durable_rename(w.temp_path, w.final_path);
}

// ---- H5FileWriter ----------------------------------------------------------------------------

struct H5FileWriter::Impl {
  std::unique_ptr<OutputLock> lock;
  std::string final_path;
  std::string temp_path;
  hid_t file = -1;
  hid_t lcpl = -1;  // creates intermediate groups
  bool committed = false;

  template <class T>
  void data(const std::string& path, hid_t file_type, hid_t mem_type, const std::vector<T>& values,
            int rank, const hsize_t* dims, const std::vector<std::string>& attrs) {
    const hid_t space = rank == 0 ? H5Screate(H5S_SCALAR) : H5Screate_simple(rank, dims, nullptr);
    const hid_t d = checked(H5Dcreate2(file, path.c_str(), file_type, space, lcpl, H5P_DEFAULT, H5P_DEFAULT),
                            "dataset " + path);
    if (!values.empty()) check(H5Dwrite(d, mem_type, H5S_ALL, H5S_ALL, H5P_DEFAULT, values.data()), path);
    for (size_t k = 0; k + 1 < attrs.size(); k += 2) string_attribute(d, attrs[k], attrs[k + 1]);
    H5Dclose(d);
    H5Sclose(space);
  }
  template <class T>
  void vector(const std::string& path, hid_t file_type, hid_t mem_type, const std::vector<T>& values,
              const std::vector<std::string>& attrs) {
    const hsize_t n = values.size();
    data(path, file_type, mem_type, values, 1, &n, attrs);
  }
  template <class T>
  void scalar(const std::string& path, hid_t file_type, hid_t mem_type, T value,
              const std::vector<std::string>& attrs) {
    data(path, file_type, mem_type, std::vector<T>{value}, 0, nullptr, attrs);
  }
  void number_attr(const std::string& object, const std::string& name, hid_t file_type,
                   hid_t mem_type, const void* value) {
    const hid_t o = checked(H5Oopen(file, object.c_str(), H5P_DEFAULT), "open " + object);
    const hid_t space = H5Screate(H5S_SCALAR);
    const hid_t a = checked(H5Acreate2(o, name.c_str(), file_type, space, H5P_DEFAULT, H5P_DEFAULT), name);
    check(H5Awrite(a, mem_type, value), "attribute " + name);
    H5Aclose(a);
    H5Sclose(space);
    H5Oclose(o);
  }
  // False when the file's close failed (its data did not reach the disk).
  bool close() {
    if (lcpl >= 0) H5Pclose(lcpl);
    lcpl = -1;
    const hid_t f = file;
    file = -1;
    return f < 0 || H5Fclose(f) >= 0;
  }
};

H5FileWriter::H5FileWriter(const std::string& path) : impl_(new Impl) {
  impl_->final_path = path;
  impl_->temp_path = partial_path(path);
  try {
    impl_->lock = std::make_unique<OutputLock>(path);
    impl_->file = create_exclusive(impl_->temp_path, path);
  } catch (...) {
    delete impl_;
    throw;
  }
  impl_->lcpl = H5Pcreate(H5P_LINK_CREATE);
  H5Pset_create_intermediate_group(impl_->lcpl, 1);
}

H5FileWriter::~H5FileWriter() {
  if (!impl_->committed) {
    if (impl_->lcpl >= 0) H5Pclose(impl_->lcpl);
    if (impl_->file >= 0) H5Fclose(impl_->file);
    std::remove(impl_->temp_path.c_str());
  }
  delete impl_;
}

void H5FileWriter::group(const std::string& path) {
  H5Gclose(checked(H5Gcreate2(impl_->file, path.c_str(), impl_->lcpl, H5P_DEFAULT, H5P_DEFAULT),
                   "group " + path));
}
void H5FileWriter::f64(const std::string& path, const std::vector<double>& v, const std::vector<std::string>& attrs) {
  impl_->vector(path, H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, v, attrs);
}
void H5FileWriter::f64(const std::string& path, double v, const std::vector<std::string>& attrs) {
  impl_->scalar(path, H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, v, attrs);
}
void H5FileWriter::f64_matrix(const std::string& path, const std::vector<double>& v, uint64_t cols,
                              const std::vector<std::string>& attrs) {
  const hsize_t dims[2] = {cols ? v.size() / cols : 0, cols};
  impl_->data(path, H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, v, 2, dims, attrs);
}
void H5FileWriter::u64(const std::string& path, const std::vector<uint64_t>& v, const std::vector<std::string>& attrs) {
  impl_->vector(path, H5T_STD_U64LE, H5T_NATIVE_UINT64, v, attrs);
}
void H5FileWriter::u64(const std::string& path, uint64_t v) {
  impl_->scalar(path, H5T_STD_U64LE, H5T_NATIVE_UINT64, v, {});
}
void H5FileWriter::u8(const std::string& path, const std::vector<uint8_t>& v, const std::vector<std::string>& attrs) {
  impl_->vector(path, H5T_STD_U8LE, H5T_NATIVE_UINT8, v, attrs);
}
void H5FileWriter::u8(const std::string& path, uint8_t v) {
  impl_->scalar(path, H5T_STD_U8LE, H5T_NATIVE_UINT8, v, {});
}
void H5FileWriter::i32(const std::string& path, const std::vector<int32_t>& v) {
  impl_->vector(path, H5T_STD_I32LE, H5T_NATIVE_INT32, v, {});
}

void H5FileWriter::attr(const std::string& object, const std::string& name, const std::string& value) {
  const hid_t o = checked(H5Oopen(impl_->file, object.c_str(), H5P_DEFAULT), "open " + object);
  string_attribute(o, name, value);
  H5Oclose(o);
}
void H5FileWriter::attr(const std::string& object, const std::string& name,
                        const std::vector<std::string>& values) {
  const hid_t o = checked(H5Oopen(impl_->file, object.c_str(), H5P_DEFAULT), "open " + object);
  string_array_attribute(o, name, values);
  H5Oclose(o);
}
void H5FileWriter::attr(const std::string& object, const std::string& name, double value) {
  impl_->number_attr(object, name, H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, &value);
}
void H5FileWriter::attr_u64(const std::string& object, const std::string& name, uint64_t value) {
  impl_->number_attr(object, name, H5T_STD_U64LE, H5T_NATIVE_UINT64, &value);
}

void H5FileWriter::commit() {
  quiet_hdf5();
  impl_->committed = true;
  if (!impl_->close()) {
    std::remove(impl_->temp_path.c_str());
    errno = 0;
    throw OutputError(impl_->final_path + ": the file could not be closed (disk full or I/O "
                      "error); nothing was written to " + impl_->final_path);
  }
  durable_rename(impl_->temp_path, impl_->final_path);
}

std::string utc_now() {
  const std::time_t t = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&t, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return buf;
}

}  // namespace h2vtol
