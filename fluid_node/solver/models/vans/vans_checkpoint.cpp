// VansSolver's checkpoint state (fluid_node/solver/checkpoint.hpp writes the file). Saved between
// two coupling intervals, where every other member is either rebuilt from the scene or recomputed
// at the start of the next interval (the particle view, the explicit non-drag force, the drag
// impulse, the momentum terms). The pressure matrix is saved as it is, not reassembled: outside
// semi_implicit coupling it is built once, from the first substep's coefficients, and a resumed
// run must solve with that one.
#include "common/state_block.hpp"
#include "fluid_node/solver/models/vans/vans_solver.hpp"

namespace coflux::fluid::vans {

namespace {
const char* const kAxis[3] = {"x", "y", "z"};
}

void FluidEffect::save_state(StateBlock& s, const std::string& p) const {
  s.put(p + "counters", std::vector<uint64_t>{calls_, face_evaluations_});
}

void FluidEffect::load_state(const StateBlock& s, const std::string& p) {
  const auto& c = s.counts_of(p + "counters");
  if (c.size() != 2) throw StateError("checkpoint: " + p + "counters has the wrong length");
  calls_ = c[0], face_evaluations_ = c[1];
}

void VansSolver::save_state(StateBlock& s) const {
  for (int a = 0; a < 3; ++a) {
    s.put(std::string("vans.u.") + kAxis[a], state_.u[a]);
    s.put(std::string("vans.eps_face.") + kAxis[a], state_.eps_face[a]);
    s.put(std::string("vans.coefficient.") + kAxis[a], coefficient_[a]);
  }
  s.put("vans.eps", state_.eps);
  s.put_real("vans.time", state_.time);
  s.put("vans.pressure", pressure_);
  s.put("vans.eps_prev", eps_prev_);
  if (!particle_force_density_.empty())
    s.put("vans.particle_force_density", particle_force_density_);
  s.put_vec3("vans.received", received_);
  s.put_vec3("vans.corrections", corrections_);
  s.put_real("vans.initial_fluid_volume", initial_fluid_volume_);
  s.put("vans.figures", std::vector<double>{outflow_volume_, inlet_volume_, max_divergence_,
                                            last_divergence_, max_cfl_, dt_last_, assembled_dt_});
  s.put("vans.counters", std::vector<uint64_t>{intervals_, substeps_, pressure_iterations_,
                                               assemblies_, unconverged_});
  for (size_t i = 0; i < effects_.size(); ++i)
    effects_[i]->save_state(s,
                            "vans.effects." + std::to_string(i) + "." + effects_[i]->name() + ".");
  s.put_count("vans.matrix.valid", matrix_valid_ ? 1 : 0);
  if (matrix_valid_) {
    SparseMatrix m = matrix_;
    m.makeCompressed();
    const auto nnz = size_t(m.nonZeros()), cols = size_t(m.cols());
    s.put("vans.matrix.outer",
          std::vector<uint64_t>(m.outerIndexPtr(), m.outerIndexPtr() + cols + 1));
    s.put("vans.matrix.inner", std::vector<uint64_t>(m.innerIndexPtr(), m.innerIndexPtr() + nnz));
    s.put("vans.matrix.values", std::vector<double>(m.valuePtr(), m.valuePtr() + nnz));
  }
}

void VansSolver::load_state(const StateBlock& s) {
  for (int a = 0; a < 3; ++a) {
    s.get_into(std::string("vans.u.") + kAxis[a], state_.u[a]);
    s.get_into(std::string("vans.eps_face.") + kAxis[a], state_.eps_face[a]);
    s.get_into(std::string("vans.coefficient.") + kAxis[a], coefficient_[a]);
  }
  s.get_into("vans.eps", state_.eps);
  state_.time = s.real("vans.time");
  s.get_into("vans.pressure", pressure_);
  s.get_into("vans.eps_prev", eps_prev_);
  // Present when model A ran with an explicit particle force: the next fields' local gradient.
  if (s.has("vans.particle_force_density"))
    particle_force_density_ = s.reals_of("vans.particle_force_density", 3 * mac_.cells());
  received_ = s.vec3("vans.received");
  corrections_ = s.vec3("vans.corrections");
  initial_fluid_volume_ = s.real("vans.initial_fluid_volume");
  const auto& f = s.reals_of("vans.figures", 7);
  outflow_volume_ = f[0], inlet_volume_ = f[1], max_divergence_ = f[2], last_divergence_ = f[3],
  max_cfl_ = f[4], dt_last_ = f[5], assembled_dt_ = f[6];
  const auto& c = s.counts_of("vans.counters");
  if (c.size() != 5) throw StateError("checkpoint: vans.counters has the wrong length");
  intervals_ = c[0], substeps_ = c[1], pressure_iterations_ = c[2], assemblies_ = c[3],
  unconverged_ = c[4];
  for (size_t i = 0; i < effects_.size(); ++i)
    effects_[i]->load_state(s,
                            "vans.effects." + std::to_string(i) + "." + effects_[i]->name() + ".");
  matrix_valid_ = s.count("vans.matrix.valid") != 0;
  if (matrix_valid_) {
    const auto& outer = s.counts_of("vans.matrix.outer");
    const auto& inner = s.counts_of("vans.matrix.inner");
    const auto& values = s.reals_of("vans.matrix.values", inner.size());
    const auto n = Eigen::Index(mac_.cells());
    if (outer.size() != size_t(n) + 1 || outer.back() != inner.size())
      throw StateError("checkpoint: vans.matrix is not a matrix of this grid");
    std::vector<Eigen::Triplet<double, int>> t;
    t.reserve(values.size());
    for (Eigen::Index c = 0; c < n; ++c)
      for (uint64_t e = outer[size_t(c)]; e < outer[size_t(c) + 1]; ++e)
        t.emplace_back(int(inner[e]), int(c), values[e]);
    matrix_.resize(n, n);
    matrix_.setFromTriplets(t.begin(), t.end());
    pressure_solver_->set_matrix(matrix_);
  }
}

}  // namespace coflux::fluid::vans
