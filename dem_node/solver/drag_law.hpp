#pragma once
// A drag law gives the drag on one particle as F_D = coefficient * (u_f - v), with the
// coefficient in N s/m, from the slip, the local porosity and the fluid. Written in this form it
// is finite at zero slip and is directly the particle's share of the implicit drag beta.
#include <memory>
#include <string>
#include <vector>

#include "common/registry.hpp"

namespace coflux::scene {
class Scene;
}

namespace coflux::dem {

struct DragInput {
  double diameter;   // m
  double slip;       // |u_f - v|, interstitial, m/s
  double porosity;   // local fluid fraction
  double density;    // fluid, kg/m^3
  double viscosity;  // fluid, Pa s
};

class DragLaw {
 public:
  static constexpr const char* kind = "drag law";
  virtual ~DragLaw() = default;
  virtual const char* name() const = 0;
  virtual double coefficient(const DragInput& in) const = 0;
};

using DragLawRegistry = Registry<DragLaw, const scene::Scene&>;

}  // namespace coflux::dem
