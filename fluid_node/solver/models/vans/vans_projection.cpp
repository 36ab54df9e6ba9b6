// The projection step of VansSolver: assemble the pressure matrix from the face coefficients,
// solve for q = dt p' / rho, and correct the predicted velocity so that
//   sum_f eps_f u_f A_f (outward) + V (eps^{n+1} - eps^n) / dt = 0
// in every cell to the solver tolerance. Pressure outlets are Dirichlet faces half a cell from
// the centre; without one the pressure is fixed by pinning one cell.
#include <spdlog/spdlog.h>
#include <time.h>

#include <cmath>

#include "fluid_node/solver/models/vans/vans_solver.hpp"

namespace coflux::fluid::vans {

void VansSolver::assemble(const FaceField& coefficient) {
  const size_t n = mac_.cells();
  std::vector<Eigen::Triplet<double, int>> t;
  t.reserve(7 * n + 1);
  for_each_face(mac_, bc_, [&](const MacFace& x) {
    const int a = x.axis;
    const size_t f = x.face;
    if (state_.closed_face(a, f)) return;
    if (state_.solved_face(a, x.p[a])) {
      const int cl = int(x.left), cr = int(x.right);
      const double kf = mac_.area_over_gap(a, x.p) / coefficient[a][f];
      t.emplace_back(cl, cl, kf);
      t.emplace_back(cr, cr, kf);
      t.emplace_back(cl, cr, -kf);
      t.emplace_back(cr, cl, -kf);
    } else if (!bc_.periodic(a)) {
      const int side = x.p[a] == 0 ? 0 : 1;
      if (bc_.face(a, side).kind != BoundaryKind::Outlet) return;
      // The outlet's pressure is set on the face, half a cell from the centre of the cell inside.
      const int c = int(x.left);
      const double ah = mac_.face_area(a, x.p) / mac_.h(a, side == 0 ? 0 : mac_.n[a] - 1);
      t.emplace_back(c, c, 2.0 * ah / coefficient[a][f]);
    }
  });
  // Without a pressure outlet the pressure is known up to a constant; fixing the diagonal of one
  // (fluid) cell makes the matrix definite, and the solution of the compatible system is unchanged
  // up to that constant. A solid cell of the column mask is cut off from every neighbour; a
  // diagonal of the fluid cells' scale keeps the matrix definite (its q stays 0: its right-hand
  // side is 0).
  size_t pinned = 0;
  const double scale = mac_.area_over_gap(0, {0, 0, 0});
  for (size_t c = 0; c < n; ++c)
    if (state_.solid_cell(c)) {
      t.emplace_back(int(c), int(c), scale);
      if (pinned == c) ++pinned;
    }
  if (!bc_.has_outlet()) t.emplace_back(int(pinned), int(pinned), scale);
  matrix_.resize(Eigen::Index(n), Eigen::Index(n));
  matrix_.setFromTriplets(t.begin(), t.end());
  pressure_solver_->set_matrix(matrix_);
  ++assemblies_;
  matrix_valid_ = true;
}

void VansSolver::project(double dt, const std::vector<double>& eps_start) {
  const double rho = state_.density;
  if (!matrix_valid_ || semi_implicit_) {
    assemble(coefficient_);
    assembled_dt_ = dt;
  }
  // Outward flux sum of eps u and its scale, per cell.
  auto divergence = [&](std::vector<double>& div, std::vector<double>* scale) {
    for (size_t c = 0; c < div.size(); ++c) {
      div[c] = mac_.volume(c) * (state_.eps[c] - eps_start[c]) / dt;
      if (scale) (*scale)[c] = std::abs(div[c]);
    }
    for_each_face(mac_, bc_, [&](const MacFace& x) {
      const int a = x.axis, ia = x.p[a];
      const bool wrap = bc_.periodic(a);
      if (wrap && ia == mac_.n[a]) return;  // the copy of layer 0
      const size_t f = x.face;
      const double flux = state_.eps_face[a][f] * state_.u[a][f] * mac_.face_area(a, x.p);
      if (ia > 0 || wrap) {  // a cell below, across the wrap on a periodic axis
        div[x.left] += flux;
        if (scale) (*scale)[x.left] += std::abs(flux);
      }
      if (ia < mac_.n[a]) {
        div[x.right] -= flux;
        if (scale) (*scale)[x.right] += std::abs(flux);
      }
    });
  };
  std::vector<double> div(mac_.cells());
  divergence(div, nullptr);
  // Dirichlet outlets: q_b = dt p'_b / rho with p'_b the outlet pressure less its hydrostatic part.
  for (size_t c = 0; c < div.size(); ++c)
    rhs_[Eigen::Index(c)] = state_.solid_cell(c) ? 0.0 : -div[c];
  for_each_outlet_face(bc_, mac_, [&](int a, int side, std::array<int, 3> p) {
    if (state_.closed_face(a, p)) return;
    Eigen::Vector3d x;
    const auto at = mac_.face_position(a, p);
    for (int b = 0; b < 3; ++b) x[b] = lo_[b] + at[size_t(b)];
    const double pb = bc_.outlet_pressure() - rho * g_hydro_.dot(x - lo_);
    const double c = coefficient_[a][mac_.face(a, p[0], p[1], p[2])];
    const double area = mac_.face_area(a, p);
    if (side == 1) --p[a];
    const double ah = area / mac_.h(a, p[a]);
    rhs_[Eigen::Index(mac_.cell(p[0], p[1], p[2]))] += 2.0 * ah / c * dt * pb / rho;
  });
  if (!bc_.has_outlet()) {
    // Compatibility of the closed system: a zero-mean right-hand side over the fluid cells.
    double sum = 0.0;
    size_t count = 0;
    for (size_t c = 0; c < div.size(); ++c)
      if (!state_.solid_cell(c)) sum += rhs_[Eigen::Index(c)], ++count;
    for (size_t c = 0; c < div.size(); ++c)
      if (!state_.solid_cell(c)) rhs_[Eigen::Index(c)] -= sum / double(count);
  }
  for (size_t c = 0; c < pressure_.size(); ++c) q_[Eigen::Index(c)] = pressure_[c] * dt / rho;
  timespec c0{}, c1{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &c0);
  const SolveResult r = pressure_solver_->solve(rhs_, q_);
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &c1);
  // CPU time, not wall time: on a shared machine it is what the solve itself cost.
  pressure_cpu_s_ += double(c1.tv_sec - c0.tv_sec) + 1e-9 * double(c1.tv_nsec - c0.tv_nsec);
  pressure_iterations_ += uint64_t(r.iterations);
  if (!r.converged) {
    ++unconverged_;
    spdlog::warn("vans: pressure solve stopped at relative residual {:.3g} after {} iterations",
                 r.relative_residual, r.iterations);
  }
  for (size_t c = 0; c < pressure_.size(); ++c) pressure_[c] = q_[Eigen::Index(c)] * rho / dt;

  // u = u* - grad q / (eps_f c_f), the gradient one-sided at a pressure outlet.
  for_each_face(mac_, bc_, [&](const MacFace& x) {
    const int a = x.axis;
    const size_t f = x.face;
    if (state_.closed_face(a, f)) return;
    if (state_.solved_face(a, x.p[a])) {
      const double grad =
          (q_[Eigen::Index(x.right)] - q_[Eigen::Index(x.left)]) / mac_.gap(a, x.p[a]);
      state_.u[a][f] -= grad / (state_.eps_face[a][f] * coefficient_[a][f]);
    } else if (!bc_.periodic(a)) {
      const int side = x.p[a] == 0 ? 0 : 1;
      if (bc_.face(a, side).kind != BoundaryKind::Outlet) return;
      Eigen::Vector3d pos;
      const auto at = mac_.face_position(a, x.p);
      for (int b = 0; b < 3; ++b) pos[b] = lo_[b] + at[size_t(b)];
      const double qb = dt / rho * (bc_.outlet_pressure() - rho * g_hydro_.dot(pos - lo_));
      const double qc = q_[Eigen::Index(x.left)];  // the cell inside
      const double half = 0.5 * mac_.h(a, side == 0 ? 0 : mac_.n[a] - 1);
      const double grad = side == 1 ? (qb - qc) / half : (qc - qb) / half;
      state_.u[a][f] -= grad / (state_.eps_face[a][f] * coefficient_[a][f]);
    }
  });
  copy_periodic_faces(state_.u);

  // What is left of the continuity equation, and what crossed the boundaries.
  std::vector<double> scale(mac_.cells());
  divergence(div, &scale);
  double worst = 0.0, biggest = 0.0;
  for (size_t c = 0; c < div.size(); ++c) {
    worst = std::max(worst, std::abs(div[c]));
    biggest = std::max(biggest, scale[c]);
  }
  last_divergence_ = biggest > 0.0 ? worst / biggest : 0.0;
  max_divergence_ = std::max(max_divergence_, last_divergence_);
  double out = 0.0, in = 0.0;
  for (int a = 0; a < 3; ++a) {
    if (bc_.periodic(a)) continue;
    const auto d = mac_.face_dims(a);
    for (int k = 0; k < d[2]; ++k)
      for (int j = 0; j < d[1]; ++j)
        for (int i = 0; i < d[0]; ++i) {
          const std::array<int, 3> p{i, j, k};
          const size_t f = mac_.face(a, i, j, k);
          const double flux = state_.eps_face[a][f] * state_.u[a][f] * mac_.face_area(a, p);
          if (p[a] == 0) {
            out -= flux;
            if (bc_.face(a, 0).kind == BoundaryKind::Inlet) in += flux;
          }
          if (p[a] == mac_.n[a]) {
            out += flux;
            if (bc_.face(a, 1).kind == BoundaryKind::Inlet) in -= flux;
          }
        }
  }
  inlet_volume_ += in * dt;
  outflow_volume_ += out * dt;
  dt_last_ = dt;
}

// The last face layer of a periodic axis is the image of the first.
void VansSolver::copy_periodic_faces(FaceField& u) const {
  for (int a = 0; a < 3; ++a) {
    if (!bc_.periodic(a)) continue;
    const auto d = mac_.face_dims(a);
    for (int k = 0; k < d[2]; ++k)
      for (int j = 0; j < d[1]; ++j)
        for (int i = 0; i < d[0]; ++i) {
          std::array<int, 3> p{i, j, k};
          if (p[a] != mac_.n[a]) continue;
          auto q = p;
          q[a] = 0;
          u[a][mac_.face(a, i, j, k)] = u[a][mac_.face(a, q[0], q[1], q[2])];
        }
  }
}

}  // namespace coflux::fluid::vans
