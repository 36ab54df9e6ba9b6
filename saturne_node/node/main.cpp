// saturne_node: the fluid side of a coflux run with code_Saturne solving the fluid
// (fluid.engine = "code_saturne", docs/saturne.md). Started by `coflux run`, or by hand:
//   saturne_node --run-id RUN --scene SCENE.toml [--set key=value]... [--ranks N]
#include "fluid_node/solver/pressure_drop_probe.hpp"
#include "participant/side_main.hpp"
#include "saturne_node/node/saturne_node.hpp"
#include "saturne_node/solver/scene_check.hpp"

int main(int argc, char** argv) {
  coflux::saturne::SaturneOptions options;
  return coflux::participant::side_main(
      argc, argv, "saturne_node",
      "coflux saturne_node: code_Saturne advances the fluid on the coupling grid, in lockstep "
      "with the coupler",
      coflux::msgs::Role::fluid,
      [&](auto& bus, auto& scene, auto& checkpoints) {
        coflux::saturne::SaturneNode node(bus, scene, checkpoints, options);
        node.run();
      },
      [](const coflux::scene::Scene& scene) {
        coflux::saturne::check_scene(scene);
        return coflux::fluid::PressureDropProbe::metric_names();
      },
      {},
      [&](CLI::App& app) {
        app.add_option("--case-dir", options.case_root,
                       "Folder the code_Saturne case is written in (default: saturne/ beside the "
                       "checkpoint folder)");
        app.add_option("--ranks", options.ranks, "MPI ranks of code_Saturne")
            ->check(CLI::Range(1, 1024));
      });
}
