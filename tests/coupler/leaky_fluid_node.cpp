// leaky_fluid_node: fluid_node with a known fault, for the momentum audit's own test
// (audit_test.cpp). Its particle_coupling leaves COFLUX_DROPPED_SHARE of the particles' force out
// of the fluid's equations, as a bug would; everything else is fluid_node's code. Built for the
// tests only.
#include <spdlog/spdlog.h>

#include "fluid_node/node/fluid_node.hpp"
#include "fluid_node/solver/models/vans/effects/particle_force_fault.hpp"
#include "participant/side_main.hpp"

int main(int argc, char** argv) {
  coflux::fluid::vans::fault::drop_particle_force_share(COFLUX_DROPPED_SHARE);
  return coflux::participant::side_main(
      argc, argv, "leaky_fluid_node", "fluid_node that drops a share of the particles' force",
      coflux::msgs::Role::fluid, [](auto& bus, auto& scene, auto& checkpoints) {
        spdlog::warn("dropping {} of the particles' force on the fluid (fault injection)",
                     COFLUX_DROPPED_SHARE);
        coflux::fluid::FluidNode node(bus, scene, checkpoints);
        node.run();
      });
}
