// dem_node: the particle side of a coflux run. Started by `coflux run`, or by hand on any host:
//   dem_node --run-id RUN --scene SCENE.toml [--set key=value]...
#include "dem_node/node/dem_node.hpp"
#include "dem_node/solver/contact_model.hpp"
#include "dem_node/solver/drag_law.hpp"
#include "dem_node/solver/effect.hpp"
#include "dem_node/solver/porosity_model.hpp"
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
      },
      [] {
        using namespace coflux::dem;
        // NSCD is no soft contact law but a solver of its own (dem_node/solver/nscd.hpp).
        auto contacts = ContactModelRegistry::instance().names();
        contacts.insert(contacts.end(), {"nscd", "none"});
        return std::map<std::string, std::vector<std::string>>{
            {"dem.effects", EffectRegistry::instance().names()},
            {"drag.law", DragLawRegistry::instance().names()},
            {"contacts.model", contacts},
            {"dem.porosity_model", PorosityModelRegistry::instance().names()}};
      });
}
