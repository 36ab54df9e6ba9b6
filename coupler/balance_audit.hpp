#pragma once
// Newton's third law on the exchanged momentum. Each interval the particle side reports the
// impulse its fluid forces delivered to the particles and the fluid side the impulse it received
// from them; they must sum to zero. The coupler does not only check: what did not balance in
// interval k is handed to the fluid as a source in interval k+1 (DESIGN.md), so the cumulative
// exchange balances to round-off whatever the scheme.
#include <Eigen/Core>
#include <algorithm>

#include "common/state_block.hpp"

namespace coflux::coupler {

class BalanceAudit {
 public:
  // one_way coupling: the fluid never receives the particles' force, so handing the imbalance
  // back to it would make the coupling two-way. The audit then only reports: the impulse on the
  // particles, the fluid's (zero) and their relative imbalance (1 whenever the particles felt the
  // fluid), and returns no source.
  explicit BalanceAudit(bool enforce = true) : enforce_(enforce) {}
  bool enforcing() const { return enforce_; }

  // Records interval k; returns the momentum source the fluid must add in interval k+1.
  Eigen::Vector3d add(const Eigen::Vector3d& on_particles, const Eigen::Vector3d& on_fluid) {
    last_particles_ = on_particles;
    last_fluid_ = on_fluid;
    cum_particles_ += on_particles;
    cum_fluid_ += on_fluid + pending_source_;  // the source handed over last interval counts now
    last_rel_ = relative(on_particles, on_fluid);
    max_rel_ = std::max(max_rel_, last_rel_);
    pending_source_ =
        enforce_ ? Eigen::Vector3d(-(on_particles + on_fluid)) : Eigen::Vector3d::Zero();
    return pending_source_;
  }

  double last_rel() const { return last_rel_; }
  double max_rel() const { return max_rel_; }
  // Cumulative imbalance with the corrections applied so far.
  double cumulative_rel() const { return relative(cum_particles_, cum_fluid_); }
  const Eigen::Vector3d& last_particles() const { return last_particles_; }
  const Eigen::Vector3d& last_fluid() const { return last_fluid_; }
  const Eigen::Vector3d& cum_particles() const { return cum_particles_; }
  const Eigen::Vector3d& cum_fluid() const { return cum_fluid_; }

  // The checkpoint of the audit (coupler/checkpoint.hpp): the cumulative figures and the pending
  // source, so a resumed run hands the fluid the same correction and reports the same balance.
  void save_state(StateBlock& s) const {
    s.put_vec3("audit.last_particles", last_particles_);
    s.put_vec3("audit.last_fluid", last_fluid_);
    s.put_vec3("audit.cum_particles", cum_particles_);
    s.put_vec3("audit.cum_fluid", cum_fluid_);
    s.put_vec3("audit.pending_source", pending_source_);
    s.put("audit.rel", std::vector<double>{last_rel_, max_rel_});
  }
  void load_state(const StateBlock& s) {
    last_particles_ = s.vec3("audit.last_particles");
    last_fluid_ = s.vec3("audit.last_fluid");
    cum_particles_ = s.vec3("audit.cum_particles");
    cum_fluid_ = s.vec3("audit.cum_fluid");
    pending_source_ = s.vec3("audit.pending_source");
    const auto& r = s.reals_of("audit.rel", 2);
    last_rel_ = r[0], max_rel_ = r[1];
  }
  const Eigen::Vector3d& pending_source() const { return pending_source_; }

  // |a + b| relative to the larger of the two; zero when nothing was exchanged.
  static double relative(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
    const double scale = std::max(a.norm(), b.norm());
    return scale > 0 ? (a + b).norm() / scale : 0.0;
  }

 private:
  Eigen::Vector3d last_particles_ = Eigen::Vector3d::Zero(), last_fluid_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d cum_particles_ = Eigen::Vector3d::Zero(), cum_fluid_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d pending_source_ = Eigen::Vector3d::Zero();
  double last_rel_ = 0.0, max_rel_ = 0.0;
  bool enforce_ = true;
};

}  // namespace coflux::coupler
