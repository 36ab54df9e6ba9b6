#pragma once
// The staggered (MAC) arrangement on the coupling grid: pressure and porosity at cell centres,
// the velocity component along axis a on the faces normal to a. Axis a has n_a + 1 face layers;
// on a periodic axis the last layer is a copy of the first, kept equal by the solver, so every
// stencil can index one layer past a cell without wrapping. Cell (i, j, k) has its lower a-face
// at face index (i, j, k) and its upper one at (i, j, k) + e_a.
#include <array>
#include <cstddef>
#include <vector>

#include "common/grid.hpp"

namespace coflux::fluid::vans {

struct MacLayout {
  std::array<int, 3> n{1, 1, 1};
  std::array<double, 3> h{1, 1, 1};  // spacing, m

  explicit MacLayout(const Grid& g) {
    const auto s = g.spacing();
    for (int a = 0; a < 3; ++a) {
      n[a] = g.n[a];
      h[a] = s[a];
    }
  }
  size_t cells() const { return size_t(n[0]) * n[1] * n[2]; }
  size_t cell(int i, int j, int k) const {
    return size_t(i) + size_t(n[0]) * (j + size_t(n[1]) * k);
  }
  // Face layers along each axis for the faces normal to `a`.
  std::array<int, 3> face_dims(int a) const {
    auto d = n;
    ++d[a];
    return d;
  }
  size_t faces(int a) const {
    const auto d = face_dims(a);
    return size_t(d[0]) * d[1] * d[2];
  }
  size_t face(int a, int i, int j, int k) const {
    const auto d = face_dims(a);
    return size_t(i) + size_t(d[0]) * (j + size_t(d[1]) * k);
  }
  double cell_volume() const { return h[0] * h[1] * h[2]; }
  double face_area(int a) const { return cell_volume() / h[a]; }
};

// A face-centred vector field, one array per axis.
using FaceField = std::array<std::vector<double>, 3>;

inline FaceField make_face_field(const MacLayout& m, double value = 0.0) {
  FaceField f;
  for (int a = 0; a < 3; ++a) f[a].assign(m.faces(a), value);
  return f;
}

}  // namespace coflux::fluid::vans
