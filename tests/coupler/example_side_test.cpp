// A side coflux did not write: examples/single_particle_dem, on the participant library alone,
// takes dem_node's place against the real coupler and fluid_node. Its bead must reach the terminal
// velocity of its own law (Schiller-Naumann), solved here apart by bisection, and the momentum
// audit must hold to its default tolerance: in the reservoir, whose far boundary takes the force,
// and in the vans fluid, whose equations take it.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "tests/run_helpers.hpp"

namespace coflux::test {
namespace {

// (rho_p - rho_f) g V = C_D(Re) pi d^2 rho_f v^2 / 8, C_D = 24/Re (1 + 0.15 Re^0.687).
double schiller_naumann_terminal_velocity(double d, double rho_p, double rho_f, double mu,
                                          double g) {
  const double weight = (rho_p - rho_f) * g * std::numbers::pi * d * d * d / 6;
  auto drag = [&](double v) {
    const double re = rho_f * d * v / mu;
    return 24 / re * (1 + 0.15 * std::pow(re, 0.687)) * std::numbers::pi * d * d * rho_f * v * v /
           8;
  };
  double lo = 1e-6, hi = 10;
  for (int i = 0; i < 200; ++i) (drag(0.5 * (lo + hi)) < weight ? lo : hi) = 0.5 * (lo + hi);
  return 0.5 * (lo + hi);
}

void expect_terminal_velocity(const std::string& scene, const std::string& name, double tol) {
  const auto r =
      run({source("launch/scenes/" + scene), "--dem-program", bin("single_particle_dem")},
          fresh_dir(name));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  ASSERT_EQ(r.summary.value("status", ""), "ok") << r.summary.dump(2);
  const double v = r.summary["metrics"]["terminal_velocity"].get<double>();
  const double want = schiller_naumann_terminal_velocity(2e-3, 2442, 1000, 1e-3, 9.81);
  std::printf("%s: v = %.5f m/s, Schiller-Naumann %.5f m/s (%+.3f%%)\n", name.c_str(), v, want,
              100 * (v / want - 1));
  EXPECT_NEAR(v, want, tol * want);
  const auto& b = r.summary["balance"];
  EXPECT_LE(b["max_rel_imbalance"].get<double>(), 1e-10);
  EXPECT_GT(std::abs(b["cum_impulse_particles"][2].get<double>()), 0.0);
}

// The reservoir's water is still: after 1 s (several relaxation times of 2 mm glass in water) the
// bead is at its terminal velocity to well below 0.1%.
TEST(ExampleSide, SingleParticleDemReachesItsTerminalVelocityInTheReservoir) {
  expect_terminal_velocity("settling_sphere.toml", "example-reservoir", 1e-3);
}

// In the vans tank the water the bead pushes down moves with it a little, in its 20 mm cell.
TEST(ExampleSide, SingleParticleDemReachesItsTerminalVelocityInTheVansFluid) {
  expect_terminal_velocity("fluid_settling_sphere.toml", "example-vans", 2e-2);
}

}  // namespace
}  // namespace coflux::test
