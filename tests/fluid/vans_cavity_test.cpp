// Lid-driven cavity at Re = U L / nu = 100 (2-D: one cell across y), run to steady state, against
// the centreline velocities of Ghia, Ghia & Shin (1982), J. Comput. Phys. 48:387-411, Tables I and
// II (Re = 100 columns; their 129 x 129 multigrid solution). Our 32 x 32 cells with the van Leer
// scheme, the multigrid pressure path and the quadratic wall closure must match within 2% of the
// lid velocity at every tabulated point (Ghia's own grid error is below 1% at Re = 100).
#include <gtest/gtest.h>

#include <cmath>

#include "fluid_node/solver/models/vans/vans_solver.hpp"
#include "tests/fluid/vans_scene.hpp"

namespace coflux::fluid::vans {
namespace {

// Table I: u along the vertical centreline x = 0.5, (y, u).
constexpr double kGhiaU[][2] = {{1.0000, 1.00000},  {0.9766, 0.84123},  {0.9688, 0.78871},
                                {0.9609, 0.73722},  {0.9531, 0.68717},  {0.8516, 0.23151},
                                {0.7344, 0.00332},  {0.6172, -0.13641}, {0.5000, -0.20581},
                                {0.4531, -0.21090}, {0.2813, -0.15662}, {0.1719, -0.10150},
                                {0.1016, -0.06434}, {0.0703, -0.04775}, {0.0625, -0.04192},
                                {0.0547, -0.03717}, {0.0000, 0.00000}};
// Table II: v along the horizontal centreline y = 0.5, (x, v).
constexpr double kGhiaV[][2] = {{1.0000, 0.00000},  {0.9688, -0.05906}, {0.9609, -0.07391},
                                {0.9531, -0.08864}, {0.9453, -0.10313}, {0.9063, -0.16914},
                                {0.8594, -0.22445}, {0.8047, -0.24533}, {0.5000, 0.05454},
                                {0.2344, 0.17527},  {0.2266, 0.17507},  {0.1563, 0.16077},
                                {0.0938, 0.12317},  {0.0781, 0.10890},  {0.0703, 0.10091},
                                {0.0625, 0.09233},  {0.0000, 0.00000}};

// Linear interpolation in a sampled profile (positions increasing), held at the ends.
double sample(const std::vector<double>& x, const std::vector<double>& f, double at) {
  if (at <= x.front()) return f.front();
  if (at >= x.back()) return f.back();
  size_t i = 1;
  while (x[i] < at) ++i;
  const double w = (at - x[i - 1]) / (x[i] - x[i - 1]);
  return (1 - w) * f[i - 1] + w * f[i];
}

TEST(VansCavity, Re100CentrelinesMatchGhiaWithinTwoPercent) {
  // 32 x 32 keeps the test at a few seconds; 48 x 48 and 64 x 64 were measured at 0.78% and
  // 0.83% largest deviation, this grid at 0.76%: the figure is set by the comparison, not by h.
  constexpr int n = 32;
  test::VansScene sc;
  sc.hi = "[1.0, 0.05, 1.0]";
  sc.cells = "[" + std::to_string(n) + ", 1, " + std::to_string(n) + "]";
  sc.interval = 0.5;
  // rho = 1000, mu = 10 Pa s: nu = 0.01 m^2/s, lid 1 m/s, Re = 100 (the "x, z" plane is Ghia's "x,
  // y").
  sc.fluid = {"effects = [\"advection\", \"viscosity\"]", "wall_velocity_z_hi = [1.0, 0.0, 0.0]",
              "pressure_solver = \"multigrid\"", "cfl = 0.9"};
  sc.viscosity = 10.0;
  VansSolver solver(sc.build("cavity"));
  // Run until the largest velocity change is below 1e-4 lid velocities per unit time (steady for
  // the 2% comparison), at most 30 time units L/U.
  std::vector<double> u, gp, previous;
  double change = 1.0;
  for (int step = 0; step < 60 && change > 1e-4; ++step) {
    solver.advance(0.5, {}, Eigen::Vector3d::Zero());
    previous = u;
    solver.fields(u, gp);
    if (!previous.empty()) {
      change = 0.0;
      for (size_t i = 0; i < u.size(); ++i)
        change = std::max(change, std::abs(u[i] - previous[i]) / 0.5);
    }
  }
  std::printf("t = %.1f, change %.2e\n", solver.state().time, change);
  ASSERT_LT(change, 1e-4) << "not steady";
  EXPECT_LT(solver.max_relative_divergence(), 1e-9);

  const auto& st = solver.state();
  const double h = 1.0 / n;
  // u_x on the x-faces at x = 0.5 (face column n/2), cell centres in z, plus the wall values.
  std::vector<double> z{0.0}, ux{0.0};
  for (int k = 0; k < n; ++k) {
    z.push_back((k + 0.5) * h);
    ux.push_back(st.u[0][st.mac.face(0, n / 2, 0, k)]);
  }
  z.push_back(1.0);
  ux.push_back(1.0);
  // u_z on the z-faces at z = 0.5 (face row n/2), cell centres in x, plus the wall values.
  std::vector<double> x{0.0}, uz{0.0};
  for (int i = 0; i < n; ++i) {
    x.push_back((i + 0.5) * h);
    uz.push_back(st.u[2][st.mac.face(2, i, 0, n / 2)]);
  }
  x.push_back(1.0);
  uz.push_back(0.0);
  double worst = 0.0;
  for (const auto& p : kGhiaU) {
    const double got = sample(z, ux, p[0]);
    worst = std::max(worst, std::abs(got - p[1]));
    EXPECT_NEAR(got, p[1], 0.02) << "u at y = " << p[0];
  }
  for (const auto& p : kGhiaV) {
    const double got = sample(x, uz, p[0]);
    worst = std::max(worst, std::abs(got - p[1]));
    EXPECT_NEAR(got, p[1], 0.02) << "v at x = " << p[0];
  }
  std::printf("cavity Re 100, %dx%d: largest deviation from Ghia %.4f of the lid velocity\n", n, n,
              worst);
}

}  // namespace
}  // namespace coflux::fluid::vans
