#pragma once
// Particle state as a structure of arrays: each loop over particles streams through a few
// contiguous arrays, which is what keeps the DEM's hot loops vectorizable and cache-friendly.
#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace coflux::dem {

// Particles leaving through an outlet are removed between coupling intervals: old particle i
// becomes new_index[i], or kGone. The numbering is monotone, so whatever is sorted by particle
// stays sorted.
inline constexpr uint32_t kGone = UINT32_MAX;

// Keeps the entries of the particles that stay, in their new places; `stride` entries per particle.
template <class T>
void compact(std::vector<T>& v, const std::vector<uint32_t>& new_index, size_t stride = 1) {
  size_t kept = 0;
  for (size_t i = 0; i < new_index.size() && stride * (i + 1) <= v.size(); ++i) {
    if (new_index[i] == kGone) continue;
    for (size_t k = 0; k < stride; ++k) v[stride * new_index[i] + k] = v[stride * i + k];
    ++kept;
  }
  if (v.size() >= stride * new_index.size()) v.resize(stride * kept);
}

struct Particles {
  std::vector<double> x, y, z;     // centre, m
  std::vector<double> vx, vy, vz;  // velocity, m/s
  std::vector<double> wx, wy, wz;  // angular velocity, rad/s
  std::vector<double> diameter;    // m
  std::vector<double> mass;        // kg
  std::vector<double> volume;      // m^3
  std::vector<double> inertia;     // moment of inertia about the centre, kg m^2 (2/5 m r^2)
  // Each bead's index in the initial bed, kept for life: beads leave at outlets, and the others
  // close ranks, so a bead's place in the arrays is not who it is.
  std::vector<uint32_t> id;

  size_t size() const { return x.size(); }
  void resize(size_t n) {
    for (auto* v : {&x, &y, &z, &vx, &vy, &vz, &wx, &wy, &wz, &diameter, &mass, &volume, &inertia})
      v->assign(n, 0.0);
    id.resize(n);
    for (size_t i = 0; i < n; ++i) id[i] = uint32_t(i);
  }
  void remove(const std::vector<uint32_t>& new_index) {
    for (auto* v : {&x, &y, &z, &vx, &vy, &vz, &wx, &wy, &wz, &diameter, &mass, &volume, &inertia})
      compact(*v, new_index);
    compact(id, new_index);
  }
};

// Per-particle force arrays, one set per force family (fluid forces are frozen over a coupling
// interval; body and contact forces change every substep).
// Torques are only assigned (and only read) by the contact pipeline, so a scene without contacts
// carries none.
struct Forces {
  std::vector<double> fx, fy, fz;
  std::vector<double> tx, ty, tz;  // torque about the centre, N m
  void assign(size_t n, bool with_torque = false) {
    for (auto* v : {&fx, &fy, &fz}) v->assign(n, 0.0);
    for (auto* v : {&tx, &ty, &tz}) v->assign(with_torque ? n : 0, 0.0);
  }
  void zero() {
    for (auto* v : {&fx, &fy, &fz, &tx, &ty, &tz}) std::fill(v->begin(), v->end(), 0.0);
  }
};

// The fluid seen by each particle, interpolated from the coupling grid with the same weights the
// cell sums use (so the forces on the two sides stay equal and opposite).
struct FluidAtParticles {
  double density = 0.0;               // kg/m^3
  double viscosity = 0.0;             // Pa s
  std::vector<double> ux, uy, uz;     // interstitial fluid velocity, m/s
  std::vector<double> gpx, gpy, gpz;  // pressure gradient, Pa/m
  std::vector<double> porosity;
  std::vector<double> wx, wy, wz;  // vorticity curl u_f, 1/s, gathered only when an effect needs it
  void assign(size_t n) {
    for (auto* v : {&ux, &uy, &uz, &gpx, &gpy, &gpz, &porosity, &wx, &wy, &wz}) v->assign(n, 0.0);
  }
};

}  // namespace coflux::dem
