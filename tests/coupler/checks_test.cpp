// A run's own verdict (summary.json "checks", docs/validation.md "Checks"): the references the
// particle side computes equal the same figures computed here from their formulas alone, a check
// passes or fails by its tolerance and says why when it cannot be made, and --require-checks
// turns a failed check into exit code 3.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "tests/run_helpers.hpp"

namespace coflux::test {
namespace {

const nlohmann::json* check_of(const nlohmann::json& summary, const std::string& figure) {
  if (!summary.contains("checks") || !summary["checks"].is_array()) return nullptr;
  for (const auto& c : summary["checks"])
    if (c.value("figure", "") == figure) return &c;
  return nullptr;
}

TEST(Checks, TheSettlingSpherePassesAgainstItsLawsTerminalVelocity) {
  const std::string out = fresh_dir("checks-sphere");
  const auto r = run({source("launch/scenes/settling_sphere.toml"), "--set",
                      "output.record_every=0", "--require-checks"},
                     out);
  ASSERT_EQ(r.exit_code, 0) << r.output << r.summary.dump(2);
  const auto* c = check_of(r.summary, "terminal_velocity");
  ASSERT_TRUE(c) << r.summary.dump(2);
  const double vt = paper_terminal_velocity(2e-3, 2442, 1000, 1e-3, 9.81, 1.0, 4.7);
  std::printf("settling sphere: v = %.6g m/s, expected %.6g m/s (here: %.6g), error %+.3f%%\n",
              (*c)["computed"].get<double>(), (*c)["expected"].get<double>(), vt,
              100 * (*c)["error"].get<double>());
  EXPECT_NEAR((*c)["expected"].get<double>(), vt, 1e-6 * vt);
  EXPECT_EQ((*c)["computed"], r.summary["metrics"]["terminal_velocity"]);
  EXPECT_TRUE((*c)["pass"].get<bool>());
  EXPECT_LE(std::abs((*c)["error"].get<double>()), 0.005);
}

TEST(Checks, AFailedCheckIsSaidAndWithRequireChecksExitsThree) {
  // Stopped after 0.02 s the bead is far from its terminal velocity.
  const std::vector<std::string> scene{source("launch/scenes/settling_sphere.toml"), "--set",
                                       "scene.duration=0.02", "--set", "output.record_every=0"};
  const std::string out = fresh_dir("checks-failed");
  const auto lax = run(scene, out);
  EXPECT_EQ(lax.exit_code, 0) << lax.output;
  ASSERT_TRUE(check_of(lax.summary, "terminal_velocity"));
  EXPECT_FALSE((*check_of(lax.summary, "terminal_velocity"))["pass"].get<bool>());
  EXPECT_EQ(lax.summary.value("status", ""), "ok");

  auto strict = scene;
  strict.push_back("--require-checks");
  const std::string out2 = fresh_dir("checks-failed-strict");
  const auto r = run(strict, out2);
  EXPECT_EQ(r.exit_code, 3) << r.output;
  EXPECT_NE(r.output.find("coflux: a check failed:\n  check terminal_velocity = "),
            std::string::npos)
      << r.output;
  EXPECT_NE(r.output.find(": FAIL"), std::string::npos) << r.output;

  // Without the figure the check cannot be made: it fails, saying why.
  auto none = scene;
  none.insert(none.end(), {"--set", "output.metrics=[]"});
  const std::string out3 = fresh_dir("checks-no-metric");
  const auto n = run(none, out3);
  ASSERT_TRUE(check_of(n.summary, "terminal_velocity")) << n.summary.dump(2);
  EXPECT_NE((*check_of(n.summary, "terminal_velocity"))
                .value("why", "")
                .find("the run reported no metrics.terminal_velocity"),
            std::string::npos)
      << n.summary.dump(2);
}

// The buoyant weight per area and Ergun's pressure drop, from the scene and the bed's own
// figures, as the formulas give them (a short run: the references, not the passes, are tested).
TEST(Checks, BuoyantWeightAndErgunReferencesAreTheirFormulas) {
  const std::string out = fresh_dir("checks-weight");
  const auto r =
      run({source("launch/scenes/fluidized_bed_small.toml"), "--set", "scene.duration=0.02",
           "--set", "output.average_from=0.0", "--set", "output.record_every=0"},
          out);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto* w = check_of(r.summary, "pressure_drop");
  ASSERT_TRUE(w) << r.summary.dump(2);
  const double vp = std::numbers::pi * 8e-9 / 6;
  const double weight = 2000 * vp * (2442 - 1000) * 9.81 / (0.02 * 0.02);
  EXPECT_NEAR((*w)["expected"].get<double>(), weight, 1e-9 * weight);
  EXPECT_EQ((*w).value("reference", ""), "buoyant_weight");

  const std::string out2 = fresh_dir("checks-ergun");
  const auto e = run({source("launch/scenes/packed_bed.toml"), "--set", "scene.duration=0.06",
                      "--set", "output.average_from=0.04", "--set", "output.record_every=0"},
                     out2);
  ASSERT_EQ(e.exit_code, 0) << e.output;
  const auto* c = check_of(e.summary, "pressure_drop");
  ASSERT_TRUE(c) << e.summary.dump(2);
  const auto& m = e.summary["metrics"];
  const double eps = m["bed_porosity"].get<double>(), h = m["bed_height"].get<double>();
  const double u = 0.01;  // packed_bed.toml's inlet velocity, m/s
  const double d = 2e-3, mu = 1e-3, rho = 1000;
  const double ergun = (150 * mu * (1 - eps) * (1 - eps) * u / (eps * eps * eps * d * d) +
                        1.75 * rho * (1 - eps) * u * u / (eps * eps * eps * d)) *
                       h;
  std::printf("packed bed: dP = %.6g Pa, Ergun %.6g Pa (here: %.6g), error %+.2f%%\n",
              (*c)["computed"].get<double>(), (*c)["expected"].get<double>(), ergun,
              100 * (*c)["error"].get<double>());
  EXPECT_NEAR((*c)["expected"].get<double>(), ergun, 1e-9 * ergun);
}

// The fixed sphere's drag coefficient against Clift, Grace & Weber's standard curve at the run's
// own Reynolds number (the coupler takes it from the fluid's metrics). A run of a few steps is far
// from the settled wake, so the check must fail there, saying by how much; the reference must be
// the curve's, which at Re 20 (20 to 260: 24/Re (1 + 0.1935 Re^0.6305)) is 2.735 and at Re 100
// 1.087 (docs/reference.md, docs/sphere-drag.md).
TEST(Checks, TheFixedSpheresDragIsHeldAgainstTheStandardCurveAtItsReynoldsNumber) {
  const std::string out = fresh_dir("checks-sphere-drag");
  const auto r =
      run({source("launch/scenes/sphere_drag.toml"), "--set", "domain.cells=[8,8,24]", "--set",
           "scene.duration=0.004", "--set", "checks.drag_coefficient=\"standard_curve\""},
          out);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto* c = check_of(r.summary, "drag_coefficient");
  ASSERT_TRUE(c) << r.summary.dump(2);
  const double re = r.summary["metrics"]["reynolds"].get<double>();
  EXPECT_NEAR(re, 20.0, 1e-9);
  const double curve = 24 / re * (1 + 0.1935 * std::pow(re, 0.6305));
  EXPECT_NEAR(curve, 2.735, 5e-4);
  EXPECT_NEAR((*c)["expected"].get<double>(), curve, 1e-12 * curve);
  const double error = (*c)["error"].get<double>();
  EXPECT_NEAR(error, r.summary["metrics"]["drag_coefficient"].get<double>() / curve - 1, 1e-12);
  EXPECT_EQ((*c)["pass"].get<bool>(), std::abs(error) <= 0.05) << c->dump(2);
  const double re100 = 100, curve100 = 24 / re100 * (1 + 0.1935 * std::pow(re100, 0.6305));
  EXPECT_NEAR(curve100, 1.087, 5e-4);
}

}  // namespace
}  // namespace coflux::test
