// A fixed bed (launch/scenes/packed_bed.toml: the DEM holds a cubic lattice of beads still in a
// periodic square column, water flows up through it) against Ergun's equation at the bed's own
// porosity and height,
//   dP = H [150 mu (1 - eps)^2 U / (eps^3 d^2) + 1.75 rho_f (1 - eps) U^2 / (eps^3 d)],
// for three velocities below fluidization and for two other beads and fluids. The drag law is
// gidaspow (Ergun's beta) under model A, and the cells are one lattice pitch, so the `divided`
// porosity is the bed's own in every cell: what is left is the coupling's, and the contract asks
// 1% of it (docs/validation.md, "A fixed bed against Ergun"). The kernel porosity on cells of 1.25
// pitches smears the bed's top edge over a cell, and its beads there see a looser bed than they
// are in: that case must come out under Ergun, by no more than 3%.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "tests/run_helpers.hpp"

namespace coflux::test {
namespace {

struct Case {
  const char* name;
  double velocity, diameter, viscosity, density;
  double width, height;  // m: whole numbers of lattice pitches (1.05 d), so the lattice has no seam
  const char* porosity_model;
  int cells_across, cells_up;
};

class PackedBed : public ::testing::TestWithParam<Case> {};

TEST_P(PackedBed, PressureDropIsErgunsAtTheBedsPorosity) {
  const Case c = GetParam();
  const std::string out = fresh_dir(std::string("packed-bed-") + c.name);
  const std::string w = std::to_string(c.width), n = std::to_string(c.cells_across);
  const auto r = run({source("launch/scenes/packed_bed.toml"), "--set",
                      "fluid.inlet_velocity=" + std::to_string(c.velocity), "--set",
                      "particles.diameter=" + std::to_string(c.diameter), "--set",
                      "particles.lattice_spacing=" + std::to_string(1.05 * c.diameter), "--set",
                      "fluid.viscosity=" + std::to_string(c.viscosity), "--set",
                      "fluid.density=" + std::to_string(c.density), "--set",
                      "domain.hi=[" + w + ", " + w + ", " + std::to_string(c.height) + "]", "--set",
                      "domain.cells=[" + n + ", " + n + ", " + std::to_string(c.cells_up) + "]",
                      "--set", std::string("dem.porosity_model=\"") + c.porosity_model + "\"",
                      "--set", "particles.lattice_hi=[" + w + ", " + w + ", 0.1]"},
                     out, std::chrono::seconds(300));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  ASSERT_EQ(r.summary.value("status", ""), "ok") << r.summary.dump(2);
  const auto& m = r.summary["metrics"];
  const double eps = m["bed_porosity"].get<double>(), h = m["bed_height"].get<double>();
  const double u = c.velocity, d = c.diameter, mu = c.viscosity, rho = c.density;
  const double ergun = h * (150 * mu * (1 - eps) * (1 - eps) * u / (eps * eps * eps * d * d) +
                            1.75 * rho * (1 - eps) * u * u / (eps * eps * eps * d));
  const double dp = m["pressure_drop"].get<double>();
  std::printf("%s (%s): eps %.4f, H %.2f mm, dP %.2f Pa, Ergun %.2f Pa (%+.2f%%)\n", c.name,
              c.porosity_model, eps, 1e3 * h, dp, ergun, 100 * (dp / ergun - 1));
  // The cubic lattice of pitch 1.05 d: 1 - (pi / 6) / 1.05^3 = 0.5477 inside the bed.
  EXPECT_NEAR(eps, 1 - std::numbers::pi / 6 / std::pow(1.05, 3), 0.002);
  if (std::string(c.porosity_model) == "divided") {
    EXPECT_NEAR(dp, ergun, 0.01 * ergun);
  } else {
    EXPECT_LT(dp, ergun);
    EXPECT_GT(dp, 0.97 * ergun);
  }
  EXPECT_LE(r.summary["balance"]["cumulative_rel_imbalance"].get<double>(), 1e-12);
}

// v_mf of this bed (eps 0.548) is about 0.043 m/s for 2 mm beads in water, 0.034 for 1 mm, and
// 0.027 for 3 mm in a fluid ten times as viscous: every velocity here is below it.
INSTANTIATE_TEST_SUITE_P(
    BedsAndFluids, PackedBed,
    ::testing::Values(
        Case{"glass_2mm_water_U5mm", 0.005, 2e-3, 1e-3, 1000, 0.021, 0.147, "divided", 10, 70},
        Case{"glass_2mm_water_U10mm", 0.01, 2e-3, 1e-3, 1000, 0.021, 0.147, "divided", 10, 70},
        Case{"glass_2mm_water_U20mm", 0.02, 2e-3, 1e-3, 1000, 0.021, 0.147, "divided", 10, 70},
        Case{"glass_1mm_water_U10mm", 0.01, 1e-3, 1e-3, 1000, 0.021, 0.147, "divided", 20, 140},
        Case{"glass_3mm_viscous_U10mm", 0.01, 3e-3, 1e-2, 1150, 0.0189, 0.14175, "divided", 6, 45},
        Case{"glass_2mm_water_U10mm_kernel", 0.01, 2e-3, 1e-3, 1000, 0.021, 0.147, "kernel", 8,
             56}),
    [](const auto& i) { return std::string(i.param.name); });

}  // namespace
}  // namespace coflux::test
