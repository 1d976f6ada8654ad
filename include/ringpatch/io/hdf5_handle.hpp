// ringpatch/io/hdf5_handle.hpp — RAII for HDF5 identifiers and the few typed helpers (attributes,
// row blocks of N x k datasets) that snapshot and checkpoint files are made of.
#pragma once

#include <hdf5.h>

#include <cstddef>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

namespace ringpatch::io {

// Owns one HDF5 identifier and closes it with the matching H5?close.
class Hdf5Handle {
 public:
  using Closer = herr_t (*)(hid_t);
  Hdf5Handle() = default;
  Hdf5Handle(hid_t id, Closer closer) : id_(id), closer_(closer) {}
  Hdf5Handle(Hdf5Handle&& o) noexcept : id_(std::exchange(o.id_, -1)), closer_(o.closer_) {}
  Hdf5Handle& operator=(Hdf5Handle&& o) noexcept {
    if (this != &o) {
      reset();
      id_ = std::exchange(o.id_, -1);
      closer_ = o.closer_;
    }
    return *this;
  }
  ~Hdf5Handle() { reset(); }
  hid_t get() const { return id_; }
  bool valid() const { return id_ >= 0; }
  hid_t release() { return std::exchange(id_, -1); }
  void reset() {
    if (id_ >= 0 && closer_) closer_(id_);
    id_ = -1;
  }

 private:
  hid_t id_ = -1;
  Closer closer_ = nullptr;
};

// Silences HDF5's own error stack printing: we report errors ourselves, in one line.
void silence_hdf5_errors();

bool has_link(hid_t location, const std::string& path);

void write_attribute(hid_t location, const std::string& name, double value);
void write_attribute(hid_t location, const std::string& name, std::int64_t value);
void write_attribute(hid_t location, const std::string& name, std::uint64_t value);
void write_attribute(hid_t location, const std::string& name, const std::string& value);
void write_attribute(hid_t location, const std::string& name, const std::vector<double>& values);
void write_attribute(hid_t location, const std::string& name,
                     const std::vector<std::uint64_t>& values);

double read_attribute_double(hid_t location, const std::string& name);
std::int64_t read_attribute_int(hid_t location, const std::string& name);
std::uint64_t read_attribute_uint(hid_t location, const std::string& name);
std::string read_attribute_string(hid_t location, const std::string& name);
std::vector<double> read_attribute_doubles(hid_t location, const std::string& name);

// Element type tags for the row-block helpers.
template <class T>
hid_t native_type();
template <>
inline hid_t native_type<double>() {
  return H5T_NATIVE_DOUBLE;
}
template <>
inline hid_t native_type<std::uint64_t>() {
  return H5T_NATIVE_UINT64;
}
template <>
inline hid_t native_type<std::int64_t>() {
  return H5T_NATIVE_INT64;
}

// The innermost message of HDF5's error stack ("truncated file: eof = ...") or "" when empty;
// HDF5 still records errors when their printing is silenced.
std::string hdf5_error_detail();

// Dataset checksums (checkpoints carry one per dataset, attribute "Checksum"): the sum modulo
// 2^64, over the elements, of element_hash(global element index, the element's 64 bits). A sum
// does not depend on which rank holds which rows nor on the order they are added, so ranks add
// their own rows and one reduction gives the checksum of the whole dataset, the same for any rank
// count. For one index the hash is a bijection of the bits, so any single changed element always
// changes the sum; several changes cancel only with probability 2^-64. It is over values, not
// bytes, so it survives a repack (gzip, chunking) of the file.
std::uint64_t element_hash(std::uint64_t index, std::uint64_t bits);
// The part of a dataset's checksum of `count` 8-byte elements whose first has global index
// `first_index`.
template <class T>
std::uint64_t partial_checksum(const T* values, std::size_t count, std::uint64_t first_index);
// This rank's part of the checksum of rows [first_row, first_row + rows) of `dataset` (elements
// of 8 bytes), read in pieces with an independent transfer. Throws a runtime_error naming
// `name` when the rows cannot be read.
std::uint64_t partial_checksum_of_rows(hid_t dataset, const std::string& name,
                                       std::uint64_t first_row, std::uint64_t rows);

// Collective: creates `name` in `group` as total_rows x width (width 1: a 1-D dataset) and
// writes this rank's rows [first_row, first_row + rows) from `data` (row-major). Returns this
// rank's part of the dataset's checksum (partial_checksum of the rows it wrote).
template <class T>
std::uint64_t write_rows(hid_t group, const std::string& name, std::uint64_t total_rows, int width,
                         std::uint64_t first_row, const std::vector<T>& data, hid_t transfer);

// Collective: the rows [first_row, first_row + rows) of `name`, checking it has `width` columns.
// `total_rows` receives the dataset's row count. Throws a runtime_error naming the dataset.
template <class T>
std::vector<T> read_rows(hid_t group, const std::string& name, int width, std::uint64_t first_row,
                         std::uint64_t rows, hid_t transfer);
std::uint64_t dataset_rows(hid_t group, const std::string& name);

}  // namespace ringpatch::io
