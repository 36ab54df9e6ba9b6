// A dense bed of fine particles: beta so large that explicit drag is unstable at the coupling
// interval. d = 0.1 mm beads in water at eps = 0.4 have beta = 150 mu (1 - eps)^2 / (eps d^2) =
// 1.35e7 kg/(m^3 s), so the fluid's drag relaxation time rho eps / beta is 30 us and the explicit
// limit dt < 2 rho eps / beta is 59 us; the interval here is 1 ms, 17 times that.
//  1. Frozen particles, a uniform body force G driving the fluid through the bed (periodic box):
//     with semi_implicit (beta on the diagonal) the superficial flow settles on Darcy's
//     u = G / beta without overshoot; the same case forced through with explicit drag grows by
//     |1 - dt beta / (rho eps)| = 33 per interval.
//  2. A scene with such a bed and explicit coupling is refused at start, naming the limit and the
//     factor by which the interval exceeds it.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>

#include "fluid_node/solver/fluid_model.hpp"
#include "fluid_node/solver/models/vans/vans_solver.hpp"
#include "fluid_node/solver/scene_check.hpp"
#include "tests/fluid/vans_scene.hpp"

namespace coflux::fluid::vans {
namespace {

constexpr double kRho = 1000.0, kMu = 1e-3, kD = 1e-4, kEps = 0.4, kG = 1e4;  // G in N/m^3
const double kBeta = 150.0 * kMu * (1 - kEps) * (1 - kEps) / (kEps * kD * kD);

// Largest |u_x| after each of `intervals` intervals of 1 ms.
std::vector<double> run_bed(const std::string& scheme, int intervals) {
  test::VansScene sc;
  sc.hi = "[0.004, 0.001, 0.004]";
  sc.cells = "[4, 1, 4]";
  sc.scheme = scheme;
  sc.fluid = {"effects = [\"particle_coupling\"]", "boundary_x_lo = \"periodic\"",
              "boundary_x_hi = \"periodic\"",      "boundary_z_lo = \"periodic\"",
              "boundary_z_hi = \"periodic\"",      "body_force = [1e4, 0.0, 0.0]"};
  VansSolver solver(sc.build());
  const size_t n = 16;
  const double v = 1e-3 * 1e-3 * 1e-3;
  const bool implicit = scheme == "semi_implicit";
  std::vector<double> eps(n, kEps), us(3 * n, 0.0), force(3 * n, 0.0), u, gp, out;
  std::vector<double> beta(n, implicit ? kBeta * v : 0.0);  // kg/s per cell
  for (int k = 0; k < intervals; ++k) {
    solver.fields(u, gp);
    // What the DEM sends (docs/protocol.md, "The interphase momentum"): explicit, the drag at the
    // current fluid velocity; semi_implicit, no explicit force and the drag's cell coefficient.
    for (size_t c = 0; c < n; ++c)
      for (int a = 0; a < 3; ++a)
        force[3 * c + a] = implicit ? 0.0 : -kBeta * v * (u[3 * c + a] - us[3 * c + a]);
    solver.advance(1e-3, {eps.data(), us.data(), force.data(), implicit ? beta.data() : nullptr},
                   Eigen::Vector3d::Zero());
    solver.fields(u, gp);
    double worst = 0.0;
    for (size_t c = 0; c < n; ++c) worst = std::max(worst, std::abs(u[3 * c]));
    out.push_back(worst);
  }
  return out;
}

TEST(VansStiffDrag, SemiImplicitSettlesOnDarcyWithoutOvershoot) {
  const double darcy = kG / kBeta;  // interstitial u with rho eps du/dt = G - beta u
  const auto u = run_bed("semi_implicit", 20);
  for (double x : u) EXPECT_LE(x, darcy * (1 + 1e-9));  // monotone from rest: never above
  // The implicit step leaves the error times 1 / (1 + dt beta / (rho eps)) = 1/35 per interval:
  // after 20 intervals it is below 1e-12 of u; 1e-9 allows for round-off in the projection.
  EXPECT_NEAR(u.back(), darcy, 1e-9 * darcy);
}

TEST(VansStiffDrag, ExplicitDragAboveTheLimitGrows) {
  // Forced past the scene check: the amplification per interval is |1 - dt beta/(rho eps)| = 33,
  // so after 6 intervals the velocity is ~1e9 times Darcy's; 1e3 is a wide margin.
  const auto u = run_bed("explicit", 6);
  EXPECT_GT(u.back(), 1e3 * kG / kBeta);
}

std::string lattice_bed(double interval) {
  return "[scene]\nname = \"stiff\"\nduration = 0.1\n"
         "[domain]\nlo = [0.0, 0.0, 0.0]\nhi = [0.002, 0.002, 0.004]\ncells = [4, 4, 8]\n"
         "[coupling]\nscheme = \"explicit\"\ninterval = " +
         std::to_string(interval) +
         "\n[fluid]\nmodel = \"vans\"\ndensity = 1000.0\nviscosity = 1e-3\n"
         "[particles]\ndiameter = 1e-4\ndensity = 2442.0\ninit = \"lattice\"\n"
         "lattice_lo = [0.0, 0.0, 0.0]\nlattice_hi = [0.002, 0.002, 0.001]\n";
}

TEST(VansStiffDrag, ExplicitIntervalAboveTheLimitIsRefusedWithTheLimitAndTheFactor) {
  // The check's estimate for this lattice (pitch 1.05 d): eps = 1 - pi / (6 1.05^3), beta from
  // Ergun's viscous term, limit 2 rho eps / beta.
  const double eps = 1.0 - std::numbers::pi / (6 * 1.05 * 1.05 * 1.05);
  const double beta = 150.0 * kMu * (1 - eps) * (1 - eps) / (eps * kD * kD);
  const double limit = 2 * kRho * eps / beta;
  char factor[32], lim[32];
  std::snprintf(factor, sizeof factor, "%.3g times", 1e-3 / limit);
  std::snprintf(lim, sizeof lim, "= %.3g s", limit);
  std::string e;
  try {
    check_scene_names(scene::Scene::load_text(lattice_bed(1e-3), "stiff.toml"));
  } catch (const scene::SceneError& x) {
    e = x.what();
  }
  std::printf("%s\n", e.c_str());
  EXPECT_NE(e.find("stiff.toml:"), std::string::npos) << e;
  EXPECT_NE(e.find("coupling.interval"), std::string::npos) << e;
  EXPECT_NE(e.find(factor), std::string::npos) << e;
  EXPECT_NE(e.find(lim), std::string::npos) << e;
  // Below the limit the same bed is accepted.
  EXPECT_NO_THROW(check_scene_names(scene::Scene::load_text(lattice_bed(0.5 * limit), "ok.toml")));
}

}  // namespace
}  // namespace coflux::fluid::vans
