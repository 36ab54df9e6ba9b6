#pragma once
// The coupling grid (docs/protocol.md): uniform Cartesian cells, cell-centred fields flattened as
// i + nx*(j + ny*k). Its hash travels in every message so that two nodes on different grids are
// refused before the first exchange. A resolved flow without particles may stretch it per axis
// (common/graded_axis.hpp): then `faces` holds each axis's face coordinates, and spacing(),
// centre() and cell_of() (the uniform grid's, which the DEM uses) do not apply.
#include <Eigen/Core>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <vector>

namespace coflux {

inline uint64_t fnv1a(const void* data, size_t n, uint64_t h = 1469598103934665603ull) {
  const auto* p = static_cast<const unsigned char*>(data);
  for (size_t i = 0; i < n; ++i) h = (h ^ p[i]) * 1099511628211ull;
  return h;
}

struct Grid {
  Eigen::Vector3d lo = Eigen::Vector3d::Zero();
  Eigen::Vector3d hi = Eigen::Vector3d::Ones();
  std::array<int, 3> n{1, 1, 1};
  // Empty on a uniform grid; else n[a] + 1 face coordinates per axis, m.
  std::array<std::vector<double>, 3> faces;

  bool stretched() const { return !faces[0].empty(); }

  Eigen::Vector3d spacing() const {
    return {(hi.x() - lo.x()) / n[0], (hi.y() - lo.y()) / n[1], (hi.z() - lo.z()) / n[2]};
  }
  size_t cells() const { return size_t(n[0]) * n[1] * n[2]; }
  double cell_volume() const {
    const auto h = spacing();
    return h.x() * h.y() * h.z();
  }
  size_t index(int i, int j, int k) const {
    return size_t(i) + size_t(n[0]) * (j + size_t(n[1]) * k);
  }
  Eigen::Vector3d centre(int i, int j, int k) const {
    const auto h = spacing();
    return lo + Eigen::Vector3d((i + 0.5) * h.x(), (j + 0.5) * h.y(), (k + 0.5) * h.z());
  }
  bool contains(const Eigen::Vector3d& x) const {
    return (x.array() >= lo.array()).all() && (x.array() < hi.array()).all();
  }
  // Index of the cell holding x; x must be inside (contains(x)).
  size_t cell_of(const Eigen::Vector3d& x) const {
    const auto h = spacing();
    std::array<int, 3> c;
    for (int a = 0; a < 3; ++a)
      c[a] = std::min(n[a] - 1, std::max(0, int(std::floor((x[a] - lo[a]) / h[a]))));
    return index(c[0], c[1], c[2]);
  }
  uint64_t hash() const {
    uint64_t h = fnv1a(lo.data(), 3 * sizeof(double));
    h = fnv1a(hi.data(), 3 * sizeof(double), h);
    h = fnv1a(n.data(), sizeof n, h);
    for (const auto& f : faces)
      if (!f.empty()) h = fnv1a(f.data(), f.size() * sizeof(double), h);
    return h;
  }
};

}  // namespace coflux
