#pragma once
#include <stdexcept>

#include "common/graded_axis.hpp"
#include "common/grid.hpp"
#include "common/run_bounds.hpp"
#include "common/scene.hpp"

namespace coflux {

// The coupling grid a scene describes, checked beyond what the schema can say alone.
inline Grid grid_from_scene(const scene::Scene& s) {
  Grid g;
  g.lo = s.get_vec3("domain.lo");
  g.hi = s.get_vec3("domain.hi");
  const auto c = s.get_int3("domain.cells");
  check_grid_fits(s, double(c[0]) * double(c[1]) * double(c[2]));
  for (int a = 0; a < 3; ++a) g.n[a] = int(c[a]);
  if (!(g.hi.array() > g.lo.array()).all())
    s.fail("domain.hi", "must be above domain.lo in every component");
  const bool lo = s.has("domain.core_lo"), hi = s.has("domain.core_hi"),
             cells = s.has("domain.core_cells");
  if (lo || hi || cells) {
    for (const char* k : {"domain.core_lo", "domain.core_hi", "domain.core_cells"})
      if (!s.has(k)) s.fail(k, "is needed with the other domain.core_* keys (a stretched grid)");
    const auto clo = s.get_vec3("domain.core_lo"), chi = s.get_vec3("domain.core_hi");
    const auto cc = s.get_int3("domain.core_cells");
    for (int a = 0; a < 3; ++a) {
      try {
        g.faces[size_t(a)] =
            graded_axis(g.lo[a], g.hi[a], clo[a], chi[a], int(cc[a]), g.n[a]).faces;
      } catch (const std::invalid_argument& e) {
        s.fail("domain.core_cells", std::string("along ") + char('x' + a) + ": " + e.what());
      }
    }
  }
  return g;
}

}  // namespace coflux
