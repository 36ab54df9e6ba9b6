#include "dem_node/dem_solver.hpp"

#include <cmath>
#include <numbers>
#include <stdexcept>

#include "common/scene.hpp"
#include "dem_node/scene_check.hpp"

namespace coflux::dem {

DemSolver::DemSolver(const scene::Scene& s, const Grid& grid) : grid_(grid) {
  check_scene_names(s);
  const double d = s.get_double("particles.diameter");
  const double rho = s.get_double("particles.density");
  const auto pos = s.get_vec3_list("particles.positions");
  p_.resize(pos.size());
  const double vol = std::numbers::pi * d * d * d / 6.0;
  for (size_t i = 0; i < pos.size(); ++i) {
    if (!grid_.contains(pos[i]))
      s.fail("particles.positions", "particle " + std::to_string(i) + " starts outside the domain");
    p_.x[i] = pos[i].x();
    p_.y[i] = pos[i].y();
    p_.z[i] = pos[i].z();
    p_.diameter[i] = d;
    p_.volume[i] = vol;
    p_.mass[i] = rho * vol;
  }
  if (s.has("particles.velocities")) {
    const auto vel = s.get_vec3_list("particles.velocities");
    for (size_t i = 0; i < vel.size(); ++i) {
      p_.vx[i] = vel[i].x();
      p_.vy[i] = vel[i].y();
      p_.vz[i] = vel[i].z();
    }
  }
  substeps_ = int(s.get_int("dem.substeps"));
  metrics_ = s.get_strings("output.metrics");

  for (const auto& name : s.get_strings("dem.effects")) {
    effects_.push_back(EffectRegistry::instance().make(name, s));
    Effect* e = effects_.back().get();
    if (e->hooks() & kFluidForce) fluid_force_effects_.push_back(e);
    if (e->hooks() & kBodyForce) body_force_effects_.push_back(e);
    needs_ |= e->needs();
  }

  const size_t n = p_.size(), c = grid_.cells();
  fluid_force_.assign(n);
  body_force_.assign(n);
  at_.assign(n);
  drag_coefficient_.assign(n, 0.0);
  sums_.porosity.assign(c, 1.0);
  sums_.solid_velocity.assign(3 * c, 0.0);
  sums_.force_on_fluid.assign(3 * c, 0.0);
  sums_.beta.assign(c, 0.0);
}

DemSolver::~DemSolver() = default;

std::vector<std::string> DemSolver::active_effects() const {
  std::vector<std::string> out;
  for (const auto& e : effects_) out.emplace_back(e->name());
  return out;
}

void DemSolver::interpolate_fluid(const FluidView& f) {
  at_.density = f.density;
  at_.viscosity = f.viscosity;
  const size_t n = p_.size();
  // Only the inputs some active effect reads are gathered.
  for (size_t i = 0; i < n; ++i) {
    double ux = 0, uy = 0, uz = 0, gx = 0, gy = 0, gz = 0, eps = 0;
    for (uint32_t e = weights_.offset[i]; e < weights_.offset[i + 1]; ++e) {
      const size_t c = weights_.cell[e];
      const double w = weights_.weight[e];
      if (needs_ & kNeedFluidVelocity) {
        ux += w * f.velocity[3 * c];
        uy += w * f.velocity[3 * c + 1];
        uz += w * f.velocity[3 * c + 2];
      }
      if (needs_ & kNeedPressureGradient) {
        gx += w * f.pressure_gradient[3 * c];
        gy += w * f.pressure_gradient[3 * c + 1];
        gz += w * f.pressure_gradient[3 * c + 2];
      }
      eps += w * sums_.porosity[c];
    }
    at_.ux[i] = ux, at_.uy[i] = uy, at_.uz[i] = uz;
    at_.gpx[i] = gx, at_.gpy[i] = gy, at_.gpz[i] = gz;
    at_.porosity[i] = eps;
  }
}

const CellSums& DemSolver::couple(const FluidView& fluid) {
  const size_t n = p_.size(), nc = grid_.cells();
  const double vcell = grid_.cell_volume();
  centre_weights(p_, grid_, weights_);

  // Porosity and solid velocity from the particle volumes.
  std::fill(sums_.solid_velocity.begin(), sums_.solid_velocity.end(), 0.0);
  std::vector<double>& solid = sums_.porosity;  // holds solid volume until the end of this block
  std::fill(solid.begin(), solid.end(), 0.0);
  sums_.solid_volume = 0.0;
  for (size_t i = 0; i < n; ++i)
    for (uint32_t e = weights_.offset[i]; e < weights_.offset[i + 1]; ++e) {
      const size_t c = weights_.cell[e];
      const double v = weights_.weight[e] * p_.volume[i];
      solid[c] += v;
      sums_.solid_velocity[3 * c] += v * p_.vx[i];
      sums_.solid_velocity[3 * c + 1] += v * p_.vy[i];
      sums_.solid_velocity[3 * c + 2] += v * p_.vz[i];
      sums_.solid_volume += v;
    }
  for (size_t c = 0; c < nc; ++c) {
    if (solid[c] > 0)
      for (int a = 0; a < 3; ++a) sums_.solid_velocity[3 * c + a] /= solid[c];
    solid[c] = 1.0 - solid[c] / vcell;
  }

  interpolate_fluid(fluid);
  fluid_force_.zero();
  std::fill(drag_coefficient_.begin(), drag_coefficient_.end(), 0.0);
  for (Effect* e : fluid_force_effects_) e->add_fluid_force(p_, at_, fluid_force_, drag_coefficient_);

  // Scheme 3: the force on the fluid is minus the sum of the particle forces, with the same weights.
  std::fill(sums_.force_on_fluid.begin(), sums_.force_on_fluid.end(), 0.0);
  std::fill(sums_.beta.begin(), sums_.beta.end(), 0.0);
  sums_.force_on_particles.setZero();
  for (size_t i = 0; i < n; ++i) {
    sums_.force_on_particles += Eigen::Vector3d(fluid_force_.fx[i], fluid_force_.fy[i], fluid_force_.fz[i]);
    for (uint32_t e = weights_.offset[i]; e < weights_.offset[i + 1]; ++e) {
      const size_t c = weights_.cell[e];
      const double w = weights_.weight[e];
      sums_.force_on_fluid[3 * c] -= w * fluid_force_.fx[i];
      sums_.force_on_fluid[3 * c + 1] -= w * fluid_force_.fy[i];
      sums_.force_on_fluid[3 * c + 2] -= w * fluid_force_.fz[i];
      sums_.beta[c] += w * drag_coefficient_[i] / vcell;
    }
  }
  return sums_;
}

Eigen::Vector3d DemSolver::advance(double dt) {
  const size_t n = p_.size();
  const double h = dt / substeps_;
  for (int s = 0; s < substeps_; ++s) {
    body_force_.zero();
    for (Effect* e : body_force_effects_) e->add_body_force(p_, body_force_);
    // Symplectic Euler: velocity first, then position with the new velocity.
    for (size_t i = 0; i < n; ++i) {
      const double inv_m = 1.0 / p_.mass[i];
      p_.vx[i] += h * inv_m * (fluid_force_.fx[i] + body_force_.fx[i]);
      p_.vy[i] += h * inv_m * (fluid_force_.fy[i] + body_force_.fy[i]);
      p_.vz[i] += h * inv_m * (fluid_force_.fz[i] + body_force_.fz[i]);
      p_.x[i] += h * p_.vx[i];
      p_.y[i] += h * p_.vy[i];
      p_.z[i] += h * p_.vz[i];
    }
    ++substeps_done_;
  }
  t_ += dt;
  ++intervals_;
  return sums_.force_on_particles * dt;
}

nlohmann::json DemSolver::report() const {
  nlohmann::json r;
  const size_t n = p_.size();
  auto& m = r["metrics"] = nlohmann::json::object();
  for (const auto& name : metrics_) {
    if (name == "terminal_velocity") {
      // Mean particle speed at the end of the run: for a settled-out single sphere, v_t.
      double s = 0;
      for (size_t i = 0; i < n; ++i) s += std::sqrt(p_.vx[i] * p_.vx[i] + p_.vy[i] * p_.vy[i] + p_.vz[i] * p_.vz[i]);
      m[name] = n ? s / double(n) : 0.0;
    } else if (name == "particle_count") {
      m[name] = n;
    } else if (name == "kinetic_energy") {
      double k = 0;
      for (size_t i = 0; i < n; ++i)
        k += 0.5 * p_.mass[i] * (p_.vx[i] * p_.vx[i] + p_.vy[i] * p_.vy[i] + p_.vz[i] * p_.vz[i]);
      m[name] = k;
    }
  }
  auto& eff = r["effects"] = nlohmann::json::object();
  for (const auto& e : effects_)
    eff[e->name()] = {{"calls", e->counters().calls}, {"particle_evaluations", e->counters().particle_evaluations}};
  r["counters"] = {{"intervals", intervals_}, {"substeps", substeps_done_}, {"particles", n}};
  return r;
}

}  // namespace coflux::dem
