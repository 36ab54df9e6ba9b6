#pragma once
// Beads added while the run goes (the scene's [insertion]; LIGGGHTS's fix insert/rate/region):
// boxes (insertion.region_lo .. region_hi, one row per region) that receive insertion.count beads
// in all, dealt to the regions by their volumes, from insertion.start on, insertion.rate beads a
// second (all at once without a rate). Each bead's centre is drawn at random in its region where
// the bead lies whole inside the domain and the column and overlaps no other, and it starts at
// insertion.velocity without spin, with its size from the insertion's distribution
// (insertion.diameters and insertion.fractions, shares of the scene's sizes; by default the
// scene's own).
//
// It works between coupling intervals, as the outlets do (DemSolver::prepare_coupling): the beads
// due by t_k are appended to the arrays, so no bead there changes its place, each with the next
// unused id. Bead n of the insertion always has the same size and region (both dealt at set-up
// from insertion.seed), and the draws at interval k come from (insertion.seed, k): a resumed run
// needs only the number already added. A bead that finds no room in its region (up to
// kDrawsPerBead draws) waits, with the beads after it, for the next interval; the report says how
// many waited.
#include <Eigen/Core>
#include <cstdint>
#include <nlohmann/json.hpp>
#include <optional>
#include <vector>

#include "common/grid.hpp"
#include "dem_node/solver/column_bound.hpp"
#include "dem_node/solver/particles.hpp"
#include "dem_node/solver/plane_of_motion.hpp"

namespace coflux {
struct StateBlock;
}
namespace coflux::scene {
class Scene;
}

namespace coflux::dem {

class Insertion {
 public:
  // Random sequential addition at a loose cloud's solid fraction takes a few draws a bead; a
  // region where this many find no room is full for now.
  static constexpr int kDrawsPerBead = 200;

  // nullopt when the scene adds no bead. Throws scene::SceneError naming the key when a region
  // holds no bead inside the domain and the column.
  static std::optional<Insertion> from_scene(const scene::Scene& s, const Grid& g);
  // The same refusals, without dealing every bead's size and box (the scene check's).
  static void check_scene(const scene::Scene& s, const Grid& g);

  uint64_t total() const { return size_.size(); }
  uint64_t inserted() const { return inserted_; }
  // How many of the beads should be in by time t.
  uint64_t due(double t) const;
  // Appends to p the beads due by time t that find room, the first with id first_id; returns
  // how many. `interval` (the coupling interval about to start) seeds the draws.
  size_t insert(Particles& p, double t, uint64_t interval, uint32_t first_id);

  void save_state(StateBlock& s) const;
  void load_state(const StateBlock& s);
  nlohmann::json report() const;

 private:
  struct Region {
    // Where the centres are drawn: the scene's box cut to the domain and the column's square;
    // each bead's radius then keeps it whole inside (fits_inside).
    Eigen::Vector3d lo, hi;
  };
  // The regions cut to the domain and the column, each checked, and their shares of the beads
  // by volume (`shares`); the sizes checked.
  static Insertion geometry(const scene::Scene& s, const Grid& g, std::vector<double>& shares);
  // Whether a bead of diameter d centred at x lies whole in the domain and the column.
  bool fits_inside(const Eigen::Vector3d& x, double d) const;

  std::vector<Region> regions_;
  std::vector<double> size_;      // bead n's diameter, m
  std::vector<uint32_t> region_;  // bead n's region
  Eigen::Vector3d velocity_ = Eigen::Vector3d::Zero();
  double start_ = 0.0, rate_ = 0.0;  // rate 0: all at start_
  double density_ = 0.0;
  double largest_ = 0.0;  // the largest diameter in the scene, the bins' width
  uint64_t seed_ = 1;
  Eigen::Vector3d domain_lo_, domain_hi_;
  ColumnBound column_;  // with radius 0: the wall itself, each bead's radius taken apart
  PlaneOfMotion plane_;
  uint64_t inserted_ = 0;
  uint64_t waited_ = 0;        // beads that were due and found no room, summed over the intervals
  uint64_t waiting_last_ = 0;  // of those, at the last insertion
  uint64_t events_ = 0;        // intervals that added a bead
};

}  // namespace coflux::dem
