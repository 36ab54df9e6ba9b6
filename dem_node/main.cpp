// dem_node: the particle side of a coflux run. Started by `coflux run`, or by hand on any host:
//   dem_node --run-id RUN --scene SCENE.toml [--set key=value]...
#include "dem_node/dem_node.hpp"
#include "msgs/node_options.hpp"

int main(int argc, char** argv) {
  CLI::App app{"coflux dem_node: moves the particles (DEM), in lockstep with the coupler"};
  coflux::msgs::NodeOptions opt;
  coflux::msgs::add_node_options(app, opt, true);
  coflux::msgs::CheckpointOptions ck;
  coflux::msgs::add_checkpoint_options(app, ck);
  CLI11_PARSE(app, argc, argv);
  coflux::msgs::setup_logging("dem_node", opt.log_level);
  coflux::msgs::install_interrupt_handlers();
  return coflux::msgs::run_node(opt, coflux::msgs::Role::dem,
                                [&](coflux::msgs::Bus& bus, const coflux::scene::Scene& s) {
                                  coflux::dem::DemNode node(bus, s, ck);
                                  node.run();
                                });
}
