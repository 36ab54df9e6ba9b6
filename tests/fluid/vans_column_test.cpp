// Hagen-Poiseuille flow in the masked cylindrical column: water enters through the bottom at the
// superficial velocity U, leaves through a pressure outlet at the top, and only viscosity acts
// (Stokes flow, so the developed profile is reached within about 0.6 D of the inlet). The column is
// given by the DEM's own keys, walls.cylinder_axis and walls.cylinder_radius, on a box 17 cells
// wide: 16 cells across the diameter, one cell centre on the axis.
//   developed:  u(r) = 2 U (1 - r^2 / R^2),  flow rate Q = U pi R^2 in every cross-section.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "fluid_node/solver/models/vans/vans_solver.hpp"
#include "tests/fluid/vans_scene.hpp"

namespace coflux::fluid::vans {
namespace {

constexpr double kD = 8e-3, kH = kD / 16, kU = 0.002;  // m, m, m/s: Re = 16, but no advection

struct ColumnRun {
  double centreline = 0.0;  // u_z on the axis, halfway up
  double worst_flow_rate_error = 0.0;
  double open_area = 0.0;
};

ColumnRun run_column() {
  test::VansScene sc;
  const double w = 17 * kH, len = 3 * kD;
  sc.hi = "[" + std::to_string(w) + ", " + std::to_string(w) + ", " + std::to_string(len) + "]";
  sc.cells = "[17, 17, 24]";  // axial cells 2 h long: the developed flow does not vary along z
  sc.interval = 0.05;
  sc.fluid = {"effects = [\"viscosity\"]",
              "boundary_z_lo = \"inlet\"",
              "boundary_z_hi = \"outlet\"",
              "inlet_velocity = " + std::to_string(kU),
              "velocity = [0.0, 0.0, " + std::to_string(kU) + "]",
              "cfl = 0.9",
              "pressure_tolerance = 1e-12"};
  const std::string table = "[walls]\ncylinder_axis = [" + std::to_string(w / 2) + ", " +
                            std::to_string(w / 2) +
                            "]\ncylinder_radius = " + std::to_string(kD / 2) + "\n";
  // The walls table goes after the fluid lines (TOML tables may come in any order).
  test::VansScene full = sc;
  full.fluid.push_back(table);
  VansSolver solver(full.build("column"));
  // The slowest mode of the start-up decays like exp(-5.78 nu t / R^2) (j_0,1^2 = 5.78): after
  // 30 s (R^2 / nu = 16 s) it is down by 2e-5, far below the 3% the test allows.
  for (int i = 0; i < 600; ++i) solver.advance(0.05, {}, Eigen::Vector3d::Zero());
  const FlowState& st = solver.state();
  const MacLayout& m = st.mac;
  ColumnRun r;
  r.centreline = st.u[2][m.face(2, 8, 8, 12)];
  const double want = kU * std::numbers::pi * kD * kD / 4;
  for (int k = 0; k <= m.n[2]; ++k) {
    double q = 0.0, open = 0.0;
    for (int j = 0; j < m.n[1]; ++j)
      for (int i = 0; i < m.n[0]; ++i) {
        const size_t f = m.face(2, i, j, k);
        q += st.eps_face[2][f] * st.u[2][f] * m.face_area(2, {i, j, k});
        if (!st.closed_face(2, f)) open += m.face_area(2, {i, j, k});
      }
    r.worst_flow_rate_error = std::max(r.worst_flow_rate_error, std::abs(q - want) / want);
    r.open_area = open;
  }
  EXPECT_LT(solver.max_relative_divergence(), 1e-9);
  return r;
}

TEST(VansColumn, HagenPoiseuilleCentrelineAndTrueAreaFlowRate) {
  const ColumnRun r = run_column();
  const double area = std::numbers::pi * kD * kD / 4;
  std::printf("staircase open area / true area = %.5f\n", r.open_area / area);
  std::printf("centreline %.6g m/s = %.5f x 2U; worst flow-rate error %.3e\n", r.centreline,
              r.centreline / (2 * kU), r.worst_flow_rate_error);
  // The staircase differs from the circle by several per cent of the area; without the inlet
  // scaling the flow rate would be off by that much.
  EXPECT_GT(std::abs(r.open_area / area - 1.0), 1e-3);
  // The brief's figure: within 3% of 2U at 16 cells across the diameter.
  EXPECT_NEAR(r.centreline, 2 * kU, 0.03 * 2 * kU);
  // Every cross-section carries U times the true area to the pressure solver's tolerance: each
  // cell's flux balance is solved to 1e-12 relative (its scale is the flux through it), and a
  // section's error sums at most the 24 layers below it, so 1e-9 is a wide margin.
  EXPECT_LT(r.worst_flow_rate_error, 1e-9);
}

TEST(VansColumn, ColumnWiderThanTheDomainIsRefusedNamingTheKey) {
  test::VansScene sc;
  sc.hi = "[0.01, 0.01, 0.02]";
  sc.fluid = {"[walls]", "cylinder_axis = [0.005, 0.005]", "cylinder_radius = 0.006"};
  try {
    VansSolver solver(sc.build("wide"));
    FAIL() << "accepted a column wider than the domain";
  } catch (const scene::SceneError& e) {
    EXPECT_NE(std::string(e.what()).find("wide.toml:"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("walls.cylinder_radius"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace coflux::fluid::vans
