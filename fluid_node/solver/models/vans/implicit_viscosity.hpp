#pragma once
// Backward Euler for the implicit effect (fluid.viscous_scheme = "implicit"): solves
// (c - dt L) u = rhs, rhs = c u of the explicit update, by Jacobi sweeps with L's own diagonal,
// the held faces fixed at their targets. VansSolver owns one when an effect is implicit.
#include <cstdint>
#include <functional>
#include <vector>

#include "fluid_node/solver/models/vans/flow_state.hpp"
#include "fluid_node/solver/models/vans/fluid_effect.hpp"
#include "fluid_node/solver/models/vans/mac_layout.hpp"

namespace coflux::fluid::vans {

class ImplicitViscosity {
 public:
  ImplicitViscosity(FluidEffect& effect, const MacLayout& mac);

  // The solver's boundary values at the end of the step: `prescribe` sets the faces a boundary
  // prescribes, `wrap` the last layer of a periodic axis from the first. Called once per sweep.
  struct BoundaryFill {
    std::function<void(FaceField&)> prescribe, wrap;
  };

  // The velocity the substep starts from, before the explicit update: the sweeps' first guess.
  void begin_substep(const FaceField& u) { start_ = u; }
  // s.u holds rhs / c of the explicit update on entry and the new velocity on return.
  // coefficient: c_f / share_f of the substep; pressure: p' of the last projection, cells.
  void solve(FlowState& s, double dt, const std::vector<HeldFace>& held,
             const FaceField& coefficient, const std::vector<double>& pressure,
             const BoundaryFill& boundary);

  uint64_t sweeps() const { return sweeps_; }
  uint64_t unconverged() const { return unconverged_; }

 private:
  void diagonal(FlowState& s);
  void accelerate(const FlowState& s);  // acc_ = L u at s.u

  FluidEffect& effect_;
  const MacLayout& mac_;
  FaceField rhs_, c_, diag_, acc_, next_, start_, shift_;
  std::vector<char> held_mask_[3];
  bool diag_ready_ = false;
  uint64_t sweeps_ = 0, unconverged_ = 0;
};

}  // namespace coflux::fluid::vans
