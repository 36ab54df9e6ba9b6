#pragma once
// Discs for 2-D scenes (particles.shape = "disc"), the paper's DEM: each particle's centre stays
// in the mid-plane of the domain across particles.plane_normal, it moves in that plane and spins
// only about the normal. Three degrees of freedom, as a 2-D DEM's disc has.
//
// Mass, volume, moment of inertia and drag are the bead's (a sphere of the same diameter): the
// fluid is 3-D, one cell across the plane, and a disc stands for the beads of a slab one bead
// thick, the pseudo-2-D bed of the field's experiments. Its terminal velocity is therefore the
// bead's, and the porosity models put its sphere volume in the slab's cells.
//
// Contacts need nothing of their own: two centres in the plane touch along a normal in the
// plane, and with in-plane velocities and normal spins every contact force lies in the plane and
// every torque along the normal, to the bit. What can leave the plane is a fluid force with a
// component across it, or a body force: project() removes those after each substep (the plates
// that bound a pseudo-2-D bed take them).
#include <cstdint>
#include <string>

#include "common/grid.hpp"
#include "common/scene.hpp"
#include "dem_node/solver/particles.hpp"

namespace coflux::dem {

struct PlaneOfMotion {
  int normal = -1;          // axis across the plane (0 x, 1 y, 2 z); -1: spheres, no plane
  double coordinate = 0.0;  // the centres' coordinate along it: the domain's mid-plane, m

  bool active() const { return normal >= 0; }

  static PlaneOfMotion from_scene(const scene::Scene& s, const Grid& g) {
    PlaneOfMotion p;
    if (!s.has("particles.shape") || s.get_string("particles.shape") != "disc") return p;
    p.normal = s.get_string("particles.plane_normal")[0] - 'x';
    p.coordinate = 0.5 * (g.lo[p.normal] + g.hi[p.normal]);
    return p;
  }

  // Out-of-plane velocity and in-plane spin to zero: what the confining plates absorb.
  void project(Particles& p) const {
    if (!active()) return;
    std::vector<double>* v[3] = {&p.vx, &p.vy, &p.vz};
    std::vector<double>* w[3] = {&p.wx, &p.wy, &p.wz};
    std::fill(v[normal]->begin(), v[normal]->end(), 0.0);
    for (int a = 0; a < 3; ++a)
      if (a != normal) std::fill(w[a]->begin(), w[a]->end(), 0.0);
  }

  // Refuses particles off the plane or moving across it, naming the key and the particle.
  void check(const scene::Scene& s, const Particles& p, const std::string& key) const;
};

}  // namespace coflux::dem
