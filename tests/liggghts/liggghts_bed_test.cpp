// The LIGGGHTS side's particle half without the bus: real LIGGGHTS (Debian libliggghts) behind
// liggghts_node/solver, driven as liggghts_node drives it. What it must get right is that the
// fluid force coflux hands over is the force LIGGGHTS integrates, whole, from the first kick of
// the interval, and that LIGGGHTS's own measure of it (the momentum audit's particle side) is that
// impulse; and that the scene's beads, gravity and contact law are the ones dem_node would run.
#include "liggghts_node/solver/liggghts_bed.hpp"

#include <gtest/gtest.h>
#include <mpi.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "common/scene_grid.hpp"
#include "dem_node/solver/dem_solver.hpp"
#include "liggghts_node/solver/liggghts_input.hpp"
#include "tests/dem/dem_test_scene.hpp"

namespace coflux::liggghts {
namespace {

using dem::test::bead_mass;
using dem::test::bead_scene;
using Eigen::Vector3d;

std::string work_dir(const std::string& name) {
  const auto d = std::filesystem::temp_directory_path() /
                 ("coflux-liggghts-test-" + name + "-" + std::to_string(::getpid()));
  std::filesystem::create_directories(d);
  return d.string();
}

struct Bed {
  scene::Scene scene;
  Grid grid;
  dem::DemSolver coupling;
  LiggghtsBed bed;
  dem::Particles local;
  Bed(scene::Scene s, const std::string& name)
      : scene(std::move(s)),
        grid(grid_from_scene(scene)),
        coupling(scene, grid, dem::Integrator::external),
        bed(MPI_COMM_WORLD, scene, grid, coupling.particles(), work_dir(name),
            work_dir(name) + "/liggghts.log") {}
  const dem::Particles& read() {
    local.resize(bed.local_count());
    bed.read_local(local);
    return local;
  }
};

// A constant force on a free bead gives it exactly F dt / m per interval, and LIGGGHTS measures
// exactly F dt: velocity Verlet is exact for a constant force. Were the first half kick of an
// interval left with the last interval's force, the second interval would give 0.95 F2 + 0.05 F1.
TEST(LiggghtsBed, FluidForceIsIntegratedWholeFromTheFirstKickOfTheInterval) {
  Bed b(bead_scene({{0.01, 0.01, 0.01}}, {{0, 0, 0}}, {}), "force");
  const double dt = 1e-5, m = bead_mass();
  dem::Forces f;
  f.assign(1);
  f.fz[0] = 1e-4;
  b.read();  // as liggghts_node does: the beads read, their forces handed back in that order
  b.bed.set_fluid_forces(f);
  Vector3d impulse = b.bed.advance();
  EXPECT_NEAR(impulse.z(), 1e-4 * dt, 1e-12 * 1e-4 * dt);
  EXPECT_NEAR(b.read().vz[0], 1e-4 * dt / m, 1e-12 * 1e-4 * dt / m);

  f.fx[0] = 2e-4;
  f.fz[0] = -1e-4;
  b.read();
  b.bed.set_fluid_forces(f);
  impulse = b.bed.advance();
  EXPECT_NEAR(impulse.x(), 2e-4 * dt, 1e-12 * 2e-4 * dt);
  EXPECT_NEAR(impulse.z(), -1e-4 * dt, 1e-12 * 1e-4 * dt);
  EXPECT_NEAR(b.read().vx[0], 2e-4 * dt / m, 1e-12 * 2e-4 * dt / m);
  EXPECT_NEAR(b.read().vz[0], 0.0, 1e-12 * 1e-4 * dt / m);
  EXPECT_EQ(b.bed.step(), 20);
}

// The scene's gravity is LIGGGHTS's fix gravity: free fall, exact under velocity Verlet.
TEST(LiggghtsBed, GravityOfTheSceneFallsFreely) {
  Bed b(bead_scene({{0.01, 0.01, 0.015}}, {{0, 0, 0}},
                   {"dem.effects=[\"gravity\"]", "gravity.g=[0.0, 0.0, -9.81]"}),
        "gravity");
  dem::Forces none;
  none.assign(1);
  b.read();
  b.bed.set_fluid_forces(none);
  for (int k = 0; k < 100; ++k) b.bed.advance();
  const double t = 100 * 1e-5;
  EXPECT_NEAR(b.read().vz[0], -9.81 * t, 1e-12 * 9.81 * t);
  EXPECT_NEAR(b.read().z[0], 0.015 - 0.5 * 9.81 * t * t, 1e-12);
}

// A bead dropped on the floor under hertz_mindlin bounces back with the scene's restitution, as it
// does under dem_node's own hertz_mindlin (the same Tsuji form): the LIGGGHTS side runs the
// scene's contact law, not LIGGGHTS's defaults.
TEST(LiggghtsBed, HertzMindlinBounceKeepsTheScenesRestitution) {
  const double v0 = 0.5;
  for (const double e : {0.5, 0.9}) {
    Bed b(bead_scene({{0.01, 0.01, 0.00105}}, {{0, 0, -v0}},
                     {"contacts.model=\"hertz_mindlin\"", "contacts.youngs_modulus=5.0e6",
                      "walls.planes=[\"z_lo\"]", "contacts.wall_restitution=" + std::to_string(e)}),
          "bounce");
    dem::Forces none;
    none.assign(1);
    b.read();
    b.bed.set_fluid_forces(none);
    for (int k = 0; k < 200 && !(b.read().z[0] > 0.00105 && b.read().vz[0] > 0); ++k)
      b.bed.advance();
    // 200 intervals of 1e-5 s hold the whole contact (about 0.4 ms) and the flight back up.
    EXPECT_NEAR(b.read().vz[0] / v0, e, 0.01 * e) << "wall restitution " << e;
  }
}

// A user's own LIGGGHTS input for the granular part (dem.liggghts_script) takes the place of the
// one coflux writes: here the same Hertz-Mindlin floor, written by hand with another wall
// restitution than the scene's, which is the one the bead then keeps.
TEST(LiggghtsBed, UsersOwnGranularInputReplacesTheScenes) {
  const std::string script = work_dir("script") + "/in.granular";
  std::ofstream(script)
      << R"(# a user's granular part: materials, contact law, the floor, integration
fix mat1 all property/global youngsModulus peratomtype 5.0e6 5.0e6
fix mat2 all property/global poissonsRatio peratomtype 0.25 0.25
fix mat3 all property/global coefficientRestitution peratomtypepair 2 0.9 0.7 0.7 0.9
fix mat4 all property/global coefficientFriction peratomtypepair 2 0.3 0.3 0.3 0.3
pair_style gran model hertz tangential history
pair_coeff * *
fix floor all wall/gran model hertz tangential history primitive type 2 zplane 0.0
fix integrate all nve/sphere
)";
  const double v0 = 0.5;
  // The scene asks for no contacts and a wall restitution of 0.9: the script's 0.7 must win.
  Bed b(bead_scene({{0.01, 0.01, 0.00105}}, {{0, 0, -v0}},
                   {"dem.liggghts_script=\"" + script + "\"", "contacts.wall_restitution=0.9"}),
        "script");
  dem::Forces none;
  none.assign(1);
  for (int k = 0; k < 200 && !(b.read().z[0] > 0.00105 && b.read().vz[0] > 0); ++k) {
    b.bed.set_fluid_forces(none);
    b.bed.advance();
  }
  EXPECT_NEAR(b.read().vz[0] / v0, 0.7, 0.01 * 0.7);
}

// The beads start where the scene puts them, in the scene's order, and the side reads them back
// whole (every rank holds them all after gather()).
TEST(LiggghtsBed, BeadsStartWhereTheScenePutsThem) {
  std::vector<Vector3d> at;
  for (int i = 0; i < 8; ++i)
    at.emplace_back(0.003 + 0.002 * i, 0.01 - 0.001 * i, 0.004 + 0.0015 * i);
  Bed b(bead_scene(at, std::vector<Vector3d>(8, Vector3d(0.01, 0, 0)), {}), "start");
  dem::Particles all;
  b.bed.gather(all);
  ASSERT_EQ(all.size(), 8u);
  for (size_t i = 0; i < 8; ++i) {
    EXPECT_DOUBLE_EQ(all.x[i], at[i].x());
    EXPECT_DOUBLE_EQ(all.y[i], at[i].y());
    EXPECT_DOUBLE_EQ(all.z[i], at[i].z());
    EXPECT_DOUBLE_EQ(all.vx[i], 0.01);
    EXPECT_NEAR(all.diameter[i], 2e-3, 1e-15);
    EXPECT_NEAR(all.mass[i], bead_mass(), 1e-12 * bead_mass());
  }
}

// What the LIGGGHTS side cannot run as dem_node would is refused at once, naming the key.
TEST(LiggghtsScene, RefusesWhatLiggghtsDoesNotRunNamingTheKey) {
  const std::vector<std::pair<std::vector<std::string>, std::string>> cases = {
      {{"dem.effects=[\"drag\", \"virtual_mass\"]"}, "dem.effects"},
      {{"dem.effects=[\"viscous_damping\"]"}, "dem.effects"},
      {{"contacts.model=\"nscd\""}, "contacts.model"},
      {{"contacts.model=\"linear_spring_dashpot\""}, "contacts.model"},
      {{"coupling.scheme=\"semi_implicit\""}, "coupling.scheme"},
      {{"fluid.boundary_z_hi=\"outlet\""}, "walls.planes"},
      {{"dem.liggghts_script=\"/nonexistent/in.granular\""}, "dem.liggghts_script"},
      {{"particles.diameters=[0.001, 0.002]"}, "particles.diameters"},
  };
  for (const auto& [sets, key] : cases) {
    const auto s = bead_scene({{0.01, 0.01, 0.01}}, {{0, 0, 0}}, sets);
    try {
      check_liggghts_scene(s);
      ADD_FAILURE() << "accepted " << sets[0];
    } catch (const std::exception& e) {
      EXPECT_NE(std::string(e.what()).find(key), std::string::npos) << e.what();
    }
  }
  EXPECT_NO_THROW(
      check_liggghts_scene(bead_scene({{0.01, 0.01, 0.01}}, {{0, 0, 0}},
                                      {"dem.effects=[\"gravity\", \"drag\", \"pressure_gradient\"]",
                                       "contacts.model=\"hertz_mindlin\""})));
}

}  // namespace
}  // namespace coflux::liggghts

int main(int argc, char** argv) {
  MPI_Init(&argc, &argv);
  ::testing::InitGoogleTest(&argc, argv);
  const int rc = RUN_ALL_TESTS();
  MPI_Finalize();
  return rc;
}
