// The implicit viscous step of VansSolver (implicit_viscosity.hpp): Jacobi sweeps on
// (c - dt L) u = rhs with the diagonal of L taken once, incremental in the last pressure.
#include "fluid_node/solver/models/vans/implicit_viscosity.hpp"

#include <algorithm>
#include <cmath>
#include <utility>

namespace coflux::fluid::vans {

ImplicitViscosity::ImplicitViscosity(FluidEffect& effect, const MacLayout& mac)
    : effect_(effect), mac_(mac) {
  for (auto* f : {&rhs_, &c_, &diag_, &acc_, &next_, &shift_}) *f = make_face_field(mac_);
}

void ImplicitViscosity::accelerate(const FlowState& s) {
  for (int a = 0; a < 3; ++a) std::fill(acc_[a].begin(), acc_[a].end(), 0.0);
  effect_.add_implicit(s, acc_);
}

void ImplicitViscosity::diagonal(FlowState& s) {
  // L is linear with the boundary values held; with every boundary value zero it is A u. Its
  // stencil reaches one face along each axis (the wall parabola's second value included), so
  // the faces of one parity of i + j + k are never each other's neighbours: A applied to the
  // indicator of one parity gives, on those faces, A's diagonal.
  FaceField saved = s.u;
  for (int parity = 0; parity < 2; ++parity) {
    for (int a = 0; a < 3; ++a) std::fill(s.u[a].begin(), s.u[a].end(), 0.0);
    for_each_solved_face(s, [&](int a, int i, int j, int k, size_t f) {
      s.u[a][f] = (i + j + k) % 2 == parity ? 1.0 : 0.0;
    });
    accelerate(s);
    for_each_solved_face(s, [&](int a, int i, int j, int k, size_t f) {
      if ((i + j + k) % 2 == parity) diag_[a][f] = -acc_[a][f];
    });
  }
  s.u = std::move(saved);
  diag_ready_ = true;
}

void ImplicitViscosity::solve(FlowState& s, double dt, const std::vector<HeldFace>& held,
                              const FaceField& coefficient, const std::vector<double>& pressure,
                              const BoundaryFill& boundary) {
  if (!diag_ready_) diagonal(s);
  boundary.prescribe(s.u);  // backward Euler: the new boundary
  for (int a = 0; a < 3; ++a) held_mask_[a].assign(s.u[a].size(), 0);
  for (const auto& h : held) held_mask_[h.axis][h.face] = 1;
  // s.u holds rhs / c of the explicit update. The sweeps start from the velocity the substep
  // started from, which a settled flow already solves (as the pressure's warm start); the held
  // faces sit at their targets while the others relax, so their neighbours see the wall they
  // stand for.
  //
  // Incremental: the sweeps solve for w = u - dt G, G the last pressure's correction as the
  // projection applies it (grad p / (rho eps c)), and G is added back before the projection. The
  // settled flow is then the steady state of the equations whatever dt: without it the split
  // leaves dt L G in the steady momentum balance, an O(dt) error.
  const double to_q = dt / s.density;
  double umax = 0.0;
  for_each_solved_face_cells(s, [&](const MacFace& x) {
    const int a = x.axis;
    const size_t f = x.face;
    const double grad = to_q * (pressure[x.right] - pressure[x.left]) / mac_.gap(a, x.p[a]);
    shift_[a][f] = grad / (s.eps_face[a][f] * coefficient[a][f]);
    c_[a][f] = coefficient[a][f] * s.share_face[a][f];
    rhs_[a][f] = c_[a][f] * (s.u[a][f] - shift_[a][f]);
    umax = std::max(umax, std::abs(s.u[a][f]));
    s.u[a][f] = start_[a][f] - shift_[a][f];
  });
  for (const auto& h : held) s.u[h.axis][h.face] = h.target - shift_[h.axis][h.face];
  constexpr int kMaxSweeps = 200;
  // Converged when a sweep changes the velocity by 1e-6 of what the first sweep did (the step's
  // own increment, so that an unfinished solve cannot stall a slowly settling flow), or by
  // 1e-13 of the largest velocity.
  const double floor = 1e-13 * std::max(umax, 1e-300);
  double first = -1.0, tol = floor;
  bool converged = false;
  for (int sweep = 0; sweep < kMaxSweeps && !converged; ++sweep) {
    accelerate(s);
    double change = 0.0;
    next_ = s.u;
    for_each_solved_face(s, [&](int a, int, int, int, size_t f) {
      if (held_mask_[a][f]) return;
      const double d = diag_[a][f], u = s.u[a][f];
      const double next = (rhs_[a][f] + dt * (acc_[a][f] + d * u)) / (c_[a][f] + dt * d);
      change = std::max(change, std::abs(next - u));
      next_[a][f] = next;
    });
    std::swap(s.u, next_);
    // The faces the stencils read but the sweeps do not move follow the ones they do: a stale
    // periodic image would settle the channel off its steady profile at a long dt
    // (VansChannel's implicit tests).
    boundary.prescribe(s.u);
    boundary.wrap(s.u);
    ++sweeps_;
    if (first < 0.0) {
      first = change;
      tol = std::max(floor, 1e-6 * first);
    }
    converged = change <= tol;
  }
  if (!converged) ++unconverged_;
  // What a held face would have become unheld: its explicit update plus the implicit term at the
  // converged neighbours (the hold's force counts the difference).
  if (!held.empty()) {
    accelerate(s);
    for (const auto& h : held)
      s.u[h.axis][h.face] =
          (rhs_[h.axis][h.face] + dt * acc_[h.axis][h.face]) / c_[h.axis][h.face] +
          shift_[h.axis][h.face];
  }
  for_each_solved_face(s, [&](int a, int, int, int, size_t f) {
    if (!held_mask_[a][f]) s.u[a][f] += shift_[a][f];
  });
}

}  // namespace coflux::fluid::vans
