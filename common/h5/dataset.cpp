#include "common/h5/dataset.hpp"

#include <algorithm>
#include <bit>
#include <type_traits>

namespace coflux::h5 {

Dataset::Dataset(Id id, std::string path) : id_(std::move(id)), path_(std::move(path)) {
  Id space(H5Dget_space(id_.get()), H5Sclose, path_ + ": H5Dget_space");
  const int rank =
      int(check(H5Sget_simple_extent_ndims(space.get()), path_ + ": H5Sget_simple_extent_ndims"));
  if (rank < 1) throw Error(path_ + ": a dataset of rows needs at least one dimension");
  std::vector<hsize_t> dims(static_cast<size_t>(rank));
  check(H5Sget_simple_extent_dims(space.get(), dims.data(), nullptr),
        path_ + ": H5Sget_simple_extent_dims");
  rows_ = dims[0];
  for (int i = 1; i < rank; ++i) {
    row_shape_.push_back(dims[size_t(i)]);
    row_size_ *= dims[size_t(i)];
  }
  // An empty value is the user-defined fill value of a double dataset chunked in row pieces; a
  // record written before there were any (one chunk a row, no fill value) has none.
  Id plist(H5Dget_create_plist(id_.get()), H5Pclose, path_ + ": H5Dget_create_plist");
  H5D_fill_value_t defined;
  check(H5Pfill_value_defined(plist.get(), &defined), path_ + ": H5Pfill_value_defined");
  Id type(H5Dget_type(id_.get()), H5Tclose, path_ + ": H5Dget_type");
  if (defined == H5D_FILL_VALUE_USER_DEFINED && rank >= 2 &&
      (H5Tequal(type.get(), H5T_IEEE_F64LE) > 0 || H5Tequal(type.get(), H5T_IEEE_F32LE) > 0) &&
      H5Pget_layout(plist.get()) == H5D_CHUNKED) {
    std::vector<hsize_t> chunk(static_cast<size_t>(rank));
    check(H5Pget_chunk(plist.get(), rank, chunk.data()), path_ + ": H5Pget_chunk");
    double fill = 0.0;
    check(H5Pget_fill_value(plist.get(), H5T_NATIVE_DOUBLE, &fill), path_ + ": H5Pget_fill_value");
    if (chunk[0] == 1) empty_ = fill, piece_ = chunk[1];
  }
}

template <class Real>
uint64_t Dataset::select_nonempty_pieces(const Real* values, uint64_t row, hid_t file_space,
                                         hid_t mem_space) const {
  const uint64_t n0 = row_shape_[0], per = row_size_ / n0;  // values per index of dimension 1
  using Bits = std::conditional_t<sizeof(Real) == 8, uint64_t, uint32_t>;
  const Bits empty_bits = std::bit_cast<Bits>(Real(*empty_));
  uint64_t selected = 0;
  check(H5Sselect_none(file_space), path_ + ": H5Sselect_none");
  check(H5Sselect_none(mem_space), path_ + ": H5Sselect_none");
  for (uint64_t lo = 0; lo < n0; lo += piece_) {
    const uint64_t hi = std::min(n0, lo + piece_);
    bool empty = true;
    for (uint64_t v = lo * per; v < hi * per && empty; ++v)
      empty = std::bit_cast<Bits>(values[v]) == empty_bits;
    if (empty) continue;
    std::vector<hsize_t> fstart{row, lo}, mstart{0, lo}, count{1, hi - lo};
    for (size_t i = 1; i < row_shape_.size(); ++i) {
      fstart.push_back(0);
      mstart.push_back(0);
      count.push_back(row_shape_[i]);
    }
    check(H5Sselect_hyperslab(file_space, H5S_SELECT_OR, fstart.data(), nullptr, count.data(),
                              nullptr),
          path_ + ": H5Sselect_hyperslab");
    check(H5Sselect_hyperslab(mem_space, H5S_SELECT_OR, mstart.data(), nullptr, count.data(),
                              nullptr),
          path_ + ": H5Sselect_hyperslab");
    ++selected;
  }
  return selected;
}

uint64_t Dataset::rows() const { return rows_; }

size_t Dataset::value_bytes() const {
  Id type(H5Dget_type(id_.get()), H5Tclose, path_ + ": H5Dget_type");
  return H5Tget_size(type.get());
}

void Dataset::append(const double* values, uint64_t n) { append_raw(values, n, H5T_NATIVE_DOUBLE); }
void Dataset::append(const float* values, uint64_t n) { append_raw(values, n, H5T_NATIVE_FLOAT); }
void Dataset::append(const uint64_t* values, uint64_t n) {
  append_raw(values, n, H5T_NATIVE_UINT64);
}

void Dataset::append_raw(const void* values, uint64_t n, hid_t mem_type) {
  if (n != row_size_)
    throw Error(path_ + ": a row has " + std::to_string(row_size_) + " values, got " +
                std::to_string(n));
  std::vector<hsize_t> dims{rows_ + 1}, start{rows_}, count{1};
  for (auto d : row_shape_) {
    dims.push_back(d);
    start.push_back(0);
    count.push_back(d);
  }
  check(H5Dset_extent(id_.get(), dims.data()), path_ + ": H5Dset_extent");
  Id file_space(H5Dget_space(id_.get()), H5Sclose, path_ + ": H5Dget_space");
  Id mem_space = memory_space(1);
  if (empty_ && (mem_type == H5T_NATIVE_DOUBLE || mem_type == H5T_NATIVE_FLOAT)) {
    const auto pieces = mem_type == H5T_NATIVE_DOUBLE
                            ? select_nonempty_pieces(static_cast<const double*>(values), rows_,
                                                     file_space.get(), mem_space.get())
                            : select_nonempty_pieces(static_cast<const float*>(values), rows_,
                                                     file_space.get(), mem_space.get());
    if (pieces > 0)
      check(H5Dwrite(id_.get(), mem_type, mem_space.get(), file_space.get(), H5P_DEFAULT, values),
            path_ + ": H5Dwrite");
    ++rows_;
    return;
  }
  check(H5Sselect_hyperslab(file_space.get(), H5S_SELECT_SET, start.data(), nullptr, count.data(),
                            nullptr),
        path_ + ": H5Sselect_hyperslab");
  check(H5Dwrite(id_.get(), mem_type, mem_space.get(), file_space.get(), H5P_DEFAULT, values),
        path_ + ": H5Dwrite");
  ++rows_;
}

void Dataset::truncate(uint64_t rows) {
  if (rows > rows_)
    throw Error(path_ + ": cannot truncate " + std::to_string(rows_) + " rows to " +
                std::to_string(rows));
  std::vector<hsize_t> dims{rows};
  for (auto d : row_shape_) dims.push_back(d);
  check(H5Dset_extent(id_.get(), dims.data()), path_ + ": H5Dset_extent");
  rows_ = rows;
}

// The memory space has the file selection's shape: with a flat one of another rank HDF5 maps the
// two element by element, which was most of the recorder's time (measured with perf).
Id Dataset::memory_space(uint64_t count_rows) const {
  std::vector<hsize_t> dims{count_rows};
  for (auto d : row_shape_) dims.push_back(d);
  return Id(H5Screate_simple(int(dims.size()), dims.data(), nullptr), H5Sclose,
            path_ + ": H5Screate_simple");
}

Id Dataset::select_rows(uint64_t first, uint64_t count_rows) const {
  if (first + count_rows > rows_)
    throw Error(path_ + ": row " + std::to_string(first + count_rows - 1) +
                " asked, the dataset has " + std::to_string(rows_) + " rows");
  std::vector<hsize_t> start{first}, count{count_rows};
  for (auto d : row_shape_) {
    start.push_back(0);
    count.push_back(d);
  }
  Id file_space(H5Dget_space(id_.get()), H5Sclose, path_ + ": H5Dget_space");
  check(H5Sselect_hyperslab(file_space.get(), H5S_SELECT_SET, start.data(), nullptr, count.data(),
                            nullptr),
        path_ + ": H5Sselect_hyperslab");
  return file_space;
}

void Dataset::write_row(uint64_t row, const std::vector<double>& values) {
  if (values.size() != row_size_)
    throw Error(path_ + ": a row has " + std::to_string(row_size_) + " values, got " +
                std::to_string(values.size()));
  Id file_space = select_rows(row, 1);
  Id mem_space = memory_space(1);
  check(H5Dwrite(id_.get(), H5T_NATIVE_DOUBLE, mem_space.get(), file_space.get(), H5P_DEFAULT,
                 values.data()),
        path_ + ": H5Dwrite");
}

void Dataset::read_raw(uint64_t first, uint64_t count_rows, void* out, hid_t mem_type) const {
  if (count_rows == 0) return;
  Id file_space = select_rows(first, count_rows);
  Id mem_space = memory_space(count_rows);
  check(H5Dread(id_.get(), mem_type, mem_space.get(), file_space.get(), H5P_DEFAULT, out),
        path_ + ": H5Dread");
}

void Dataset::read_row(uint64_t row, std::vector<double>& out) const {
  out.resize(row_size_);
  read_raw(row, 1, out.data(), H5T_NATIVE_DOUBLE);
}

void Dataset::read_row(uint64_t row, std::vector<float>& out) const {
  out.resize(row_size_);
  read_raw(row, 1, out.data(), H5T_NATIVE_FLOAT);
}

void Dataset::read_row(uint64_t row, std::vector<uint64_t>& out) const {
  out.resize(row_size_);
  read_raw(row, 1, out.data(), H5T_NATIVE_UINT64);
}

std::vector<double> Dataset::read_all_double() const {
  std::vector<double> v(rows_ * row_size_);
  read_raw(0, rows_, v.data(), H5T_NATIVE_DOUBLE);
  return v;
}

std::vector<uint64_t> Dataset::read_all_u64() const {
  std::vector<uint64_t> v(rows_ * row_size_);
  read_raw(0, rows_, v.data(), H5T_NATIVE_UINT64);
  return v;
}

}  // namespace coflux::h5
