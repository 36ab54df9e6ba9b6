// old_protocol_node: a particle side that speaks another version of the protocol, for
// run_failures_test: it says ready with protocol version kProtocolVersion - 1 until the coupler
// refuses it. Built for the tests only.
#include <thread>

#include "common/scene_grid.hpp"
#include "msgs/bus.hpp"
#include "participant/side_main.hpp"

int main(int argc, char** argv) {
  using namespace coflux;
  return participant::side_main(
      argc, argv, "old_protocol_node", "a DEM side of an older protocol (tests only)",
      msgs::Role::dem, [](msgs::Bus& bus, const scene::Scene& scene, auto&) {
        msgs::Publisher<msgs::NodeStatus> status(bus);
        msgs::NodeStatus s;
        s.run_id = bus.run_id();
        s.role = msgs::Role::dem;
        s.state = msgs::NodeState::ready;
        s.grid_hash = grid_from_scene(scene).hash();
        s.scene_hash = scene.hash();
        s.protocol_version = msgs::kProtocolVersion - 1;
        for (int i = 0; i < 500; ++i) {  // 10 s at most: the coupler refuses within its first
          status.write(s);
          std::this_thread::sleep_for(std::chrono::milliseconds(20));
        }
      });
}
