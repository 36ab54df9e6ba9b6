// The HDF5 wrapper (common/h5/) on real files: what is written reads back bit for bit, rows grow
// one at a time, large rows are compressed and small ones are not, every misuse fails with a
// message naming the object, and a writer killed between two flushes leaves a file that reads up
// to its last flushed row.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <limits>

#include "common/h5/dataset.hpp"
#include "common/h5/file.hpp"

namespace coflux::h5 {
namespace {

std::string temp_path(const std::string& name) {
  return (std::filesystem::temp_directory_path() /
          ("coflux-h5-" + name + "-" + std::to_string(::getpid()) + ".h5"))
      .string();
}

int filters_of(const std::string& file, const std::string& path) {
  File f = File::open_read(file);
  Id ds(H5Dopen2(f.root().id(), path.c_str(), H5P_DEFAULT), H5Dclose, path);
  Id plist(H5Dget_create_plist(ds.get()), H5Pclose, path);
  return H5Pget_nfilters(plist.get());
}

uint64_t storage_bytes(const std::string& file, const std::string& path) {
  File f = File::open_read(file);
  Id ds(H5Dopen2(f.root().id(), path.c_str(), H5P_DEFAULT), H5Dclose, path);
  return H5Dget_storage_size(ds.get());
}

TEST(H5Wrapper, PiecesOfARowThatHoldOnlyTheEmptyValueAreNotWrittenAndReadBackAsIt) {
  // A bed's porosity in the bottom fifth of a 20,000-cell column: the water above (and the
  // -0.0, which is not the empty value's bits) must come back exactly, for the bottom's bytes only.
  const std::string path = temp_path("empty-pieces");
  const uint64_t cells = 20000;
  std::vector<double> bed(cells, 1.0), none(cells, 1.0), moved(cells, 1.0);
  for (uint64_t c = 0; c < cells / 5; ++c) bed[c] = 0.4 + 1e-6 * double(c);
  bed[cells - 1] = -0.0;
  for (uint64_t c = cells / 2; c < cells / 2 + 10; ++c) moved[c] = 0.5;
  {
    File f = File::create(path);
    Dataset d = f.root().create_rows_double("porosity", {cells}, Compression::none, 1.0);
    Dataset full = f.root().create_rows_double("whole", {cells}, Compression::none);
    d.append(bed);
    d.append(none);
    full.append(bed);
    full.append(none);
    f.flush();
  }
  const uint64_t sparse = storage_bytes(path, "porosity"), whole = storage_bytes(path, "whole");
  EXPECT_EQ(whole, 2 * cells * sizeof(double));
  // The bed's 4,000 cells lie in the first 4,096-cell piece, the -0.0 in the last; the empty row
  // and the 14,000 cells of water between take nothing.
  EXPECT_EQ(sparse, 2 * 4096 * sizeof(double));
  {
    // Reopened, as a resumed run's record is: the empty value comes from the file.
    File f = File::open_write(path);
    Dataset d = f.root().open_dataset("porosity");
    d.truncate(1);
    d.append(moved);
    f.flush();
  }
  File f = File::open_read(path);
  const Dataset d = f.root().open_dataset("porosity");
  ASSERT_EQ(d.rows(), 2u);
  std::vector<double> back;
  d.read_row(0, back);
  EXPECT_EQ(std::memcmp(back.data(), bed.data(), cells * sizeof(double)), 0);
  EXPECT_TRUE(std::signbit(back[cells - 1]));
  d.read_row(1, back);
  EXPECT_EQ(back, moved);
}

TEST(H5Wrapper, RowsAndAttributesReadBackBitForBit) {
  const std::string path = temp_path("roundtrip");
  // Values whose last bits matter: a lossy or converting path would change them.
  const std::vector<double> row0{0.1,   -1.0 / 3.0, std::numeric_limits<double>::denorm_min(),
                                 1e308, -0.0,       6.02214076e23};
  const std::vector<double> row1{std::nextafter(1.0, 2.0), 2.0, 3.0, 4.0, 5.0, 6.0};
  {
    File f = File::create(path);
    f.root().set_attribute("text", std::string("line one\nline two = \"quoted\""));
    f.root().set_attribute("empty", std::string());
    Group g = f.root().create_group("grid");
    g.set_attribute("lo", std::vector<double>{0.0, -0.5, 1.0 / 7.0});
    g.set_attribute("cells", std::vector<uint64_t>{5, 5, 18446744073709551615ull});
    Dataset d = g.create_rows_double("v", {2, 3});
    EXPECT_EQ(d.rows(), 0u);
    d.append(row0);
    d.append(row1);
    Dataset u = g.create_rows_u64("step", {});
    for (uint64_t k = 0; k < 10; ++k) u.append(uint64_t(k * 1000003u));
    f.flush();
  }
  File f = File::open_read(path);
  EXPECT_EQ(f.root().string_attribute("text"), "line one\nline two = \"quoted\"");
  EXPECT_EQ(f.root().string_attribute("empty"), "");
  Group g = f.root().open_group("grid");
  EXPECT_EQ(g.double_attribute("lo"), (std::vector<double>{0.0, -0.5, 1.0 / 7.0}));
  EXPECT_EQ(g.u64_attribute("cells"), (std::vector<uint64_t>{5, 5, 18446744073709551615ull}));
  const Dataset d = g.open_dataset("v");
  EXPECT_EQ(d.rows(), 2u);
  EXPECT_EQ(d.row_shape(), (std::vector<uint64_t>{2, 3}));
  std::vector<double> got;
  d.read_row(0, got);
  ASSERT_EQ(got.size(), row0.size());
  EXPECT_EQ(std::memcmp(got.data(), row0.data(), row0.size() * sizeof(double)), 0);
  d.read_row(1, got);
  EXPECT_EQ(got, row1);
  const auto steps = g.open_dataset("step").read_all_u64();
  ASSERT_EQ(steps.size(), 10u);
  for (uint64_t k = 0; k < 10; ++k) EXPECT_EQ(steps[k], uint64_t(k * 1000003u));
  std::filesystem::remove(path);
}

TEST(H5Wrapper, LargeRowsAreCompressedAndCompressWell) {
  const std::string path = temp_path("compress");
  const size_t cells = 20000;
  {
    File f = File::create(path);
    Dataset big = f.root().create_rows_double("field", {cells, 3});
    Dataset small = f.root().create_rows_double("scalar", {});
    Dataset raw = f.root().create_rows_double("raw", {cells, 3}, Compression::none);
    // A hydrostatic pressure gradient: the same value in every cell, as the reservoir sends.
    std::vector<double> row(3 * cells);
    for (size_t c = 0; c < cells; ++c) row[3 * c + 2] = -9810.0;
    for (int k = 0; k < 20; ++k) {
      big.append(row);
      small.append(double(k));
      if (k < 2) raw.append(row);
    }
    f.flush();
  }
  EXPECT_EQ(filters_of(path, "field"), 2);   // shuffle + deflate
  EXPECT_EQ(filters_of(path, "scalar"), 0);  // a few bytes a row: not worth a filter
  EXPECT_EQ(filters_of(path, "raw"), 0);     // asked for none
  // 20 rows of 480 kB of one repeated value: deflate must get that far below 1% of its size; the
  // two raw rows are all of their 960 kB.
  const auto raw_bytes = 2 * 3 * cells * sizeof(double);
  EXPECT_GT(std::filesystem::file_size(path), raw_bytes);
  EXPECT_LT(std::filesystem::file_size(path), raw_bytes + 20 * 3 * cells * sizeof(double) / 100);
  std::filesystem::remove(path);
}

TEST(H5Wrapper, MisuseFailsNamingTheObject) {
  const std::string path = temp_path("misuse");
  File f = File::create(path);
  Dataset d = f.root().create_group("fields").create_rows_double("velocity", {4, 3});
  try {
    d.append(std::vector<double>(11, 0.0));
    FAIL() << "a short row was accepted";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("/fields/velocity: a row has 12 values, got 11"),
              std::string::npos)
        << e.what();
  }
  std::vector<double> out;
  EXPECT_THROW(d.read_row(0, out), Error);
  try {
    f.root().open_group("fields").open_dataset("pressure");
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("/fields/pressure: no such dataset"), std::string::npos)
        << e.what();
  }
  EXPECT_THROW(f.root().string_attribute("missing"), Error);
  try {
    File::open_read("/nonexistent/dir/run.h5");
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/dir/run.h5"), std::string::npos);
  }
  std::filesystem::remove(path);
}

TEST(H5Wrapper, WriterKilledAfterAFlushLeavesEveryFlushedRowReadable) {
  const std::string path = temp_path("killed");
  constexpr int kRows = 50;
  const pid_t child = ::fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    File f = File::create(path);
    Dataset field = f.root().create_rows_double("field", {1000, 3});
    Dataset step = f.root().create_rows_u64("step", {});
    for (int k = 0; k < kRows; ++k) {
      field.append(std::vector<double>(3000, double(k)));
      step.append(uint64_t(k));
      f.flush();
    }
    // Unflushed changes after the last flush, then death without closing the file.
    field.append(std::vector<double>(3000, -1.0));
    ::raise(SIGKILL);
  }
  int status = 0;
  ASSERT_EQ(::waitpid(child, &status, 0), child);
  ASSERT_TRUE(WIFSIGNALED(status));
  File f = File::open_read(path);
  const Dataset step = f.root().open_dataset("step");
  ASSERT_EQ(step.rows(), uint64_t(kRows));
  const Dataset field = f.root().open_dataset("field");
  ASSERT_GE(field.rows(), uint64_t(kRows));
  std::vector<double> row;
  for (uint64_t k = 0; k < uint64_t(kRows); ++k) {
    field.read_row(k, row);
    EXPECT_EQ(row[0], double(k));
    EXPECT_EQ(row[2999], double(k));
  }
  std::filesystem::remove(path);
}

TEST(H5Wrapper, RowCanBeReplacedInPlace) {
  const std::string path = temp_path("replace");
  {
    File f = File::create(path);
    Dataset d = f.root().create_rows_double("x", {2});
    d.append(std::vector<double>{1, 2});
    d.append(std::vector<double>{3, 4});
  }
  {
    File f = File::open_write(path);
    f.root().open_dataset("x").write_row(1, {5, 6});
  }
  File f = File::open_read(path);
  EXPECT_EQ(f.root().open_dataset("x").read_all_double(), (std::vector<double>{1, 2, 5, 6}));
  std::filesystem::remove(path);
}

}  // namespace
}  // namespace coflux::h5
