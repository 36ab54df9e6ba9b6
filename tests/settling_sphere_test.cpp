// The settling sphere end to end: the real launcher, coupler, fluid_node and dem_node over DDS on
// loopback. The terminal velocity the run reports must equal the one of the same drag law,
// solved here independently by bisection, within 0.5%; the exchanged momentum must balance to
// round-off (1e-12).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "tests/run_helpers.hpp"

namespace coflux::test {
namespace {

struct Case {
  const char* name;
  double d, rho_p, rho_f, mu;
};

void PrintTo(const Case& c, std::ostream* os) { *os << c.name; }

class SettlingSphere : public ::testing::TestWithParam<Case> {};

TEST_P(SettlingSphere, TerminalVelocityMatchesDragLaw) {
  const Case c = GetParam();
  const std::string out = fresh_dir(std::string("settling-") + c.name);
  const auto r = run({source("launch/scenes/settling_sphere.toml"), "--set",
                      "particles.diameter=" + std::to_string(c.d), "--set",
                      "particles.density=" + std::to_string(c.rho_p), "--set",
                      "fluid.density=" + std::to_string(c.rho_f), "--set",
                      "fluid.viscosity=" + std::to_string(c.mu)},
                     out);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  ASSERT_EQ(r.summary.value("status", ""), "ok") << r.summary.dump(2);

  // The scene's tank: 0.1 x 0.1 x 1.0 m in 5 x 5 x 50 cells; eps of the bead's cell.
  const double vcell = 0.02 * 0.02 * 0.02;
  const double eps = 1.0 - std::numbers::pi * c.d * c.d * c.d / 6.0 / vcell;
  const double expected = paper_terminal_velocity(c.d, c.rho_p, c.rho_f, c.mu, 9.81, eps, 4.7);
  const double got = r.summary["metrics"]["terminal_velocity"].get<double>();
  EXPECT_NEAR(got, expected, 0.005 * expected) << "expected " << expected << " m/s";
  EXPECT_LE(r.summary["balance"]["max_rel_imbalance"].get<double>(), 1e-12);
  EXPECT_LE(r.summary["balance"]["cumulative_rel_imbalance"].get<double>(), 1e-12);
  EXPECT_EQ(r.summary["steps"].get<int>(), 1000);
  for (const char* node : {"coupler", "fluid", "dem", "total"})
    EXPECT_GT(r.summary["wall_s"][node].get<double>(), 0.0) << node;
}

INSTANTIATE_TEST_SUITE_P(Combinations, SettlingSphere,
                         ::testing::Values(Case{"glass_in_water", 2e-3, 2442, 1000, 1e-3},
                                           Case{"steel_in_water", 2e-3, 7800, 1000, 1e-3},
                                           Case{"large_glass_in_water", 3e-3, 2442, 1000, 1e-3},
                                           Case{"glass_in_viscous_brine", 2e-3, 2442, 1100, 1e-2}),
                         [](const auto& info) { return std::string(info.param.name); });

TEST(SettlingSphere, ShippedSceneAsItIs) {
  const std::string out = fresh_dir("settling-shipped");
  const auto r = run({source("launch/scenes/settling_sphere.toml")}, out);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const double eps = 1.0 - std::numbers::pi * 8e-9 / 6.0 / 8e-6;
  const double expected = paper_terminal_velocity(2e-3, 2442, 1000, 1e-3, 9.81, eps, 4.7);
  EXPECT_NEAR(r.summary["metrics"]["terminal_velocity"].get<double>(), expected, 0.005 * expected);
  // Independent of the drag law: the free-settling value docs/reference.md quotes for glass in
  // water.
  EXPECT_NEAR(expected, 0.261, 0.002);
}

// Virtual mass, for a bead nearly as light as the water (rho_p = 1050 kg/m^3): it drags along half
// its volume of water, so it gathers speed as if 48% heavier while its weight and drag stay:
//   (m + C_vm rho_f V_p) dv/dt = (rho_p - rho_f) V_p g - F_drag(v).
// Solved here by RK4 with the paper's drag: at t = 0.05 s the bead has 44.3% of its terminal
// velocity with virtual mass and 59.3% without. The run must land within 1% of the former.
TEST(SettlingSphere, VirtualMassSlowsTheStartOfALightBeadAsItsEquationSays) {
  const double d = 2e-3, rho_p = 1050, rho_f = 1000, mu = 1e-3, g = 9.81, mn = 4.7;
  const double vp = std::numbers::pi * d * d * d / 6, eps = 1.0 - vp / 8e-6;
  auto speed_at = [&](double added, double t_end) {
    auto accel = [&](double v) {
      const double re = eps * rho_f * d * v / mu;
      const double drag = v > 0 ? 24.0 / re * (1 + 0.15 * std::pow(re, 0.687)) * std::numbers::pi *
                                      rho_f * d * d * v * v / 8 * std::pow(eps, -mn)
                                : 0.0;
      return ((rho_p - rho_f) * vp * g - drag) / (rho_p * vp + added);
    };
    double v = 0;
    const double h = 1e-5;
    for (int k = 0; k < int(std::lround(t_end / h)); ++k) {
      const double k1 = accel(v), k2 = accel(v + 0.5 * h * k1), k3 = accel(v + 0.5 * h * k2),
                   k4 = accel(v + h * k3);
      v += h / 6 * (k1 + 2 * k2 + 2 * k3 + k4);
    }
    return v;
  };
  const double with_vm = speed_at(0.5 * rho_f * vp, 0.05), without = speed_at(0.0, 0.05);
  const auto r =
      run({source("launch/scenes/settling_sphere.toml"), "--set", "particles.density=1050", "--set",
           "dem.effects=[\"gravity\", \"pressure_gradient\", \"drag\", \"virtual_mass\"]", "--set",
           "scene.duration=0.05", "--set", "coupling.interval=1e-4", "--set", "dem.substeps=1"},
          fresh_dir("settling-virtual-mass"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  ASSERT_EQ(r.summary.value("status", ""), "ok") << r.summary.dump(2);
  const double got = r.summary["metrics"]["terminal_velocity"].get<double>();
  std::printf("v(0.05 s): %.6g m/s; equation with virtual mass %.6g, without %.6g\n", got, with_vm,
              without);
  EXPECT_NEAR(got, with_vm, 0.01 * with_vm);
  EXPECT_GT(std::abs(got - without), 0.2 * without);  // the effect is really there
  EXPECT_EQ(r.summary["effects"]["dem"]["virtual_mass"]["calls"].get<uint64_t>(), 500u);
}

}  // namespace
}  // namespace coflux::test
