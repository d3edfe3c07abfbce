#pragma once
// The HDF5 results file (layout in results/README.md). Written to "<path>.partial" and renamed
// onto <path> only when complete, so a results file is never half-written or overwritten by a
// run that fails.
#include <cstdint>
#include <string>
#include <vector>

namespace h2vtol {

struct H5Column {
  std::string name;  // dataset name under its group
  std::string unit;
  std::vector<std::string> extra_string_attrs;  // name=value pairs, flattened: {name, value, ...}
};

class H5ResultWriter {
 public:
  // Creates the temporary file with /inputs/<inputs[k].name> and /outputs/<outputs[k].name>
  // (float64 [samples]), /status (uint8) and /failure_modes (uint32), chunked by `chunk`,
  // with shuffle + deflate level 4 when `compress`.
  H5ResultWriter(const std::string& path, uint64_t samples, uint64_t chunk, bool compress,
                 const std::vector<H5Column>& inputs, const std::vector<H5Column>& outputs,
                 const std::vector<std::string>& status_names,
                 const std::vector<std::string>& failure_bit_names);
  ~H5ResultWriter();  // removes the temporary file unless commit() succeeded
  H5ResultWriter(const H5ResultWriter&) = delete;
  H5ResultWriter& operator=(const H5ResultWriter&) = delete;

  // Rows [first, first + n): inputs[k * n + j], outputs[k * n + j] (column-major blocks).
  // Blocks must come in row order; rows are staged and written a chunk at a time.
  void write_block(uint64_t first, uint64_t n, const double* inputs, const double* outputs,
                   const uint8_t* status, const uint32_t* failures);

  void root_string_attribute(const std::string& name, const std::string& value);
  void root_uint64_attribute(const std::string& name, uint64_t value);
  // A float64 dataset at an absolute path ("/summary/p_success"), groups created as needed,
  // with optional string attributes {name, value, ...} and an optional float64 array attribute.
  void dataset(const std::string& path, const std::vector<double>& values,
               const std::vector<std::string>& string_attrs = {},
               const std::string& array_attr_name = "",
               const std::vector<double>& array_attr = {});
  void dataset_u64(const std::string& path, const std::vector<uint64_t>& values,
                   const std::vector<std::string>& names_attr = {});

  // Closes the file and renames it onto the final path. Throws on failure.
  void commit();

 private:
  struct Impl;
  Impl* impl_;
};

}  // namespace h2vtol
