// Initial states: a random pour places non-overlapping beads in the column, bottom layers first;
// a bed saved to HDF5 by particles.save_file, or a dem_node checkpoint of another run (another drag
// law, say), starts the next run bit for bit; a lattice fills
// the 42.3 mm column from the bottom up with non-overlapping beads inside the wall and the domain;
// a CSV bed is read back exactly; bad input is refused naming the key (and the file line).
#include "dem_node/solver/initial_state.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>

#include "common/h5/checkpoint_file.hpp"
#include "common/scene.hpp"
#include "common/scene_grid.hpp"
#include "common/state_block.hpp"
#include "dem_node/solver/bed_file.hpp"
#include "dem_node/solver/checkpoint.hpp"
#include "dem_node/solver/dem_solver.hpp"
#include "tests/dem/pour_column_scene.hpp"

namespace coflux::dem {
namespace {

const std::string kColumn =
    test::column_scene("column", 0.1, 0.3, "[4, 4, 24]", 1e-4, R"(init = "lattice"
lattice_lo = [0.0, 0.0, 0.0]
lattice_hi = [0.0423, 0.0423, 0.3]
[dem]
substeps = 100
[contacts]
model = "hertz_mindlin"
)");

TEST(InitialState, LatticeFillsTheColumnBottomUpWithoutOverlap) {
  const auto s = scene::Scene::load_text(kColumn, "column.toml", {"particles.count=2000"});
  const Grid g = grid_from_scene(s);
  const auto st = initial_state(s, g);
  ASSERT_EQ(st.positions.size(), 2000u);
  const double d = 2e-3, r = 0.02115;
  double zmax = 0;
  for (size_t i = 0; i < st.positions.size(); ++i) {
    const auto& x = st.positions[i];
    EXPECT_LE(std::hypot(x.x() - r, x.y() - r), r - 0.5 * d + 1e-15) << i;  // inside the wall
    EXPECT_GE(x.z() - 0.5 * d, -1e-15) << i;                                // above the floor
    zmax = std::max(zmax, x.z());
    for (size_t j = 0; j < i; ++j)
      ASSERT_GE((x - st.positions[j]).norm(), d * (1 - 1e-12)) << i << " " << j;
  }
  // Bottom up: 2000 beads at a 2.1 mm pitch in a 42.3 mm circle (about 300 per layer) need about
  // seven layers, far below the 300 mm the box allows.
  EXPECT_LT(zmax, 0.02);
}

// The fcc lattice: every bead's nearest neighbours sit at the pitch (twelve of them inside the
// bulk), and a box of whole cubic cells (side 2 pitch / sqrt(2), four beads each) holds solid
// pi / (3 sqrt(2)) / 1.05^3: porosity 0.3603 at the default pitch, the densest random packing's.
TEST(InitialState, FccLatticeHasTwelveNeighboursAtThePitchAndTheDensestPorosity) {
  const auto s =
      scene::Scene::load_text(kColumn, "column.toml",
                              {"particles.lattice_kind=\"fcc\"", "walls.cylinder_radius=0.5",
                               "particles.lattice_hi=[0.0423, 0.0423, 0.03]"});
  const auto st = initial_state(s, grid_from_scene(s));
  const double d = 2e-3, pitch = 1.05 * d, step = pitch / std::numbers::sqrt2;
  // Three cubic cells a side, from half a step below the third site on each axis.
  const Eigen::Vector3d lo = Eigen::Vector3d::Constant(0.5 * d + 1.5 * step),
                        hi = lo + Eigen::Vector3d::Constant(6 * step);
  size_t inside = 0;
  for (size_t i = 0; i < st.positions.size(); ++i) {
    const auto& x = st.positions[i];
    int near = 0;
    double nearest = 1.0;
    for (size_t j = 0; j < st.positions.size(); ++j) {
      if (j == i) continue;
      const double r = (x - st.positions[j]).norm();
      nearest = std::min(nearest, r);
      near += r < pitch * (1 + 1e-9);
    }
    ASSERT_NEAR(nearest, pitch, 1e-12) << i;
    if ((x.array() >= lo.array()).all() && (x.array() < hi.array()).all()) {
      ++inside;
      EXPECT_EQ(near, 12) << i;
    }
  }
  EXPECT_EQ(inside, 4u * 27u);
  const double solid = double(inside) * std::numbers::pi * d * d * d / 6 / (hi - lo).prod();
  EXPECT_NEAR(1 - solid, 1 - std::numbers::pi / (3 * std::numbers::sqrt2) / std::pow(1.05, 3),
              1e-12);
  EXPECT_NEAR(1 - solid, 0.3603, 1e-4);
}

TEST(InitialState, LatticeRefusesMoreParticlesThanItHolds) {
  try {
    const auto s = scene::Scene::load_text(
        kColumn, "column.toml",
        {"particles.count=2000", "particles.lattice_hi=[0.0423,0.0423,0.004]"});
    initial_state(s, grid_from_scene(s));
    FAIL() << "expected a refusal";
  } catch (const scene::SceneError& e) {
    EXPECT_NE(std::string(e.what()).find("particles.count"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("holds only"), std::string::npos) << e.what();
  }
}

TEST(InitialState, CsvBedIsReadBackExactly) {
  const auto dir =
      std::filesystem::temp_directory_path() / ("coflux-init-" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  {
    std::ofstream f(dir / "bed.csv");
    f << "# x,y,z,vx,vy,vz\n0.01,0.01,0.01,0,0,-0.1\n0.0125,0.02,0.03,0.5,0,0\n";
  }
  const std::string scene_path = (dir / "scene.toml").string();
  std::string text = kColumn;
  text.replace(text.find("init = \"lattice\""), 16, "init = \"file\"\nfile = \"bed.csv\"");
  {
    std::ofstream f(scene_path);
    f << text;
  }
  const auto s = scene::Scene::load_file(scene_path);
  const Grid g = grid_from_scene(s);
  DemSolver solver(s, g);
  ASSERT_EQ(solver.particles().size(), 2u);
  EXPECT_EQ(solver.particles().y[1], 0.02);
  EXPECT_EQ(solver.particles().vz[0], -0.1);
  EXPECT_EQ(solver.particles().vx[1], 0.5);

  {
    std::ofstream f(dir / "bed.csv", std::ios::app);
    f << "0.01,0.02\n";
  }
  try {
    initial_state(s, g);
    FAIL() << "expected a refusal";
  } catch (const scene::SceneError& e) {
    EXPECT_NE(std::string(e.what()).find("bed.csv:4: 2 fields; expected x,y,z"), std::string::npos)
        << e.what();
    EXPECT_NE(std::string(e.what()).find("particles.file"), std::string::npos) << e.what();
  }
}

// A line read only in part is a bed other than the file's: trailing junk in a number, a column
// too many, an empty field or a non-finite value is refused naming the line and the field.
TEST(InitialState, CsvLinesAreParsedStrictly) {
  const auto dir =
      std::filesystem::temp_directory_path() / ("coflux-strict-" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const std::string scene_path = (dir / "scene.toml").string();
  std::string text = kColumn;
  text.replace(text.find("init = \"lattice\""), 16, "init = \"file\"\nfile = \"bed.csv\"");
  std::ofstream(scene_path) << text;
  const auto s = scene::Scene::load_file(scene_path);
  const Grid g = grid_from_scene(s);
  const std::pair<const char*, const char*> cases[] = {
      {"0.01,0.01,0.5xyz", "bed.csv:2: field 3 '0.5xyz' is not a number"},
      // Four fields are x,y,z,d (docs/polydisperse.md), but not after a line of three.
      {"0.01,0.01,0.01,abc", "bed.csv:2: 4 fields, and the first particle's line has 3"},
      {"0.01,0.01,0.01,0,0,0,0.002,1", "bed.csv:2: 8 fields; expected x,y,z or x,y,z,vx,vy,vz"},
      {"0.01,,0.01", "bed.csv:2: field 2 '' is not a number"},
      {"0.01,0.01,0.01,", "bed.csv:2: 4 fields"},
      {"0.01 0.01 0.01 7", "bed.csv:2: 4 fields"},
      {"0.01,0.01,inf", "bed.csv:2: field 3 is not finite"},
      {"0.01,0.01,0x10", "bed.csv:2: field 3 '0x10' is not a number"},
  };
  for (const auto& [line, why] : cases) {
    std::ofstream(dir / "bed.csv") << "0.01,0.01,0.02\n" << line << "\n";
    try {
      initial_state(s, g);
      ADD_FAILURE() << "accepted: " << line;
    } catch (const scene::SceneError& e) {
      EXPECT_NE(std::string(e.what()).find(why), std::string::npos) << line << ": " << e.what();
    }
  }
  // Blanks around fields, blank and comment lines, and CRLF endings are a CSV's own.
  std::ofstream(dir / "bed.csv") << "# x, y, z\r\n 0.01 , 0.01 , 0.02\r\n\r\n0.02 0.02 0.02\n";
  EXPECT_EQ(initial_state(s, g).positions.size(), 2u);
}

TEST(InitialState, ListWithoutPositionsIsRefused) {
  std::string text = kColumn;
  text.replace(text.find("init = \"lattice\""), 16, "init = \"list\"");
  const auto s = scene::Scene::load_text(text, "column.toml");
  try {
    initial_state(s, grid_from_scene(s));
    FAIL();
  } catch (const scene::SceneError& e) {
    EXPECT_NE(std::string(e.what()).find("particles.positions"), std::string::npos) << e.what();
  }
}

TEST(InitialState, PourPlacesBeadsApartInsideTheColumnBottomUp) {
  std::string text = kColumn;
  text.replace(text.find("init = \"lattice\""), 16,
               "init = \"pour\"\npour_lo = [0.0, 0.0, 0.01]\npour_hi = [0.0423, 0.0423, 0.05]");
  const auto s = scene::Scene::load_text(text, "column.toml", {"particles.count=3000"});
  const auto st = initial_state(s, grid_from_scene(s));
  ASSERT_EQ(st.positions.size(), 3000u);
  const double d = 2e-3, r = 0.02115;
  for (size_t i = 0; i < st.positions.size(); ++i) {
    const auto& x = st.positions[i];
    EXPECT_LE(std::hypot(x.x() - r, x.y() - r), r - 0.5 * d + 1e-15) << i;
    EXPECT_GE(x.z(), 0.01 + 0.5 * d - 1e-15) << i;
    EXPECT_LE(x.z(), 0.05 - 0.5 * d + 1e-15) << i;
    if (i > 0) {  // bottom layers first
      EXPECT_GE(std::floor((x.z() - 0.011) / d), std::floor((st.positions[i - 1].z() - 0.011) / d))
          << i;
    }
    for (size_t j = 0; j < i; ++j) ASSERT_GE((x - st.positions[j]).norm(), d) << i << " " << j;
  }
  // 3000 beads in 40 mm of the column is a solid fraction of 0.22, which random addition reaches;
  // 12,000 (0.89) is beyond its jamming limit (0.38), and the refusal says so.
  try {
    initial_state(scene::Scene::load_text(text, "column.toml", {"particles.count=12000"}),
                  grid_from_scene(s));
    FAIL() << "expected a refusal";
  } catch (const scene::SceneError& e) {
    EXPECT_NE(std::string(e.what()).find("particles.count"), std::string::npos) << e.what();
  }
}

// The same beads, bit for bit: where, how fast, how big and how heavy.
void expect_same_bed(const Particles& q, const Particles& p) {
  ASSERT_EQ(q.size(), p.size());
  for (size_t i = 0; i < p.size(); ++i) {
    ASSERT_EQ(q.x[i], p.x[i]) << i;
    ASSERT_EQ(q.y[i], p.y[i]) << i;
    ASSERT_EQ(q.z[i], p.z[i]) << i;
    ASSERT_EQ(q.vx[i], p.vx[i]) << i;
    ASSERT_EQ(q.vz[i], p.vz[i]) << i;
    ASSERT_EQ(q.diameter[i], p.diameter[i]) << i;
    ASSERT_EQ(q.mass[i], p.mass[i]) << i;
  }
}

// kColumn written to a folder of its own, so that files named relative to the scene land there.
struct ColumnSceneDir {
  std::filesystem::path dir;
  std::string scene_path;
  explicit ColumnSceneDir(const std::string& name)
      : dir(std::filesystem::temp_directory_path() /
            ("coflux-" + name + "-" + std::to_string(::getpid()))),
        scene_path((dir / "scene.toml").string()) {
    std::filesystem::create_directories(dir);
    std::ofstream(scene_path) << kColumn;
  }
  ~ColumnSceneDir() { std::filesystem::remove_all(dir); }
};

TEST(InitialState, Hdf5BedSavedByOneRunStartsTheNextExactly) {
  const ColumnSceneDir at("h5bed");
  const auto& dir = at.dir;
  const std::string& scene_path = at.scene_path;
  const auto first = scene::Scene::load_file(
      scene_path,
      {"particles.count=500", "particles.save_file=\"bed.h5\"", "dem.effects=[\"gravity\"]"});
  DemSolver a(first, grid_from_scene(first));
  a.advance(1e-4);  // moving beads: the velocities are saved too
  EXPECT_EQ(save_bed_if_asked(first, a.particles()), (dir / "bed.h5").string());

  const auto second =
      scene::Scene::load_file(scene_path, {"particles.init=\"file\"", "particles.file=\"bed.h5\""});
  DemSolver b(second, grid_from_scene(second));
  const auto& p = a.particles();
  expect_same_bed(b.particles(), p);
  EXPECT_NE(p.vz[0], 0.0);

  try {
    initial_state(scene::Scene::load_file(
                      scene_path, {"particles.init=\"file\"", "particles.file=\"missing.h5\""}),
                  grid_from_scene(second));
    FAIL() << "expected a refusal";
  } catch (const scene::SceneError& e) {
    EXPECT_NE(std::string(e.what()).find("particles.file"), std::string::npos) << e.what();
  }
}

TEST(InitialState, AnotherRunsDemCheckpointStartsANewRunFromItsBed) {
  // The 97 mm column's runs at m·n = 2.8 and 3.2 start from the m·n = 3.0 run's fluidized bed:
  // the new run (another law, so another scene) takes the particles as they were at t_K.
  const ColumnSceneDir at("ckbed");
  const auto& dir = at.dir;
  const std::string& scene_path = at.scene_path;
  const auto first =
      scene::Scene::load_file(scene_path, {"particles.count=500", "dem.effects=[\"gravity\"]"});
  DemSolver a(first, grid_from_scene(first));
  for (int i = 0; i < 3; ++i) a.advance(1e-4);
  write_checkpoint((dir / "step_000000003").string(), first, grid_from_scene(first), "run-a", 3,
                   3e-4, a);

  const auto second = scene::Scene::load_file(
      scene_path,
      {"particles.init=\"file\"", "particles.file=\"step_000000003/dem.h5\"", "drag.mn=2.8"});
  DemSolver b(second, grid_from_scene(second));
  const auto& p = a.particles();
  expect_same_bed(b.particles(), p);
  EXPECT_LT(p.vz[0], 0.0);  // falling: the velocities came along

  // The fluid's checkpoint is not a bed, and says so.
  StateBlock fluid_state;
  fluid_state.put_real("solver.time", 0.0);
  checkpoint::write((dir / "step_000000003").string(),
                    {"fluid", 3, 3e-4, first.hash(), 0, first.canonical_text(), "run-a"},
                    fluid_state);
  try {
    initial_state(
        scene::Scene::load_file(
            scene_path, {"particles.init=\"file\"", "particles.file=\"step_000000003/fluid.h5\""}),
        grid_from_scene(second));
    FAIL() << "expected a refusal";
  } catch (const scene::SceneError& e) {
    EXPECT_NE(std::string(e.what()).find("a bed comes from a dem checkpoint"), std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace coflux::dem
