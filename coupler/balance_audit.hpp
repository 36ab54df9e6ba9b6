#pragma once
// Newton's third law on the exchanged momentum (docs/protocol.md, "The momentum audit"). Each
// interval the particle side reports the impulse its integrator gave the particles from the fluid
// forces, and the fluid side, separately, the impulse its momentum equation took on the faces it
// solved and the impulse its boundaries took instead: two numbers computed apart, by two
// discretizations, that must sum to zero within coupling.balance_tolerance. What did not balance
// is handed to the fluid as a source in the next interval, and counts in the cumulative balance
// only once the fluid reports it applied, so the cumulative exchange balances whatever the scheme.
#include <Eigen/Core>
#include <algorithm>

#include "common/state_block.hpp"

namespace coflux::coupler {

class BalanceAudit {
 public:
  // One interval as the two sides reported it (N s).
  struct Interval {
    Eigen::Vector3d particles = Eigen::Vector3d::Zero();  // on the particles
    Eigen::Vector3d fluid = Eigen::Vector3d::Zero();      // on the fluid's solved faces
    Eigen::Vector3d boundary = Eigen::Vector3d::Zero();   // taken by the fluid's boundaries
    Eigen::Vector3d source = Eigen::Vector3d::Zero();     // hand-back the fluid applied
    // Of `particles`, what the particle side hands the fluid only with the next exchange (the
    // reaction of the added mass): the audit takes it out of this interval and into the next.
    Eigen::Vector3d deferred = Eigen::Vector3d::Zero();
  };

  // one_way coupling: the fluid never receives the particles' force, so handing the imbalance
  // back to it would make the coupling two-way. The audit then only reports (relative imbalance 1
  // whenever the particles felt the fluid), returns no source and never fails.
  explicit BalanceAudit(bool enforce = true, double tolerance = 1e-10)
      : enforce_(enforce), tolerance_(tolerance) {}
  bool enforcing() const { return enforce_; }
  double tolerance() const { return tolerance_; }

  // Records interval k; returns the momentum source the fluid must add in interval k+1: all that
  // is still unbalanced, so a source the fluid did not fully apply is owed again.
  Eigen::Vector3d add(const Interval& i) {
    last_ = i;
    const Eigen::Vector3d due = i.particles - i.deferred + deferred_before_;
    deferred_before_ = i.deferred;
    cum_particles_ += due;
    cum_fluid_ += i.fluid + i.boundary + i.source;
    last_rel_ = relative(due, i.fluid + i.boundary);
    max_rel_ = std::max(max_rel_, last_rel_);
    pending_source_ =
        enforce_ ? Eigen::Vector3d(-(cum_particles_ + cum_fluid_)) : Eigen::Vector3d::Zero();
    return pending_source_;
  }
  // The last interval, or the cumulative exchange, beyond the tolerance (never in one_way).
  bool interval_exceeded() const { return enforce_ && last_rel_ > tolerance_; }
  bool cumulative_exceeded() const { return enforce_ && cumulative_rel() > tolerance_; }

  double last_rel() const { return last_rel_; }
  double max_rel() const { return max_rel_; }
  double cumulative_rel() const { return relative(cum_particles_, cum_fluid_); }
  const Interval& last() const { return last_; }
  const Eigen::Vector3d& cum_particles() const { return cum_particles_; }
  const Eigen::Vector3d& cum_fluid() const { return cum_fluid_; }

  // The checkpoint of the audit (coupler/checkpoint.hpp): the cumulative figures and the pending
  // source, so a resumed run hands the fluid the same correction and reports the same balance.
  void save_state(StateBlock& s) const {
    s.put_vec3("audit.last_particles", last_.particles);
    s.put_vec3("audit.last_fluid", last_.fluid);
    s.put_vec3("audit.last_boundary", last_.boundary);
    s.put_vec3("audit.last_source", last_.source);
    s.put_vec3("audit.last_deferred", last_.deferred);
    s.put_vec3("audit.deferred_before", deferred_before_);
    s.put_vec3("audit.cum_particles", cum_particles_);
    s.put_vec3("audit.cum_fluid", cum_fluid_);
    s.put_vec3("audit.pending_source", pending_source_);
    s.put("audit.rel", std::vector<double>{last_rel_, max_rel_});
  }
  void load_state(const StateBlock& s) {
    last_.particles = s.vec3("audit.last_particles");
    last_.fluid = s.vec3("audit.last_fluid");
    last_.boundary = s.vec3("audit.last_boundary");
    last_.source = s.vec3("audit.last_source");
    last_.deferred = s.vec3("audit.last_deferred");
    deferred_before_ = s.vec3("audit.deferred_before");
    cum_particles_ = s.vec3("audit.cum_particles");
    cum_fluid_ = s.vec3("audit.cum_fluid");
    pending_source_ = s.vec3("audit.pending_source");
    const auto& r = s.reals_of("audit.rel", 2);
    last_rel_ = r[0], max_rel_ = r[1];
  }
  const Eigen::Vector3d& pending_source() const { return pending_source_; }
  // What the particle side still owes the fluid at the end of the last interval (N s).
  const Eigen::Vector3d& deferred() const { return deferred_before_; }

  // |a + b| relative to the larger of the two; zero when nothing was exchanged.
  static double relative(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
    const double scale = std::max(a.norm(), b.norm());
    return scale > 0 ? (a + b).norm() / scale : 0.0;
  }

 private:
  Interval last_;
  Eigen::Vector3d cum_particles_ = Eigen::Vector3d::Zero(), cum_fluid_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d pending_source_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d deferred_before_ = Eigen::Vector3d::Zero();
  double last_rel_ = 0.0, max_rel_ = 0.0;
  bool enforce_ = true;
  double tolerance_ = 1e-10;
};

}  // namespace coflux::coupler
