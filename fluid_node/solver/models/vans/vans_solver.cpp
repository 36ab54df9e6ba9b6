#include "fluid_node/solver/models/vans/vans_solver.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <set>

#include "common/column_cells.hpp"
#include "common/scene.hpp"
#include "common/scene_grid.hpp"
#include "fluid_node/solver/scene_check.hpp"

namespace coflux::fluid::vans {

VansSolver::VansSolver(const scene::Scene& s)
    : mac_(grid_from_scene(s)),
      bc_(s, mac_.n),
      state_(mac_, bc_),
      terms_(mac_),
      lo_(s.get_vec3("domain.lo")),
      cfl_(s.get_double("fluid.cfl")),
      pressure_(mac_.cells(), 0.0),
      eps_prev_(mac_.cells(), 1.0),
      coefficient_(make_face_field(mac_, 1.0)) {
  state_.density = s.get_double("fluid.density");
  state_.viscosity = s.get_double("fluid.viscosity");
  state_.model = s.get_string("fluid.vans_model") == "A" ? VansModel::A : VansModel::B;
  state_.lo = lo_;
  build_column(s);
  const auto& registry = FluidEffectRegistry::instance();
  for (const auto& name : s.get_strings("fluid.effects")) {
    if (!registry.has(name))
      s.fail("fluid.effects",
             "unknown fluid effect '" + name + "' (known: " + registry.names_joined() + ")");
    effects_.push_back(registry.make(name, s));
    g_hydro_ += effects_.back()->hydrostatic_gravity();
  }
  const std::string scheme = s.get_string("coupling.scheme");
  const auto active = active_effects();
  reads_particles_ =
      scheme != "one_way" && std::count(active.begin(), active.end(), "particle_coupling") > 0;
  semi_implicit_ = scheme == "semi_implicit";
  // The particles' porosity, forces and the column's cut cells are on equal cells.
  if (!mac_.uniform && (reads_particles_ || state_.column.active))
    s.fail("domain.core_cells",
           std::string("a stretched grid is for resolved flows without particles or column: "
                       "this scene has ") +
               (state_.column.active ? "a column (walls.cylinder_radius)"
                                     : "particle_coupling in fluid.effects"));
  for (auto& e : effects_)
    if (e->implicit()) implicit_effect_ = e.get();
  if (implicit_effect_ && (reads_particles_ || state_.column.active))
    s.fail(
        "fluid.viscous_scheme",
        std::string("the implicit viscous step is for resolved flows without particles or "
                    "column (its diagonal is taken once, for a fixed porosity): this scene has ") +
            (state_.column.active ? "a column (walls.cylinder_radius)"
                                  : "particle_coupling in fluid.effects"));
  if (implicit_effect_)
    for (auto* f : {&implicit_rhs_, &implicit_c_, &implicit_diag_, &implicit_acc_, &implicit_next_,
                    &implicit_shift_})
      *f = make_face_field(mac_);
  if (state_.column.active && reads_particles_) {
    column_shares_ = true;
    inlet_scale_ = share_inlet_scale_;
    set_porosity(state_.column.share);
    eps_prev_ = state_.column.share;
    face_average(state_.column.share, state_.share_face);
  }
  body_force_ = s.get_vec3("fluid.body_force");
  pressure_solver_ = make_pressure_solver(s.get_string("fluid.pressure_solver"),
                                          s.get_double("fluid.pressure_tolerance"),
                                          int(s.get_int("fluid.pressure_max_iterations")), mac_.n);
  // The water starts still: p' uniform at the outlet's value, so the first FluidFields carry the
  // hydrostatic gradient, not a jump from p' = 0 to the outlet's p' across the last half cell.
  double outlet_sum = 0.0;
  size_t outlet_faces = 0;
  for_each_outlet_face(bc_, mac_, [&](int a, int, const std::array<int, 3>& p) {
    Eigen::Vector3d x;
    const auto at = mac_.face_position(a, p);
    for (int b = 0; b < 3; ++b) x[b] = lo_[b] + at[size_t(b)];
    outlet_sum += bc_.outlet_pressure() - state_.density * g_hydro_.dot(x - lo_);
    ++outlet_faces;
  });
  if (outlet_faces > 0)
    std::fill(pressure_.begin(), pressure_.end(), outlet_sum / double(outlet_faces));
  // The figures the scene asks of the fluid side come from the effect that computes them.
  for (const auto& m : s.get_strings("output.metrics")) {
    const auto fluid_metrics = metric_names();
    if (std::find(fluid_metrics.begin(), fluid_metrics.end(), m) == fluid_metrics.end()) continue;
    bool found = false;
    for (const auto& e : effects_) found = found || e->metrics().contains(m);
    if (!found)
      s.fail("output.metrics", "metric '" + m + "' needs the immersed_sphere fluid effect");
    metrics_.push_back(m);
  }
  const Eigen::Vector3d u0 = s.get_vec3("fluid.velocity");
  for (int a = 0; a < 3; ++a) std::fill(state_.u[a].begin(), state_.u[a].end(), u0[a]);
  apply_boundary_velocities(state_.u, 0.0);
  rhs_.setZero(Eigen::Index(mac_.cells()));
  q_.setZero(Eigen::Index(mac_.cells()));
  if (!mac_.uniform)
    for (int a = 0; a < 3; ++a)
      spdlog::info("vans: stretched grid along {}: {} cells from {:.4g} to {:.4g} m", "xyz"[a],
                   mac_.n[a], mac_.min_width(a),
                   *std::max_element(mac_.width[a].begin(), mac_.width[a].end()));
  std::string names;
  for (const auto& n : active) names += (names.empty() ? "" : ", ") + n;
  spdlog::info("vans: model {}, pressure solver {}, effects [{}]",
               state_.model == VansModel::A ? "A" : "B", pressure_solver_->name(), names);
}

VansSolver::~VansSolver() = default;

void VansSolver::build_column(const scene::Scene& s) {
  const auto cells = ColumnCells::from_scene(s, grid_from_scene(s));
  if (!cells) return;
  ColumnMask& m = state_.column;
  m.active = true;
  const auto axis = s.get_doubles("walls.cylinder_axis");
  m.cx = axis[0];
  m.cy = axis[1];
  m.radius = cells->radius();
  for (int a = 0; a < 2; ++a)
    for (int side = 0; side < 2; ++side)
      if (bc_.face(a, side).kind == BoundaryKind::Inlet)
        s.fail(std::string("fluid.boundary_") + Boundaries::face_name(a, side),
               "an inlet through the side of a vertical column: only z faces may be inlets");
  m.solid.assign(mac_.cells(), 0);
  m.share.assign(mac_.cells(), 0.0);
  for (size_t c = 0; c < mac_.cells(); ++c) {
    m.solid[c] = !cells->open(c);
    m.share[c] = cells->open(c) ? cells->open_share(c) : 1.0;
  }
  for (int a = 0; a < 3; ++a) m.closed[a].assign(mac_.faces(a), 0);
  for_each_face_cells(
      [&](int a, size_t f, size_t l, size_t r) { m.closed[a][f] = m.solid[l] || m.solid[r]; });
  // Two cuts of one column. Without particles, the staircase with the wall-distance ghosts of
  // the viscous term: its inlet faces carry U pi R^2 / (staircase area) so that the flow rate is
  // U times the true area (Hagen-Poiseuille's centreline within 1.3 % at 16 cells across; taking
  // the shares instead puts it 5 % low). With particles, the open shares: a bed's pressure drop is
  // its weight over the area the fluid has, which the staircase gets wrong by up to 8 % (9 cells
  // across), and the beads' porosity is of the volume open to them. The inlet then carries
  // U * share / eps_face, scaled by pi R^2 over the shares' area.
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

std::vector<std::string> VansSolver::active_effects() const {
  std::vector<std::string> out;
  for (const auto& e : effects_) out.push_back(e->name());
  return out;
}

void VansSolver::set_velocity(const std::function<Eigen::Vector3d(const Eigen::Vector3d&)>& field) {
  for (int a = 0; a < 3; ++a) {
    const auto d = mac_.face_dims(a);
    for (int k = 0; k < d[2]; ++k)
      for (int j = 0; j < d[1]; ++j)
        for (int i = 0; i < d[0]; ++i) {
          const std::array<int, 3> p{i, j, k};
          Eigen::Vector3d x;
          const auto at = mac_.face_position(a, p);
          for (int b = 0; b < 3; ++b) x[b] = lo_[b] + at[size_t(b)];
          state_.u[a][mac_.face(a, i, j, k)] = field(x)[a];
        }
  }
  apply_boundary_velocities(state_.u, state_.time);
}

double VansSolver::fluid_volume() const {
  double v = 0.0;
  if (!mac_.uniform) {
    for (size_t c = 0; c < state_.eps.size(); ++c)
      if (!state_.solid_cell(c)) v += state_.eps[c] * mac_.volume(c);
    return v;
  }
  for (size_t c = 0; c < state_.eps.size(); ++c)
    if (!state_.solid_cell(c)) v += state_.eps[c];
  return v * mac_.uniform_cell_volume();
}

void VansSolver::set_porosity(const std::vector<double>& eps) {
  state_.eps = eps;
  face_average(eps, state_.eps_face);
}

void VansSolver::face_average(const std::vector<double>& cell, FaceField& face) const {
  for_each_face_cells(
      [&](int a, size_t f, size_t l, size_t r) { face[a][f] = 0.5 * (cell[l] + cell[r]); });
}

void VansSolver::apply_boundary_velocities(FaceField& u, double t) const {
  const double inlet = bc_.inlet_velocity(t);
  for (int a = 0; a < 3; ++a) {
    const auto d = mac_.face_dims(a);
    const int n = mac_.n[a];
    for (int side = 0; side < 2; ++side) {
      const FaceBoundary& fb = bc_.face(a, side);
      const int layer = side == 0 ? 0 : n;
      for (int k = 0; k < d[2]; ++k)
        for (int j = 0; j < d[1]; ++j)
          for (int i = 0; i < d[0]; ++i) {
            std::array<int, 3> p{i, j, k};
            if (p[a] != layer) continue;
            const size_t f = mac_.face(a, i, j, k);
            switch (fb.kind) {
              case BoundaryKind::Wall:
              case BoundaryKind::Slip:
                u[a][f] = 0.0;
                break;
              case BoundaryKind::Inlet:
                u[a][f] = (side == 0 ? inlet : -inlet) * inlet_scale_ * inlet_share(a, i, j, k) /
                          state_.eps_face[a][f];
                break;
              case BoundaryKind::Outlet: {
                auto q = p;
                q[a] = side == 0 ? 1 : n - 1;
                u[a][f] = u[a][mac_.face(a, q[0], q[1], q[2])];
                break;
              }
              case BoundaryKind::Periodic:
                if (side == 1) {
                  auto q = p;
                  q[a] = 0;
                  u[a][f] = u[a][mac_.face(a, q[0], q[1], q[2])];
                }
                break;
            }
          }
    }
  }
  if (state_.column.active)
    for (int a = 0; a < 3; ++a)
      for (size_t f = 0; f < u[a].size(); ++f)
        if (state_.column.closed[a][f]) u[a][f] = 0.0;
}

double VansSolver::stable_dt() const {
  const auto active = active_effects();
  const bool advection = std::count(active.begin(), active.end(), "advection") > 0;
  // An implicit viscosity sets no bound.
  const bool viscous =
      std::count(active.begin(), active.end(), "viscosity") > 0 && implicit_effect_ == nullptr;
  double rate = 0.0;  // 1/s: the explicit terms' largest eigenvalue bound
  if (advection)
    for (int a = 0; a < 3; ++a) {
      if (mac_.n[a] == 1) continue;
      double umax = 0.0;
      for (double v : state_.u[a]) umax = std::max(umax, std::abs(v));
      rate += umax / mac_.min_width(a);
    }
  double extra = 0.0;
  for (const auto& e : effects_) extra += e->extra_diffusivity();
  if (viscous || extra > 0.0) {
    const double eps_min = *std::min_element(state_.eps.begin(), state_.eps.end());
    const double nu = (viscous ? state_.viscosity / (state_.density * eps_min) : 0.0) + extra;
    for (int a = 0; a < 3; ++a)
      if (mac_.n[a] > 1) rate += 2.0 * nu / (mac_.min_width(a) * mac_.min_width(a));
  }
  return rate > 0.0 ? cfl_ / rate : std::numeric_limits<double>::infinity();
}

AppliedMomentum VansSolver::advance(double interval, const ParticleView& given,
                                    const Eigen::Vector3d& momentum_source) {
  ParticleView p = given;
  if (semi_implicit_ && reads_particles_ && p.force_on_fluid && p.beta && p.solid_velocity) {
    // The DEM's cell sums carry the drag at u_f(t_k) (Scheme 3); the drag is taken implicitly at
    // the new velocity instead, so what stays explicit is F_pf + beta V (u_f(t_k) - u_s).
    std::vector<double> u;
    velocity_field(u);
    non_drag_force_.assign(p.force_on_fluid, p.force_on_fluid + 3 * mac_.cells());
    const double v = mac_.uniform_cell_volume();  // particles need a uniform grid
    for (size_t c = 0; c < mac_.cells(); ++c)
      for (int a = 0; a < 3; ++a)
        non_drag_force_[3 * c + a] += p.beta[c] * v * (u[3 * c + a] - p.solid_velocity[3 * c + a]);
    p.force_on_fluid = non_drag_force_.data();
  }
  std::vector<double> eps_new(mac_.cells(), 1.0);
  if (reads_particles_) {
    if (p.porosity != nullptr)
      for (size_t c = 0; c < eps_new.size(); ++c) {
        if (!(p.porosity[c] > 0.0 && p.porosity[c] <= 1.0))
          throw std::runtime_error("vans: porosity " + std::to_string(p.porosity[c]) + " in cell " +
                                   std::to_string(c) + " is outside (0, 1]");
        eps_new[c] = p.porosity[c];
      }
  }
  // The DEM's porosity is the void share of a cell's open volume; the fluid's is of the cell.
  if (column_shares_)
    for (size_t c = 0; c < eps_new.size(); ++c) eps_new[c] *= state_.column.share[c];
  if (intervals_ == 0) {
    eps_prev_ = eps_new;
    set_porosity(eps_new);
    apply_boundary_velocities(state_.u, state_.time);
    initial_fluid_volume_ = fluid_volume();  // the beads were there from the start
  }
  for (auto& e : effects_) e->begin_interval(p);
  // The hand-back is spread over the faces the equation solves, so that all of it is applied.
  const Eigen::Vector3d solved = solved_face_volume();
  for (int a = 0; a < 3; ++a)
    source_density_[a] = solved[a] > 0.0 ? momentum_source[a] / (interval * solved[a]) : 0.0;
  interval_drag_impulse_.setZero();
  applied_ = AppliedMomentum{};

  std::vector<double> eps_a(mac_.cells()), eps_b(mac_.cells());
  double tau = 0.0;
  while (tau < interval * (1.0 - 1e-12)) {
    const int remaining =
        int(std::ceil((interval - tau) / std::min(stable_dt(), interval - tau) - 1e-9));
    const double dt = (interval - tau) / std::max(1, remaining);
    const double w0 = tau / interval, w1 = (tau + dt) / interval;
    for (size_t c = 0; c < eps_a.size(); ++c) {
      eps_a[c] = (1 - w0) * eps_prev_[c] + w0 * eps_new[c];
      eps_b[c] = (1 - w1) * eps_prev_[c] + w1 * eps_new[c];
    }
    substep(dt, eps_a, eps_b);
    tau += dt;
  }
  source_density_.setZero();
  eps_prev_ = eps_new;
  applied_.from_particles += interval_drag_impulse_;
  received_ += applied_.from_particles + applied_.boundary;
  corrections_ += applied_.source;
  ++intervals_;
  return applied_;
}

Eigen::Vector3d VansSolver::solved_face_volume() const {
  Eigen::Vector3d v = Eigen::Vector3d::Zero();
  for_each_solved_face(state_, [&](int a, int i, int j, int k, size_t) {
    v[a] += face_volume(a, {i, j, k});
  });
  return v;
}

double VansSolver::face_volume(int a, const std::array<int, 3>& p) const {
  return mac_.uniform ? mac_.uniform_cell_volume() : mac_.face_area(a, p) * mac_.gap(a, p[a]);
}

void VansSolver::step(double dt) { substep(dt, state_.eps, state_.eps); }

void VansSolver::substep(double dt, const std::vector<double>& eps_start,
                         const std::vector<double>& eps_end) {
  set_porosity(eps_end);
  terms_.clear();
  for (auto& e : effects_) e->add_terms(state_, terms_);
  const double rho = state_.density;
  bool has_beta = false;
  if (implicit_effect_) implicit_start_ = state_.u;
  // What this update applies of the particles' force and of the hand-back is summed here, where it
  // is applied: the momentum audit's fluid side.
  Eigen::Vector3d particle_impulse = Eigen::Vector3d::Zero(),
                  source_impulse = Eigen::Vector3d::Zero();
  for_each_solved_face(state_, [&](int a, int i, int j, int k, size_t f) {
    const double rho_eps = rho * state_.eps_face[a][f];
    const double vf = dt * face_volume(a, {i, j, k});
    particle_impulse[a] += terms_.particle_force[a][f] * vf;
    source_impulse[a] += source_density_[a] * vf;
    double u = state_.u[a][f] +
               dt * (terms_.acceleration[a][f] + (terms_.force[a][f] + terms_.particle_force[a][f] +
                                                  body_force_[a] + source_density_[a]) /
                                                     rho_eps);
    double c = 1.0;
    if (terms_.beta[a][f] != 0.0) {
      c = 1.0 + dt * terms_.beta[a][f] / rho_eps;
      u = (u + dt * terms_.beta_us[a][f] / rho_eps) / c;
    }
    // The fluid in a cut cell of the column takes share * grad p; the wall carries the rest.
    coefficient_[a][f] = c / state_.share_face[a][f];
    state_.u[a][f] = u;
    has_beta = has_beta || c != 1.0;
  });
  applied_.from_particles += particle_impulse;
  applied_.source += source_impulse;
  applied_.boundary += dt * terms_.boundary_particle_force;
  if (implicit_effect_) solve_implicit(dt);
  for (auto& h : terms_.held) {
    h.force_density =
        rho * state_.eps_face[h.axis][h.face] * (h.target - state_.u[h.axis][h.face]) / dt;
    state_.u[h.axis][h.face] = h.target;
  }
  state_.held = terms_.held;
  // An outlet face moves with the face inside it, drag included, so that the pressure drop of a
  // bed reaches the outlet unchanged.
  for_each_outlet_face(bc_, mac_, [&](int a, int side, const std::array<int, 3>& p) {
    auto q = p;
    q[a] = side == 0 ? 1 : mac_.n[a] - 1;
    coefficient_[a][mac_.face(a, p[0], p[1], p[2])] =
        coefficient_[a][mac_.face(a, q[0], q[1], q[2])];
  });
  double cfl = 0.0;
  for (int a = 0; a < 3; ++a)
    if (mac_.n[a] > 1)
      for (double v : state_.u[a]) cfl = std::max(cfl, std::abs(v) * dt / mac_.min_width(a));
  max_cfl_ = std::max(max_cfl_, cfl);
  state_.time += dt;
  apply_boundary_velocities(state_.u, state_.time);
  // An implicit beta (a penalised solid) puts dt in the pressure matrix: a new dt, a new matrix.
  if (has_beta && dt != assembled_dt_) matrix_valid_ = false;
  project(dt, eps_start);
  if (semi_implicit_) {
    const double v = mac_.uniform_cell_volume();
    for_each_solved_face(state_, [&](int a, int, int, int, size_t f) {
      interval_drag_impulse_[a] -=
          (terms_.beta[a][f] * state_.u[a][f] - terms_.beta_us[a][f]) * v * dt;
    });
  }
  ++substeps_;
}

void VansSolver::implicit_diagonal() {
  // L is linear with the boundary values held; with every boundary value zero it is A u. Its
  // stencil reaches one face along each axis (the wall parabola's second value included), so
  // the faces of one parity of i + j + k are never each other's neighbours: A applied to the
  // indicator of one parity gives, on those faces, A's diagonal.
  FaceField saved = state_.u;
  for (int parity = 0; parity < 2; ++parity) {
    for (int a = 0; a < 3; ++a) std::fill(state_.u[a].begin(), state_.u[a].end(), 0.0);
    for_each_solved_face(state_, [&](int a, int i, int j, int k, size_t f) {
      state_.u[a][f] = (i + j + k) % 2 == parity ? 1.0 : 0.0;
    });
    for (int a = 0; a < 3; ++a) std::fill(implicit_acc_[a].begin(), implicit_acc_[a].end(), 0.0);
    implicit_effect_->add_implicit(state_, implicit_acc_);
    for_each_solved_face(state_, [&](int a, int i, int j, int k, size_t f) {
      if ((i + j + k) % 2 == parity) implicit_diag_[a][f] = -implicit_acc_[a][f];
    });
  }
  state_.u = std::move(saved);
  implicit_diag_ready_ = true;
}

void VansSolver::solve_implicit(double dt) {
  if (!implicit_diag_ready_) implicit_diagonal();
  apply_boundary_velocities(state_.u, state_.time + dt);  // backward Euler: the new boundary
  for (int a = 0; a < 3; ++a) held_mask_[a].assign(state_.u[a].size(), 0);
  for (const auto& h : terms_.held) held_mask_[h.axis][h.face] = 1;
  // state_.u holds rhs / c of the explicit update. The sweeps start from the velocity the substep
  // started from, which a settled flow already solves (as the pressure's warm start); the held
  // faces sit at their targets while the others relax, so their neighbours see the wall they
  // stand for.
  //
  // Incremental: the sweeps solve for w = u - dt G, G the last pressure's correction as the
  // projection applies it (grad p / (rho eps c)), and G is added back before the projection. The
  // settled flow is then the steady state of the equations whatever dt: without it the split
  // leaves dt L G in the steady momentum balance, an O(dt) error.
  const double to_q = dt / state_.density;
  double umax = 0.0;
  for_each_solved_face(state_, [&](int a, int i, int j, int k, size_t f) {
    std::array<int, 3> r{i, j, k}, l{i, j, k};
    if (--l[a] < 0) l[a] += mac_.n[a];
    const double grad =
        to_q * (pressure_[mac_.cell(r[0], r[1], r[2])] - pressure_[mac_.cell(l[0], l[1], l[2])]) /
        mac_.gap(a, r[a]);
    implicit_shift_[a][f] = grad / (state_.eps_face[a][f] * coefficient_[a][f]);
    implicit_c_[a][f] = coefficient_[a][f] * state_.share_face[a][f];
    implicit_rhs_[a][f] = implicit_c_[a][f] * (state_.u[a][f] - implicit_shift_[a][f]);
    umax = std::max(umax, std::abs(state_.u[a][f]));
    state_.u[a][f] = implicit_start_[a][f] - implicit_shift_[a][f];
  });
  for (const auto& h : terms_.held)
    state_.u[h.axis][h.face] = h.target - implicit_shift_[h.axis][h.face];
  constexpr int kMaxSweeps = 200;
  // Converged when a sweep changes the velocity by 1e-6 of what the first sweep did (the step's
  // own increment, so that an unfinished solve cannot stall a slowly settling flow), or by
  // 1e-13 of the largest velocity.
  const double floor = 1e-13 * std::max(umax, 1e-300);
  double first = -1.0, tol = floor;
  bool converged = false;
  for (int sweep = 0; sweep < kMaxSweeps && !converged; ++sweep) {
    for (int a = 0; a < 3; ++a) std::fill(implicit_acc_[a].begin(), implicit_acc_[a].end(), 0.0);
    implicit_effect_->add_implicit(state_, implicit_acc_);
    double change = 0.0;
    implicit_next_ = state_.u;
    for_each_solved_face(state_, [&](int a, int, int, int, size_t f) {
      if (held_mask_[a][f]) return;
      const double d = implicit_diag_[a][f], u = state_.u[a][f];
      const double next =
          (implicit_rhs_[a][f] + dt * (implicit_acc_[a][f] + d * u)) / (implicit_c_[a][f] + dt * d);
      change = std::max(change, std::abs(next - u));
      implicit_next_[a][f] = next;
    });
    std::swap(state_.u, implicit_next_);
    // The faces the stencils read but the sweeps do not move follow the ones they do (a stale
    // periodic image would settle the flow 0.25% off at dt = 0.5 s in the channel test).
    apply_boundary_velocities(state_.u, state_.time + dt);
    copy_periodic_faces(state_.u);
    ++implicit_sweeps_;
    if (first < 0.0) {
      first = change;
      tol = std::max(floor, 1e-6 * first);
    }
    converged = change <= tol;
  }
  if (!converged) ++implicit_unconverged_;
  // What a held face would have become unheld: its explicit update plus the implicit term at the
  // converged neighbours (the hold's force counts the difference).
  if (!terms_.held.empty()) {
    for (int a = 0; a < 3; ++a) std::fill(implicit_acc_[a].begin(), implicit_acc_[a].end(), 0.0);
    implicit_effect_->add_implicit(state_, implicit_acc_);
    for (const auto& h : terms_.held)
      state_.u[h.axis][h.face] =
          (implicit_rhs_[h.axis][h.face] + dt * implicit_acc_[h.axis][h.face]) /
              implicit_c_[h.axis][h.face] +
          implicit_shift_[h.axis][h.face];
  }
  for_each_solved_face(state_, [&](int a, int, int, int, size_t f) {
    if (!held_mask_[a][f]) state_.u[a][f] += implicit_shift_[a][f];
  });
}

void VansSolver::velocity_field(std::vector<double>& velocity) const {
  velocity.resize(3 * mac_.cells());
  for (int k = 0; k < mac_.n[2]; ++k)
    for (int j = 0; j < mac_.n[1]; ++j)
      for (int i = 0; i < mac_.n[0]; ++i) {
        const size_t c = mac_.cell(i, j, k);
        const std::array<int, 3> lo{i, j, k};
        for (int a = 0; a < 3; ++a) {
          std::array<int, 3> hi = lo;
          ++hi[a];
          velocity[3 * c + a] = 0.5 * (state_.u[a][mac_.face(a, lo[0], lo[1], lo[2])] +
                                       state_.u[a][mac_.face(a, hi[0], hi[1], hi[2])]);
        }
      }
}

void VansSolver::fields(std::vector<double>& velocity,
                        std::vector<double>& pressure_gradient) const {
  velocity_field(velocity);
  const size_t n = mac_.cells();
  pressure_gradient.resize(3 * n);
  const double rho = state_.density;
  // Gradient of p' on the a-face (i, j, k); at a wall or inlet, that of the next interior face.
  auto face_gradient = [&](int a, std::array<int, 3> r) {
    if (r[a] == mac_.n[a] && bc_.periodic(a)) r[a] = 0;
    if (!state_.solved_face(a, r[a])) {
      const int side = r[a] == 0 ? 0 : 1;
      if (bc_.face(a, side).kind == BoundaryKind::Outlet) {
        Eigen::Vector3d x;
        const auto at = mac_.face_position(a, r);
        for (int b = 0; b < 3; ++b) x[b] = lo_[b] + at[size_t(b)];
        const double pb = bc_.outlet_pressure() - rho * g_hydro_.dot(x - lo_);
        if (side == 1) --r[a];
        const double pc = pressure_[mac_.cell(r[0], r[1], r[2])];
        const double half = 0.5 * mac_.h(a, r[a]);
        return side == 1 ? (pb - pc) / half : (pc - pb) / half;
      }
      r[a] = side == 0 ? 1 : mac_.n[a] - 1;
    }
    auto l = r;
    if (--l[a] < 0) l[a] += mac_.n[a];
    if (r[a] == mac_.n[a]) r[a] = 0;
    return (pressure_[mac_.cell(r[0], r[1], r[2])] - pressure_[mac_.cell(l[0], l[1], l[2])]) /
           mac_.gap(a, r[a]);
  };
  for (int k = 0; k < mac_.n[2]; ++k)
    for (int j = 0; j < mac_.n[1]; ++j)
      for (int i = 0; i < mac_.n[0]; ++i) {
        const size_t c = mac_.cell(i, j, k);
        for (int a = 0; a < 3; ++a) {
          std::array<int, 3> lo{i, j, k}, hi{i, j, k};
          ++hi[a];
          double dynamic = 0.0;
          if (mac_.n[a] > 1 && !state_.solid_cell(c)) {
            // Next to the column's wall the closed face has no pressure gradient to offer; the
            // open one stands for the cell.
            const bool lo_open = !state_.closed_face(a, lo), hi_open = !state_.closed_face(a, hi);
            if (lo_open && hi_open)
              dynamic = 0.5 * (face_gradient(a, lo) + face_gradient(a, hi));
            else if (lo_open || hi_open)
              dynamic = face_gradient(a, lo_open ? lo : hi);
          }
          pressure_gradient[3 * c + a] = rho * g_hydro_[a] + dynamic;
        }
      }
}

nlohmann::json VansSolver::report() const {
  nlohmann::json effects = nlohmann::json::object(), metrics = nlohmann::json::object();
  for (const auto& e : effects_) {
    effects[e->name()] = e->counters();
    const auto m = e->metrics();
    for (const auto& name : metrics_)
      if (m.contains(name)) metrics[name] = m[name];
  }
  nlohmann::json r = {
      {"metrics", metrics},
      {"effects", effects},
      {"counters",
       {{"intervals", intervals_},
        {"substeps", substeps_},
        {"pressure_solver", pressure_solver_->name()},
        {"pressure_iterations", pressure_iterations_},
        {"pressure_cpu_s", pressure_cpu_s_},
        {"pressure_assemblies", assemblies_},
        {"unconverged_pressure_solves", unconverged_},
        {"max_relative_divergence", max_divergence_},
        {"max_cfl", max_cfl_},
        {"implicit_sweeps", implicit_sweeps_},
        {"unconverged_implicit_solves", implicit_unconverged_},
        {"inlet_volume", inlet_volume_},
        {"net_outflow_volume", outflow_volume_},
        {"fluid_volume_change", fluid_volume() - initial_fluid_volume_},
        {"impulse_received", {received_.x(), received_.y(), received_.z()}},
        {"momentum_source_total", {corrections_.x(), corrections_.y(), corrections_.z()}}}}};
  r["counters"]["built"] = {{"fluid_effect", FluidEffectRegistry::instance().built()},
                            {"fluid_model", FluidModelRegistry::instance().built()}};
  return r;
}

}  // namespace coflux::fluid::vans

COFLUX_REGISTER(coflux::fluid::FluidModelRegistry, "vans", coflux::fluid::vans::VansSolver)
