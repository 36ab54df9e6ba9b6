// fluid_node: the fluid side of a coflux run. Started by `coflux run`, or by hand on any host:
//   fluid_node --run-id RUN --scene SCENE.toml [--set key=value]...
#include "fluid_node/node/fluid_node.hpp"
#include "fluid_node/solver/fluid_model.hpp"
#include "fluid_node/solver/models/vans/fluid_effect.hpp"
#include "fluid_node/solver/models/vans/pressure_solver.hpp"
#include "fluid_node/solver/pressure_drop_probe.hpp"
#include "fluid_node/solver/scene_check.hpp"
#include "participant/side_main.hpp"

int main(int argc, char** argv) {
  return coflux::participant::side_main(
      argc, argv, "fluid_node",
      "coflux fluid_node: advances the fluid on the coupling grid, in lockstep with the coupler",
      coflux::msgs::Role::fluid,
      [](auto& bus, auto& scene, auto& checkpoints) {
        coflux::fluid::FluidNode node(bus, scene, checkpoints);
        node.run();
      },
      [](const coflux::scene::Scene& scene) {
        coflux::fluid::check_scene_names(scene);
        auto metrics = coflux::fluid::metric_names();
        for (const auto& m : coflux::fluid::PressureDropProbe::metric_names()) metrics.push_back(m);
        return metrics;
      },
      [] {
        using namespace coflux::fluid;
        return std::map<std::string, std::vector<std::string>>{
            {"fluid.model", FluidModelRegistry::instance().names()},
            {"fluid.effects", vans::FluidEffectRegistry::instance().names()},
            {"fluid.pressure_solver", vans::PressureSolverRegistry::instance().names()}};
      });
}
