// VansSolver (vans_solver.hpp): its set-up from the scene, the step size, and one coupling
// interval as substeps of explicit update, implicit viscosity when asked, and projection. The
// column mask, the projection, the fields handed out and the checkpoints have files of their own.
#include "fluid_node/solver/models/vans/vans_solver.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <cmath>

#include "common/scene.hpp"
#include "common/scene_grid.hpp"
#include "common/scene_keys.hpp"
#include "fluid_node/solver/models/vans/implicit_viscosity.hpp"
#include "fluid_node/solver/models/vans/vans_scene_check.hpp"

// The scene keys this style reads (common/scene_keys.hpp).
COFLUX_SCENE_KEYS(
    Key("fluid.cfl", Kind::Double,
        "bound on the explicit advective plus viscous number of one substep")
        .gt(0)
        .le(1)
        .or_default("0.5"),
    Key("fluid.body_force", Kind::Vec3,
        "uniform driving force density (a mean pressure gradient for periodic channels)")
        .or_default("[0.0, 0.0, 0.0]")
        .in("N/m^3"))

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
  effects_ = make_effects(s);
  for (const auto& e : effects_) g_hydro_ += e->hydrostatic_gravity();
  const std::string scheme = s.get_string("coupling.scheme");
  const auto active = active_effects();
  reads_particles_ =
      scheme != "one_way" && std::count(active.begin(), active.end(), "particle_coupling") > 0;
  semi_implicit_ = scheme == "semi_implicit";
  FluidEffect* implicit_effect = nullptr;
  for (auto& e : effects_)
    if (e->implicit()) implicit_effect = e.get();
  check_resolved_flow(s, mac_.uniform, implicit_effect != nullptr, reads_particles_,
                      state_.column.active);
  if (implicit_effect) implicit_ = std::make_unique<ImplicitViscosity>(*implicit_effect, mac_);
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
  metrics_ = fluid_metrics(s, effects_);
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
  for_each_face(mac_, bc_, [&](const MacFace& x) {
    face[x.axis][x.face] = 0.5 * (cell[x.left] + cell[x.right]);
  });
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
  const bool viscous = std::count(active.begin(), active.end(), "viscosity") > 0 && !implicit_;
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

AppliedMomentum VansSolver::advance(double interval, const ParticleView& p,
                                    const Eigen::Vector3d& momentum_source) {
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
  if (state_.model == VansModel::A && reads_particles_ && !semi_implicit_ &&
      p.force_on_fluid != nullptr) {
    const double inv_v = 1.0 / mac_.uniform_cell_volume();  // particles need a uniform grid
    particle_force_density_.resize(3 * mac_.cells());
    for (size_t e = 0; e < particle_force_density_.size(); ++e)
      particle_force_density_[e] = p.force_on_fluid[e] * inv_v;
  }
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
  if (implicit_) implicit_->begin_substep(state_.u);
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
  if (implicit_) {
    const double t = state_.time + dt;
    implicit_->solve(state_, dt, terms_.held, coefficient_, pressure_,
                     {[&](FaceField& u) { apply_boundary_velocities(u, t); },
                      [&](FaceField& u) { copy_periodic_faces(u); }});
  }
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
        {"implicit_sweeps", implicit_ ? implicit_->sweeps() : 0},
        {"unconverged_implicit_solves", implicit_ ? implicit_->unconverged() : 0},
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
