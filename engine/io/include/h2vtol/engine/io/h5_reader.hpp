#pragma once
// Reading an HDF5 file, read only (h2vtol analyze-run, report, merge, export, inputs): attributes, whole small
// datasets, and rows of 1-D columns by ranges or by index lists (hyperslab and point selections),
// so that a caller holds a bounded number of rows at a time whatever the file's size. Every
// failure is an InputError naming the file and the object ("a truncated or damaged file?").
#include <cstdint>
#include <string>
#include <vector>

namespace h2vtol {

class H5Reader {
 public:
  // Opens `path` read only. InputError naming it: no such file, not a regular file, not HDF5,
  // or HDF5 cannot open it (truncated or damaged).
  explicit H5Reader(const std::string& path);
  ~H5Reader();
  H5Reader(const H5Reader&) = delete;
  H5Reader& operator=(const H5Reader&) = delete;

  const std::string& path() const { return path_; }

  // Whether the link exists ("a/b/c": each level asked in turn, as HDF5 requires).
  bool exists(const std::string& link) const;
  bool is_dataset(const std::string& link) const;
  // The links of a group in HDF5's name order (empty when it is missing or not a group).
  std::vector<std::string> members(const std::string& group) const;

  // Attributes of an object ("/" the root, or a group's or a dataset's path). A missing
  // attribute, or one of another type, reads as "" / empty / false.
  bool has_attribute(const std::string& object, const std::string& name) const;
  std::string string_attribute(const std::string& object, const std::string& name) const;
  // The same, false when it is missing or not a string (an attribute that must be there).
  bool string_attribute(const std::string& object, const std::string& name, std::string* value) const;
  std::vector<std::string> string_array_attribute(const std::string& object, const std::string& name) const;
  bool uint64_attribute(const std::string& object, const std::string& name, uint64_t* value) const;
  bool double_attribute(const std::string& object, const std::string& name, double* value) const;
  std::vector<double> double_array_attribute(const std::string& object, const std::string& name) const;

  // A dataset's dimensions (empty for a scalar). InputError when it is missing or unreadable.
  std::vector<uint64_t> shape(const std::string& dataset) const;
  uint64_t rows(const std::string& dataset) const;  // dimension 0 (1 for a scalar)
  bool filtered(const std::string& dataset) const;  // stored with filters (run --compress); false when missing
  // A whole dataset, converted by HDF5 from any numeric type (row-major for 2-D).
  std::vector<double> f64(const std::string& dataset) const;
  std::vector<uint64_t> u64(const std::string& dataset) const;
  double f64_scalar(const std::string& dataset) const;  // the first value
  uint64_t u64_scalar(const std::string& dataset) const;

  // Rows [first, first + n) of a 1-D dataset into out[0 .. n), converted as the name says.
  void f64_rows(const std::string& dataset, uint64_t first, uint64_t n, double* out) const;
  void u8_rows(const std::string& dataset, uint64_t first, uint64_t n, uint8_t* out) const;
  void u32_rows(const std::string& dataset, uint64_t first, uint64_t n, uint32_t* out) const;
  void u64_rows(const std::string& dataset, uint64_t first, uint64_t n, uint64_t* out) const;
  // The rows `rows` (ascending) of a 1-D dataset into out[0 .. rows.size()).
  void f64_points(const std::string& dataset, const std::vector<uint64_t>& rows, double* out) const;
  void u8_points(const std::string& dataset, const std::vector<uint64_t>& rows, uint8_t* out) const;

  // InputError "PATH: cannot read WHAT (a truncated or damaged file?)".
  [[noreturn]] void unreadable(const std::string& what) const;

 private:
  void read_rows(const std::string& dataset, int64_t mem_type, uint64_t first, uint64_t n, void* out) const;
  void read_points(const std::string& dataset, int64_t mem_type, const std::vector<uint64_t>& rows,
                   void* out) const;
  void read_all(const std::string& dataset, int64_t mem_type, uint64_t count, void* out) const;
  std::string path_;
  int64_t id_ = -1;  // hid_t
};

}  // namespace h2vtol
