// The column's cut on the coupling grid (common/column_cells.hpp). A bed's pressure drop is its
// weight over the area the fluid has, so the open shares must add up to the column's true area
// pi R^2 whatever the resolution, no share may exceed the cell, and every masked sliver must land
// in open cells of the same layer with fractions summing to one (else solid volume is lost).
#include "common/column_cells.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>

namespace coflux {
namespace {

struct Case {
  int n;          // cells across the domain
  double width;   // domain width, m
  double radius;  // m
  bool room;      // the staircase has room for every sliver: the open area is exactly pi R^2
};

TEST(ColumnCells, SharesAddUpToTheTrueAreaAtEveryResolution) {
  // The paper's two columns at the scenes' grids, and odd, even and off-centre cuts.
  for (const Case& c :
       {Case{9, 0.0423, 0.02115, true}, Case{18, 0.0423, 0.02115, true},
        Case{20, 0.097, 0.0485, true}, Case{41, 0.097, 0.0485, false}, Case{12, 0.05, 0.0246, true},
        Case{16, 0.04, 0.02, true}, Case{7, 0.03, 0.0149, false}}) {
    Grid g;
    g.hi = Eigen::Vector3d(c.width, c.width, 0.01);
    g.n = {c.n, c.n, 2};
    const double cx = 0.5 * c.width, cy = 0.5 * c.width;
    const ColumnCells cut(g, cx, cy, c.radius);
    const double area = std::numbers::pi * c.radius * c.radius;
    // The areas are exact to round-off; what no open cell had room for is accounted for.
    EXPECT_NEAR((cut.open_area() + cut.unplaced_area()) / area, 1.0, 1e-12) << c.n;
    std::printf("%2d cells across R = %.4g m: open area / pi R^2 = %.6f\n", c.n, c.radius,
                cut.open_area() / area);
    if (c.room) {
      EXPECT_NEAR(cut.open_area() / area, 1.0, 1e-12) << c.n;
    }
    // Without room the loss is the staircase's own shortfall near the wall: a few per cent at
    // worst, against the 4 to 8 % of the staircase itself.
    EXPECT_GT(cut.open_area() / area, 0.97) << c.n;
    const size_t layer = size_t(c.n) * size_t(c.n);
    const double h2 = (c.width / c.n) * (c.width / c.n);
    double summed = 0.0;
    for (size_t cell = 0; cell < g.cells(); ++cell) {
      if (cut.open(cell)) {
        EXPECT_GT(cut.open_share(cell), 0.0) << cell;
        EXPECT_LE(cut.open_share(cell), 1.0 + 1e-15) << cell;
        if (cell < layer) summed += cut.open_share(cell) * h2;
        continue;
      }
      EXPECT_EQ(cut.open_share(cell), 0.0);
      double fractions = 0.0;
      cut.for_each_spill(cell, [&](size_t to, double f) {
        EXPECT_TRUE(cut.open(to));
        EXPECT_EQ(to / layer, cell / layer) << "a sliver left its layer";
        fractions += f;
      });
      EXPECT_NEAR(fractions, 1.0, 1e-12) << "masked cell " << cell;
    }
    EXPECT_NEAR(summed, cut.open_area(), 1e-12 * area);
  }
}

TEST(ColumnCells, RectangleAreaMatchesClosedForms) {
  const double r = 1.0;
  // The whole disc, a quarter of it, and a rectangle inside it.
  EXPECT_NEAR(ColumnCells::circle_rectangle_area(0, 0, r, -2, 2, -2, 2), std::numbers::pi, 1e-14);
  EXPECT_NEAR(ColumnCells::circle_rectangle_area(0, 0, r, 0, 2, 0, 2), std::numbers::pi / 4, 1e-14);
  EXPECT_DOUBLE_EQ(ColumnCells::circle_rectangle_area(0, 0, r, -0.5, 0.5, -0.5, 0.5), 1.0);
  // A circular segment: the part of the unit disc above y = 0.5 is acos(0.5) - 0.5 sqrt(0.75).
  EXPECT_NEAR(ColumnCells::circle_rectangle_area(0, 0, r, -2, 2, 0.5, 2),
              std::acos(0.5) - 0.5 * std::sqrt(0.75), 1e-14);
  EXPECT_EQ(ColumnCells::circle_rectangle_area(0, 0, r, 1.5, 2, -2, 2), 0.0);
}

}  // namespace
}  // namespace coflux
