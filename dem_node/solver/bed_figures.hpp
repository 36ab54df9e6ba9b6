#pragma once
// The bed's figures, as a fluidized-bed experiment reads them: its height and mean porosity.
//   bed_height: the height above the floor (domain.lo z) below which 99% of the particle centres
//     lie, plus a radius. A quantile rather than the highest particle, so that the few beads a
//     bubble throws up do not count as bed; 99% keeps the figure within the top layer of a packed
//     bed of a few thousand beads or more.
//   bed_porosity: 1 - N V_p / (A H), over the bed's cross-section A (the column's pi R^2, or the
//     domain's x-y area) and height H: the eps of H = H0 (1 - eps0) / (1 - eps).
//   bed_height_uniform: twice the particles' mean height above the floor: the height of the
//     uniform bed with the same centre of mass (a uniform bed from 0 to H has its centres' mean at
//     H / 2). Unlike the quantile it does not count the loose top layer, so it is the figure to
//     hold against the 1-D balance of a homogeneous bed (docs/reference.md).
//   bed_core_porosity (beds in a column): the porosity of the bed's core, where the field
//     measures a packing: a cylinder two diameters inside the wall, from two diameters above the
//     floor to three below the bed's height (the wall and the floor order the beads in layers
//     for a few diameters, and the top is rough by one), each bead's volume inside it exact
//     (core_volume.hpp). NaN for a bed too shallow to have a core.
//   size_segregation (several sizes, particles.diameters): the mean height above the floor of the
//     beads smaller than the midpoint of the smallest and largest sizes, over that of the others:
//     about 1 in a mixed bed, above 1 when the small ride on top (docs/polydisperse.md).
// Sampled once per coupling interval, averaged like the fluid's pressure drop
// (common/plateaus.hpp): over the second half of a steady run, or of each plateau of a sweep.
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "common/figure_history.hpp"
#include "common/plateaus.hpp"
#include "common/scene.hpp"
#include "dem_node/solver/core_volume.hpp"
#include "dem_node/solver/particles.hpp"

namespace coflux::dem {

class BedFigures {
 public:
  static std::vector<std::string> metric_names();

  explicit BedFigures(const scene::Scene& s);
  bool active() const { return active_; }
  double bed_height(const Particles& p);  // m; reuses a scratch buffer, no allocation once sized
  double bed_porosity(const Particles& p, double height) const;
  double uniform_height(const Particles& p) const;  // m
  double core_porosity(const Particles& p, double height) const;
  // NaN when either class is empty.
  static double size_segregation(const Particles& p, double floor, double split);
  void sample(double time, const Particles& p);
  void report(nlohmann::json& metrics) const;
  // The samples, for a checkpoint: a resumed run averages the same ones as one that never stopped.
  void save_state(StateBlock& s) const;
  // False when the figures are on and the checkpoint holds no samples (written before
  // checkpoints kept them): the averages then cover only the steps after the resume.
  bool load_state(const StateBlock& s);

 private:
  bool wants_core() const { return core_.radius > 0.0; }

  double floor_ = 0.0, area_ = 0.0, split_ = 0.0, largest_ = 0.0;
  CylinderSlab core_;  // its radius set when bed_core_porosity is wanted
  std::vector<Plateau> plateaus_;
  std::vector<std::string> wanted_;
  bool active_ = false;
  std::vector<double> scratch_;
  FigureHistory height_, porosity_, uniform_, segregation_, core_porosity_;
};

}  // namespace coflux::dem
