// --scene-from-bus: both nodes, started by hand without a scene file, take the coupler's
// transient-local Scene from the bus. The coupler's scene differs from the embedded default (a
// steel bead), so nodes that fell back on the default would be refused at the handshake (scene
// hash) and a run that succeeds must settle at the steel bead's terminal velocity.
#include <gtest/gtest.h>

#include <random>

#include "tests/run_helpers.hpp"

namespace coflux::test {
namespace {

TEST(SceneFromBus, BothNodesRunTheCouplersScene) {
  const std::string out = fresh_dir("scene-from-bus");
  const std::string run_id =
      "scene-from-bus-" + std::to_string(::getpid()) + "-" + std::to_string(std::random_device{}());
  runtime::SpawnOptions o;
  o.env = loopback_env();
  auto start = [&](const std::string& name, std::vector<std::string> args) {
    runtime::SpawnOptions so = o;
    so.stdout_file = out + "/" + name + ".log";
    so.stderr_file = "=stdout";
    args.insert(args.begin(), {bin(name), "--run-id", run_id});
    return std::make_unique<runtime::ChildProcess>(args, so);
  };
  // The nodes first: they wait for the scene, which is transient-local, so the order is free.
  auto fluid = start("fluid_node", {"--scene-from-bus"});
  auto dem = start("dem_node", {"--scene-from-bus"});
  auto coupler =
      start("coupler", {"--scene", source("launch/scenes/settling_sphere.toml"), "--set",
                        "particles.density=7800", "--set", "scene.duration=1.5", "--out", out});
  const auto cc = coupler->wait_for(std::chrono::seconds(60));
  const auto fc = fluid->wait_for(std::chrono::seconds(10)),
             dc = dem->wait_for(std::chrono::seconds(10));
  ASSERT_TRUE(cc && fc && dc);
  EXPECT_EQ(*cc, 0) << read_file(out + "/coupler.log");
  EXPECT_EQ(*fc, 0) << read_file(out + "/fluid_node.log");
  EXPECT_EQ(*dc, 0) << read_file(out + "/dem_node.log");
  for (const char* log : {"/fluid_node.log", "/dem_node.log"})
    EXPECT_NE(read_file(out + log).find("(from the bus)"), std::string::npos) << log;

  const auto result = read_json(out + "/coupler.json");
  ASSERT_EQ(result.value("status", ""), "ok") << result.dump(2);
  const double d = 2e-3, eps = 1.0 - std::numbers::pi * d * d * d / 6.0 / 8e-6;
  const double expected = paper_terminal_velocity(d, 7800, 1000, 1e-3, 9.81, eps, 4.7);
  EXPECT_NEAR(result["metrics"]["terminal_velocity"].get<double>(), expected, 0.005 * expected);
  // The coupler recorded the run it ran, from the nodes that took its scene.
  EXPECT_TRUE(std::filesystem::exists(out + "/run.h5"));
}

}  // namespace
}  // namespace coflux::test
