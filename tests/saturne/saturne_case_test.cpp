// The mesh saturne_node writes for code_Saturne (saturne_node/solver/saturne_case.hpp) read back as
// a GMSH reader would: element e (1-based) must be the coupling grid's cell e - 1 (its eight
// corners' mean is Grid::centre of that cell), since code_Saturne keeps the element order as its
// global cell numbers and no field is interpolated; every boundary quad must lie on the side its
// group names, with its nodes turning about the outward normal (what code_Saturne's preprocessor
// orients faces by), each side covered once.
#include "saturne_node/solver/saturne_case.hpp"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

namespace coflux::saturne {
namespace {

TEST(SaturneCase, TheMeshsElementsAreTheGridsCellsInItsOrder) {
  Grid g;
  g.lo = {0.01, -0.02, 0.0};
  g.hi = {0.031, 0.001, 0.147};
  g.n = {3, 4, 5};
  const std::string path =
      (std::filesystem::temp_directory_path() / "coflux_saturne_case_test.msh").string();
  write_box_mesh(g, path);

  std::ifstream in(path);
  std::string line;
  std::map<long, Eigen::Vector3d> nodes;
  std::vector<std::vector<long>> hexes;
  std::map<int, std::vector<std::vector<long>>> quads;
  while (std::getline(in, line)) {
    if (line == "$Nodes") {
      std::getline(in, line);
      const long n = std::stol(line);
      for (long i = 0; i < n; ++i) {
        long id;
        Eigen::Vector3d x;
        in >> id >> x.x() >> x.y() >> x.z();
        nodes[id] = x;
      }
    } else if (line == "$Elements") {
      std::getline(in, line);
      const long n = std::stol(line);
      for (long i = 0; i < n; ++i) {
        long id, type, ntags, tag1, tag2;
        in >> id >> type >> ntags >> tag1 >> tag2;
        ASSERT_EQ(ntags, 2);
        std::vector<long> v(type == 5 ? 8 : 4);
        for (auto& x : v) in >> x;
        if (type == 5) {
          ASSERT_EQ(id, long(hexes.size()) + 1) << "cells come first, numbered in order";
          hexes.push_back(v);
        } else {
          ASSERT_EQ(type, 3);
          quads[int(tag1)].push_back(v);
        }
      }
    }
  }
  ASSERT_EQ(nodes.size(), size_t(4 * 5 * 6));
  ASSERT_EQ(hexes.size(), g.cells());
  for (int k = 0; k < g.n[2]; ++k)
    for (int j = 0; j < g.n[1]; ++j)
      for (int i = 0; i < g.n[0]; ++i) {
        Eigen::Vector3d c = Eigen::Vector3d::Zero();
        for (long v : hexes[g.index(i, j, k)]) c += nodes.at(v);
        EXPECT_LT((c / 8 - g.centre(i, j, k)).norm(), 1e-15) << i << " " << j << " " << k;
      }
  const Eigen::Vector3d mid = 0.5 * (g.lo + g.hi);
  for (int side = 0; side < 6; ++side) {
    const int axis = side / 2;
    const double plane = side % 2 ? g.hi[axis] : g.lo[axis];
    const auto& list = quads[side + 1];
    // ny nz faces on an x side, nx nz on a y side, nx ny on a z side.
    EXPECT_EQ(list.size(), side < 2 ? size_t(20) : side < 4 ? size_t(15) : size_t(12)) << side;
    double area = 0;
    for (const auto& q : list) {
      const Eigen::Vector3d a = nodes.at(q[0]), b = nodes.at(q[1]), c = nodes.at(q[2]),
                            d = nodes.at(q[3]);
      for (const auto& x : {a, b, c, d}) EXPECT_NEAR(x[axis], plane, 1e-15);
      const Eigen::Vector3d n = 0.5 * ((c - a).cross(d - b));
      const Eigen::Vector3d centre = 0.25 * (a + b + c + d);
      EXPECT_GT(n.dot(centre - mid), 0.0) << "outward, side " << side;
      area += n.norm();
    }
    const Eigen::Vector3d span = g.hi - g.lo;
    EXPECT_NEAR(area, span[(axis + 1) % 3] * span[(axis + 2) % 3], 1e-15) << side;
  }
  std::filesystem::remove(path);
}

}  // namespace
}  // namespace coflux::saturne
