// The fluid through frozen particle fields.
// 1. A packed bed (eps = 0.40 uniform) in a 1-D column with an inlet below and an outlet above:
//    the particles' force on the fluid is F = -beta u_f V per cell with beta from Ergun, computed
//    here each interval from the fluid velocity the solver reports,
//      beta = eps (150 mu (1 - eps)^2 / (eps^3 d^2) + 1.75 rho (1 - eps) |U| / (eps^3 d)),  U = eps
//      u_f,
//    so that beta u_f is Ergun's pressure gradient. The steady pressure drop over the bed must be
//      dP = L (150 mu (1 - eps)^2 U / (eps^3 d^2) + 1.75 rho (1 - eps) U^2 / (eps^3 d)).
//    Both the explicit force and the implicit beta (semi_implicit, interval 20 ms) are checked;
//    with semi_implicit the drag comes apart from F_pf as the cell total beta V (docs/protocol.md,
//    "The interphase momentum"), and the fluid applies it once, implicitly.
// 2. A porosity field that moves through a 3-D box: the fluid volume sum(eps V) changes only by
//    what crosses the boundaries, and every projection leaves div(eps u) + d(eps)/dt at the
//    solver tolerance.
#include <gtest/gtest.h>

#include <cmath>

#include "fluid_node/solver/models/vans/vans_solver.hpp"
#include "tests/fluid/vans_scene.hpp"

namespace coflux::fluid::vans {
namespace {

constexpr double kRho = 1000.0, kMu = 1e-3, kD = 2e-3, kEps = 0.40, kL = 0.1;

double ergun_gradient(double u_superficial) {
  const double e3 = kEps * kEps * kEps;
  return 150.0 * kMu * (1 - kEps) * (1 - kEps) * u_superficial / (e3 * kD * kD) +
         1.75 * kRho * (1 - kEps) * u_superficial * std::abs(u_superficial) / (e3 * kD);
}
double ergun_beta(double u_interstitial) {
  const double e3 = kEps * kEps * kEps;
  return kEps * (150.0 * kMu * (1 - kEps) * (1 - kEps) / (e3 * kD * kD) +
                 1.75 * kRho * (1 - kEps) * std::abs(kEps * u_interstitial) / (e3 * kD));
}

double bed_pressure_drop(double u_superficial, bool implicit_drag) {
  test::VansScene sc;
  sc.hi = "[0.01, 0.01, " + std::to_string(kL) + "]";
  sc.cells = "[1, 1, 20]";
  const double interval = implicit_drag ? 0.02 : 1e-3;
  sc.interval = interval;
  sc.scheme = implicit_drag ? "semi_implicit" : "explicit";
  sc.fluid = {"effects = [\"advection\", \"viscosity\", \"particle_coupling\"]",
              "boundary_z_lo = \"inlet\"", "boundary_z_hi = \"outlet\"",
              "inlet_velocity = " + std::to_string(u_superficial)};
  VansSolver solver(sc.build());
  const size_t n = 20;
  const double v = 0.01 * 0.01 * kL / 20;
  std::vector<double> eps(n, kEps), us(3 * n, 0.0), force(3 * n, 0.0), beta(n, 0.0), u, gp;
  solver.fields(u, gp);
  // The drag relaxes the fluid in rho eps / beta ~ 3 ms; 200 intervals are >= 70 of those.
  for (int step = 0; step < 200; ++step) {
    for (size_t c = 0; c < n; ++c) {
      // As the DEM sends them: explicit, the drag at the current fluid velocity; semi_implicit,
      // no explicit force (the beads are at rest and feel only the drag) and the drag's
      // coefficient as a cell total, which the fluid takes at its new velocity.
      const double b = ergun_beta(u[3 * c + 2]);
      if (implicit_drag) beta[c] = b * v;
      for (int a = 0; a < 3; ++a) force[3 * c + a] = implicit_drag ? 0.0 : -b * u[3 * c + a] * v;
    }
    solver.advance(1e-3, {eps.data(), us.data(), force.data(), beta.data()},
                   Eigen::Vector3d::Zero());
    solver.fields(u, gp);
  }
  EXPECT_LT(solver.max_relative_divergence(), 1e-9);
  for (size_t c = 0; c < n; ++c)
    EXPECT_NEAR(kEps * u[3 * c + 2], u_superficial, 1e-9 * u_superficial);
  double mean_gradient = 0.0;
  for (size_t c = 0; c < n; ++c) mean_gradient += gp[3 * c + 2] / double(n);
  return -mean_gradient * kL;
}

class ErgunBed : public ::testing::TestWithParam<bool> {};

TEST_P(ErgunBed, PressureDropEqualsErgunAtThreeVelocities) {
  // From creeping (Re_p = 5) to near minimum fluidisation of the paper's beads (Re_p ~ 40).
  for (double u : {0.0025, 0.01, 0.02}) {
    const double got = bed_pressure_drop(u, GetParam());
    const double want = ergun_gradient(u) * kL;
    std::printf("U = %.4f m/s: dP = %.2f Pa, Ergun %.2f Pa\n", u, got, want);
    // The brief asks for 1%. At steady state the discrete balance grad p = -beta u is exact, on the
    // outlet half-cell too, so anything above the pressure tolerance would be a bug: 1e-6.
    EXPECT_NEAR(got, want, 1e-6 * want);
  }
}

INSTANTIATE_TEST_SUITE_P(ExplicitAndImplicitDrag, ErgunBed, ::testing::Values(false, true));

TEST(MovingPorosity, FluidVolumeChangesOnlyByTheBoundaryFlux) {
  test::VansScene sc;
  sc.hi = "[0.04, 0.04, 0.08]";
  sc.cells = "[8, 8, 16]";
  sc.interval = 0.02;
  sc.fluid = {"effects = [\"advection\", \"viscosity\", \"gravity\", \"particle_coupling\"]",
              "boundary_z_lo = \"inlet\"",
              "boundary_z_hi = \"outlet\"",
              "boundary_x_lo = \"slip\"",
              "inlet_velocity = 0.01",
              "pressure_tolerance = 1e-10"};
  VansSolver solver(sc.build());
  const Grid g = [] {
    Grid x;
    x.hi = Eigen::Vector3d(0.04, 0.04, 0.08);
    x.n = {8, 8, 16};
    return x;
  }();
  const size_t n = g.cells();
  std::vector<double> eps(n), us(3 * n, 0.0), force(3 * n, 0.0), beta(n, 0.0);
  // A cloud of particles (eps down to 0.45) rising at 0.05 m/s through the box.
  auto porosity_at = [&](double t) {
    const Eigen::Vector3d centre(0.02, 0.018, 0.015 + 0.05 * t);
    for (int k = 0; k < 16; ++k)
      for (int j = 0; j < 8; ++j)
        for (int i = 0; i < 8; ++i) {
          const double r2 = (g.centre(i, j, k) - centre).squaredNorm();
          eps[g.index(i, j, k)] = 1.0 - 0.55 * std::exp(-r2 / (0.01 * 0.01));
        }
  };
  porosity_at(0.0);
  solver.advance(sc.interval, {eps.data(), us.data(), force.data(), beta.data()},
                 Eigen::Vector3d::Zero());
  const double v0 = solver.fluid_volume(), out0 = solver.outflow_volume();
  double changed = 0.0;  // volume the cloud moved, for the scale of the bound
  for (int step = 1; step <= 40; ++step) {
    const auto before = eps;
    porosity_at(step * sc.interval);
    for (size_t c = 0; c < n; ++c) changed += std::abs(eps[c] - before[c]) * g.cell_volume();
    solver.advance(sc.interval, {eps.data(), us.data(), force.data(), beta.data()},
                   Eigen::Vector3d::Zero());
    ASSERT_LT(solver.last_relative_divergence(), 1e-9) << "interval " << step;
  }
  const double inflow = 40 * sc.interval * 0.01 * 0.04 * 0.04;
  const double imbalance = (solver.fluid_volume() - v0) + (solver.outflow_volume() - out0);
  std::printf(
      "fluid volume change %.6e m^3, net outflow %.6e m^3, imbalance %.3e m^3 (moved %.3e, in "
      "%.3e)\n",
      solver.fluid_volume() - v0, solver.outflow_volume() - out0, imbalance, changed, inflow);
  // Each projection leaves a residual of relative size <= the tolerance (1e-10) in the 2-norm,
  // so at most sqrt(N) * 1e-10 of the volumes moved in the sum; 1e-8 of them is that bound.
  EXPECT_LE(std::abs(imbalance), 1e-8 * (changed + inflow));
  // The check has something to find: the cloud pushed fluid out beyond what came in (~4.5e-8 m^3).
  EXPECT_GT(std::abs(solver.outflow_volume() - out0), 1e5 * std::abs(imbalance));
}

TEST(PressureSolvers, MultigridAndConjugateGradientGiveTheSameFlow) {
  // The moving cloud of the test above for ten intervals with each pressure path: both stop at a
  // relative residual of 1e-11, so the velocities may differ by a few 1e-10 of their scale.
  auto run = [](const std::string& solver) {
    test::VansScene sc;
    sc.hi = "[0.04, 0.04, 0.08]";
    sc.cells = "[8, 8, 16]";
    sc.interval = 0.02;
    sc.fluid = {"boundary_z_lo = \"inlet\"", "boundary_z_hi = \"outlet\"", "inlet_velocity = 0.01",
                "pressure_tolerance = 1e-11", "pressure_solver = \"" + solver + "\""};
    VansSolver s(sc.build());
    Grid g;
    g.hi = Eigen::Vector3d(0.04, 0.04, 0.08);
    g.n = {8, 8, 16};
    const size_t n = g.cells();
    std::vector<double> eps(n), us(3 * n, 0.0), force(3 * n, 0.0), beta(n, 0.0);
    for (int step = 0; step < 10; ++step) {
      const Eigen::Vector3d centre(0.02, 0.018, 0.015 + 0.05 * step * 0.02);
      for (int k = 0; k < 16; ++k)
        for (int j = 0; j < 8; ++j)
          for (int i = 0; i < 8; ++i)
            eps[g.index(i, j, k)] =
                1.0 - 0.55 * std::exp(-(g.centre(i, j, k) - centre).squaredNorm() / 1e-4);
      s.advance(0.02, {eps.data(), us.data(), force.data(), beta.data()}, Eigen::Vector3d::Zero());
    }
    std::vector<double> u, gp;
    s.fields(u, gp);
    return u;
  };
  const auto a = run("cg"), b = run("multigrid");
  double scale = 0.0, diff = 0.0;
  for (size_t i = 0; i < a.size(); ++i) {
    scale = std::max(scale, std::abs(a[i]));
    diff = std::max(diff, std::abs(a[i] - b[i]));
  }
  std::printf("cg vs multigrid: largest velocity difference %.3e of %.3e m/s\n", diff, scale);
  EXPECT_LT(diff, 1e-8 * scale);
}

}  // namespace
}  // namespace coflux::fluid::vans
