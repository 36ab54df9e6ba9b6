#pragma once
// What a test can say about a PNG without decoding it: the signature, the IHDR chunk's size and
// the file's length.
#include <gtest/gtest.h>

#include <cstdint>
#include <fstream>
#include <string>

namespace coflux::test {

struct PngInfo {
  bool valid = false;  // signature and an IHDR first
  uint32_t width = 0, height = 0;
  uint64_t bytes = 0;
};

inline PngInfo png_info(const std::string& path) {
  PngInfo info;
  std::ifstream f(path, std::ios::binary);
  if (!f) return info;
  unsigned char h[24] = {};
  f.read(reinterpret_cast<char*>(h), sizeof h);
  if (f.gcount() != sizeof h) return info;
  static const unsigned char sig[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
  for (int i = 0; i < 8; ++i)
    if (h[i] != sig[i]) return info;
  if (std::string(reinterpret_cast<char*>(h + 12), 4) != "IHDR") return info;
  auto be32 = [&](int o) {
    return uint32_t(h[o]) << 24 | uint32_t(h[o + 1]) << 16 | uint32_t(h[o + 2]) << 8 | h[o + 3];
  };
  info.width = be32(16);
  info.height = be32(20);
  f.seekg(0, std::ios::end);
  info.bytes = uint64_t(f.tellg());
  info.valid = true;
  return info;
}

// A plot with axes, ticks, labels and a curve: at least 400 x 300 pixels, at most a poster, and
// more bytes than an empty canvas of that size compresses to (a blank 880 x 550 PNG is ~5 kB).
inline ::testing::AssertionResult is_sensible_plot(const std::string& path) {
  const auto p = png_info(path);
  if (!p.valid) return ::testing::AssertionFailure() << path << " is not a PNG";
  if (p.width < 400 || p.height < 300 || p.width > 4000 || p.height > 4000)
    return ::testing::AssertionFailure() << path << " is " << p.width << " x " << p.height;
  if (p.bytes < 15000)
    return ::testing::AssertionFailure() << path << " has only " << p.bytes << " bytes";
  return ::testing::AssertionSuccess();
}

}  // namespace coflux::test
