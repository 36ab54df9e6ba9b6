#pragma once
// The particle snapshot of a recorded step, converted to single precision by a thread of its own
// while the DEM goes on with work that only reads the particles (the exchange: interpolating the
// fluid, the forces and the cell sums). The DEM's thread is the coupled run's critical path, and
// converting a large bed there was a measurable share of its step when every step is recorded
// (bench/coupling_overhead.cpp; bench-results/dem_solver_notes.txt); here it costs a hand-off
// and, before the particles move again, a check that the thread is done.
//
// Between begin() and wait() the caller must not change the particles, nor read or write the
// snapshot's arrays and count (its header is the caller's).
#include "common/bounded_worker.hpp"
#include "dem_node/solver/particles.hpp"
#include "msgs/messages.hpp"

namespace coflux::dem {

// The snapshot's arrays and count from the particles as they are (its fluid_force aside).
inline void fill_snapshot(const Particles& p, msgs::ParticleSnapshot& s) {
  const size_t n = p.size();
  s.count = uint32_t(n);
  s.position.resize(3 * n);
  s.velocity.resize(3 * n);
  s.spin.resize(3 * n);
  s.diameter.resize(n);
  s.id.assign(p.id.begin(), p.id.end());
  for (size_t i = 0; i < n; ++i) {
    float* x = &s.position[3 * i];
    float* v = &s.velocity[3 * i];
    float* w = &s.spin[3 * i];
    x[0] = float(p.x[i]), x[1] = float(p.y[i]), x[2] = float(p.z[i]);
    v[0] = float(p.vx[i]), v[1] = float(p.vy[i]), v[2] = float(p.vz[i]);
    w[0] = float(p.wx[i]), w[1] = float(p.wy[i]), w[2] = float(p.wz[i]);
    s.diameter[i] = float(p.diameter[i]);
  }
}

// Each particle's fluid force, as the particles were moved by it over the interval that ends now
// (none when `fluid` is not one per particle).
inline void fill_fluid_force(const Forces* fluid, size_t n, msgs::ParticleSnapshot& s) {
  const bool forces = fluid && fluid->fx.size() == n;
  s.fluid_force.resize(forces ? 3 * n : 0);
  for (size_t i = 0; forces && i < n; ++i) {
    float* f = &s.fluid_force[3 * i];
    f[0] = float(fluid->fx[i]), f[1] = float(fluid->fy[i]), f[2] = float(fluid->fz[i]);
  }
}

class SnapshotWorker {
 public:
  SnapshotWorker()
      : worker_(
            1, [](Job& j) { fill_snapshot(*j.particles, *j.into); }, false,
            Placement::off_callers_cpu) {}

  // The fluid forces are copied here, on the caller's thread: the exchange that follows
  // replaces them while the particles stay.
  void begin(const Particles& particles, const Forces* fluid, msgs::ParticleSnapshot& into) {
    fill_fluid_force(fluid, particles.size(), into);
    worker_.push({&particles, &into});
    pending_ = true;
  }
  bool pending() const { return pending_; }
  // Returns once the snapshot begun last is complete (at once when none is under way).
  void wait() {
    if (!pending_) return;
    worker_.drain();
    pending_ = false;
  }

 private:
  struct Job {
    const Particles* particles = nullptr;
    msgs::ParticleSnapshot* into = nullptr;
  };
  bool pending_ = false;
  BoundedWorker<Job> worker_;
};

}  // namespace coflux::dem
