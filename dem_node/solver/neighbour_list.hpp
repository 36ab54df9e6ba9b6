#pragma once
// Verlet neighbour lists built by linked cells. A pair (i < j) is listed when its gap is below the
// skin; the list stays valid, with no new search, until some particle has moved more than half the
// skin since the last build (then no unlisted pair can have closed the gap). Building bins the
// particles in cells no smaller than the widest pair's reach, so each particle is compared only
// with the 27 cells around its own: O(N). Each listed pair carries its tangential spring history,
// handed over from the previous list at each rebuild. Along a periodic axis the bins tile the
// period and wrap, and distances are the nearest image's (the period must hold three bins).
#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

#include "dem_node/solver/particles.hpp"
#include "dem_node/solver/periodic_box.hpp"

namespace coflux {
struct StateBlock;
}

namespace coflux::dem {

class NeighbourList {
 public:
  // skin > 0, m. The list is rebuilt when a particle has moved more than trigger * skin (at most
  // 0.5): then every pair whose gap is below (1 - 2 trigger) skin is listed.
  explicit NeighbourList(double skin, double trigger = 0.5, PeriodicBox box = {});

  // Rebuilds when needed (always on the first call). Returns true when it rebuilt.
  bool update(const Particles& p);

  size_t pairs() const { return first_.size(); }
  const std::vector<uint32_t>& first() const { return first_; }
  const std::vector<uint32_t>& second() const { return second_; }
  std::vector<Eigen::Vector3d>& shear() { return shear_; }
  uint64_t rebuilds() const { return rebuilds_; }
  // Particles were removed: the pairs of those that stay keep their springs under the new numbers,
  // the build positions follow, so the list stays valid without a rebuild.
  void renumber(const std::vector<uint32_t>& new_index);
  // Checkpoints (dem_node/solver/checkpoint.cpp): the listed pairs, their springs and the build
  // positions, so a resumed run rebuilds when the uninterrupted one would.
  void save_state(StateBlock& s, const std::string& prefix) const;
  void load_state(const StateBlock& s, const std::string& prefix);

 private:
  void rebuild(const Particles& p);

  double skin_, trigger_;
  PeriodicBox box_;  // pairs across a periodic face are found through their nearest image
  uint64_t rebuilds_ = 0;
  std::vector<double> x0_, y0_, z0_;  // positions at the last build
  std::vector<uint32_t> first_, second_;
  std::vector<uint64_t> keys_;  // (first << 32 | second), ascending, for the history hand-over
  std::vector<Eigen::Vector3d> shear_;
  // Scratch of the build (kept to avoid reallocating at every build).
  std::vector<uint32_t> bin_start_, bin_of_, sorted_;
  std::vector<uint64_t> new_keys_;
  std::vector<Eigen::Vector3d> new_shear_;
};

}  // namespace coflux::dem
