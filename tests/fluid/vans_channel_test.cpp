// Plane Poiseuille flow: a channel between two no-slip walls (z = 0 and z = H), periodic along
// the flow (x), driven by a uniform body force G (the mean pressure gradient), started from rest.
//   steady:   u(z) = G z (H - z) / (2 mu)
//   start-up: u(z, t) = steady - sum_{n odd} 4 G H^2 / (mu pi^3 n^3) sin(n pi z / H) exp(-n^2 pi^2
//   nu t / H^2)
// The start-up flow is followed from nu t / H^2 = 0.02 (set as the initial state, so the
// unresolvable instant of the start is not part of the measure) to 0.1 (half developed): its
// truncation errors in space (the Laplacian on the higher modes) and time (explicit Euler with
// dt ~ h^2) are both O(h^2), so the L2 error must fall by 4x per halving of h. The steady profile
// is a parabola, which the quadratic wall closure and the 3-point Laplacian reproduce exactly.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <string>

#include "fluid_node/solver/models/vans/vans_solver.hpp"
#include "tests/fluid/vans_scene.hpp"

namespace coflux::fluid::vans {
namespace {

constexpr double kH = 0.01;   // m, channel height
constexpr double kMu = 1e-3;  // Pa s (water)
constexpr double kNu = 1e-6;  // m^2/s
constexpr double kG = 0.8;    // N/m^3: centreline velocity G H^2 / (8 mu) = 0.01 m/s, Re = 100

double startup_exact(double z, double t) {
  const double pi = std::numbers::pi;
  double u = kG * z * (kH - z) / (2.0 * kMu);
  for (int n = 1; n < 400; n += 2)
    u -= 4.0 * kG * kH * kH / (kMu * pi * pi * pi * n * n * n) * std::sin(n * pi * z / kH) *
         std::exp(-n * n * pi * pi * kNu * t / (kH * kH));
  return u;
}

// L2 error of the profile, relative to the L2 norm of the exact one, at time t (infinite: steady).
// core_cells > 0: a stretched grid across the channel, uniform over its middle half (core_cells of
// the n cells) and growing toward both walls.
double poiseuille_l2_error(int n, double t_start, double t_end, int intervals, int core_cells = 0,
                           const std::string& viscous_scheme = "explicit",
                           uint64_t* substeps = nullptr) {
  test::VansScene sc;
  sc.hi = "[0.02, 0.001, " + std::to_string(kH) + "]";
  sc.cells = "[2, 1, " + std::to_string(n) + "]";
  if (core_cells > 0)
    sc.domain = {"core_lo = [0.0, 0.0, " + std::to_string(0.25 * kH) + "]",
                 "core_hi = [0.02, 0.001, " + std::to_string(0.75 * kH) + "]",
                 "core_cells = [2, 1, " + std::to_string(core_cells) + "]"};
  sc.interval = t_end / intervals;
  sc.fluid = {"effects = [\"advection\", \"viscosity\", \"gravity\"]",
              "boundary_x_lo = \"periodic\"", "boundary_x_hi = \"periodic\"",
              "body_force = [0.8, 0.0, 0.0]", "viscous_scheme = \"" + viscous_scheme + "\""};
  VansSolver solver(sc.build());
  if (t_start > 0)
    solver.set_velocity([&](const Eigen::Vector3d& x) {
      return Eigen::Vector3d(startup_exact(x.z(), t_start), 0, 0);
    });
  const double span = t_end - t_start;
  for (int step = 0; step < intervals; ++step)
    solver.advance(span / intervals, {}, Eigen::Vector3d::Zero());
  std::vector<double> u, gp, u_alone;
  solver.fields(u, gp);
  solver.velocity_field(u_alone);  // what fluid_node sends when no one reads the gradient
  EXPECT_EQ(u_alone, u);
  double err2 = 0.0, ref2 = 0.0;
  for (int k = 0; k < n; ++k) {
    const double z = solver.state().mac.centre_x[2][size_t(k)];
    const double exact = startup_exact(z, t_start + solver.state().time);
    for (int i = 0; i < 2; ++i) {
      const double got = u[3 * (i + 2 * k)];
      err2 += (got - exact) * (got - exact);
      ref2 += exact * exact;
      EXPECT_NEAR(u[3 * (i + 2 * k) + 2], 0.0, 1e-12);  // no wall-normal flow
    }
  }
  EXPECT_LT(solver.max_relative_divergence(), 1e-9);
  if (substeps) *substeps = solver.substeps();
  return std::sqrt(err2 / ref2);
}

TEST(VansChannel, StartupPoiseuilleConvergesAtSecondOrderAndIsUnderHalfAPercentAt16Cells) {
  const double t = 0.1 * kH * kH / kNu;  // 10 s
  std::vector<int> cells{16, 32, 64, 128};
  std::vector<double> err;
  // One substep per interval, dt = 1/6 s * (8/n)^2: a fixed ratio dt/h^2, so the time error
  // (explicit Euler) scales like the space error.
  for (int n : cells) err.push_back(poiseuille_l2_error(n, 0.2 * t, t, 60 * (n / 8) * (n / 8)));
  for (size_t i = 0; i < cells.size(); ++i)
    std::printf("start-up Poiseuille %3d cells across: L2 error %.3e\n", cells[i], err[i]);
  EXPECT_LT(err[0], 0.005);  // the brief's figure at 16 cells across
  // The wall closure's local truncation error is O(h) on the near-wall row, which adds an O(h^3)
  // part of the other sign to the O(h^2) interior error: the pair orders climb towards 2
  // (measured 1.69, 1.85, 1.93). Over the three refinements the least-squares order must reach
  // 1.8, and every pair but the coarsest must too.
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  for (size_t i = 0; i < cells.size(); ++i) {
    const double x = std::log2(double(cells[i])), y = std::log2(err[i]);
    sx += x, sy += y, sxx += x * x, sxy += x * y;
  }
  const double m = double(cells.size());
  const double fitted = -(m * sxy - sx * sy) / (m * sxx - sx * sx);
  std::printf("least-squares order over %d..%d cells: %.3f\n", cells.front(), cells.back(), fitted);
  EXPECT_GE(fitted, 1.8);
  for (size_t i = 1; i < cells.size(); ++i) {
    const double order = std::log2(err[i - 1] / err[i]);
    std::printf("observed order %d -> %d: %.3f\n", cells[i - 1], cells[i], order);
    EXPECT_GE(order, i == 1 ? 1.6 : 1.8);
  }
}

TEST(VansChannel, SteadyPoiseuilleParabolaIsReproduced) {
  // After 1.5 diffusion times H^2/nu the slowest mode is down by exp(-pi^2 * 1.5) = 4e-7; what
  // is left of it bounds the error.
  const double err = poiseuille_l2_error(16, 0.0, 150.0, 150);
  std::printf("steady Poiseuille 16 cells across: L2 error %.3e\n", err);
  EXPECT_LT(err, 2e-6);
}

// The same start-up flow on a stretched grid (domain.core_*): the middle half of the channel holds
// 5/8 of the cells and the cells grow toward the walls (by 1.2 per cell at 16 cells, 1.1 at 32,
// 1.05 at 64: a smooth grading refined), so the near-wall rows are the coarsest. The three-point
// differences at the cells' own distances and the wall parabola at its own distances keep second
// order on a smooth grading; at 16 cells the error is within the brief's 0.5 % as on the uniform
// grid.
TEST(VansChannel, StartupPoiseuilleOnAStretchedGridConvergesAtSecondOrder) {
  const double t = 0.1 * kH * kH / kNu;
  std::vector<int> cells{16, 32, 64, 128};
  std::vector<double> err;
  // The solver's substeps keep dt within the viscous limit of the smallest cell.
  for (int n : cells)
    err.push_back(poiseuille_l2_error(n, 0.2 * t, t, 60 * (n / 8) * (n / 8), 5 * n / 8));
  for (size_t i = 0; i < cells.size(); ++i)
    std::printf("stretched start-up Poiseuille %3d cells across: L2 error %.3e\n", cells[i],
                err[i]);
  EXPECT_LT(err[0], 0.005);
  // The coarse near-wall rows carry the wall closure's O(h) local error on cells 1.2-1.6 times the
  // uniform ones, so the pair orders climb more slowly than there (measured 1.51, 1.74, 1.87): each
  // pair must beat the one before, and the finest reach 1.8.
  double last = 0.0;
  for (size_t i = 1; i < cells.size(); ++i) {
    const double order = std::log2(err[i - 1] / err[i]);
    std::printf("observed order %d -> %d: %.3f\n", cells[i - 1], cells[i], order);
    EXPECT_GT(order, last);
    last = order;
  }
  EXPECT_GE(last, 1.8);
}

// A parabola is what the stretched stencils reproduce exactly, as the uniform ones do.
TEST(VansChannel, SteadyPoiseuilleParabolaIsReproducedOnAStretchedGrid) {
  const double err = poiseuille_l2_error(16, 0.0, 150.0, 150, 10);
  std::printf("steady Poiseuille, stretched, 16 cells across: L2 error %.3e\n", err);
  EXPECT_LT(err, 2e-6);
}

// Backward Euler for the viscous term (fluid.viscous_scheme = "implicit"): the substep is then
// bound by advection alone (0.01 m/s through cells 1 cm long: 0.5 s at cfl 0.5), over 5 times
// the explicit step of the 16-cell channel, cfl / (2 nu / h^2 + u / h_x) = 0.08 s, and the
// parabola must still be its steady state to the sweeps' tolerance. Started from rest; 300 s is
// 3 diffusion times, by when backward Euler's slowest mode is down by
// (1 + dt nu pi^2 / H^2)^-600 = 1e-13.
TEST(VansChannel, ImplicitViscositySteadyParabolaAtFiveTimesTheExplicitStep) {
  uint64_t implicit_substeps = 0, explicit_substeps = 0;
  const double err = poiseuille_l2_error(16, 0.0, 300.0, 300, 0, "implicit", &implicit_substeps);
  poiseuille_l2_error(16, 0.0, 1.0, 1, 0, "explicit", &explicit_substeps);
  std::printf(
      "implicit steady Poiseuille: L2 error %.3e, %llu substeps for 300 s (explicit: "
      "%llu for 1 s)\n",
      err, (unsigned long long)implicit_substeps, (unsigned long long)explicit_substeps);
  EXPECT_LT(err, 2e-6);
  EXPECT_LE(double(implicit_substeps) / 300.0, double(explicit_substeps) / 5.0);
}

// The start-up flow, backward Euler at the explicit test's own step: first order in time, so at
// 16 cells the error stays within the brief's 0.5 % only if the sweeps converge each substep.
TEST(VansChannel, ImplicitViscosityStartupPoiseuilleAt16Cells) {
  const double t = 0.1 * kH * kH / kNu;
  const double err = poiseuille_l2_error(16, 0.2 * t, t, 60 * 4, 0, "implicit");
  std::printf("implicit start-up Poiseuille 16 cells: L2 error %.3e\n", err);
  EXPECT_LT(err, 0.005);
}

// Its diagonal is taken once, for a fixed porosity: a scene whose porosity moves with particles
// is refused at start, naming the key.
TEST(VansChannel, ImplicitViscosityIsRefusedWithParticleCoupling) {
  test::VansScene sc;
  sc.hi = "[0.01, 0.01, 0.02]";
  sc.cells = "[4, 4, 8]";
  sc.fluid = {"effects = [\"viscosity\", \"gravity\", \"particle_coupling\"]",
              "boundary_z_lo = \"inlet\"", "boundary_z_hi = \"outlet\"",
              "viscous_scheme = \"implicit\""};
  try {
    VansSolver solver(sc.build("implicit_bed"));
    FAIL() << "an implicit viscous step with particle coupling must be refused";
  } catch (const std::exception& e) {
    EXPECT_NE(std::string(e.what()).find("fluid.viscous_scheme"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("particle_coupling"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace coflux::fluid::vans
