// A wall-free fluidized bed (launch/scenes/wide_bed_periodic.toml: periodic in x and y for the
// fluid and the particles) against docs/reference.md's 1-D balance of the same drag law. With no
// walls to lean on, a bead at rest in the mean carries its buoyant weight by drag alone at the slip
// U / eps, so the bed's porosity is the root of F_drag(eps, U / eps) = V_p (rho_p - rho_f) g and
// its height H = N V_p / (A (1 - eps)). The run's bed_height_uniform (twice the beads' mean
// height) must land within 3% of that H at four velocities, for the paper's law (m n = 3.0) and
// for Di Felice's. The drag formulas below are written from the papers, apart from the solver's.
//
// Why 3% holds and what it allows: the bed is homogeneous only in the mean (beads collide, the
// top layer is loose, the bottom sits on the distributor), and the averaging window of 0.75 s
// keeps a few tenths of a per cent of fluctuation; the soft contacts' overlaps shorten the bed by
// under 0.1%.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "tests/run_helpers.hpp"

namespace coflux::test {
namespace {

constexpr double kD = 2e-3, kRhoP = 2442, kRhoF = 1000, kMu = 1e-3, kG = 9.81, kN = 2000,
                 kArea = 0.02 * 0.02;
const double kVp = std::numbers::pi * kD * kD * kD / 6;

// The drag on a bead at rest in a uniform bed of porosity eps at superficial velocity U, N.
double paper_drag(double eps, double u) {
  const double slip = u / eps, re = kRhoF * kD * u / kMu;  // Re of the superficial slip
  const double cd = re < 1000 ? 24.0 / re * (1 + 0.15 * std::pow(re, 0.687)) : 0.44;
  return cd * std::numbers::pi * kRhoF * kD * kD * slip * slip / 8 * std::pow(eps, -3.0);
}
double di_felice_drag(double eps, double u) {
  const double re = kRhoF * kD * u / kMu;
  const double cd = std::pow(0.63 + 4.8 / std::sqrt(re), 2);  // Dallavalle
  const double chi = 3.7 - 0.65 * std::exp(-0.5 * std::pow(1.5 - std::log10(re), 2));
  return cd * std::numbers::pi * kRhoF * kD * kD * u * u / 8 * std::pow(eps, -chi);
}

// H of the 1-D balance, by bisection on eps (the drag falls as eps rises).
double balance_height(const std::string& law, double u) {
  const double weight = kVp * (kRhoP - kRhoF) * kG;
  double lo = 0.2, hi = 0.999;
  for (int k = 0; k < 200; ++k) {
    const double eps = 0.5 * (lo + hi);
    const double f = law == "paper" ? paper_drag(eps, u) : di_felice_drag(eps, u);
    (f > weight ? lo : hi) = eps;
  }
  return kN * kVp / (kArea * (1 - 0.5 * (lo + hi)));
}

struct Case {
  std::string law;
  double velocity;
};

class WideBed : public ::testing::TestWithParam<Case> {};

TEST_P(WideBed, HeightLandsOnTheOneDimensionalBalanceOfItsDragLaw) {
  const Case c = GetParam();
  const std::string out = fresh_dir("wide-bed-" + c.law + "-" + std::to_string(c.velocity));
  const auto r = run(
      {source("launch/scenes/wide_bed_periodic.toml"), "--set",
       "fluid.inlet_velocity=" + std::to_string(c.velocity), "--set", "drag.law=\"" + c.law + "\""},
      out, std::chrono::seconds(600));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  ASSERT_EQ(r.summary.value("status", ""), "ok") << r.summary.dump(2);
  const auto& m = r.summary["metrics"];
  const double h = m["bed_height_uniform"].get<double>(), want = balance_height(c.law, c.velocity);
  std::printf("%s U = %.3f m/s: H = %.2f mm, 1-D balance %.2f mm (%+.2f%%)\n", c.law.c_str(),
              c.velocity, 1e3 * h, 1e3 * want, 100 * (h / want - 1));
  EXPECT_NEAR(h, want, 0.03 * want);
  // The run's own check of the same height (summary.json "checks") has the same reference,
  // computed by the particle side with the scene's law.
  for (const auto& c : r.summary["checks"]) {
    if (c.value("figure", "") == "bed_height_uniform") {
      EXPECT_NEAR(c["expected"].get<double>(), want, 1e-6 * want) << c.dump();
    }
  }
  // And momentum: the pressure drop carries the buoyant weight per area.
  const double weight = kN * kVp * (kRhoP - kRhoF) * kG / kArea;
  EXPECT_NEAR(m["pressure_drop"].get<double>(), weight, 0.02 * weight);
  EXPECT_LE(r.summary["balance"]["cumulative_rel_imbalance"].get<double>(), 1e-12);
}

// From just above fluidization to a bed 1.7 times its packed height, for each law (Di Felice's
// fluidizes later: at 0.03 m/s its balance porosity, 0.34, is a packed bed).
INSTANTIATE_TEST_SUITE_P(Laws, WideBed,
                         ::testing::Values(Case{"paper", 0.03}, Case{"paper", 0.05},
                                           Case{"paper", 0.07}, Case{"paper", 0.09},
                                           Case{"di_felice", 0.05}, Case{"di_felice", 0.07},
                                           Case{"di_felice", 0.09}, Case{"di_felice", 0.11}),
                         [](const auto& i) {
                           return i.param.law + "_" +
                                  std::to_string(int(std::lround(1000 * i.param.velocity))) +
                                  "mm_per_s";
                         });

}  // namespace
}  // namespace coflux::test
