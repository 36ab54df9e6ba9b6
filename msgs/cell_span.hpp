#pragma once
// Private to msgs/: the per-cell arrays cross the bus as a span of cells (coflux.idl).
// ParticleFields sends the span of cells that hold particles. The trimming is exact: a cell is
// left out only if every array holds its empty value bit for bit (porosity 1.0, +0.0 elsewhere),
// so the receiver's expanded sample is the sender's, and a NaN or any stray value keeps its cell
// in the span for validation to see. FluidFields sends the span the DEM asked for (FieldRequest).
#include <bit>
#include <cstdint>
#include <string>
#include <vector>

namespace coflux::msgs::wire {

struct CellSpan {
  uint32_t first = 0;
  uint32_t count = 0;
};

// An array of `per` values per cell, and the bit pattern of a cell that holds no particle.
struct SpanArray {
  const std::vector<double>* values;
  unsigned per;
  double empty;
};

inline bool empty_cell(const SpanArray* arrays, size_t n, size_t c) {
  for (size_t a = 0; a < n; ++a) {
    const auto& v = *arrays[a].values;
    if (v.empty()) continue;  // left out by the scheme
    for (unsigned i = 0; i < arrays[a].per; ++i)
      if (std::bit_cast<uint64_t>(v[arrays[a].per * c + i]) !=
          std::bit_cast<uint64_t>(arrays[a].empty))
        return false;
  }
  return true;
}

// The smallest span outside which every cell is empty; at least one cell (when there are cells).
// An array whose length is not `per` values for each of `cells` goes whole (span of all cells),
// so a malformed sample reaches the receiver's validation as it was sent.
inline CellSpan occupied_span(const SpanArray* arrays, size_t n, uint32_t cells) {
  for (size_t a = 0; a < n; ++a) {
    const auto& v = *arrays[a].values;
    if (!v.empty() && v.size() != size_t{arrays[a].per} * cells) return {0, cells};
  }
  if (cells == 0) return {0, 0};
  uint32_t lo = 0, hi = cells;
  while (lo + 1 < hi && empty_cell(arrays, n, lo)) ++lo;
  while (hi - 1 > lo && empty_cell(arrays, n, hi - 1)) --hi;
  return {lo, hi - lo};
}

inline std::string span_outside(CellSpan s, uint32_t cells) {
  return "cell span [" + std::to_string(s.first) + ", " +
         std::to_string(uint64_t{s.first} + s.count) + ") is not inside the " +
         std::to_string(cells) + " cells";
}

// The whole-grid array from the span of it the wire carried; "" or why it cannot be laid out.
inline std::string expand(const double* span, uint32_t length, CellSpan s, uint32_t cells,
                          unsigned per, double empty, std::vector<double>& out) {
  if (length == 0) {
    out.clear();  // left out
    return {};
  }
  if (length != size_t{per} * s.count)
    return std::to_string(length) + " values for a span of " + std::to_string(s.count) +
           " cells of " + std::to_string(per);
  out.assign(size_t{per} * cells, empty);
  std::copy(span, span + length, out.begin() + std::ptrdiff_t{per} * s.first);
  return {};
}

}  // namespace coflux::msgs::wire
