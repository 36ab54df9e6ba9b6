#pragma once
// A small RAII wrapper over the HDF5 C API, enough for the run record (coupler/recorder.hpp) and
// its replay: files, groups, string and numeric attributes, and extendible datasets. Every HDF5
// call's return code is checked; a failure throws h5::Error naming the call and the object.
// HDF5's own error stack printing is switched off so the message says it once.
#include <hdf5.h>

#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace coflux::h5 {

class Error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// One HDF5 identifier with the function that closes it; movable, not copyable.
class Id {
 public:
  using Closer = herr_t (*)(hid_t);
  Id() = default;
  Id(hid_t id, Closer close, const std::string& what);  // throws if id < 0
  ~Id() { reset(); }
  Id(Id&& o) noexcept : id_(o.id_), close_(o.close_) { o.id_ = -1; }
  Id& operator=(Id&& o) noexcept;
  Id(const Id&) = delete;
  Id& operator=(const Id&) = delete;
  hid_t get() const { return id_; }
  bool valid() const { return id_ >= 0; }
  void reset();

 private:
  hid_t id_ = -1;
  Closer close_ = nullptr;
};

// Throws Error("what: HDF5 call failed") when rc < 0; returns rc otherwise.
int64_t check(int64_t rc, const std::string& what);

class Dataset;

// Whether a large-row dataset is deflate-compressed (with the shuffle filter, which helps doubles
// compress) or stored as it is.
enum class Compression { deflate, none };

// A group (the file's root included): children, attributes.
class Group {
 public:
  Group(Id id, std::string path) : id_(std::move(id)), path_(std::move(path)) {}
  const std::string& path() const { return path_; }
  hid_t id() const { return id_.get(); }

  Group create_group(const std::string& name);
  Group open_group(const std::string& name) const;
  bool has(const std::string& name) const;

  // An extendible dataset of `row_shape` rows (e.g. {cells, 3}), zero rows at first, chunked;
  // rows of 4 KiB and more are one row a chunk, compressed unless told otherwise.
  //
  // With an `empty` value (a field that is mostly one value: porosity 1 where there are no
  // particles, zero force), a large row is cut into chunks of about 32 KiB along its first
  // dimension and a chunk that holds only `empty` (bit for bit) is never written: HDF5 reads it
  // back as the dataset's fill value, `empty`, so every reader (h5py, ParaView) sees the whole
  // row, and the empty water above a bed costs neither bytes nor compression time.
  Dataset create_rows_double(const std::string& name, const std::vector<uint64_t>& row_shape,
                             Compression compression = Compression::deflate,
                             std::optional<double> empty = std::nullopt);
  // As create_rows_double, stored and written in single precision (the particle snapshots).
  Dataset create_rows_float(const std::string& name, const std::vector<uint64_t>& row_shape,
                            Compression compression = Compression::deflate,
                            std::optional<double> empty = std::nullopt);
  Dataset create_rows_u64(const std::string& name, const std::vector<uint64_t>& row_shape);
  Dataset open_dataset(const std::string& name) const;

  // A fixed one-dimensional array of any length, zero included (checkpoints: one value per
  // particle, face or pair); contiguous, so writing one costs no compression time.
  void write_array(const std::string& name, const std::vector<double>& v);
  void write_array(const std::string& name, const std::vector<uint64_t>& v);
  // A fixed two-dimensional table of `v.size() / columns` rows (the record's mesh for XDMF
  // readers that take whole datasets: points, hexahedra).
  void write_table(const std::string& name, const std::vector<double>& v, uint64_t columns);
  void write_table(const std::string& name, const std::vector<uint64_t>& v, uint64_t columns);
  // A virtual dataset of the shape of one row of `source`, reading row `row` of it: the row seen
  // as a dataset of its own, for readers that cannot select a hyperslab, without a copy. The row
  // need not be written yet.
  void create_row_view(const std::string& name, const Dataset& source, uint64_t row);
  std::vector<double> read_array_double(const std::string& name) const;
  std::vector<uint64_t> read_array_u64(const std::string& name) const;

  void set_attribute(const std::string& name, const std::string& value);
  void set_attribute(const std::string& name, const std::vector<double>& value);
  void set_attribute(const std::string& name, const std::vector<uint64_t>& value);
  bool has_attribute(const std::string& name) const;
  std::string string_attribute(const std::string& name) const;
  std::vector<double> double_attribute(const std::string& name) const;
  std::vector<uint64_t> u64_attribute(const std::string& name) const;

 private:
  Id id_;
  std::string path_;
};

class File {
 public:
  // Truncates an existing file.
  static File create(const std::string& path);
  static File open_read(const std::string& path);
  static File open_write(const std::string& path);  // an existing file, to change it in place

  Group& root() { return root_; }
  const Group& root() const { return root_; }
  const std::string& path() const { return path_; }
  // Writes every cached change to disk, so that a process killed afterwards leaves a readable
  // file with everything written so far.
  void flush();

 private:
  File(Id id, std::string path);
  Id id_;
  std::string path_;
  Group root_;
};

}  // namespace coflux::h5
