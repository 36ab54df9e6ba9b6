#pragma once
// liggghts_node: the particle side of a coflux run with LIGGGHTS moving the beads (the scene's
// dem.engine = "liggghts"; docs/liggghts.md). It runs on every MPI rank of `mpirun -np N`: each
// rank holds LIGGGHTS's share of the beads (its domain decomposition) and computes their fluid
// forces with coflux's coupling code; the per-cell sums are reduced to rank 0, the only rank on
// the bus (docs/protocol.md "A side on several processes"). Rank 0 broadcasts each step's command
// and fluid fields to the others.
#include <mpi.h>

#include <memory>
#include <string>

#include "common/grid.hpp"
#include "common/scene.hpp"
#include "dem_node/solver/dem_solver.hpp"
#include "liggghts_node/solver/liggghts_bed.hpp"
#include "msgs/bus.hpp"
#include "participant/participant.hpp"
#include "runtime/node_options.hpp"

namespace coflux::liggghts {

struct LiggghtsOptions {
  std::string log_file = "liggghts.log";  // LIGGGHTS's own log (its errors are there)
  std::string work_dir;                   // its data file; a fresh folder under /tmp when empty
};

class LiggghtsNode {
 public:
  // `bus` on rank 0 only; nullptr on the others.
  LiggghtsNode(MPI_Comm comm, msgs::Bus* bus, const scene::Scene& scene,
               runtime::CheckpointOptions checkpoints, LiggghtsOptions options);
  ~LiggghtsNode();
  void run();

 private:
  bool leader() const { return rank_ == 0; }
  // The coupler's next command, from rank 0 to all; false on stop.
  bool next_step(participant::Step& s);
  // The fluid's fields of step k, received by rank 0 and broadcast.
  void receive_fluid(uint64_t k);
  // This rank's beads' fluid forces from the fluid fields, the cell sums reduced to rank 0, and
  // rank 0's ParticleFields out.
  void exchange(uint64_t k, double time);
  void checkpoint(uint64_t k, double time);
  nlohmann::json report() const;

  MPI_Comm comm_;
  int rank_ = 0, ranks_ = 1;
  const scene::Scene& scene_;
  Grid grid_;
  runtime::CheckpointOptions checkpoints_;
  LiggghtsOptions options_;
  dem::DemSolver solver_;  // the coupling code: porosity, drag laws, the scene's fluid forces
  std::unique_ptr<LiggghtsBed> bed_;
  std::unique_ptr<participant::Participant<msgs::Role::dem>> participant_;  // rank 0
  dem::Particles whole_;  // every bead, in id order, after each interval
  bool pressure_gradient_ = false;
  std::vector<double> velocity_, pressure_gradient_field_;
  std::vector<double> local_sums_, reduced_;  // this rank's force sums and count; all ranks' on 0
  double density_ = 0.0, viscosity_ = 0.0;
  msgs::FluidFields in_;  // rank 0's
  msgs::ParticleFields out_;
  msgs::ParticleSnapshot snapshot_;
  std::string temp_dir_;    // made here, removed at the end
  nlohmann::json effects_;  // the effects' counters of all ranks, at the end
  struct Timing {
    double couple_s = 0, advance_s = 0, gather_s = 0, mpi_s = 0, wait_s = 0;
  } timing_;
};

}  // namespace coflux::liggghts
