#pragma once
// What VansSolver's constructor asks of its scene before it builds a field: the fluid effects the
// scene names and the combinations of keys this model cannot run, each refused with Scene::fail
// naming the key to change.
#include <memory>
#include <string>
#include <vector>

#include "fluid_node/solver/models/vans/boundaries.hpp"
#include "fluid_node/solver/models/vans/fluid_effect.hpp"

namespace coflux::scene {
class Scene;
}

namespace coflux::fluid::vans {

// The effects fluid.effects names, built in its order; an unknown name is refused with the list
// of the registered ones.
std::vector<std::unique_ptr<FluidEffect>> make_effects(const scene::Scene& s);

// A vertical column's side faces (x and y) may not be inlets.
void check_column_boundaries(const scene::Scene& s, const Boundaries& bc);

// A stretched grid, and an implicit viscous step (its diagonal is taken once, for a fixed
// porosity), are for resolved flows: refused with particle coupling or a column.
void check_resolved_flow(const scene::Scene& s, bool uniform_grid, bool implicit_viscosity,
                         bool reads_particles, bool column);

// The fluid metrics output.metrics asks for, in its order, each refused unless one of the
// effects computes it.
std::vector<std::string> fluid_metrics(const scene::Scene& s,
                                       const std::vector<std::unique_ptr<FluidEffect>>& effects);

}  // namespace coflux::fluid::vans
