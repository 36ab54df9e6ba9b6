#pragma once
// The vertical cylindrical column (walls.cylinder_axis, walls.cylinder_radius) on the coupling
// grid, one rule for the fluid's mask, the particles' porosity and the pressure-drop probe.
//
// A cell is open when its centre lies inside the circle. That staircase of whole cells has the
// wrong area (several per cent at the paper's resolutions: bench-results/fluid_solver_notes.txt),
// and a bed's pressure drop is its weight over that area. So each open cell carries the share of
// its volume inside the column, phi; the slivers of the column that fall in masked cells are
// spilled into open neighbours with room, so that sum(phi) h_x h_y = pi R^2 wherever there is
// room. The fluid's porosity in a cell is then phi - V_solid / V_cell: the wall is solid volume the
// fluid cannot fill, as the beads are.
//
// The column is vertical, so every layer has the same cross-section: the tables are per (i, j).
#include <cstdint>
#include <optional>
#include <vector>

#include "common/grid.hpp"
#include "common/scene.hpp"

namespace coflux {

class ColumnCells {
 public:
  // The column the scene's walls describe on grid g; std::nullopt without walls.cylinder_radius.
  // Fails naming the key when the column does not fit the grid or is too coarse for its slivers.
  static std::optional<ColumnCells> from_scene(const scene::Scene& s, const Grid& g);
  ColumnCells(const Grid& g, double cx, double cy, double radius);

  bool open(size_t cell) const { return open_[cell % layer_]; }
  // The share of the cell's volume the fluid and the particles may fill (0 when masked).
  double open_share(size_t cell) const { return share_[cell % layer_]; }
  // Where a masked cell's content goes: open cells of the same layer and their fractions (sum 1).
  struct Spill {
    uint32_t cell;  // in the layer, i + nx j
    double fraction;
  };
  template <class F>
  void for_each_spill(size_t cell, F&& f) const {
    const size_t ij = cell % layer_, base = cell - ij;
    for (uint32_t e = spill_offset_[ij]; e < spill_offset_[ij + 1]; ++e)
      f(base + spill_[e].cell, spill_[e].fraction);
  }
  // sum(phi) h_x h_y over a layer, m^2: pi R^2 less unplaced_area().
  double open_area() const { return open_area_; }
  // The slivers' area no open cell within three cells had room for, m^2 (0 unless the staircase
  // is smaller than the circle somewhere); their content is still spilled.
  double unplaced_area() const { return unplaced_; }
  double radius() const { return radius_; }
  size_t open_per_layer() const;

  // Area of the cell rectangle [x0, x1] x [y0, y1] inside the circle, m^2.
  static double circle_rectangle_area(double cx, double cy, double r, double x0, double x1,
                                      double y0, double y1);

 private:
  size_t layer_ = 0;
  double radius_ = 0.0, open_area_ = 0.0, unplaced_ = 0.0;
  std::vector<uint8_t> open_;
  std::vector<double> share_;
  std::vector<uint32_t> spill_offset_;
  std::vector<Spill> spill_;
};

}  // namespace coflux
