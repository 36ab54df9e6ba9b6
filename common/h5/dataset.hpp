#pragma once
// An HDF5 dataset seen as a growing list of equal-shaped rows: dimension 0 is unlimited (one row
// per recorded step), the other dimensions are the row's shape. Appending a row extends the
// dataset by one and writes it; reading takes one row back.
#include <hdf5.h>

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "common/h5/file.hpp"

namespace coflux::h5 {

class Dataset {
 public:
  Dataset(Id id, std::string path);
  const std::string& path() const { return path_; }
  hid_t id() const { return id_.get(); }

  uint64_t rows() const;
  const std::vector<uint64_t>& row_shape() const { return row_shape_; }
  uint64_t row_size() const { return row_size_; }  // values per row
  size_t value_bytes() const;                      // of a value as stored

  // `values` must hold row_size() values, of the dataset's type.
  void append(const double* values, uint64_t n);
  void append(const float* values, uint64_t n);
  void append(const uint64_t* values, uint64_t n);
  void append(const std::vector<double>& v) { append(v.data(), v.size()); }
  void append(const std::vector<float>& v) { append(v.data(), v.size()); }
  void append(const std::vector<uint64_t>& v) { append(v.data(), v.size()); }
  void append(double v) { append(&v, 1); }
  void append(uint64_t v) { append(&v, 1); }

  // Drops every row from `rows` on (rows <= rows()): a resumed run continues its record from the
  // checkpoint's last row.
  void truncate(uint64_t rows);

  // Replaces an existing row (row < rows()).
  void write_row(uint64_t row, const std::vector<double>& values);

  void read_row(uint64_t row, std::vector<double>& out) const;
  void read_row(uint64_t row, std::vector<float>& out) const;
  void read_row(uint64_t row, std::vector<uint64_t>& out) const;
  std::vector<double> read_all_double() const;
  std::vector<uint64_t> read_all_u64() const;

 private:
  void append_raw(const void* values, uint64_t n, hid_t mem_type);
  // The file dataspace with rows [first, first + count) selected.
  Id select_rows(uint64_t first, uint64_t count) const;
  Id memory_space(uint64_t rows) const;  // `rows` rows of row_shape(), packed
  void read_raw(uint64_t first, uint64_t count, void* out, hid_t mem_type) const;

  // Selects, in `file_space` (row `row`) and `mem_space` (one row), the chunks of the row that
  // hold anything but the empty value; returns how many.
  template <class Real>
  uint64_t select_nonempty_pieces(const Real* values, uint64_t row, hid_t file_space,
                                  hid_t mem_space) const;

  Id id_;
  std::string path_;
  std::vector<uint64_t> row_shape_;
  uint64_t row_size_ = 1;
  uint64_t rows_ = 0;
  // Set when the dataset was created with an empty value (Group::create_rows_double, _float): rows
  // are chunked in pieces of `piece_` along their first dimension, and empty pieces not written.
  std::optional<double> empty_;
  uint64_t piece_ = 0;
};

}  // namespace coflux::h5
