// src/io/hdf5_handle.cpp — HDF5 attribute and row-block helpers. Errors throw std::runtime_error
// naming the object; callers add the file name and turn them into ringpatch::Error.
#include "ringpatch/io/hdf5_handle.hpp"

#include <algorithm>
#include <cstring>
#include <stdexcept>

namespace ringpatch::io {
namespace {

void require(bool ok, const std::string& what) {
  if (!ok) throw std::runtime_error(what);
}

// The full path of `name` inside `group` ("/Aggregates/Mass"), so a message says which one.
std::string path_in(hid_t group, const std::string& name) {
  char buffer[256] = {};
  const ssize_t length = H5Iget_name(group, buffer, sizeof buffer);
  std::string base = length > 0 ? std::string(buffer) : std::string();
  if (base == "/") base.clear();
  return base + "/" + name;
}

Hdf5Handle open_attribute(hid_t location, const std::string& name) {
  require(H5Aexists(location, name.c_str()) > 0, "missing attribute '" + name + "'");
  Hdf5Handle a(H5Aopen(location, name.c_str(), H5P_DEFAULT), H5Aclose);
  require(a.valid(), "cannot open attribute '" + name + "'");
  return a;
}

template <class T>
void write_array_attribute(hid_t location, const std::string& name, hid_t type, const T* data,
                           hsize_t n, bool scalar) {
  Hdf5Handle space(scalar ? H5Screate(H5S_SCALAR) : H5Screate_simple(1, &n, nullptr), H5Sclose);
  if (H5Aexists(location, name.c_str()) > 0) H5Adelete(location, name.c_str());
  Hdf5Handle a(H5Acreate2(location, name.c_str(), type, space.get(), H5P_DEFAULT, H5P_DEFAULT),
               H5Aclose);
  require(a.valid() && H5Awrite(a.get(), type, data) >= 0, "cannot write attribute '" + name + "'");
}

// Selects rows [first, first + rows) of an N x width dataspace and returns the matching memory
// space; a rank without rows selects nothing but still takes part in the collective transfer.
Hdf5Handle select_rows(hid_t file_space, int rank, hsize_t first, hsize_t rows, hsize_t width) {
  const hsize_t start[2] = {first, 0}, count[2] = {rows, width};
  Hdf5Handle memory(H5Screate_simple(rank, count, nullptr), H5Sclose);
  if (rows) {
    H5Sselect_hyperslab(file_space, H5S_SELECT_SET, start, nullptr, count, nullptr);
  } else {
    H5Sselect_none(file_space);
    H5Sselect_none(memory.get());
  }
  return memory;
}

}  // namespace

void silence_hdf5_errors() {
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
}

bool has_link(hid_t location, const std::string& path) {
  // Checks every component, as H5Lexists requires.
  std::size_t start = path[0] == '/' ? 1 : 0;
  while (true) {
    const auto slash = path.find('/', start);
    const std::string prefix = path.substr(0, slash);
    if (H5Lexists(location, prefix.c_str(), H5P_DEFAULT) <= 0) return false;
    if (slash == std::string::npos) return true;
    start = slash + 1;
  }
}

void write_attribute(hid_t loc, const std::string& name, double v) {
  write_array_attribute(loc, name, H5T_NATIVE_DOUBLE, &v, 1, true);
}
void write_attribute(hid_t loc, const std::string& name, std::int64_t v) {
  write_array_attribute(loc, name, H5T_NATIVE_INT64, &v, 1, true);
}
void write_attribute(hid_t loc, const std::string& name, std::uint64_t v) {
  write_array_attribute(loc, name, H5T_NATIVE_UINT64, &v, 1, true);
}
void write_attribute(hid_t loc, const std::string& name, const std::vector<double>& v) {
  write_array_attribute(loc, name, H5T_NATIVE_DOUBLE, v.data(), v.size(), false);
}
void write_attribute(hid_t loc, const std::string& name, const std::vector<std::uint64_t>& v) {
  write_array_attribute(loc, name, H5T_NATIVE_UINT64, v.data(), v.size(), false);
}
void write_attribute(hid_t loc, const std::string& name, const std::string& v) {
  Hdf5Handle type(H5Tcopy(H5T_C_S1), H5Tclose);
  H5Tset_size(type.get(), v.empty() ? 1 : v.size());
  H5Tset_strpad(type.get(), H5T_STR_NULLTERM);
  H5Tset_cset(type.get(), H5T_CSET_UTF8);
  const std::string padded = v.empty() ? std::string(1, '\0') : v;
  write_array_attribute(loc, name, type.get(), padded.data(), 1, true);
}

double read_attribute_double(hid_t loc, const std::string& name) {
  auto a = open_attribute(loc, name);
  double v = 0;
  require(H5Aread(a.get(), H5T_NATIVE_DOUBLE, &v) >= 0, "cannot read attribute '" + name + "'");
  return v;
}
std::int64_t read_attribute_int(hid_t loc, const std::string& name) {
  auto a = open_attribute(loc, name);
  std::int64_t v = 0;
  require(H5Aread(a.get(), H5T_NATIVE_INT64, &v) >= 0, "cannot read attribute '" + name + "'");
  return v;
}
std::uint64_t read_attribute_uint(hid_t loc, const std::string& name) {
  auto a = open_attribute(loc, name);
  std::uint64_t v = 0;
  require(H5Aread(a.get(), H5T_NATIVE_UINT64, &v) >= 0, "cannot read attribute '" + name + "'");
  return v;
}
std::vector<double> read_attribute_doubles(hid_t loc, const std::string& name) {
  auto a = open_attribute(loc, name);
  Hdf5Handle space(H5Aget_space(a.get()), H5Sclose);
  const hssize_t n = H5Sget_simple_extent_npoints(space.get());
  std::vector<double> v(static_cast<std::size_t>(std::max<hssize_t>(n, 0)));
  require(H5Aread(a.get(), H5T_NATIVE_DOUBLE, v.data()) >= 0,
          "cannot read attribute '" + name + "'");
  return v;
}
std::string read_attribute_string(hid_t loc, const std::string& name) {
  auto a = open_attribute(loc, name);
  Hdf5Handle type(H5Aget_type(a.get()), H5Tclose);
  require(H5Tget_class(type.get()) == H5T_STRING, "attribute '" + name + "' is not a string");
  if (H5Tis_variable_str(type.get()) > 0) {
    char* s = nullptr;
    Hdf5Handle mem(H5Tcopy(H5T_C_S1), H5Tclose);
    H5Tset_size(mem.get(), H5T_VARIABLE);
    require(H5Aread(a.get(), mem.get(), &s) >= 0, "cannot read attribute '" + name + "'");
    std::string out = s ? s : "";
    H5free_memory(s);
    return out;
  }
  std::string out(H5Tget_size(type.get()), '\0');
  require(H5Aread(a.get(), type.get(), out.data()) >= 0, "cannot read attribute '" + name + "'");
  out.resize(out.find('\0') == std::string::npos ? out.size() : out.find('\0'));
  return out;
}

std::string hdf5_error_detail() {
  std::string innermost;
  H5Ewalk2(
      H5E_DEFAULT, H5E_WALK_UPWARD,
      [](unsigned n, const H5E_error2_t* e, void* out) -> herr_t {
        if (n == 0 && e->desc) *static_cast<std::string*>(out) = e->desc;
        return 0;
      },
      &innermost);
  return innermost;
}

std::uint64_t element_hash(std::uint64_t index, std::uint64_t bits) {
  // SplitMix64's finalizer (a bijection of 64 bits) of the value's bits, keyed by the mixed index.
  auto mix = [](std::uint64_t x) {
    x ^= x >> 30;
    x *= 0xbf58476d1ce4e5b9ULL;
    x ^= x >> 27;
    x *= 0x94d049bb133111ebULL;
    return x ^ (x >> 31);
  };
  return mix(bits ^ mix(index + 0x9e3779b97f4a7c15ULL));
}

template <class T>
std::uint64_t partial_checksum(const T* values, std::size_t count, std::uint64_t first_index) {
  static_assert(sizeof(T) == sizeof(std::uint64_t));
  std::uint64_t sum = 0;
  for (std::size_t i = 0; i < count; ++i) {
    std::uint64_t bits;
    std::memcpy(&bits, values + i, sizeof bits);
    sum += element_hash(first_index + i, bits);
  }
  return sum;
}
template std::uint64_t partial_checksum<double>(const double*, std::size_t, std::uint64_t);
template std::uint64_t partial_checksum<std::uint64_t>(const std::uint64_t*, std::size_t,
                                                       std::uint64_t);
template std::uint64_t partial_checksum<std::int64_t>(const std::int64_t*, std::size_t,
                                                      std::uint64_t);

std::uint64_t partial_checksum_of_rows(hid_t dataset, const std::string& name,
                                       std::uint64_t first_row, std::uint64_t rows) {
  Hdf5Handle file_type(H5Dget_type(dataset), H5Tclose);
  Hdf5Handle type(H5Tget_native_type(file_type.get(), H5T_DIR_ASCEND), H5Tclose);
  require(type.valid() && H5Tget_size(type.get()) == sizeof(std::uint64_t) &&
              H5Tget_class(type.get()) != H5T_STRING,
          "dataset '" + name + "' does not hold 8-byte numbers");
  Hdf5Handle file_space(H5Dget_space(dataset), H5Sclose);
  const int rank = H5Sget_simple_extent_ndims(file_space.get());
  hsize_t dims[2] = {0, 1};
  require(rank >= 1 && rank <= 2 && H5Sget_simple_extent_dims(file_space.get(), dims, nullptr) >= 0,
          "dataset '" + name + "' is not 1- or 2-dimensional");
  require(first_row + rows <= dims[0], "dataset '" + name + "' has fewer rows than expected");
  const hsize_t width = dims[1];
  // Pieces of at most 2^20 elements (8 MiB) keep the memory small for any file.
  const hsize_t piece_rows = std::max<hsize_t>(1, (hsize_t{1} << 20) / std::max<hsize_t>(width, 1));
  std::vector<std::uint64_t> buffer;
  std::uint64_t sum = 0;
  for (hsize_t row = first_row; row < first_row + rows; row += piece_rows) {
    const hsize_t n = std::min<hsize_t>(piece_rows, first_row + rows - row);
    const hsize_t start[2] = {row, 0}, count[2] = {n, width};
    H5Sselect_hyperslab(file_space.get(), H5S_SELECT_SET, start, nullptr, count, nullptr);
    Hdf5Handle memory(H5Screate_simple(rank, count, nullptr), H5Sclose);
    buffer.resize(n * width);
    require(H5Dread(dataset, type.get(), memory.get(), file_space.get(), H5P_DEFAULT,
                    buffer.data()) >= 0,
            "cannot read dataset '" + name + "' (" + hdf5_error_detail() + ")");
    sum += partial_checksum(buffer.data(), buffer.size(), row * width);
  }
  return sum;
}

template <class T>
std::uint64_t write_rows(hid_t group, const std::string& name, std::uint64_t total_rows, int width,
                         std::uint64_t first_row, const std::vector<T>& data, hid_t transfer) {
  const int rank = width == 1 ? 1 : 2;
  const hsize_t dims[2] = {total_rows, static_cast<hsize_t>(width)};
  Hdf5Handle file_space(H5Screate_simple(rank, dims, nullptr), H5Sclose);
  Hdf5Handle set(H5Dcreate2(group, name.c_str(), native_type<T>(), file_space.get(), H5P_DEFAULT,
                            H5P_DEFAULT, H5P_DEFAULT),
                 H5Dclose);
  require(set.valid(), "cannot create dataset '" + name + "'");
  if (total_rows == 0) return 0;  // nothing to write (HDF5 rejects the empty transfer)
  const hsize_t rows = data.size() / static_cast<std::size_t>(width);
  Hdf5Handle memory =
      select_rows(file_space.get(), rank, first_row, rows, static_cast<hsize_t>(width));
  const T dummy{};  // a rank with no rows must still pass a non-null buffer
  require(H5Dwrite(set.get(), native_type<T>(), memory.get(), file_space.get(), transfer,
                   rows ? data.data() : &dummy) >= 0,
          "cannot write dataset '" + name + "'");
  return partial_checksum(data.data(), data.size(), first_row * static_cast<std::uint64_t>(width));
}

std::uint64_t dataset_rows(hid_t group, const std::string& name) {
  require(has_link(group, name), "missing dataset '" + path_in(group, name) + "'");
  Hdf5Handle set(H5Dopen2(group, name.c_str(), H5P_DEFAULT), H5Dclose);
  require(set.valid(), "cannot open dataset '" + name + "'");
  Hdf5Handle space(H5Dget_space(set.get()), H5Sclose);
  hsize_t dims[2] = {0, 0};
  require(H5Sget_simple_extent_dims(space.get(), dims, nullptr) >= 1,
          "dataset '" + name + "' is empty");
  return dims[0];
}

template <class T>
std::vector<T> read_rows(hid_t group, const std::string& name, int width, std::uint64_t first_row,
                         std::uint64_t rows, hid_t transfer) {
  require(has_link(group, name), "missing dataset '" + path_in(group, name) + "'");
  Hdf5Handle set(H5Dopen2(group, name.c_str(), H5P_DEFAULT), H5Dclose);
  require(set.valid(), "cannot open dataset '" + name + "'");
  Hdf5Handle file_space(H5Dget_space(set.get()), H5Sclose);
  const int rank = H5Sget_simple_extent_ndims(file_space.get());
  hsize_t dims[2] = {0, 1};
  H5Sget_simple_extent_dims(file_space.get(), dims, nullptr);
  const bool shape_ok = (width == 1 && (rank == 1 || (rank == 2 && dims[1] == 1))) ||
                        (width > 1 && rank == 2 && dims[1] == static_cast<hsize_t>(width));
  require(shape_ok, "dataset '" + name + "' has the wrong shape (expected N x " +
                        std::to_string(width) + ")");
  require(first_row + rows <= dims[0], "dataset '" + name + "' has fewer rows than expected");
  std::vector<T> out(rows * static_cast<std::size_t>(width));
  T dummy{};
  Hdf5Handle memory = select_rows(file_space.get(), rank, first_row, rows, rank == 2 ? dims[1] : 1);
  require(H5Dread(set.get(), native_type<T>(), memory.get(), file_space.get(), transfer,
                  rows ? out.data() : &dummy) >= 0,
          "cannot read dataset '" + name + "' (truncated or corrupt file?)");
  return out;
}

template std::uint64_t write_rows<double>(hid_t, const std::string&, std::uint64_t, int,
                                          std::uint64_t, const std::vector<double>&, hid_t);
template std::uint64_t write_rows<std::uint64_t>(hid_t, const std::string&, std::uint64_t, int,
                                                 std::uint64_t, const std::vector<std::uint64_t>&,
                                                 hid_t);
template std::uint64_t write_rows<std::int64_t>(hid_t, const std::string&, std::uint64_t, int,
                                                std::uint64_t, const std::vector<std::int64_t>&,
                                                hid_t);
template std::vector<double> read_rows<double>(hid_t, const std::string&, int, std::uint64_t,
                                               std::uint64_t, hid_t);
template std::vector<std::uint64_t> read_rows<std::uint64_t>(hid_t, const std::string&, int,
                                                             std::uint64_t, std::uint64_t, hid_t);
template std::vector<std::int64_t> read_rows<std::int64_t>(hid_t, const std::string&, int,
                                                           std::uint64_t, std::uint64_t, hid_t);

}  // namespace ringpatch::io
