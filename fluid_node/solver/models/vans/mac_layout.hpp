#pragma once
// The staggered (MAC) arrangement on the coupling grid: pressure and porosity at cell centres,
// the velocity component along axis a on the faces normal to a. Axis a has n_a + 1 face layers;
// on a periodic axis the last layer is a copy of the first, kept equal by the solver, so every
// stencil can index one layer past a cell without wrapping. Cell (i, j, k) has its lower a-face
// at face index (i, j, k) and its upper one at (i, j, k) + e_a.
#include <algorithm>
#include <array>
#include <cstddef>
#include <vector>

#include "common/grid.hpp"

namespace coflux::fluid::vans {

struct MacLayout {
  std::array<int, 3> n{1, 1, 1};
  // Per axis: the width of each cell (n[a]), the coordinate of each face and of each centre from
  // the domain's lower corner, and at each face the distance from the centre below to the centre
  // above (n[a] + 1; at the end faces that across a periodic boundary, the mean width of the two
  // end cells: a wall or outlet face is half a cell from its centre, which its code says). On a
  // uniform grid every width is the spacing h.
  std::array<std::vector<double>, 3> width, face_x, centre_x, centre_gap;
  bool uniform = true;

  explicit MacLayout(const Grid& g) {
    const auto s = g.spacing();
    uniform = !g.stretched();
    for (int a = 0; a < 3; ++a) {
      n[a] = g.n[a];
      auto& w = width[a];
      auto& f = face_x[a];
      f.resize(size_t(n[a]) + 1);
      w.resize(size_t(n[a]));
      for (int i = 0; i <= n[a]; ++i)
        f[size_t(i)] = uniform ? i * s[a] : g.faces[size_t(a)][size_t(i)] - g.lo[a];
      for (int i = 0; i < n[a]; ++i)
        w[size_t(i)] = uniform ? s[a] : f[size_t(i) + 1] - f[size_t(i)];
      centre_x[a].resize(size_t(n[a]));
      for (int i = 0; i < n[a]; ++i)
        centre_x[a][size_t(i)] =
            uniform ? (i + 0.5) * s[a] : 0.5 * (f[size_t(i)] + f[size_t(i) + 1]);
      auto& d = centre_gap[a];
      d.resize(size_t(n[a]) + 1);
      for (int i = 1; i < n[a]; ++i) d[size_t(i)] = 0.5 * (w[size_t(i) - 1] + w[size_t(i)]);
      d.front() = d.back() = 0.5 * (w.front() + w.back());  // exactly h when uniform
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
  double h(int a, int i) const { return width[a][size_t(i)]; }
  double cell_volume(int i, int j, int k) const { return h(0, i) * h(1, j) * h(2, k); }
  double cell_volume(const std::array<int, 3>& p) const { return cell_volume(p[0], p[1], p[2]); }
  double volume(size_t c) const {
    const int i = int(c % size_t(n[0])), j = int(c / size_t(n[0]) % size_t(n[1]));
    return cell_volume(i, j, int(c / (size_t(n[0]) * size_t(n[1]))));
  }
  // The cell volume of a uniform grid (the particle coupling's; it refuses stretched grids).
  double uniform_cell_volume() const { return spacing(0) * spacing(1) * spacing(2); }
  double domain_volume() const {
    return uniform ? uniform_cell_volume() * double(cells())
                   : face_x[0].back() * face_x[1].back() * face_x[2].back();
  }
  // Area of the a-face at face-grid index p (the widths of its cell along the other two axes).
  // The uniform grid's is written as it always was (V / h_a), so that its arithmetic is unchanged.
  double face_area(int a, const std::array<int, 3>& p) const {
    if (uniform) return uniform_cell_volume() / spacing(a);
    const int b = (a + 1) % 3, c = (a + 2) % 3;
    return h(b, p[b]) * h(c, p[c]);
  }
  // The pressure matrix's coefficient of an interior a-face: its area over the centres' distance.
  double area_over_gap(int a, const std::array<int, 3>& p) const {
    return face_area(a, p) / gap(a, p[a]);
  }
  // Length along a of the momentum control volume of the a-face at index i (centre to centre).
  double gap(int a, int i) const { return centre_gap[a][size_t(i)]; }
  // Position of the centre of the a-face at p from the domain's lower corner.
  std::array<double, 3> face_position(int a, const std::array<int, 3>& p) const {
    std::array<double, 3> x{};
    for (int b = 0; b < 3; ++b) x[b] = b == a ? face_x[b][size_t(p[b])] : centre_x[b][size_t(p[b])];
    return x;
  }
  double min_width(int a) const { return *std::min_element(width[a].begin(), width[a].end()); }
  // The uniform spacing, for the code that needs one (it refuses stretched grids).
  double spacing(int a) const { return width[a].front(); }
};

// A face-centred vector field, one array per axis.
using FaceField = std::array<std::vector<double>, 3>;

inline FaceField make_face_field(const MacLayout& m, double value = 0.0) {
  FaceField f;
  for (int a = 0; a < 3; ++a) f[a].assign(m.faces(a), value);
  return f;
}

}  // namespace coflux::fluid::vans
