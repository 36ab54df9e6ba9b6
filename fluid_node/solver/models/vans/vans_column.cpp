// The column mask of VansSolver (walls.cylinder_axis, walls.cylinder_radius): which cells are
// solid, which faces closed, each cell's open share, and the inlet's scale to the true area.
#include <spdlog/spdlog.h>

#include <numbers>

#include "common/column_cells.hpp"
#include "common/scene.hpp"
#include "common/scene_grid.hpp"
#include "fluid_node/solver/models/vans/vans_scene_check.hpp"
#include "fluid_node/solver/models/vans/vans_solver.hpp"

namespace coflux::fluid::vans {

void VansSolver::build_column(const scene::Scene& s) {
  const auto cells = ColumnCells::from_scene(s, grid_from_scene(s));
  if (!cells) return;
  ColumnMask& m = state_.column;
  m.active = true;
  const auto axis = s.get_doubles("walls.cylinder_axis");
  m.cx = axis[0];
  m.cy = axis[1];
  m.radius = cells->radius();
  check_column_boundaries(s, bc_);
  m.solid.assign(mac_.cells(), 0);
  m.share.assign(mac_.cells(), 0.0);
  for (size_t c = 0; c < mac_.cells(); ++c) {
    m.solid[c] = !cells->open(c);
    m.share[c] = cells->open(c) ? cells->open_share(c) : 1.0;
  }
  for (int a = 0; a < 3; ++a) m.closed[a].assign(mac_.faces(a), 0);
  for_each_face(mac_, bc_, [&](const MacFace& x) {
    m.closed[x.axis][x.face] = m.solid[x.left] || m.solid[x.right];
  });
  // Two cuts of one column. Without particles, the staircase with the wall-distance ghosts of
  // the viscous term: its inlet faces carry U pi R^2 / (staircase area) so that the flow rate is
  // U times the true area; for a clear fluid it is the better wall of the two
  // (VansColumn.HagenPoiseuilleCentrelineAndTrueAreaFlowRate, docs/validation.md). With particles,
  // the open shares: a bed's pressure drop is its weight over the area the fluid has, which the
  // staircase's cells overstate at a few cells across (tests/column_cells_test.cpp prints the
  // ratio), and the beads' porosity is of the volume open to them. The inlet then carries U * share
  // / eps_face, scaled by pi R^2 over the shares' area.
  size_t open_faces = 0;
  for (int j = 0; j < mac_.n[1]; ++j)
    for (int i = 0; i < mac_.n[0]; ++i) open_faces += !m.solid[mac_.cell(i, j, 0)];
  staircase_inlet_scale_ =
      std::numbers::pi * m.radius * m.radius / (double(open_faces) * mac_.face_area(2, {0, 0, 0}));
  share_inlet_scale_ = std::numbers::pi * m.radius * m.radius / cells->open_area();
  inlet_scale_ = staircase_inlet_scale_;
  if (cells->unplaced_area() > 0.0)
    spdlog::warn(
        "vans: the column's staircase has no room near the wall for {:.3g} % of its area; "
        "with particles a bed's pressure drop comes out that much high (finer cells "
        "across the column, or a cell centre on its axis, change the staircase)",
        100.0 * cells->unplaced_area() / (std::numbers::pi * m.radius * m.radius));
  size_t fluid = 0;
  for (uint8_t v : m.solid) fluid += !v;
  spdlog::info(
      "vans: column of radius {} m at ({}, {}): {} fluid cells of {}, open area {:.6g} "
      "m^2 (pi R^2 = {:.6g})",
      m.radius, m.cx, m.cy, fluid, mac_.cells(), cells->open_area(),
      std::numbers::pi * m.radius * m.radius);
}

}  // namespace coflux::fluid::vans
