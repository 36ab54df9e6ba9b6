// DemSolver: its set-up from the scene, the particles' integration over a coupling interval
// (advance(): substeps of kick and drift), the outlets and the report. The exchange with the
// fluid (porosity, interpolation, fluid forces and their cell sums) is in fluid_coupling.cpp.
#include "dem_node/solver/dem_solver.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "common/exchanged_fields.hpp"
#include "common/scene.hpp"
#include "dem_node/solver/contact_model.hpp"
#include "dem_node/solver/contacts.hpp"
#include "dem_node/solver/drag_law.hpp"
#include "dem_node/solver/initial_state.hpp"
#include "dem_node/solver/nscd.hpp"
#include "dem_node/solver/plane_of_motion.hpp"
#include "dem_node/solver/porosity_model.hpp"
#include "dem_node/solver/scene_check.hpp"

namespace coflux::dem {

DemSolver::DemSolver(const scene::Scene& s, const Grid& grid, Integrator integrator)
    : integrator_(integrator), grid_(grid), bed_(s) {
  const bool own = integrator == Integrator::own;
  check_scene_names(s);
  const double d_scene = s.get_double("particles.diameter");
  const double rho = s.get_double("particles.density");
  const InitialState init = initial_state(s, grid_);
  const auto& pos = init.positions;
  if (grid_.stretched() && !pos.empty())
    s.fail("domain.core_cells",
           "a stretched grid is for resolved flows without particles: the DEM's porosity and "
           "coupling forces are summed on equal cells (leave domain.core_* out)");
  p_.resize(pos.size());
  for (size_t i = 0; i < pos.size(); ++i) {
    const double d = init.diameters.empty() ? d_scene : init.diameters[i];
    const double vol = std::numbers::pi * d * d * d / 6.0;
    if (!grid_.contains(pos[i]))
      s.fail(s.get_string("particles.init") == "file" ? "particles.file" : "particles.positions",
             "particle " + std::to_string(i) + " starts outside the domain");
    p_.x[i] = pos[i].x();
    p_.y[i] = pos[i].y();
    p_.z[i] = pos[i].z();
    p_.diameter[i] = d;
    p_.volume[i] = vol;
    p_.mass[i] = rho * vol;
    p_.inertia[i] = 0.1 * p_.mass[i] * d * d;  // 2/5 m r^2, solid sphere
  }
  {
    const auto& vel = init.velocities;
    for (size_t i = 0; i < vel.size(); ++i) {
      p_.vx[i] = vel[i].x();
      p_.vy[i] = vel[i].y();
      p_.vz[i] = vel[i].z();
    }
  }
  plane_ = PlaneOfMotion::from_scene(s, grid_);
  plane_.check(s, p_,
               s.get_string("particles.init") == "file" ? "particles.file" : "particles.positions");
  substeps_ = int(s.get_int("dem.substeps"));
  fixed_ = s.get_bool("dem.fixed");
  if (fixed_)  // held: at rest, whatever velocities the scene gave
    for (auto* v : {&p_.vx, &p_.vy, &p_.vz, &p_.wx, &p_.wy, &p_.wz})
      std::fill(v->begin(), v->end(), 0.0);
  porosity_model_ = PorosityModelRegistry::instance().make(s.get_string("dem.porosity_model"), s);
  min_porosity_ = s.get_double("dem.min_porosity");
  box_ = PeriodicBox::from_scene(s, grid_);
  // The fluid's cut of the column, so the beads' porosity is of the volume open to them; a
  // coupling grid too coarse to cut (a DEM-only scene) has no fluid that would read it.
  if (grid_.n[0] >= 3 && grid_.n[1] >= 3) column_ = ColumnCells::from_scene(s, grid_);
  metrics_ = s.get_strings("output.metrics");

  for (const auto& name : s.get_strings("dem.effects")) {
    auto made = EffectRegistry::instance().make(name, s);
    if (!own && made->hooks() != kFluidForce) continue;  // the other integrator's
    effects_.push_back(std::move(made));
    Effect* e = effects_.back().get();
    if (e->hooks() & kFluidForce) fluid_force_effects_.push_back(e);
    if (e->hooks() & kBodyForce) body_force_effects_.push_back(e);
    if (e->hooks() & kAddedMass) added_mass_effects_.push_back(e);
    needs_ |= e->needs();
  }
  // Contacts are asked for by contacts.model, not listed in dem.effects: one key says which model.
  const std::string contact_model = s.get_string("contacts.model");
  if (!own) {
    // the other code's contacts
  } else if (contact_model == "nscd") {
    auto c = std::make_unique<Nscd>(s, grid_);
    nscd_ = c.get();
    impulse_effects_.push_back(nscd_);
    effects_.push_back(std::move(c));
    needs_ |= nscd_->needs();
  } else if (contact_model != "none") {
    auto c = std::make_unique<Contacts>(s, grid_);
    contacts_ = c.get();
    contact_effects_.push_back(contacts_);
    effects_.push_back(std::move(c));
    needs_ |= contacts_->needs();
  }
  spins_ = own && contact_model != "none";

  // A particle may leave only through an open face of the fluid that no DEM wall closes; through
  // any other it is an error (require_inside).
  const auto planes = s.get_strings("walls.planes");
  for (int f = 0; f < 6; ++f) {
    const std::string face = std::string(1, char('x' + f / 2)) + (f % 2 ? "_hi" : "_lo");
    const std::string key = "fluid.boundary_" + face;
    outlet_face_[size_t(f)] = own && s.has(key) && s.get_string(key) == "outlet" &&
                              std::find(planes.begin(), planes.end(), face) == planes.end();
  }
  substep_drag_ = own && s.get_string("dem.drag_update") == "substep";
  if (substep_drag_)
    for (Effect* e : fluid_force_effects_)
      if (e->reads_particle_velocity()) slip_effects_.push_back(e);
  initial_count_ = p_.size();
  if (own) insertion_ = Insertion::from_scene(s, grid_);
  if (!added_mass_effects_.empty())
    for (auto* v : {&vm_rx_, &vm_ry_, &vm_rz_}) v->assign(p_.size(), 0.0);
  if (substep_drag_)
    for (auto* v : {&drag_rx_, &drag_ry_, &drag_rz_}) v->assign(p_.size(), 0.0);
  size_particle_arrays();
  const size_t c = grid_.cells();
  sums_.porosity.assign(c, 1.0);
  cell_solid_.assign(c, 0.0);
  sums_.force_on_fluid.assign(3 * c, 0.0);
  implicit_drag_sums_ = exchanged_fields(s).implicit_drag;
  if (implicit_drag_sums_) {
    sums_.solid_velocity.assign(3 * c, 0.0);
    sums_.beta.assign(c, 0.0);
  }
}

DemSolver::~DemSolver() = default;

void DemSolver::set_contact_threads(int n) {
  if (nscd_) nscd_->set_threads(n);
}

void DemSolver::size_particle_arrays() {
  const size_t n = p_.size();
  fluid_force_.assign(n);
  substep_force_.assign(n, spins_);
  at_.assign(n);
  drag_coefficient_.assign(n, 0.0);
  if (!added_mass_effects_.empty()) {
    added_mass_.assign(n, 0.0);
    for (Effect* e : added_mass_effects_) e->add_added_mass(p_, added_mass_);
  }
  if (substep_drag_) {
    slip_start_.assign(n);
    slip_now_.assign(n);
    interval_force_.assign(n);
    slip_coefficient_.assign(n, 0.0);
    for (auto* v : {&extra_x_, &extra_y_, &extra_z_}) v->assign(n, 0.0);
  }
}

void DemSolver::remove_at_outlets() {
  if (std::none_of(outlet_face_.begin(), outlet_face_.end(), [](bool b) { return b; })) return;
  const size_t n = p_.size();
  new_index_.resize(n);
  uint32_t kept = 0;
  for (size_t i = 0; i < n; ++i) {
    const double x[3] = {p_.x[i], p_.y[i], p_.z[i]};
    bool out = false;
    for (int a = 0; a < 3; ++a)
      out = out || (outlet_face_[size_t(2 * a)] && x[a] < grid_.lo[a]) ||
            (outlet_face_[size_t(2 * a + 1)] && x[a] > grid_.hi[a]);
    if (out) {
      new_index_[i] = kGone;
      ++removed_;
      removed_volume_ += p_.volume[i];
    } else {
      new_index_[i] = kept++;
    }
  }
  if (kept == n) return;
  p_.remove(new_index_);
  for (const auto& e : effects_) e->renumber(new_index_);
  for (auto* v : {&vm_rx_, &vm_ry_, &vm_rz_, &drag_rx_, &drag_ry_, &drag_rz_})
    if (!v->empty()) compact(*v, new_index_);
  size_particle_arrays();
}

void DemSolver::insert_due() {
  if (!insertion_) return;
  const size_t first = p_.size();
  const uint32_t first_id = uint32_t(initial_count_ + insertion_->inserted());
  if (insertion_->insert(p_, t_, intervals_, first_id) == 0) return;
  for (const auto& e : effects_) e->append(first);
  for (auto* v : {&vm_rx_, &vm_ry_, &vm_rz_, &drag_rx_, &drag_ry_, &drag_rz_})
    if (!v->empty()) v->resize(p_.size(), 0.0);
  size_particle_arrays();
}

std::vector<std::string> DemSolver::active_effects() const {
  std::vector<std::string> out;
  for (const auto& e : effects_) out.emplace_back(e->name());
  return out;
}

void DemSolver::substep_forces(double h) {
  substep_force_.zero();
  for (Effect* e : body_force_effects_) e->add_body_force(p_, substep_force_);
  for (Effect* e : contact_effects_) e->add_contact_force(p_, substep_force_, h);
}

Eigen::Vector3d DemSolver::kick(double h) {
  const size_t n = p_.size();
  const double* added = added_mass_.empty() ? nullptr : added_mass_.data();
  auto kick_one = [&](size_t i) {
    const double inv_m = h / (added ? p_.mass[i] + added[i] : p_.mass[i]);
    p_.vx[i] += inv_m * (fluid_force_.fx[i] + substep_force_.fx[i]);
    p_.vy[i] += inv_m * (fluid_force_.fy[i] + substep_force_.fy[i]);
    p_.vz[i] += inv_m * (fluid_force_.fz[i] + substep_force_.fz[i]);
    if (!spins_) return;
    const double inv_i = h / p_.inertia[i];
    p_.wx[i] += inv_i * substep_force_.tx[i];
    p_.wy[i] += inv_i * substep_force_.ty[i];
    p_.wz[i] += inv_i * substep_force_.tz[i];
  };
  // The fluid forces' impulse as this kick applies it, particle by particle: the momentum audit's
  // particle side, summed where it is integrated rather than taken from the exchanged sums.
  double ix = 0, iy = 0, iz = 0;
  // An OpenMP if() clause still builds a team of one each time, which costs more than a small
  // system's whole loop: branch instead.
  if (n > kParallelParticles) {
#pragma omp parallel for schedule(static) reduction(+ : ix, iy, iz)
    for (size_t i = 0; i < n; ++i) {
      kick_one(i);
      ix += fluid_force_.fx[i], iy += fluid_force_.fy[i], iz += fluid_force_.fz[i];
    }
  } else {
    for (size_t i = 0; i < n; ++i) {
      kick_one(i);
      ix += fluid_force_.fx[i], iy += fluid_force_.fy[i], iz += fluid_force_.fz[i];
    }
  }
  return h * Eigen::Vector3d(ix, iy, iz);
}

void DemSolver::update_slip_forces(double h) {
  slip_now_.zero();
  for (Effect* e : slip_effects_) e->add_fluid_force(p_, at_, slip_now_, slip_coefficient_);
  const size_t n = p_.size();
  for (size_t i = 0; i < n; ++i) {
    const double dx = slip_now_.fx[i] - slip_start_.fx[i], dy = slip_now_.fy[i] - slip_start_.fy[i],
                 dz = slip_now_.fz[i] - slip_start_.fz[i];
    fluid_force_.fx[i] = interval_force_.fx[i] + dx;
    fluid_force_.fy[i] = interval_force_.fy[i] + dy;
    fluid_force_.fz[i] = interval_force_.fz[i] + dz;
    extra_x_[i] += h * dx, extra_y_[i] += h * dy, extra_z_[i] += h * dz;
  }
}

Eigen::Vector3d DemSolver::held_impulse(double h) const {
  double ix = 0, iy = 0, iz = 0;
  for (size_t i = 0; i < p_.size(); ++i)
    ix += fluid_force_.fx[i], iy += fluid_force_.fy[i], iz += fluid_force_.fz[i];
  return h * Eigen::Vector3d(ix, iy, iz);
}

void DemSolver::drift(double h) {
  const size_t n = p_.size();
  const bool periodic = box_.any();
  auto drift_one = [&](size_t i) {
    p_.x[i] += h * p_.vx[i];
    p_.y[i] += h * p_.vy[i];
    p_.z[i] += h * p_.vz[i];
    if (periodic) {
      p_.x[i] = box_.wrap(p_.x[i], 0);
      p_.y[i] = box_.wrap(p_.y[i], 1);
      p_.z[i] = box_.wrap(p_.z[i], 2);
    }
  };
  if (n > kParallelParticles) {
#pragma omp parallel for schedule(static)
    for (size_t i = 0; i < n; ++i) drift_one(i);
  } else {
    for (size_t i = 0; i < n; ++i) drift_one(i);
  }
}

Eigen::Vector3d DemSolver::advance(double dt) {
  const double h = dt / substeps_;
  // A held bed: the fluid forces of this interval were computed and exchanged in couple(); its
  // support takes them from the particles, and nothing moves.
  Eigen::Vector3d impulse = Eigen::Vector3d::Zero();
  if (fixed_) {
    for (int s = 0; s < substeps_; ++s) impulse += held_impulse(h);
    substeps_done_ += uint64_t(substeps_);
  }
  if (!added_mass_.empty()) {
    vx0_ = p_.vx;
    vy0_ = p_.vy;
    vz0_ = p_.vz;
  }
  // Symplectic Euler, read as leapfrog: the stored velocity is the one at the half step, so the
  // scheme is second order and time-reversible for conservative forces (an elastic collision gives
  // its energy back) with one force evaluation per substep. The fluid force is frozen over the
  // interval (Scheme 3); body and contact forces are evaluated every substep.
  const bool slip_substeps = substep_drag_ && !fixed_ && !slip_effects_.empty();
  if (slip_substeps) {
    interval_force_.fx = fluid_force_.fx, interval_force_.fy = fluid_force_.fy;
    interval_force_.fz = fluid_force_.fz;
    for (auto* v : {&extra_x_, &extra_y_, &extra_z_}) std::fill(v->begin(), v->end(), 0.0);
  }
  for (int s = 0; s < substeps_ && !fixed_; ++s) {
    substep_forces(h);
    if (slip_substeps && s > 0) update_slip_forces(h);
    impulse += kick(h);
    for (Effect* e : impulse_effects_) e->apply_impulses(p_, h);
    plane_.project(p_);
    drift(h);
    ++substeps_done_;
  }
  t_ += dt;
  ++intervals_;
  bed_.sample(t_, p_);
  deferred_.setZero();
  if (slip_substeps) {
    // What the beads took beyond the exchanged force: theirs now, the fluid's with the next
    // exchange. fluid_forces() then gives the interval's mean force on each bead.
    for (size_t i = 0; i < p_.size(); ++i) {
      deferred_ += Eigen::Vector3d(extra_x_[i], extra_y_[i], extra_z_[i]);
      drag_rx_[i] = -extra_x_[i] / dt;
      drag_ry_[i] = -extra_y_[i] / dt;
      drag_rz_[i] = -extra_z_[i] / dt;
      fluid_force_.fx[i] = interval_force_.fx[i] + extra_x_[i] / dt;
      fluid_force_.fy[i] = interval_force_.fy[i] + extra_y_[i] / dt;
      fluid_force_.fz[i] = interval_force_.fz[i] + extra_z_[i] / dt;
    }
  }
  coupled_ = false;   // the next refresh_fluid_forces() needs a couple() first
  prepared_ = false;  // the particles moved
  // The added inertia's share of the fluid force, -m_a dv: on the particles now, on the fluid
  // with the next exchange.
  for (size_t i = 0; i < added_mass_.size(); ++i) {
    const Eigen::Vector3d dp =
        added_mass_[i] *
        Eigen::Vector3d(p_.vx[i] - vx0_[i], p_.vy[i] - vy0_[i], p_.vz[i] - vz0_[i]);
    impulse -= dp;
    deferred_ -= dp;
    vm_rx_[i] = dp.x() / dt;
    vm_ry_[i] = dp.y() / dt;
    vm_rz_[i] = dp.z() / dt;
  }
  return impulse;
}

namespace {
double kinetic_energy_of(const Particles& p) {
  double k = 0;
  const size_t n = p.size();
  for (size_t i = 0; i < n; ++i)
    k += 0.5 * p.mass[i] * (p.vx[i] * p.vx[i] + p.vy[i] * p.vy[i] + p.vz[i] * p.vz[i]) +
         0.5 * p.inertia[i] * (p.wx[i] * p.wx[i] + p.wy[i] * p.wy[i] + p.wz[i] * p.wz[i]);
  return k;
}
}  // namespace

double DemSolver::kinetic_energy() const { return kinetic_energy_of(whole_ ? *whole_ : p_); }

Particles& DemSolver::external_particles(size_t n) {
  if (integrator_ != Integrator::external)
    throw std::logic_error("DemSolver::external_particles: this solver integrates its own");
  if (p_.size() != n) {
    p_.resize(n);
    size_particle_arrays();
  }
  prepared_ = false;
  coupled_ = false;
  return p_;
}

void DemSolver::moved_externally(double dt, int substeps) {
  t_ += dt;
  ++intervals_;
  substeps_done_ += uint64_t(substeps);
  bed_.sample(t_, whole_ ? *whole_ : p_);
  coupled_ = false;
  prepared_ = false;
}

nlohmann::json DemSolver::report() const {
  nlohmann::json r;
  const Particles& bed = whole_ ? *whole_ : p_;  // the bed the figures are of
  const size_t n = bed.size();
  auto& m = r["metrics"] = nlohmann::json::object();
  for (const auto& name : metrics_) {
    if (name == "terminal_velocity") {
      // Mean particle speed at the end of the run: for a settled-out single sphere, v_t.
      double s = 0;
      for (size_t i = 0; i < n; ++i)
        s += std::sqrt(bed.vx[i] * bed.vx[i] + bed.vy[i] * bed.vy[i] + bed.vz[i] * bed.vz[i]);
      m[name] = n ? s / double(n) : 0.0;
    } else if (name == "particle_count") {
      m[name] = n;
    } else if (name == "kinetic_energy") {
      m[name] = kinetic_energy();
    }
  }
  bed_.report(m);
  auto& eff = r["effects"] = nlohmann::json::object();
  for (const auto& e : effects_)
    eff[e->name()] = {{"calls", e->counters().calls},
                      {"particle_evaluations", e->counters().particle_evaluations}};
  if (contacts_) eff[contacts_->name()] = contacts_->counters_json();
  if (nscd_) eff[nscd_->name()] = nscd_->counters_json();
  const nlohmann::json contacts = contacts_ ? contacts_->counters_json() : nlohmann::json();
  double solid = 0.0, d2 = 0.0, d3 = 0.0;
  for (size_t i = 0; i < n; ++i) {
    const double d = bed.diameter[i];
    solid += bed.volume[i], d2 += d * d, d3 += d * d * d;
  }
  r["counters"] = {{"intervals", intervals_},
                   {"substeps", substeps_done_},
                   {"particles", n},
                   {"solid_volume", solid},
                   {"sauter_diameter", n ? d3 / d2 : 0.0},
                   {"removed_at_outlets", removed_},
                   {"removed_volume", removed_volume_},
                   {"kinetic_energy", kinetic_energy()},
                   {"porosity_model", porosity_model_->name()},
                   {"porosity_clamps", porosity_clamps_},
                   {"porosity_clamps_last", porosity_clamps_last_},
                   {"neighbour_rebuilds", contacts_ ? contacts_->neighbour_rebuilds()
                                          : nscd_   ? nscd_->neighbour_rebuilds()
                                                    : 0},
                   {"contacts", contacts_ ? contacts["contacts"].get<uint64_t>()
                                : nscd_   ? nscd_->touching()
                                          : 0},
                   {"wall_contacts", contacts_ ? contacts["wall_contacts"].get<uint64_t>() : 0}};
  if (insertion_) r["counters"]["insertion"] = insertion_->report();
  r["counters"]["built"] = {{"effect", EffectRegistry::instance().built()},
                            {"drag_law", DragLawRegistry::instance().built()},
                            {"contact_model", ContactModelRegistry::instance().built()},
                            {"porosity_model", PorosityModelRegistry::instance().built()}};
  return r;
}

}  // namespace coflux::dem
