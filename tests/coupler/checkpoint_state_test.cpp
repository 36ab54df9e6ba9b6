// The solvers' checkpoint state, without DDS: a solver saved to a checkpoint file after some
// intervals and restored into a fresh solver of the same scene continues exactly as the solver
// that never stopped, bit for bit (the same code on the same inputs: any difference is state the
// checkpoint missed). The multi-process resume over the bus is resume_test.cpp.
#include <gtest/gtest.h>

#include <cstring>
#include <filesystem>

#include "common/h5/checkpoint_file.hpp"
#include "common/scene.hpp"
#include "common/scene_grid.hpp"
#include "common/state_block.hpp"
#include "dem_node/solver/checkpoint.hpp"
#include "dem_node/solver/contacts.hpp"
#include "fluid_node/solver/checkpoint.hpp"

namespace coflux::test {
namespace {

std::string source(const std::string& rel) { return std::string(COFLUX_SOURCE_DIR) + "/" + rel; }

std::string fresh_dir(const std::string& name) {
  const auto d = std::filesystem::temp_directory_path() /
                 ("coflux-test-" + name + "-" + std::to_string(::getpid()));
  std::filesystem::remove_all(d);
  return d.string();
}

bool same_bits(const std::vector<double>& a, const std::vector<double>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(double)) == 0;
}

// A report without its wall and CPU times (keys ending in "_s"), which no checkpoint carries over.
nlohmann::json without_timings(nlohmann::json j) {
  if (!j.is_object()) return j;
  nlohmann::json out = nlohmann::json::object();
  for (auto& [k, v] : j.items())
    if (k.size() < 2 || k.substr(k.size() - 2) != "_s") out[k] = without_timings(v);
  return out;
}

// Still water with its hydrostatic pressure gradient, for the DEM alone.
struct StillWater {
  explicit StillWater(const scene::Scene& s, const Grid& g)
      : u(3 * g.cells(), 0.0), gp(3 * g.cells(), 0.0) {
    const auto grav = s.get_vec3("gravity.g");
    for (size_t c = 0; c < g.cells(); ++c)
      for (int a = 0; a < 3; ++a) gp[3 * c + a] = s.get_double("fluid.density") * grav[a];
    view = {u.data(), gp.data(), s.get_double("fluid.density"), s.get_double("fluid.viscosity")};
  }
  std::vector<double> u, gp;
  dem::FluidView view;
};

TEST(CheckpointState, ContactBedContinuesBitForBitFromItsCheckpoint) {
  // Beads pouring into the column as the insertion adds them: Hertz-Mindlin with friction, so the
  // tangential springs, the neighbour list, the wall springs and the insertion's count all carry
  // over the checkpoint (the first beads reach the floor after about 0.15 s).
  const auto s = scene::Scene::load_file(source("launch/scenes/pour_column.toml"));
  const Grid g = grid_from_scene(s);
  const double dt = s.get_double("coupling.interval");
  const StillWater water(s, g);
  dem::DemSolver whole(s, g), first(s, g), second(s, g);
  constexpr int kBefore = 200, kAfter = 40;
  for (int k = 0; k < kBefore + kAfter; ++k) {
    whole.couple(water.view);
    whole.advance(dt);
  }
  for (int k = 0; k < kBefore; ++k) {
    first.couple(water.view);
    first.advance(dt);
  }
  ASSERT_GT(first.contacts()->touching_pairs() + first.contacts()->touching_walls(), 0u)
      << "the test needs contacts at the checkpoint";
  const std::string dir = fresh_dir("ckpt-dem");
  dem::write_checkpoint(dir, s, g, "test", kBefore, kBefore * dt, first);
  EXPECT_FALSE(std::filesystem::exists(checkpoint::file_in(dir, "dem") + ".tmp"));
  EXPECT_EQ(dem::restore_checkpoint(dir, s, g, second), uint64_t(kBefore));
  for (int k = 0; k < kAfter; ++k) {
    second.couple(water.view);
    second.advance(dt);
  }
  const auto& a = whole.particles();
  const auto& b = second.particles();
  EXPECT_TRUE(same_bits(a.x, b.x) && same_bits(a.y, b.y) && same_bits(a.z, b.z));
  EXPECT_TRUE(same_bits(a.vx, b.vx) && same_bits(a.vy, b.vy) && same_bits(a.vz, b.vz));
  EXPECT_TRUE(same_bits(a.wx, b.wx) && same_bits(a.wy, b.wy) && same_bits(a.wz, b.wz));
  EXPECT_EQ(without_timings(whole.report()), without_timings(second.report()));
}

TEST(CheckpointState, VansFluidContinuesBitForBitFromItsCheckpoint) {
  // A bead-sized force pushing the water down in one cell, so the flow, the pressure and the
  // pressure solver's first guess all change from one interval to the next.
  const auto s = scene::Scene::load_file(source("launch/scenes/fluid_settling_sphere.toml"));
  const Grid g = grid_from_scene(s);
  const double dt = s.get_double("coupling.interval");
  const size_t n = g.cells();
  std::vector<double> eps(n, 1.0), us(3 * n, 0.0), f(3 * n, 0.0), beta(n, 0.0);
  eps[n / 2] = 0.999;
  f[3 * (n / 2) + 2] = -5e-5;
  const fluid::ParticleView view{eps.data(), us.data(), f.data(), beta.data()};
  auto whole = fluid::make_fluid_model(s), first = fluid::make_fluid_model(s),
       second = fluid::make_fluid_model(s);
  constexpr int kBefore = 30, kAfter = 20;
  const Eigen::Vector3d source_term(0, 0, 1e-9);
  for (int k = 0; k < kBefore + kAfter; ++k) whole->advance(dt, view, source_term);
  for (int k = 0; k < kBefore; ++k) first->advance(dt, view, source_term);
  const std::string dir = fresh_dir("ckpt-fluid");
  fluid::PressureDropProbe probe_first(s), probe_second(s);
  fluid::write_checkpoint(dir, s, g, "test", kBefore, kBefore * dt, *first, probe_first);
  EXPECT_EQ(fluid::restore_checkpoint(dir, s, g, *second, probe_second), uint64_t(kBefore));
  for (int k = 0; k < kAfter; ++k) second->advance(dt, view, source_term);
  std::vector<double> ua, pa, ub, pb;
  whole->fields(ua, pa);
  second->fields(ub, pb);
  EXPECT_TRUE(same_bits(ua, ub));
  EXPECT_TRUE(same_bits(pa, pb));
  // Water moved: a test that compared two fields at rest would prove nothing.
  double speed = 0;
  for (double v : ua) speed = std::max(speed, std::abs(v));
  EXPECT_GT(speed, 0.0);
  EXPECT_EQ(without_timings(whole->report()), without_timings(second->report()));
}

TEST(CheckpointState, ACheckpointOfAnotherSceneIsRefusedNamingTheFile) {
  const auto s = scene::Scene::load_file(source("launch/scenes/pour_column.toml"));
  const auto other =
      scene::Scene::load_file(source("launch/scenes/pour_column.toml"), {"particles.density=2500"});
  const Grid g = grid_from_scene(s);
  dem::DemSolver a(s, g), b(other, g);
  const std::string dir = fresh_dir("ckpt-other");
  dem::write_checkpoint(dir, s, g, "test", 1, 0.001, a);
  try {
    dem::restore_checkpoint(dir, other, g, b);
    FAIL() << "restored a checkpoint of another scene";
  } catch (const StateError& e) {
    EXPECT_NE(std::string(e.what()).find("dem.h5: written for scene"), std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace coflux::test
