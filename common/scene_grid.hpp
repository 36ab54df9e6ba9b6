#pragma once
#include "common/grid.hpp"
#include "common/scene.hpp"

namespace coflux {

// The coupling grid a scene describes, checked beyond what the schema can say alone.
inline Grid grid_from_scene(const scene::Scene& s) {
  Grid g;
  g.lo = s.get_vec3("domain.lo");
  g.hi = s.get_vec3("domain.hi");
  const auto c = s.get_int3("domain.cells");
  for (int a = 0; a < 3; ++a) g.n[a] = int(c[a]);
  if (!(g.hi.array() > g.lo.array()).all())
    s.fail("domain.hi", "must be above domain.lo in every component");
  return g;
}

}  // namespace coflux
