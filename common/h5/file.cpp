#include "common/h5/file.hpp"

#include <algorithm>

#include "common/h5/dataset.hpp"

namespace coflux::h5 {

namespace {

// HDF5 prints its error stack to stderr by default; our exceptions say what failed instead.
struct QuietErrors {
  QuietErrors() { H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr); }
};
const QuietErrors quiet_errors;

// Rows below this size share chunks and are stored uncompressed: a flush every step would
// otherwise re-compress each partly filled chunk every step, for a few bytes of gain.
constexpr uint64_t kSmallRowBytes = 4096;

std::string join(const std::string& path, const std::string& name) {
  return path == "/" ? "/" + name : path + "/" + name;
}

// A dataset's chunk: one row when rows are large (a field of many cells), otherwise enough rows
// to make about 4 KiB, so per-step scalars do not end up in chunks of a few bytes.
std::vector<hsize_t> chunk_of(const std::vector<uint64_t>& row_shape, size_t value_bytes) {
  uint64_t row = 1;
  for (auto d : row_shape) row *= d;
  const uint64_t bytes = row * value_bytes;
  std::vector<hsize_t> chunk{hsize_t(bytes >= kSmallRowBytes ? 1 : kSmallRowBytes / bytes)};
  for (auto d : row_shape) chunk.push_back(d);
  return chunk;
}

// An empty-valued dataset's chunk: one row, cut along its first dimension into ~32 KiB pieces.
constexpr uint64_t kEmptyChunkBytes = 32768;

std::vector<hsize_t> piecewise_chunk_of(const std::vector<uint64_t>& row_shape,
                                        size_t value_bytes) {
  std::vector<hsize_t> chunk = chunk_of(row_shape, value_bytes);
  if (chunk[0] != 1 || row_shape.empty()) return chunk;  // small rows: as any other
  uint64_t rest = value_bytes;
  for (size_t i = 1; i < row_shape.size(); ++i) rest *= row_shape[i];
  chunk[1] = hsize_t(std::clamp<uint64_t>(kEmptyChunkBytes / rest, 1, row_shape[0]));
  return chunk;
}

Dataset create_rows(hid_t parent, const std::string& path, const std::string& name,
                    const std::vector<uint64_t>& row_shape, hid_t file_type, size_t value_bytes,
                    Compression compression, std::optional<double> empty = std::nullopt) {
  std::vector<hsize_t> dims{0}, maxdims{H5S_UNLIMITED};
  for (auto d : row_shape) {
    if (d == 0) throw Error(join(path, name) + ": a row dimension is zero");
    dims.push_back(d);
    maxdims.push_back(d);
  }
  const std::string full = join(path, name);
  Id space(H5Screate_simple(int(dims.size()), dims.data(), maxdims.data()), H5Sclose,
           full + ": H5Screate_simple");
  Id plist(H5Pcreate(H5P_DATASET_CREATE), H5Pclose, full + ": H5Pcreate");
  const auto chunk =
      empty ? piecewise_chunk_of(row_shape, value_bytes) : chunk_of(row_shape, value_bytes);
  check(H5Pset_chunk(plist.get(), int(chunk.size()), chunk.data()), full + ": H5Pset_chunk");
  if (empty)
    check(H5Pset_fill_value(plist.get(), H5T_NATIVE_DOUBLE, &*empty), full + ": H5Pset_fill_value");
  if (chunk[0] == 1 && compression == Compression::deflate) {
    check(H5Pset_shuffle(plist.get()), full + ": H5Pset_shuffle");
    check(H5Pset_deflate(plist.get(), 1), full + ": H5Pset_deflate");
  }
  Id ds(H5Dcreate2(parent, name.c_str(), file_type, space.get(), H5P_DEFAULT, plist.get(),
                   H5P_DEFAULT),
        H5Dclose, full + ": H5Dcreate2");
  return Dataset(std::move(ds), full);
}

Id attribute_space(size_t n) {
  const hsize_t dims[1] = {hsize_t(n)};
  return Id(H5Screate_simple(1, dims, nullptr), H5Sclose, "H5Screate_simple");
}

void replace_attribute(hid_t obj, const std::string& name, const std::string& what) {
  if (check(H5Aexists(obj, name.c_str()), what + ": H5Aexists") > 0)
    check(H5Adelete(obj, name.c_str()), what + ": H5Adelete");
}

template <class T>
void set_numeric(hid_t obj, const std::string& what, const std::string& name,
                 const std::vector<T>& v, hid_t type) {
  replace_attribute(obj, name, what);
  Id space = attribute_space(v.size());
  Id a(H5Acreate2(obj, name.c_str(), type, space.get(), H5P_DEFAULT, H5P_DEFAULT), H5Aclose,
       what + ": H5Acreate2");
  check(H5Awrite(a.get(), type, v.data()), what + ": H5Awrite");
}

template <class T>
std::vector<T> get_numeric(hid_t obj, const std::string& what, const std::string& name,
                           hid_t type) {
  if (check(H5Aexists(obj, name.c_str()), what + ": H5Aexists") == 0)
    throw Error(what + ": no such attribute");
  Id a(H5Aopen(obj, name.c_str(), H5P_DEFAULT), H5Aclose, what + ": H5Aopen");
  Id space(H5Aget_space(a.get()), H5Sclose, what + ": H5Aget_space");
  const auto n =
      check(H5Sget_simple_extent_npoints(space.get()), what + ": H5Sget_simple_extent_npoints");
  std::vector<T> v(static_cast<size_t>(n));
  check(H5Aread(a.get(), type, v.data()), what + ": H5Aread");
  return v;
}

}  // namespace

namespace {
// The innermost cause on HDF5's error stack: for a failed system call, its own message ("No space
// left on device"), which the outer entries ("H5Fflush failed") hide.
std::string innermost_cause() {
  std::string cause;
  H5Ewalk2(
      H5E_DEFAULT, H5E_WALK_UPWARD,
      [](unsigned n, const H5E_error2_t* e, void* out) -> herr_t {
        if (n == 0 && e->desc) *static_cast<std::string*>(out) = e->desc;
        return 0;
      },
      &cause);
  const std::string tag = "error message = '";
  if (const auto at = cause.find(tag); at != std::string::npos) {
    const auto end = cause.find('\'', at + tag.size());
    cause = cause.substr(at + tag.size(), end == std::string::npos ? end : end - at - tag.size());
  }
  H5Eclear2(H5E_DEFAULT);
  return cause;
}

Error call_failed(const std::string& what) {
  const std::string cause = innermost_cause();
  return Error(what + ": HDF5 call failed" + (cause.empty() ? "" : " (" + cause + ")"));
}
}  // namespace

int64_t check(int64_t rc, const std::string& what) {
  if (rc < 0) throw call_failed(what);
  return rc;
}

Id::Id(hid_t id, Closer close, const std::string& what) : id_(id), close_(close) {
  if (id < 0) throw call_failed(what);
}

Id& Id::operator=(Id&& o) noexcept {
  if (this != &o) {
    reset();
    id_ = o.id_;
    close_ = o.close_;
    o.id_ = -1;
  }
  return *this;
}

void Id::reset() {
  if (id_ >= 0 && close_) close_(id_);
  id_ = -1;
}

namespace {
// Attributes in dense storage from the first one: a compact attribute holds at most 64 KiB, and
// a scene's text (an attribute, so that h5dump and h5py show it with its group) can be longer.
void dense_attributes(hid_t creation_plist, const std::string& what) {
  check(H5Pset_attr_phase_change(creation_plist, 0, 0), what + ": H5Pset_attr_phase_change");
}
}  // namespace

Group Group::create_group(const std::string& name) {
  const std::string full = join(path_, name);
  Id gcpl(H5Pcreate(H5P_GROUP_CREATE), H5Pclose, full + ": H5Pcreate");
  dense_attributes(gcpl.get(), full);
  return Group(Id(H5Gcreate2(id(), name.c_str(), H5P_DEFAULT, gcpl.get(), H5P_DEFAULT), H5Gclose,
                  full + ": H5Gcreate2"),
               full);
}

Group Group::open_group(const std::string& name) const {
  const std::string full = join(path_, name);
  if (!has(name)) throw Error(full + ": no such group in the file");
  return Group(Id(H5Gopen2(id(), name.c_str(), H5P_DEFAULT), H5Gclose, full + ": H5Gopen2"), full);
}

bool Group::has(const std::string& name) const {
  return check(H5Lexists(id(), name.c_str(), H5P_DEFAULT), join(path_, name) + ": H5Lexists") > 0;
}

Dataset Group::create_rows_double(const std::string& name, const std::vector<uint64_t>& row_shape,
                                  Compression compression, std::optional<double> empty) {
  return create_rows(id(), path_, name, row_shape, H5T_IEEE_F64LE, sizeof(double), compression,
                     empty);
}

Dataset Group::create_rows_float(const std::string& name, const std::vector<uint64_t>& row_shape,
                                 Compression compression, std::optional<double> empty) {
  return create_rows(id(), path_, name, row_shape, H5T_IEEE_F32LE, sizeof(float), compression,
                     empty);
}

Dataset Group::create_rows_u64(const std::string& name, const std::vector<uint64_t>& row_shape) {
  return create_rows(id(), path_, name, row_shape, H5T_STD_U64LE, sizeof(uint64_t),
                     Compression::deflate);
}

Dataset Group::open_dataset(const std::string& name) const {
  const std::string full = join(path_, name);
  if (!has(name)) throw Error(full + ": no such dataset in the file");
  return Dataset(Id(H5Dopen2(id(), name.c_str(), H5P_DEFAULT), H5Dclose, full + ": H5Dopen2"),
                 full);
}

namespace {

// A contiguous dataset of `rank` dimensions `dims` holding v.
template <class T>
void write_shaped(hid_t parent, const std::string& full, const std::string& name,
                  const std::vector<T>& v, int rank, const hsize_t* dims, hid_t file_type,
                  hid_t mem_type) {
  Id space(H5Screate_simple(rank, dims, nullptr), H5Sclose, full + ": H5Screate_simple");
  Id ds(H5Dcreate2(parent, name.c_str(), file_type, space.get(), H5P_DEFAULT, H5P_DEFAULT,
                   H5P_DEFAULT),
        H5Dclose, full + ": H5Dcreate2");
  if (!v.empty())
    check(H5Dwrite(ds.get(), mem_type, H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data()),
          full + ": H5Dwrite");
}

template <class T>
void write_fixed(hid_t parent, const std::string& full, const std::string& name,
                 const std::vector<T>& v, hid_t file_type, hid_t mem_type) {
  const hsize_t dims[1] = {hsize_t(v.size())};
  write_shaped(parent, full, name, v, 1, dims, file_type, mem_type);
}

template <class T>
std::vector<T> read_fixed(hid_t parent, const std::string& full, const std::string& name,
                          hid_t mem_type) {
  Id ds(H5Dopen2(parent, name.c_str(), H5P_DEFAULT), H5Dclose, full + ": H5Dopen2");
  Id space(H5Dget_space(ds.get()), H5Sclose, full + ": H5Dget_space");
  const auto n =
      check(H5Sget_simple_extent_npoints(space.get()), full + ": H5Sget_simple_extent_npoints");
  std::vector<T> v(static_cast<size_t>(n));
  if (n > 0)
    check(H5Dread(ds.get(), mem_type, H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data()), full + ": H5Dread");
  return v;
}

}  // namespace

void Group::write_array(const std::string& name, const std::vector<double>& v) {
  write_fixed(id(), join(path_, name), name, v, H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE);
}

void Group::write_array(const std::string& name, const std::vector<uint64_t>& v) {
  write_fixed(id(), join(path_, name), name, v, H5T_STD_U64LE, H5T_NATIVE_UINT64);
}

namespace {

template <class T>
void write_table_of(hid_t parent, const std::string& full, const std::string& name,
                    const std::vector<T>& v, uint64_t columns, hid_t file_type, hid_t mem_type) {
  if (columns == 0 || v.size() % columns != 0)
    throw Error(full + ": " + std::to_string(v.size()) + " values are not rows of " +
                std::to_string(columns));
  const hsize_t dims[2] = {hsize_t(v.size() / columns), hsize_t(columns)};
  write_shaped(parent, full, name, v, 2, dims, file_type, mem_type);
}

}  // namespace

void Group::write_table(const std::string& name, const std::vector<double>& v, uint64_t columns) {
  write_table_of(id(), join(path_, name), name, v, columns, H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE);
}

void Group::write_table(const std::string& name, const std::vector<uint64_t>& v, uint64_t columns) {
  write_table_of(id(), join(path_, name), name, v, columns, H5T_STD_U64LE, H5T_NATIVE_UINT64);
}

void Group::create_row_view(const std::string& name, const Dataset& source, uint64_t row) {
  const std::string full = join(path_, name);
  Id source_space(H5Dget_space(source.id()), H5Sclose, full + ": H5Dget_space");
  const int rank = int(
      check(H5Sget_simple_extent_ndims(source_space.get()), full + ": H5Sget_simple_extent_ndims"));
  const size_t n = static_cast<size_t>(rank);
  std::vector<hsize_t> dims(n), start(n, 0), count(n);
  check(H5Sget_simple_extent_dims(source_space.get(), dims.data(), nullptr),
        full + ": H5Sget_simple_extent_dims");
  // The mapping may name a row beyond the source's extent now: it is read once written.
  dims[0] = std::max<hsize_t>(dims[0], row + 1);
  Id mapped(H5Screate_simple(rank, dims.data(), nullptr), H5Sclose, full + ": H5Screate_simple");
  start[0] = row;
  count[0] = 1;
  for (int k = 1; k < rank; ++k) count[size_t(k)] = dims[size_t(k)];
  check(H5Sselect_hyperslab(mapped.get(), H5S_SELECT_SET, start.data(), nullptr, count.data(),
                            nullptr),
        full + ": H5Sselect_hyperslab");
  const int view_rank = std::max(1, rank - 1);
  std::vector<hsize_t> view_dims(count.begin() + 1, count.end());
  if (view_dims.empty()) view_dims.push_back(1);
  Id view_space(H5Screate_simple(view_rank, view_dims.data(), nullptr), H5Sclose,
                full + ": H5Screate_simple");
  Id dcpl(H5Pcreate(H5P_DATASET_CREATE), H5Pclose, full + ": H5Pcreate");
  // "." is this file: the view lives beside its source.
  check(H5Pset_virtual(dcpl.get(), view_space.get(), ".", source.path().c_str(), mapped.get()),
        full + ": H5Pset_virtual");
  Id type(H5Dget_type(source.id()), H5Tclose, full + ": H5Dget_type");
  Id ds(H5Dcreate2(id(), name.c_str(), type.get(), view_space.get(), H5P_DEFAULT, dcpl.get(),
                   H5P_DEFAULT),
        H5Dclose, full + ": H5Dcreate2 (virtual)");
}

std::vector<double> Group::read_array_double(const std::string& name) const {
  if (!has(name)) throw Error(join(path_, name) + ": no such dataset in the file");
  return read_fixed<double>(id(), join(path_, name), name, H5T_NATIVE_DOUBLE);
}

std::vector<uint64_t> Group::read_array_u64(const std::string& name) const {
  if (!has(name)) throw Error(join(path_, name) + ": no such dataset in the file");
  return read_fixed<uint64_t>(id(), join(path_, name), name, H5T_NATIVE_UINT64);
}

void Group::set_attribute(const std::string& name, const std::string& value) {
  const std::string what = path_ + "@" + name;
  replace_attribute(id(), name, what);
  // A fixed-length string of the text's size: h5py and h5dump read it as plain text.
  Id type(H5Tcopy(H5T_C_S1), H5Tclose, what + ": H5Tcopy");
  check(H5Tset_size(type.get(), std::max<size_t>(1, value.size())), what + ": H5Tset_size");
  check(H5Tset_strpad(type.get(), H5T_STR_NULLPAD), what + ": H5Tset_strpad");
  Id space(H5Screate(H5S_SCALAR), H5Sclose, what + ": H5Screate");
  Id a(H5Acreate2(id(), name.c_str(), type.get(), space.get(), H5P_DEFAULT, H5P_DEFAULT), H5Aclose,
       what + ": H5Acreate2");
  const std::string padded = value.empty() ? std::string(1, '\0') : value;
  check(H5Awrite(a.get(), type.get(), padded.data()), what + ": H5Awrite");
}

void Group::set_attribute(const std::string& name, const std::vector<double>& value) {
  set_numeric(id(), path_ + "@" + name, name, value, H5T_NATIVE_DOUBLE);
}

void Group::set_attribute(const std::string& name, const std::vector<uint64_t>& value) {
  set_numeric(id(), path_ + "@" + name, name, value, H5T_NATIVE_UINT64);
}

bool Group::has_attribute(const std::string& name) const {
  return check(H5Aexists(id(), name.c_str()), path_ + "@" + name + ": H5Aexists") > 0;
}

std::string Group::string_attribute(const std::string& name) const {
  const std::string what = path_ + "@" + name;
  if (check(H5Aexists(id(), name.c_str()), what + ": H5Aexists") == 0)
    throw Error(what + ": no such attribute");
  Id a(H5Aopen(id(), name.c_str(), H5P_DEFAULT), H5Aclose, what + ": H5Aopen");
  Id type(H5Aget_type(a.get()), H5Tclose, what + ": H5Aget_type");
  if (H5Tget_class(type.get()) != H5T_STRING || H5Tis_variable_str(type.get()) > 0)
    throw Error(what + ": not a fixed-length string attribute");
  std::string s(H5Tget_size(type.get()), '\0');
  check(H5Aread(a.get(), type.get(), s.data()), what + ": H5Aread");
  s.resize(s.find('\0') == std::string::npos ? s.size() : s.find('\0'));
  return s;
}

std::vector<double> Group::double_attribute(const std::string& name) const {
  return get_numeric<double>(id(), path_ + "@" + name, name, H5T_NATIVE_DOUBLE);
}

std::vector<uint64_t> Group::u64_attribute(const std::string& name) const {
  return get_numeric<uint64_t>(id(), path_ + "@" + name, name, H5T_NATIVE_UINT64);
}

File::File(Id id, std::string path)
    : id_(std::move(id)),
      path_(std::move(path)),
      root_(Id(H5Gopen2(id_.get(), "/", H5P_DEFAULT), H5Gclose, path_ + ": H5Gopen2 /"), "/") {}

File File::create(const std::string& path) {
  // Dense attribute storage needs the 1.8 file format at least; HDF5 1.8 and later, h5py and
  // ParaView read it.
  Id fcpl(H5Pcreate(H5P_FILE_CREATE), H5Pclose, path + ": H5Pcreate");
  dense_attributes(fcpl.get(), path);
  Id fapl(H5Pcreate(H5P_FILE_ACCESS), H5Pclose, path + ": H5Pcreate");
  check(H5Pset_libver_bounds(fapl.get(), H5F_LIBVER_V18, H5F_LIBVER_LATEST),
        path + ": H5Pset_libver_bounds");
  return File(Id(H5Fcreate(path.c_str(), H5F_ACC_TRUNC, fcpl.get(), fapl.get()), H5Fclose,
                 path + ": H5Fcreate (is the folder writable?)"),
              path);
}

File File::open_read(const std::string& path) {
  return File(Id(H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), H5Fclose,
                 path + ": H5Fopen (missing, or not an HDF5 file?)"),
              path);
}

File File::open_write(const std::string& path) {
  return File(Id(H5Fopen(path.c_str(), H5F_ACC_RDWR, H5P_DEFAULT), H5Fclose,
                 path + ": H5Fopen for writing (missing, read-only, or not an HDF5 file?)"),
              path);
}

void File::flush() { check(H5Fflush(id_.get(), H5F_SCOPE_GLOBAL), path_ + ": H5Fflush"); }

}  // namespace coflux::h5
