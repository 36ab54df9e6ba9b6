// The code_Saturne fluid side (fluid.engine = "code_saturne", docs/saturne.md) with real
// code_Saturne, the real launcher, coupler and dem_node over DDS:
//  * the fixed bed of launch/scenes/packed_bed.toml (gidaspow under model A, one cell per lattice
//    pitch) against Ergun's equation at the bed's own porosity and height, to the contract's 1%;
//    and its first 20 steps on two MPI ranks, whose fields must be the one rank's to 1e-6;
//  * the audit: code_Saturne's equations take the particles' force at the gradient they solve and
//    the particles at the one before, so once the flow is steady every step's imbalance must be
//    round-off and the pressure's relaxation, far below the force one grid cell carries (1/7000 of
//    the bed's): under 1e-6 over the run's second half;
//  * scene errors that name their key.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "common/h5/dataset.hpp"
#include "common/h5/file.hpp"
#include "tests/run_helpers.hpp"

namespace coflux::test {
namespace {

double ergun(double eps, double h, double u) {
  const double d = 2e-3, mu = 1e-3, rho = 1000;
  return h * (150 * mu * (1 - eps) * (1 - eps) * u / (eps * eps * eps * d * d) +
              1.75 * rho * (1 - eps) * u * u / (eps * eps * eps * d));
}

std::vector<double> balance(const std::string& out, const char* name) {
  const auto f = h5::File::open_read(out + "/run.h5");
  return f.root().open_group("balance").open_dataset(name).read_all_double();
}

std::vector<double> fluid_row(const std::string& out, const char* name, uint64_t row) {
  const auto f = h5::File::open_read(out + "/run.h5");
  std::vector<double> v;
  f.root().open_group("fields").open_group("fluid").open_dataset(name).read_row(row, v);
  return v;
}

RunResult packed_bed(const std::string& out, int ranks, double duration) {
  return run({source("launch/scenes/packed_bed.toml"), "--set", "fluid.engine=\"code_saturne\"",
              "--set", "scene.duration=" + std::to_string(duration), "--set",
              "output.average_from=" + std::to_string(duration / 2), "--fluid-ranks",
              std::to_string(ranks)},
             out, std::chrono::seconds(600));
}

TEST(SaturneFluid, PackedBedPressureDropIsErgunsOnOneAndTwoRanks) {
  // 0.1 s on one rank: the flow through the bed is steady within 0.05 s, the second half is
  // averaged.
  const std::string out = fresh_dir("saturne-packed-bed-1");
  const auto r = packed_bed(out, 1, 0.1);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  ASSERT_EQ(r.summary.value("status", ""), "ok") << r.summary.dump(2);
  const auto& m = r.summary["metrics"];
  const double eps = m["bed_porosity"].get<double>(), h = m["bed_height"].get<double>();
  const double dp = m["pressure_drop"].get<double>(), e = ergun(eps, h, 0.01);
  std::printf(
      "code_Saturne on 1 rank: eps %.4f, H %.2f mm, dP %.3f Pa, Ergun %.3f Pa (%+.2f%%), "
      "wall %.1f s\n",
      eps, 1e3 * h, dp, e, 100 * (dp / e - 1), r.summary["wall_s"]["total"].get<double>());
  EXPECT_NEAR(dp, e, 0.01 * e);

  const auto rel = balance(out, "rel_imbalance");
  ASSERT_GE(rel.size(), 100u);
  const double late = *std::max_element(rel.begin() + long(3 * rel.size() / 4), rel.end());
  std::printf(
      "  audit: largest relative imbalance of a step over the last quarter %.3g, "
      "cumulative %.3g\n",
      late, r.summary["balance"]["cumulative_rel_imbalance"].get<double>());
  EXPECT_LT(late, 1e-6);
  EXPECT_FALSE(r.summary["balance"]["enforced"].get<bool>());

  // The first 20 steps on two ranks: code_Saturne's last recorded fields, cell by cell as the
  // record keeps them, the one-rank run's to the solver's tolerance.
  const std::string out2 = fresh_dir("saturne-packed-bed-2");
  const auto r2 = packed_bed(out2, 2, 0.02);
  ASSERT_EQ(r2.exit_code, 0) << r2.output;
  ASSERT_EQ(r2.summary.value("status", ""), "ok") << r2.summary.dump(2);
  std::printf("code_Saturne on 2 ranks: 20 steps, wall %.1f s\n",
              r2.summary["wall_s"]["total"].get<double>());
  for (const char* name : {"velocity", "pressure", "pressure_gradient"}) {
    const auto a = fluid_row(out, name, 19), b = fluid_row(out2, name, 19);
    ASSERT_EQ(a.size(), b.size()) << name;
    double scale = 0, diff = 0;
    for (size_t i = 0; i < a.size(); ++i) {
      scale = std::max(scale, std::abs(a[i]));
      diff = std::max(diff, std::abs(a[i] - b[i]));
    }
    std::printf("  %s: largest difference %.3g of %.3g\n", name, diff, scale);
    // Not the last bits: the pressure solver stops at its tolerance (1e-8 of the residual), whose
    // iterates differ with the partition; 1e-6 of each field is far below any physical figure.
    EXPECT_LT(diff, 1e-6 * scale) << name;
  }
}

// One bead settling in a closed tank of still water (launch/scenes/settling_sphere.toml) with
// code_Saturne as the fluid: one way, the water code_Saturne holds at rest is the reservoir's, so
// the bead's terminal velocity is the reservoir run's to the last bits (its pressure gradient plus
// rho g is exactly hydrostatic); two way, the bead's wake moves the water a little, and the
// velocity must stay within the scene's 0.5% of the drag law's own.
TEST(SaturneFluid, SettlingBeadInATankReachesTheLawsTerminalVelocity) {
  auto settle = [](const std::string& name, std::vector<std::string> sets) {
    std::vector<std::string> args{source("launch/scenes/settling_sphere.toml")};
    for (const auto& s : sets) args.insert(args.end(), {"--set", s});
    const std::string out = fresh_dir(name);
    auto r = run(args, out, std::chrono::seconds(300));
    EXPECT_EQ(r.summary.value("status", ""), "ok") << r.output;
    return r;
  };
  const auto reservoir = settle("saturne-settle-reservoir", {});
  const std::vector<std::string> saturne{"fluid.engine=\"code_saturne\"", "fluid.model=\"vans\"",
                                         "fluid.vans_model=\"A\""};
  auto one_way = saturne;
  one_way.push_back("coupling.scheme=\"one_way\"");
  auto two_way = saturne;
  two_way.push_back("dem.porosity_model=\"divided\"");
  const auto a = settle("saturne-settle-one-way", one_way);
  const auto b = settle("saturne-settle-two-way", two_way);
  const double v0 = reservoir.summary["metrics"]["terminal_velocity"].get<double>();
  const double v1 = a.summary["metrics"]["terminal_velocity"].get<double>();
  const double v2 = b.summary["metrics"]["terminal_velocity"].get<double>();
  const double law = b.summary["checks"][0]["expected"].get<double>();
  std::printf(
      "terminal velocity: reservoir %.6f, code_Saturne one way %.6f, two way %.6f (%+.3f%% "
      "on the law's %.6f m/s)\n",
      v0, v1, v2, 100 * (v2 / law - 1), law);
  EXPECT_NEAR(v1, v0, 1e-12 * v0);
  EXPECT_NEAR(v2, law, 0.005 * law);
}

TEST(SaturneFluid, SceneErrorsNameTheKey) {
  struct Bad {
    std::vector<std::string> sets;
    const char* key;
  };
  const std::vector<Bad> bad{
      {{"coupling.scheme=\"semi_implicit\""}, "coupling.scheme"},
      {{"fluid.vans_model=\"B\"", "drag.law=\"paper\""}, "fluid.vans_model"},
      {{"output.checkpoint_every=10"}, "output.checkpoint_every"},
      {{"fluid.model=\"reservoir\""}, "fluid.model"},
      {{"fluid.effects=[\"advection\", \"gravity\", \"particle_coupling\"]"}, "fluid.effects"},
  };
  for (const auto& b : bad) {
    std::vector<std::string> argv{bin("saturne_node"),
                                  "--check-scene",
                                  "--scene",
                                  source("launch/scenes/packed_bed.toml"),
                                  "--set",
                                  "fluid.engine=\"code_saturne\""};
    for (const auto& s : b.sets) argv.insert(argv.end(), {"--set", s});
    runtime::SpawnOptions o;
    o.capture_stdout = true;
    o.stderr_file = "=stdout";
    runtime::ChildProcess p(argv, o);
    std::string said;
    while (auto line = p.read_line(std::chrono::seconds(20))) said += *line + "\n";
    const auto code = p.wait_for(std::chrono::seconds(20));
    ASSERT_TRUE(code);
    EXPECT_EQ(*code, 2) << said;
    EXPECT_NE(said.find(b.key), std::string::npos) << said;
    // Where the value came from: the scene's file and line, or the --set that gave it.
    EXPECT_TRUE(said.find("packed_bed.toml:") != std::string::npos ||
                said.find(std::string("--set ") + b.key) != std::string::npos)
        << said;
  }
}

}  // namespace
}  // namespace coflux::test
