#pragma once
// The beads as LIGGGHTS moves them, seen through coflux's particle arrays: one rank's share read
// out for the coupling code (dem_node/solver's porosity models, drag laws and effects), each
// bead's fluid force handed back, and one coupling interval of LIGGGHTS steps with the impulse
// LIGGGHTS measured itself. Knows MPI (LIGGGHTS's communicator) and no bus.
//
// The force goes in as CFDEMcoupling's does: a per-atom property (fix property/atom) that fix
// addforce applies at every step (docs/liggghts.md). Velocity Verlet kicks half a step with the
// force of the step before, so the first half kick of an interval would take the last interval's
// fluid force: set_fluid_forces() puts the change into LIGGGHTS's force array too, and every kick
// of the interval takes the interval's own force, as the fluid does.
#include <mpi.h>

#include <Eigen/Core>
#include <memory>
#include <string>
#include <vector>

#include "common/grid.hpp"
#include "dem_node/solver/particles.hpp"
#include "liggghts_node/solver/liggghts_engine.hpp"

namespace coflux::scene {
class Scene;
}

namespace coflux::liggghts {

using dem::Particles;

class LiggghtsBed {
 public:
  // Opens LIGGGHTS on `comm` and sets up the scene's beads (`initial`, the same on every rank:
  // rank 0 writes them to a data file in `work_dir`), its granular part and the coupling. With
  // `restart_file` LIGGGHTS reads its state from there instead (a checkpoint).
  LiggghtsBed(MPI_Comm comm, const scene::Scene& s, const Grid& grid, const Particles& initial,
              const std::string& work_dir, const std::string& log_file,
              const std::string& restart_file = "");

  // This rank's beads, in id order, into `p` (sized to local_count() by the caller).
  size_t local_count() const;
  void read_local(Particles& p) const;
  // Every bead, in id order (the scene's order), on every rank.
  void gather(Particles& all) const;
  // The fluid forces of this rank's beads, in the last read_local()'s order, for the next
  // advance().
  void set_fluid_forces(const dem::Forces& f);
  // One coupling interval of `substeps` LIGGGHTS steps. Returns the impulse (N s) of the fluid
  // forces as LIGGGHTS integrated them: its own per-step sum over every bead it holds, times the
  // step.
  Eigen::Vector3d advance();
  // LIGGGHTS's restart file of the beads (positions, velocities, contact histories), collective.
  void write_restart(const std::string& path);
  long long step() const;
  int substeps() const { return substeps_; }
  LiggghtsEngine& engine() { return *engine_; }

 private:
  MPI_Comm comm_;
  std::unique_ptr<LiggghtsEngine> engine_;
  int substeps_ = 1;
  double h_ = 0.0;
  mutable std::vector<double> buffer_;
  mutable std::vector<int> order_;  // read_local()'s k-th bead is LIGGGHTS's local atom order_[k]
};

}  // namespace coflux::liggghts
