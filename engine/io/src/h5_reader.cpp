#include "h2vtol/engine/io/h5_reader.hpp"

#include <hdf5.h>

#include <filesystem>
#include <type_traits>

#include "h2vtol/models/error.hpp"

namespace h2vtol {

static_assert(std::is_same_v<hid_t, int64_t>, "H5Reader keeps an hid_t as int64_t");

namespace {

// Closes an HDF5 identifier on every path out.
struct Id {
  hid_t id = -1;
  herr_t (*close)(hid_t) = nullptr;
  Id(hid_t i, herr_t (*c)(hid_t)) : id(i), close(c) {}
  ~Id() {
    if (id >= 0 && close) close(id);
  }
  Id(const Id&) = delete;
  Id& operator=(const Id&) = delete;
  bool ok() const { return id >= 0; }
};

// The memory type of a variable-length string in the character set of `ftype`.
hid_t vlen_string_type(hid_t ftype) {
  const hid_t type = H5Tcopy(H5T_C_S1);
  H5Tset_size(type, H5T_VARIABLE);
  H5Tset_cset(type, H5Tget_cset(ftype));  // HDF5 converts no string between character sets
  return type;
}

}  // namespace

H5Reader::H5Reader(const std::string& path) : path_(path) {
  H5dont_atexit();  // before the library's first use, as h5file.cpp's writers do (a failed close)
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) throw InputError(path + ": no such file");
  if (!std::filesystem::is_regular_file(path, ec)) throw InputError(path + ": not a regular file");
  if (H5Fis_hdf5(path.c_str()) <= 0) throw InputError(path + ": not an HDF5 file");
  id_ = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  if (id_ < 0) {
    throw InputError(path + ": HDF5 cannot open it (a truncated or damaged file?)");
  }
}

H5Reader::~H5Reader() {
  if (id_ >= 0) H5Fclose(id_);
}

void H5Reader::unreadable(const std::string& what) const {
  throw InputError(path_ + ": cannot read " + what + " (a truncated or damaged file?)");
}

bool H5Reader::exists(const std::string& link) const {
  if (link.empty() || link == "/") return true;
  size_t at = 0;
  while (true) {
    at = link.find('/', at + 1);
    const std::string part = link.substr(0, at);
    if (H5Lexists(id_, part.c_str(), H5P_DEFAULT) <= 0) return false;
    if (at == std::string::npos) return true;
  }
}

bool H5Reader::is_dataset(const std::string& link) const {
  if (!exists(link)) return false;
  H5O_info_t info{};
  if (H5Oget_info_by_name2(id_, link.c_str(), &info, H5O_INFO_BASIC, H5P_DEFAULT) < 0) return false;
  return info.type == H5O_TYPE_DATASET;
}

std::vector<std::string> H5Reader::members(const std::string& group) const {
  std::vector<std::string> names;
  if (!exists(group)) return names;
  H5O_info_t oinfo{};
  if (H5Oget_info_by_name2(id_, group.c_str(), &oinfo, H5O_INFO_BASIC, H5P_DEFAULT) < 0 || oinfo.type != H5O_TYPE_GROUP) {
    return names;
  }
  const Id g(H5Gopen2(id_, group.c_str(), H5P_DEFAULT), H5Gclose);
  if (!g.ok()) unreadable(group);
  H5G_info_t info{};
  if (H5Gget_info(g.id, &info) < 0) unreadable(group);
  for (hsize_t k = 0; k < info.nlinks; ++k) {
    const ssize_t size = H5Lget_name_by_idx(g.id, ".", H5_INDEX_NAME, H5_ITER_INC, k, nullptr, 0, H5P_DEFAULT);
    if (size < 0) unreadable(group + " (its links)");
    std::string name(static_cast<size_t>(size), '\0');
    H5Lget_name_by_idx(g.id, ".", H5_INDEX_NAME, H5_ITER_INC, k, name.data(), name.size() + 1, H5P_DEFAULT);
    names.push_back(name);
  }
  return names;
}

bool H5Reader::has_attribute(const std::string& object, const std::string& name) const {
  if (!exists(object)) return false;
  return H5Aexists_by_name(id_, object.c_str(), name.c_str(), H5P_DEFAULT) > 0;
}

std::string H5Reader::string_attribute(const std::string& object, const std::string& name) const {
  if (!has_attribute(object, name)) return "";
  const Id attr(H5Aopen_by_name(id_, object.c_str(), name.c_str(), H5P_DEFAULT, H5P_DEFAULT), H5Aclose);
  if (!attr.ok()) return "";
  const Id ftype(H5Aget_type(attr.id), H5Tclose);
  const Id space(H5Aget_space(attr.id), H5Sclose);
  std::string value;
  if (H5Tget_class(ftype.id) == H5T_STRING && H5Tis_variable_str(ftype.id) > 0 &&
      H5Sget_simple_extent_npoints(space.id) == 1) {
    const Id type(vlen_string_type(ftype.id), H5Tclose);
    char* text = nullptr;
    if (H5Aread(attr.id, type.id, &text) >= 0 && text != nullptr) value = text;
    if (text) H5free_memory(text);
  }
  return value;
}

std::vector<std::string> H5Reader::string_array_attribute(const std::string& object,
                                                          const std::string& name) const {
  std::vector<std::string> values;
  if (!has_attribute(object, name)) return values;
  const Id attr(H5Aopen_by_name(id_, object.c_str(), name.c_str(), H5P_DEFAULT, H5P_DEFAULT), H5Aclose);
  if (!attr.ok()) return values;
  const Id ftype(H5Aget_type(attr.id), H5Tclose);
  const Id space(H5Aget_space(attr.id), H5Sclose);
  const hssize_t n = H5Sget_simple_extent_npoints(space.id);
  if (H5Tget_class(ftype.id) == H5T_STRING && H5Tis_variable_str(ftype.id) > 0 && n > 0) {
    const Id type(vlen_string_type(ftype.id), H5Tclose);
    std::vector<char*> texts(static_cast<size_t>(n), nullptr);
    if (H5Aread(attr.id, type.id, texts.data()) >= 0) {
      for (char* t : texts) values.emplace_back(t ? t : "");
    }
    for (char* t : texts) {
      if (t) H5free_memory(t);
    }
  }
  return values;
}

bool H5Reader::uint64_attribute(const std::string& object, const std::string& name, uint64_t* value) const {
  if (!has_attribute(object, name)) return false;
  const Id attr(H5Aopen_by_name(id_, object.c_str(), name.c_str(), H5P_DEFAULT, H5P_DEFAULT), H5Aclose);
  if (!attr.ok()) return false;
  const Id ftype(H5Aget_type(attr.id), H5Tclose);
  const Id space(H5Aget_space(attr.id), H5Sclose);
  return H5Tget_class(ftype.id) == H5T_INTEGER && H5Sget_simple_extent_npoints(space.id) == 1 &&
         H5Aread(attr.id, H5T_NATIVE_UINT64, value) >= 0;
}

bool H5Reader::double_attribute(const std::string& object, const std::string& name, double* value) const {
  const std::vector<double> v = double_array_attribute(object, name);
  if (v.size() != 1) return false;
  *value = v[0];
  return true;
}

std::vector<double> H5Reader::double_array_attribute(const std::string& object, const std::string& name) const {
  std::vector<double> values;
  if (!has_attribute(object, name)) return values;
  const Id attr(H5Aopen_by_name(id_, object.c_str(), name.c_str(), H5P_DEFAULT, H5P_DEFAULT), H5Aclose);
  if (!attr.ok()) return values;
  const Id ftype(H5Aget_type(attr.id), H5Tclose);
  const Id space(H5Aget_space(attr.id), H5Sclose);
  const H5T_class_t cls = H5Tget_class(ftype.id);
  const hssize_t n = H5Sget_simple_extent_npoints(space.id);
  if ((cls == H5T_FLOAT || cls == H5T_INTEGER) && n > 0) {
    values.resize(static_cast<size_t>(n));
    if (H5Aread(attr.id, H5T_NATIVE_DOUBLE, values.data()) < 0) values.clear();
  }
  return values;
}

std::vector<uint64_t> H5Reader::shape(const std::string& dataset) const {
  if (!exists(dataset)) unreadable(dataset + " (missing)");
  const Id d(H5Dopen2(id_, dataset.c_str(), H5P_DEFAULT), H5Dclose);
  if (!d.ok()) unreadable(dataset);
  const Id space(H5Dget_space(d.id), H5Sclose);
  const int rank = H5Sget_simple_extent_ndims(space.id);
  if (rank < 0 || rank > 8) unreadable(dataset + " (its shape)");
  hsize_t dims[8] = {};
  H5Sget_simple_extent_dims(space.id, dims, nullptr);
  return std::vector<uint64_t>(dims, dims + rank);
}

uint64_t H5Reader::rows(const std::string& dataset) const {
  const std::vector<uint64_t> s = shape(dataset);
  return s.empty() ? 1 : s[0];
}

void H5Reader::read_all(const std::string& dataset, int64_t mem_type, uint64_t count, void* out) const {
  const Id d(H5Dopen2(id_, dataset.c_str(), H5P_DEFAULT), H5Dclose);
  if (!d.ok()) unreadable(dataset);
  if (count > 0 && H5Dread(d.id, mem_type, H5S_ALL, H5S_ALL, H5P_DEFAULT, out) < 0) unreadable(dataset);
}

std::vector<double> H5Reader::f64(const std::string& dataset) const {
  uint64_t count = 1;
  for (uint64_t d : shape(dataset)) count *= d;
  std::vector<double> v(count);
  read_all(dataset, H5T_NATIVE_DOUBLE, count, v.data());
  return v;
}

std::vector<uint64_t> H5Reader::u64(const std::string& dataset) const {
  uint64_t count = 1;
  for (uint64_t d : shape(dataset)) count *= d;
  std::vector<uint64_t> v(count);
  read_all(dataset, H5T_NATIVE_UINT64, count, v.data());
  return v;
}

double H5Reader::f64_scalar(const std::string& dataset) const {
  const std::vector<double> v = f64(dataset);
  if (v.empty()) unreadable(dataset + " (empty)");
  return v[0];
}

uint64_t H5Reader::u64_scalar(const std::string& dataset) const {
  const std::vector<uint64_t> v = u64(dataset);
  if (v.empty()) unreadable(dataset + " (empty)");
  return v[0];
}

void H5Reader::read_rows(const std::string& dataset, int64_t mem_type, uint64_t first, uint64_t n,
                         void* out) const {
  if (n == 0) return;
  if (!exists(dataset)) unreadable(dataset + " (missing)");
  const Id d(H5Dopen2(id_, dataset.c_str(), H5P_DEFAULT), H5Dclose);
  if (!d.ok()) unreadable(dataset);
  const Id file_space(H5Dget_space(d.id), H5Sclose);
  if (H5Sget_simple_extent_ndims(file_space.id) != 1 ||
      static_cast<uint64_t>(H5Sget_simple_extent_npoints(file_space.id)) < first + n) {
    unreadable(dataset + " (rows " + std::to_string(first) + " to " + std::to_string(first + n) + ")");
  }
  const hsize_t start = first, count = n;
  if (H5Sselect_hyperslab(file_space.id, H5S_SELECT_SET, &start, nullptr, &count, nullptr) < 0) {
    unreadable(dataset);
  }
  const Id mem_space(H5Screate_simple(1, &count, nullptr), H5Sclose);
  if (H5Dread(d.id, mem_type, mem_space.id, file_space.id, H5P_DEFAULT, out) < 0) unreadable(dataset);
}

void H5Reader::read_points(const std::string& dataset, int64_t mem_type, const std::vector<uint64_t>& rows,
                           void* out) const {
  if (rows.empty()) return;
  if (!exists(dataset)) unreadable(dataset + " (missing)");
  const Id d(H5Dopen2(id_, dataset.c_str(), H5P_DEFAULT), H5Dclose);
  if (!d.ok()) unreadable(dataset);
  const Id file_space(H5Dget_space(d.id), H5Sclose);
  const uint64_t n = static_cast<uint64_t>(H5Sget_simple_extent_npoints(file_space.id));
  if (H5Sget_simple_extent_ndims(file_space.id) != 1 || rows.back() >= n) unreadable(dataset + " (rows)");
  const std::vector<hsize_t> coords(rows.begin(), rows.end());
  if (H5Sselect_elements(file_space.id, H5S_SELECT_SET, coords.size(), coords.data()) < 0) unreadable(dataset);
  const hsize_t count = coords.size();
  const Id mem_space(H5Screate_simple(1, &count, nullptr), H5Sclose);
  if (H5Dread(d.id, mem_type, mem_space.id, file_space.id, H5P_DEFAULT, out) < 0) unreadable(dataset);
}

void H5Reader::f64_rows(const std::string& dataset, uint64_t first, uint64_t n, double* out) const {
  read_rows(dataset, H5T_NATIVE_DOUBLE, first, n, out);
}
void H5Reader::u8_rows(const std::string& dataset, uint64_t first, uint64_t n, uint8_t* out) const {
  read_rows(dataset, H5T_NATIVE_UINT8, first, n, out);
}
void H5Reader::u32_rows(const std::string& dataset, uint64_t first, uint64_t n, uint32_t* out) const {
  read_rows(dataset, H5T_NATIVE_UINT32, first, n, out);
}
void H5Reader::u64_rows(const std::string& dataset, uint64_t first, uint64_t n, uint64_t* out) const {
  read_rows(dataset, H5T_NATIVE_UINT64, first, n, out);
}

bool H5Reader::filtered(const std::string& dataset) const {
  if (!is_dataset(dataset)) return false;
  const Id d(H5Dopen2(id_, dataset.c_str(), H5P_DEFAULT), H5Dclose);
  if (!d.ok()) return false;
  const Id dcpl(H5Dget_create_plist(d.id), H5Pclose);
  return dcpl.ok() && H5Pget_nfilters(dcpl.id) > 0;
}

bool H5Reader::string_attribute(const std::string& object, const std::string& name, std::string* value) const {
  if (!has_attribute(object, name)) return false;
  const Id attr(H5Aopen_by_name(id_, object.c_str(), name.c_str(), H5P_DEFAULT, H5P_DEFAULT), H5Aclose);
  if (!attr.ok()) return false;
  const Id ftype(H5Aget_type(attr.id), H5Tclose);
  if (H5Tget_class(ftype.id) != H5T_STRING) return false;
  *value = string_attribute(object, name);
  return true;
}
void H5Reader::f64_points(const std::string& dataset, const std::vector<uint64_t>& rows, double* out) const {
  read_points(dataset, H5T_NATIVE_DOUBLE, rows, out);
}
void H5Reader::u8_points(const std::string& dataset, const std::vector<uint64_t>& rows, uint8_t* out) const {
  read_points(dataset, H5T_NATIVE_UINT8, rows, out);
}

}  // namespace h2vtol
