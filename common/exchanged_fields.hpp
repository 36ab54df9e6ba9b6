#pragma once
// Which of the exchange's optional arrays a scene's coupling step carries: only those the side
// that receives them reads. Half of what the two nodes exchange every step was read by no one in
// the default (explicit, model B) scenes: the fluid's pressure gradient, which model B's particles
// do not take (buoyancy only), and the particles' solid velocity and drag coefficient, which only
// the semi-implicit drag uses. Leaving them out halves the bytes on the step's critical path (two
// ~0.5 MB transfers over loopback UDP) and the record's compression work. An array left out is sent
// empty, checked as empty and not recorded.
#include "common/scene.hpp"

namespace coflux {

struct ExchangedFields {
  bool pressure_gradient = true;  // FluidFields.pressure_gradient
  bool implicit_drag = true;      // ParticleFields.solid_velocity and .beta
};

// Whether the particles feel the fluid's whole pressure gradient (fluid.vans_model A) rather than
// only its hydrostatic part (B: buoyancy). The formulation is the coupling's, whatever fluid model
// solves the flow: a reservoir's gradient is hydrostatic, so under either it gives the buoyancy.
bool particles_take_whole_pressure_gradient(const scene::Scene& s);

ExchangedFields exchanged_fields(const scene::Scene& s);

}  // namespace coflux
