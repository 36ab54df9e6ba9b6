// leaky_fluid_node: fluid_node with a known fault, for the momentum audit's own test
// (audit_test.cpp). Its particle_coupling leaves COFLUX_DROPPED_SHARE of the particles' force out
// of the fluid's equations, as a bug would; everything else is fluid_node's code. Built for the
// tests only.
#include <spdlog/spdlog.h>

#include "fluid_node/fluid_node.hpp"
#include "fluid_node/models/vans/effects/particle_force_fault.hpp"
#include "msgs/node_options.hpp"

int main(int argc, char** argv) {
  CLI::App app{"fluid_node that drops a share of the particles' force (tests only)"};
  coflux::msgs::NodeOptions opt;
  coflux::msgs::add_node_options(app, opt, true);
  coflux::msgs::CheckpointOptions ck;
  coflux::msgs::add_checkpoint_options(app, ck);
  CLI11_PARSE(app, argc, argv);
  coflux::msgs::setup_logging("leaky_fluid_node", opt.log_level);
  coflux::msgs::install_interrupt_handlers();
  coflux::fluid::vans::fault::drop_particle_force_share(COFLUX_DROPPED_SHARE);
  spdlog::warn("dropping {} of the particles' force on the fluid (fault injection)",
               COFLUX_DROPPED_SHARE);
  return coflux::msgs::run_node(opt, coflux::msgs::Role::fluid,
                                [&](coflux::msgs::Bus& bus, const coflux::scene::Scene& s) {
                                  coflux::fluid::FluidNode node(bus, s, ck);
                                  node.run();
                                });
}
