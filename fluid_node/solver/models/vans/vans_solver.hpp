#pragma once
// `vans`: incompressible volume-averaged Navier-Stokes on the coupling grid (fluid model).
//
//   continuity  d(eps)/dt + div(eps u) = 0
//   momentum    rho eps (du/dt + u . grad u) = -grad p + div(eps^a tau) + rho eps g + f_pf + f_body
// with u the interstitial velocity, eps the porosity from the particles, f_pf = F_pf / V_cell the
// particles' force on the fluid (N/m^3), a = 1 for model A and 0 for model B of Zhou et al. (2010).
// Because F_pf is the exact reverse of what the DEM's fluid-force effects applied (Scheme 3),
// both models share this equation; they differ in which forces the DEM applies (model A: drag
// plus -V_p grad p; model B: drag plus hydrostatic buoyancy) and in the stress. The paper's drag
// law belongs with model B: its eq (3) has no pressure-gradient force, and its porosity function
// is defined so that the drag alone balances the buoyant weight of a particle at minimum
// fluidisation (eq 7, the Richardson-Zaki closure). Model B is the default.
//
// Discretisation: MAC grid, explicit advection (upwind or van Leer TVD) and viscosity, the
// particle force explicit or, for semi_implicit coupling, the drag beta implicit; then a
// projection: with K_f = A_f / (h c_f), c_f = 1 + dt beta_f / (rho eps_f), solve
//   sum_f K_f (q_nb - q_c) = sum_f eps_f u*_f A_f + V (eps^{n+1} - eps^n) / dt,   q = dt p' / rho,
// and set u = u* - K_f-scaled grad q / eps_f, so div(eps u) + d(eps)/dt = 0 to the solver
// tolerance after every projection. p' is the pressure less its hydrostatic part rho g.x.
// Substeps inside one coupling interval keep the advective CFL number and the explicit viscous
// number in bounds.
#include <Eigen/Core>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "fluid_node/solver/fluid_model.hpp"
#include "fluid_node/solver/models/vans/boundaries.hpp"
#include "fluid_node/solver/models/vans/flow_state.hpp"
#include "fluid_node/solver/models/vans/fluid_effect.hpp"
#include "fluid_node/solver/models/vans/pressure_solver.hpp"

namespace coflux::fluid::vans {

class ImplicitViscosity;

class VansSolver final : public FluidModel {
 public:
  explicit VansSolver(const scene::Scene& scene);
  ~VansSolver() override;

  const char* name() const override { return "vans"; }
  void fields(std::vector<double>& velocity, std::vector<double>& pressure_gradient) const override;
  void velocity_field(std::vector<double>& velocity) const override;
  void pressure_field(std::vector<double>& pressure) const override;
  AppliedMomentum advance(double dt, const ParticleView& particles,
                          const Eigen::Vector3d& momentum_source) override;
  double density() const override { return state_.density; }
  double viscosity() const override { return state_.viscosity; }
  nlohmann::json report() const override;
  // Checkpoints (vans_checkpoint.cpp): velocity, porosity, pressure (the next solve's first
  // guess), the previous interval's porosity and the counters.
  void save_state(StateBlock& s) const override;
  void load_state(const StateBlock& s) override;

  // An initial condition: the interstitial velocity u(x) sampled at the face centres, then the
  // boundary values. For tests and benchmarks (a scene starts from fluid.velocity).
  void set_velocity(const std::function<Eigen::Vector3d(const Eigen::Vector3d&)>& u);

  // For tests and benchmarks.
  const FlowState& state() const { return state_; }
  // Dynamic pressure p' = p - rho g.(x - domain.lo) at the cell centres, Pa.
  const std::vector<double>& dynamic_pressure() const { return pressure_; }
  // Total fluid volume sum(eps V) and the cumulative volume that left through the boundaries.
  double fluid_volume() const;
  double outflow_volume() const { return outflow_volume_; }
  // Cumulative volume that came in through the inlet faces.
  double inlet_volume() const { return inlet_volume_; }
  // Largest |div(eps u) + d(eps)/dt| over any cell after any projection, relative to the largest
  // flux magnitude through a cell; and the same for the last projection only.
  double max_relative_divergence() const { return max_divergence_; }
  double last_relative_divergence() const { return last_divergence_; }
  uint64_t substeps() const { return substeps_; }
  std::vector<std::string> active_effects() const;
  // One substep of length dt with the porosity going from eps_old to eps_new (no particle view
  // beyond what begin_interval gave the effects); for benchmarks.
  void step(double dt);

 private:
  void build_column(const scene::Scene& s);  // vans_column.cpp
  // Each face the mean of its two cells (the boundary's cell on a boundary face).
  void face_average(const std::vector<double>& cell, FaceField& face) const;
  void set_porosity(const std::vector<double>& eps_new);
  double stable_dt() const;
  void substep(double dt, const std::vector<double>& eps_start, const std::vector<double>& eps_end);
  void apply_boundary_velocities(FaceField& u, double t) const;
  void copy_periodic_faces(FaceField& u) const;
  void project(double dt, const std::vector<double>& eps_start);
  void assemble(const FaceField& coefficient);

  MacLayout mac_;
  Boundaries bc_;
  FlowState state_;
  MomentumTerms terms_;
  std::vector<std::unique_ptr<FluidEffect>> effects_;
  std::unique_ptr<PressureSolver> pressure_solver_;
  Eigen::Vector3d g_hydro_ = Eigen::Vector3d::Zero(), body_force_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d lo_;
  double cfl_ = 0.5;
  // pi R^2 over the inlet's open area: the staircase's, or the column shares' when they apply.
  double inlet_scale_ = 1.0, staircase_inlet_scale_ = 1.0, share_inlet_scale_ = 1.0;
  bool column_shares_ = false;  // a column and particles: porosity times the cells' open shares
  // The open share of the cell behind boundary face (i, j, k) normal to a, when the shares apply.
  double inlet_share(int a, int i, int j, int k) const {
    if (!column_shares_) return 1.0;
    std::array<int, 3> p{i, j, k};
    p[a] = std::min(p[a], mac_.n[a] - 1);
    return state_.column.share[mac_.cell(p[0], p[1], p[2])];
  }
  bool reads_particles_ = false, semi_implicit_ = false;

  std::vector<double> pressure_;  // p', cells
  // Model A, explicit particle force: the last interval's F_pf / V_cell (N/m^3, 3 per cell), the
  // local part of the cell's pressure gradient (vans_fields.cpp); empty otherwise.
  std::vector<double> particle_force_density_;
  std::vector<double> eps_prev_;  // porosity at the start of the interval
  FaceField coefficient_;         // c_f of the last assembly
  // The viscous step's solve when fluid.viscous_scheme = implicit (implicit_viscosity.hpp).
  std::unique_ptr<ImplicitViscosity> implicit_;
  bool matrix_valid_ = false;
  SparseMatrix matrix_;
  Eigen::VectorXd rhs_, q_;
  double dt_last_ = 0.0, assembled_dt_ = -1.0, pressure_cpu_s_ = 0.0;
  std::vector<std::string> metrics_;  // the fluid metrics output.metrics asks for

  Eigen::Vector3d received_ = Eigen::Vector3d::Zero(), corrections_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d interval_drag_impulse_ = Eigen::Vector3d::Zero();
  // This interval's hand-back as a force density (N/m^3), and what the interval applied so far.
  Eigen::Vector3d source_density_ = Eigen::Vector3d::Zero();
  AppliedMomentum applied_;
  Eigen::Vector3d solved_face_volume() const;  // m^3 of the solved faces' control volumes, per axis
  double face_volume(int a, const std::array<int, 3>& p) const;
  double outflow_volume_ = 0.0, inlet_volume_ = 0.0, max_divergence_ = 0.0, last_divergence_ = 0.0,
         max_cfl_ = 0.0;
  // The fluid volume at the first exchange: what it is now plus what left through the boundaries
  // must still add up to it.
  double initial_fluid_volume_ = 0.0;
  uint64_t intervals_ = 0, substeps_ = 0, pressure_iterations_ = 0, assemblies_ = 0,
           unconverged_ = 0;
};

}  // namespace coflux::fluid::vans
