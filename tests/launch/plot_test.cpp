// coflux plot on real runs: the PNGs it writes are plots, and the pressure-drop series it
// computes (--csv) equals one computed here from run.h5 with the HDF5 wrapper, and is zero in a
// tank of still water.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <sstream>

#include "common/h5/dataset.hpp"
#include "common/h5/file.hpp"
#include "tests/launch/png_check.hpp"
#include "tests/run_helpers.hpp"

using namespace coflux::test;
namespace h5 = coflux::h5;
namespace fs = std::filesystem;

namespace {

struct Tool {
  int code = -1;
  std::string output;
};

Tool plot(const std::vector<std::string>& args, const std::string& log) {
  std::vector<std::string> argv{bin("coflux"), "plot"};
  argv.insert(argv.end(), args.begin(), args.end());
  coflux::runtime::SpawnOptions o;
  o.stdout_file = log;
  o.stderr_file = "=stdout";
  o.env = loopback_env();
  coflux::runtime::ChildProcess p(argv, o);
  const auto c = p.wait_for(std::chrono::seconds(60));
  return {c ? *c : -1, read_file(log)};
}

std::vector<std::vector<double>> read_csv(const std::string& path, std::string& header) {
  std::ifstream f(path);
  std::getline(f, header);
  std::vector<std::vector<double>> rows;
  for (std::string line; std::getline(f, line);) {
    std::vector<double> r;
    std::stringstream s(line);
    for (std::string cell; std::getline(s, cell, ',');) r.push_back(std::stod(cell));
    rows.push_back(r);
  }
  return rows;
}

h5::Dataset open(const h5::File& f, const std::string& group, const std::string& sub,
                 const std::string& name) {
  return f.root().open_group(group).open_group(sub).open_dataset(name);
}

}  // namespace

// The settling sphere in a closed tank of still water solved by vans (fluid_settling_sphere):
// the fluid's pressure is computed, not prescribed, and the bead's drag reaction enters it.
TEST(Plot, PressureDropOfStillWaterIsZeroAndMatchesTheRecord) {
  const std::string out = fresh_dir("plot");
  // 50 coupling steps: the bead is falling, the water still. It stops before the bead's centre
  // first crosses a cell face (0.94 m, at t = 0.068 s): each crossing changes the porosity of two
  // cells, and the water's response to that (vans' continuity source) shifts the whole tank's
  // pressure by about 2 Pa for a few steps (docs/img/plot_fluid_settling_sphere_*.png), which is
  // the fluid model's behaviour, not hydrostatics, and not what this test is about.
  constexpr double kDuration = 0.05;
  const auto r = run({source("launch/scenes/fluid_settling_sphere.toml"), "--set",
                      "scene.duration=" + std::to_string(kDuration)},
                     out);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const std::string csv = out + "/series.csv";
  const auto t = plot({out, "--csv", csv}, out + "/plot.out");
  ASSERT_EQ(t.code, 0) << t.output;
  for (const char* png : {"bed_and_pressure.png", "balance.png", "kinetic_energy.png"}) {
    const std::string path = out + "/plots/" + png;
    EXPECT_NE(t.output.find(path), std::string::npos) << "not printed: " << path << "\n"
                                                      << t.output;
    EXPECT_TRUE(is_sensible_plot(path));
  }
  // No inlet table in this scene: no dP-U plots.
  EXPECT_FALSE(fs::exists(out + "/plots/dp_vs_u.png"));

  std::string header;
  const auto rows = read_csv(csv, header);
  ASSERT_EQ(header, "step,time_s,pressure_drop_Pa,bed_height_m");

  // The same quantities from run.h5, here: the scene's numbers are the test's own (tank 0.1 x 0.1
  // x 1 m, 5 x 5 x 50 cells, rho_f 1000, g_z -9.81, d 2 mm).
  const h5::File f = h5::File::open_read(out + "/run.h5");
  const auto steps = f.root().open_group("steps").open_dataset("step").read_all_u64();
  ASSERT_EQ(rows.size(), steps.size());
  ASSERT_GE(steps.size(), 40u);
  const auto grad = open(f, "fields", "fluid", "pressure_gradient");
  const auto rho = open(f, "fields", "fluid", "density").read_all_double();
  const auto pos = f.root().open_group("particles").open_dataset("position");
  constexpr int nx = 5, ny = 5, nz = 50;
  constexpr double hz = 1.0 / nz, gz = -9.81;
  // The bead's radius as recorded: snapshots are single precision (msgs/coflux.idl).
  const double radius = double(float(2e-3)) / 2;
  // The hydrostatic head rho_f |g| H, 9810 Pa: the size of the terms the integral cancels, so its
  // round-off is ~1e-16 of it; a sign slip (dp/dz + rho_f g_z) would show as 2 rho_f |g| H.
  const double head = 1000.0 * 9.81 * 1.0;
  // In a closed tank the only load beyond hydrostatic is the bead's drag reaction: the water's
  // net vertical momentum is zero (u.n = 0 on every wall), so dP A = drag - wall shear, and the
  // drag of a bead released at rest rises from 0 towards its buoyant weight. So 0 <= dP <= the
  // bead's buoyant weight per area, (rho_p - rho_f) g pi d^3 / 6 / A = 5.9e-3 Pa, give or take
  // 10% for the pressure solve and the porosity of the bead's cell.
  const double bead = (2442.0 - 1000.0) * 9.81 * M_PI * 8e-9 / 6.0 / 0.01;
  double worst = 0;
  for (size_t s = 0; s < steps.size(); ++s) {
    std::vector<double> g, x;
    grad.read_row(s, g);
    pos.read_row(s, x);
    ASSERT_EQ(g.size(), size_t(3 * nx * ny * nz));
    double sum = 0;
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i) {
        double column = 0;
        for (int k = 0; k < nz; ++k)
          column -= (g[3 * (i + nx * (j + ny * k)) + 2] - rho[s] * gz) * hz;
        sum += column;
      }
    const double dp = sum / (nx * ny);
    EXPECT_EQ(rows[s][0], double(steps[s]));
    EXPECT_NEAR(rows[s][2], dp, 1e-12 * head) << "step " << steps[s];
    EXPECT_LE(rows[s][2], 1.1 * bead) << "step " << steps[s];
    EXPECT_GE(rows[s][2], -0.1 * bead) << "step " << steps[s];
    worst = std::max(worst, std::fabs(rows[s][2]));
    // One particle: its 99th percentile is its own height.
    EXPECT_NEAR(rows[s][3], x[2] + radius, 1e-12) << "step " << steps[s];
  }
  std::cerr << "largest |dP| of still water: " << worst << " Pa (bead weight per area " << bead
            << " Pa)\n";
  EXPECT_LT(rows.back()[3], 0.95 + radius);  // the bead fell, so the series is not a constant
}

// The default scene's bed under model B: its beads feel buoyancy from the header's density, so the
// pressure gradient is neither sent nor recorded, and the plots take the pressure drop the fluid
// measured and recorded itself. Once the bed is fluidized that drop carries the buoyant bed
// weight per area (momentum: the fluid holds the bed up), whatever the drag law.
TEST(Plot, AModelBBedPlotsThePressureDropTheFluidRecorded) {
  const std::string out = fresh_dir("plot-bed");
  const auto r = run({source("launch/scenes/fluidized_bed_small.toml"), "--set",
                      "scene.duration=0.4", "--set", "output.record_every=50"},
                     out);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const std::string csv = out + "/series.csv";
  const auto t = plot({out, "--csv", csv}, out + "/plot.out");
  ASSERT_EQ(t.code, 0) << t.output;
  EXPECT_TRUE(is_sensible_plot(out + "/plots/bed_and_pressure.png"));

  const h5::File f = h5::File::open_read(out + "/run.h5");
  EXPECT_FALSE(f.root().open_group("fields").open_group("fluid").has("pressure_gradient"));
  const auto dp = open(f, "fields", "fluid", "pressure_drop").read_all_double();
  const auto time = f.root().open_group("steps").open_dataset("time").read_all_double();
  std::string header;
  const auto rows = read_csv(csv, header);
  ASSERT_EQ(rows.size(), dp.size());
  ASSERT_EQ(rows.size(), 40u);
  // 2,000 beads of 2 mm, rho_p 2442, in water, on the 20 x 20 mm section.
  const double weight = 2000 * (2442.0 - 1000.0) * 9.81 * M_PI * 8e-9 / 6.0 / 4e-4;
  double late = 0;
  int n = 0;
  for (size_t s = 0; s < rows.size(); ++s) {
    ASSERT_TRUE(std::isfinite(dp[s])) << "step row " << s;
    // The CSV prints the shortest digits that read back exactly: the recorded value itself.
    EXPECT_EQ(rows[s][2], dp[s]) << "row " << s;
    if (time[s] >= 0.2) late += dp[s], ++n;
  }
  late /= n;
  std::cerr << "recorded pressure drop over 0.2-0.4 s: " << late << " Pa (buoyant weight " << weight
            << " Pa)\n";
  // Within 2%, the mark for the fluidized drop (docs/validation.md: +0.3% over 0.5-1 s).
  EXPECT_NEAR(late / weight, 1.0, 0.02);
}

TEST(Plot, RefusesFoldersItCannotPlot) {
  const std::string out = fresh_dir("plot-unrecorded");
  const auto r = run({source("launch/scenes/settling_sphere.toml"), "--set", "scene.duration=0.01",
                      "--set", "output.record_every=0"},
                     out);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  ASSERT_FALSE(fs::exists(out + "/run.h5"));
  const auto t = plot({out}, out + "/plot.out");
  EXPECT_EQ(t.code, 2) << t.output;
  EXPECT_NE(t.output.find("not recorded"), std::string::npos) << t.output;
  EXPECT_FALSE(fs::exists(out + "/plots/balance.png"));

  const std::string empty = fresh_dir("plot-empty");
  const auto e = plot({empty}, fs::temp_directory_path() / "coflux-plot-empty.out");
  EXPECT_EQ(e.code, 2) << e.output;
  EXPECT_NE(e.output.find("neither run.h5 nor summary.json"), std::string::npos) << e.output;
}
