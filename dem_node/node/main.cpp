// dem_node: the particle side of a coflux run. Started by `coflux run`, or by hand on any host:
//   dem_node --run-id RUN --scene SCENE.toml [--set key=value]...
#include "dem_node/node/dem_node.hpp"
#include "dem_node/solver/scene_check.hpp"
#include "participant/side_main.hpp"

int main(int argc, char** argv) {
  return coflux::participant::side_main(
      argc, argv, "dem_node",
      "coflux dem_node: moves the particles (DEM), in lockstep with the coupler",
      coflux::msgs::Role::dem,
      [](auto& bus, auto& scene, auto& checkpoints) {
        coflux::dem::DemNode node(bus, scene, checkpoints);
        node.run();
      },
      [](const coflux::scene::Scene& scene) {
        coflux::dem::check_scene_names(scene);
        return coflux::dem::metric_names();
      });
}
