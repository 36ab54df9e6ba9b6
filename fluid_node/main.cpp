// fluid_node: the fluid side of a coflux run. Started by `coflux run`, or by hand on any host:
//   fluid_node --run-id RUN --scene SCENE.toml [--set key=value]...
#include <spdlog/spdlog.h>

#include "fluid_node/fluid_node.hpp"
#include "msgs/node_options.hpp"

int main(int argc, char** argv) {
  CLI::App app{
      "coflux fluid_node: advances the fluid on the coupling grid, in lockstep with the coupler"};
  coflux::msgs::NodeOptions opt;
  coflux::msgs::add_node_options(app, opt, true);
  coflux::msgs::CheckpointOptions ck;
  coflux::msgs::add_checkpoint_options(app, ck);
  CLI11_PARSE(app, argc, argv);
  coflux::msgs::setup_logging("fluid_node", opt.log_level);
  coflux::msgs::install_interrupt_handlers();
  return coflux::msgs::run_node(opt, coflux::msgs::Role::fluid,
                                [&](coflux::msgs::Bus& bus, const coflux::scene::Scene& s) {
                                  coflux::fluid::FluidNode node(bus, s, ck);
                                  node.run();
                                });
}
