// DemSolver's side of the exchange with the fluid (Scheme 3, dem_solver.hpp): the particles
// spread over the coupling cells (weights, porosity, solid velocity), the fluid interpolated to
// the particles, the particles' fluid forces and their sums per cell for the fluid. The particles'
// integration over the interval is in dem_solver.cpp.
#include <omp.h>

#include <algorithm>
#include <stdexcept>

#include "dem_node/solver/cell_vorticity.hpp"
#include "dem_node/solver/dem_solver.hpp"
#include "dem_node/solver/porosity_model.hpp"

namespace coflux::dem {

void DemSolver::interpolate_fluid(const FluidView& f) {
  at_.density = f.density;
  at_.viscosity = f.viscosity;
  const size_t n = p_.size();
  if (needs_ & kNeedVorticity) cell_vorticity(grid_, box_, f.velocity, cell_vorticity_);
  if (exchange_threads_ > 1 && n > kParallelParticles) {
    const size_t nt = size_t(exchange_threads_);
#pragma omp parallel for schedule(static, 1) num_threads(exchange_threads_)
    for (size_t r = 0; r < nt; ++r) interpolate_fluid_range(f, n * r / nt, n * (r + 1) / nt);
  } else {
    interpolate_fluid_range(f, 0, n);
  }
}

void DemSolver::interpolate_fluid_range(const FluidView& f, size_t begin, size_t end) {
  // Only the inputs some active effect reads are gathered.
  for (size_t i = begin; i < end; ++i) {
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
    if (needs_ & kNeedVorticity) {
      double wx = 0, wy = 0, wz = 0;
      for (uint32_t e = weights_.offset[i]; e < weights_.offset[i + 1]; ++e) {
        const double* w = cell_vorticity_.data() + 3 * weights_.cell[e];
        wx += weights_.weight[e] * w[0];
        wy += weights_.weight[e] * w[1];
        wz += weights_.weight[e] * w[2];
      }
      at_.wx[i] = wx, at_.wy[i] = wy, at_.wz[i] = wz;
    }
  }
}

void DemSolver::prepare_coupling() {
  if (prepared_) return;
  remove_at_outlets();
  insert_due();
  const size_t n = p_.size(), nc = grid_.cells();
  const double vcell = grid_.cell_volume();
  porosity_model_->weights(p_, grid_, weights_);
  if (column_) {
    spill_into_column(*column_, weights_, spilled_);
    std::swap(weights_, spilled_);
  }

  // Porosity and solid velocity from the particle volumes.
  std::vector<double>& solid = sums_.porosity;  // holds solid volume until the end of this block
  std::fill(solid.begin(), solid.end(), 0.0);
  sums_.solid_volume = 0.0;
  uint32_t lo = UINT32_MAX, hi = 0;
  if (implicit_drag_sums_) {
    std::fill(sums_.solid_velocity.begin(), sums_.solid_velocity.end(), 0.0);
    for (size_t i = 0; i < n; ++i)
      for (uint32_t e = weights_.offset[i]; e < weights_.offset[i + 1]; ++e) {
        const size_t c = weights_.cell[e];
        lo = std::min(lo, weights_.cell[e]), hi = std::max(hi, weights_.cell[e]);
        const double v = weights_.weight[e] * p_.volume[i];
        solid[c] += v;
        sums_.solid_velocity[3 * c] += v * p_.vx[i];
        sums_.solid_velocity[3 * c + 1] += v * p_.vy[i];
        sums_.solid_velocity[3 * c + 2] += v * p_.vz[i];
        sums_.solid_volume += v;
      }
  } else {
    for (size_t i = 0; i < n; ++i)
      for (uint32_t e = weights_.offset[i]; e < weights_.offset[i + 1]; ++e) {
        const double v = weights_.weight[e] * p_.volume[i];
        solid[weights_.cell[e]] += v;
        sums_.solid_volume += v;
        lo = std::min(lo, weights_.cell[e]), hi = std::max(hi, weights_.cell[e]);
      }
  }
  // Every cell a weight names, zero weights too (the fluid's value there is still read).
  cells_read_ = {lo, hi};
  if (reduce_cells_) {  // the other parts of the bed (set_cell_reduction)
    auto& b = reduce_buffer_;
    b.assign(solid.begin(), solid.end());
    if (implicit_drag_sums_)
      b.insert(b.end(), sums_.solid_velocity.begin(), sums_.solid_velocity.end());
    b.push_back(sums_.solid_volume);
    reduce_cells_(b);
    std::copy(b.begin(), b.begin() + long(nc), solid.begin());
    if (implicit_drag_sums_)
      std::copy(b.begin() + long(nc), b.begin() + long(4 * nc), sums_.solid_velocity.begin());
    sums_.solid_volume = b.back();
  }

  porosity_clamps_last_ = 0;
  for (size_t c = 0; c < nc; ++c) {
    cell_solid_[c] = solid[c];
    if (implicit_drag_sums_ && solid[c] > 0)
      for (int a = 0; a < 3; ++a) sums_.solid_velocity[3 * c + a] /= solid[c];
    // Relative to the volume open to the beads: a cut cell of the column holds less than V_cell;
    // a masked one is empty after the spill.
    const double open_volume = column_ ? column_->open_share(c) * vcell : vcell;
    solid[c] = open_volume > 0.0 ? 1.0 - solid[c] / open_volume : 1.0;
    if (solid[c] < min_porosity_) {  // a cell packed beyond what the drag laws can take
      solid[c] = min_porosity_;
      ++porosity_clamps_last_;
    }
  }
  porosity_clamps_ += porosity_clamps_last_;
  prepared_ = true;
}

std::optional<std::pair<uint32_t, uint32_t>> DemSolver::fluid_cells_read() {
  prepare_coupling();
  if (needs_ & kNeedVorticity) return std::nullopt;
  if (weights_.cell.empty()) return std::pair<uint32_t, uint32_t>{0, 1};  // no particle: nothing
  return std::pair<uint32_t, uint32_t>{cells_read_.first,
                                       cells_read_.second - cells_read_.first + 1};
}

namespace {
// OpenMP's thread count for the parallel regions that name none (the fluid-force effects'), for
// the life of the scope.
class OmpThreads {
 public:
  explicit OmpThreads(int n) : saved_(omp_get_max_threads()) { omp_set_num_threads(n); }
  ~OmpThreads() { omp_set_num_threads(saved_); }
  OmpThreads(const OmpThreads&) = delete;
  OmpThreads& operator=(const OmpThreads&) = delete;

 private:
  int saved_;
};
}  // namespace

const CellSums& DemSolver::couple(const FluidView& fluid) {
  prepare_coupling();
  OmpThreads threads(exchange_threads_);
  interpolate_fluid(fluid);
  fluid_forces_and_sums();
  coupled_ = true;
  return sums_;
}

const CellSums& DemSolver::refresh_fluid_forces(const FluidView& fluid) {
  if (!coupled_)
    throw std::logic_error("DemSolver::refresh_fluid_forces: call couple() first in this interval");
  OmpThreads threads(exchange_threads_);
  interpolate_fluid(fluid);
  fluid_forces_and_sums();
  return sums_;
}

void DemSolver::fluid_forces_and_sums() {
  const size_t n = p_.size(), nc = grid_.cells();
  fluid_force_.zero();
  std::fill(drag_coefficient_.begin(), drag_coefficient_.end(), 0.0);
  if (substep_drag_) {
    // The slip-dependent part first and apart, so each substep can replace it (advance()).
    slip_start_.zero();
    for (Effect* e : slip_effects_) e->add_fluid_force(p_, at_, slip_start_, drag_coefficient_);
    fluid_force_.fx = slip_start_.fx, fluid_force_.fy = slip_start_.fy;
    fluid_force_.fz = slip_start_.fz;
    for (Effect* e : fluid_force_effects_)
      if (!e->reads_particle_velocity())
        e->add_fluid_force(p_, at_, fluid_force_, drag_coefficient_);
  } else {
    for (Effect* e : fluid_force_effects_)
      e->add_fluid_force(p_, at_, fluid_force_, drag_coefficient_);
  }

  // Scheme 3: the force on the fluid is minus the sum of the particle forces, with the same
  // weights (and the virtual mass's lagged reaction). With semi_implicit the drag c_i (u_i - v_i)
  // leaves that sum and goes as beta = sum w c_i and beta u_s = sum w c_i v_i, which the fluid
  // takes at its new velocity: one convention, per cell totals, nothing for the fluid to undo
  // (docs/protocol.md, "The interphase momentum"). Each exchange thread sums its own range of
  // particles into its own cells; the ranges are then added in thread order, so the sums depend
  // on the thread count only, and with one thread they are those of the serial loop.
  const bool parallel = exchange_threads_ > 1 && n > kParallelParticles;
  const size_t nt = parallel ? size_t(exchange_threads_) : 1;
  const bool with_beta = implicit_drag_sums_;
  const size_t stride = (with_beta ? 7 : 3) * nc;  // fx fy fz, then beta, then beta u_s (3)
  thread_sums_.resize(nt * stride);
  auto sum_range = [&](size_t t, size_t begin, size_t end) {
    double* f = thread_sums_.data() + t * stride;
    double* beta = f + 3 * nc;
    double* beta_us = f + 4 * nc;
    std::fill(f, f + stride, 0.0);
    for (size_t i = begin; i < end; ++i) {
      double fx = fluid_force_.fx[i], fy = fluid_force_.fy[i], fz = fluid_force_.fz[i];
      const double ci = with_beta ? drag_coefficient_[i] : 0.0;
      if (with_beta) {
        fx -= ci * (at_.ux[i] - p_.vx[i]);
        fy -= ci * (at_.uy[i] - p_.vy[i]);
        fz -= ci * (at_.uz[i] - p_.vz[i]);
      }
      // The reactions the last interval left for this one: the added mass's, the substeps'
      // drag's.
      const double rx = (vm_rx_.empty() ? 0.0 : vm_rx_[i]) + (drag_rx_.empty() ? 0.0 : drag_rx_[i]);
      const double ry = (vm_rx_.empty() ? 0.0 : vm_ry_[i]) + (drag_rx_.empty() ? 0.0 : drag_ry_[i]);
      const double rz = (vm_rx_.empty() ? 0.0 : vm_rz_[i]) + (drag_rx_.empty() ? 0.0 : drag_rz_[i]);
      const bool reacts = !vm_rx_.empty() || !drag_rx_.empty();
      for (uint32_t e = weights_.offset[i]; e < weights_.offset[i + 1]; ++e) {
        const size_t c = weights_.cell[e];
        const double w = weights_.weight[e];
        f[3 * c] -= w * fx;
        f[3 * c + 1] -= w * fy;
        f[3 * c + 2] -= w * fz;
        if (reacts) {
          f[3 * c] += w * rx;
          f[3 * c + 1] += w * ry;
          f[3 * c + 2] += w * rz;
        }
        if (with_beta) {
          beta[c] += w * ci;
          beta_us[3 * c] += w * ci * p_.vx[i];
          beta_us[3 * c + 1] += w * ci * p_.vy[i];
          beta_us[3 * c + 2] += w * ci * p_.vz[i];
        }
      }
    }
  };
  if (parallel) {
#pragma omp parallel for schedule(static, 1) num_threads(int(nt))
    for (size_t r = 0; r < nt; ++r) sum_range(r, n * r / nt, n * (r + 1) / nt);
  } else {
    sum_range(0, 0, n);
  }
  for (size_t j = 0; j < 3 * nc; ++j) {
    double v = thread_sums_[j];
    for (size_t t = 1; t < nt; ++t) v += thread_sums_[t * stride + j];
    sums_.force_on_fluid[j] = v;
  }
  if (with_beta)
    for (size_t c = 0; c < nc; ++c) {
      double b = thread_sums_[3 * nc + c];
      for (size_t t = 1; t < nt; ++t) b += thread_sums_[t * stride + 3 * nc + c];
      sums_.beta[c] = b;
      if (!(b > 0.0)) continue;  // no drag here: u_s stays the volume-weighted mean
      for (int a = 0; a < 3; ++a) {
        double bu = thread_sums_[4 * nc + 3 * c + a];
        for (size_t t = 1; t < nt; ++t) bu += thread_sums_[t * stride + 4 * nc + 3 * c + a];
        sums_.solid_velocity[3 * c + a] = bu / b;
      }
    }
  sums_.force_on_particles.setZero();
  for (size_t i = 0; i < n; ++i)
    sums_.force_on_particles +=
        Eigen::Vector3d(fluid_force_.fx[i], fluid_force_.fy[i], fluid_force_.fz[i]);
}

}  // namespace coflux::dem
