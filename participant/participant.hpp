#pragma once
// The participant library: everything a side of a coflux run does on the bus, behind one small
// interface (preCICE's adapter API is the model). A side written on it, in coflux or outside, is
//
//   coflux::participant::Participant<Role::dem> p(bus, scene);
//   p.initialize();
//   for (Step s; p.advance(s);) {       // the coupler's command for step k; false on stop
//     p.receive(s.k, fluid);            // the peer's fields of step k, checked
//     ...                               // the side's own solver
//     p.send(s.k, s.time, particles);   // this side's fields, and the record's copy
//     p.complete(s.k, impulse);         // the impulse it applied (the momentum audit)
//   }
//   p.finalize(report);
//
// and needs nothing of coflux's solvers. It hides DDS, the handshake and its greeting, liveliness
// (a coupler that dies ends every wait with an error), refused samples, the step deadline, the
// record's copies, the fluid's cell requests and the timings. docs/protocol.md is the contract it
// speaks; examples/ has a side written on it.
#include <chrono>
#include <cstdint>
#include <functional>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>

#include "common/exchanged_fields.hpp"
#include "common/grid.hpp"
#include "common/record_cadence.hpp"
#include "common/scene.hpp"
#include "msgs/bus.hpp"
#include "msgs/messages.hpp"
#include "msgs/threaded_publisher.hpp"
#include "participant/particle_record_copy.hpp"
#include "runtime/node_link.hpp"
#include "runtime/record_copy.hpp"

namespace coflux::participant {

using msgs::Role;

// What the coupler asks of one coupling step.
struct Step {
  uint64_t k = 0;
  double time = 0.0;  // s, t_k
  double dt = 0.0;    // s, the coupling interval
  // Write the side's state at t_k as checkpoint step_<k> before anything else
  // (docs/protocol.md "Checkpoint"); checkpoint_dir(k) is where.
  bool checkpoint = false;
  msgs::Vec3 momentum_source{};  // N s the fluid adds over this interval (the audit's hand-back)
};

// The fields a role sends and receives.
template <Role R>
struct Fields;
template <>
struct Fields<Role::fluid> {
  using Out = msgs::FluidFields;
  using In = msgs::ParticleFields;
};
template <>
struct Fields<Role::dem> {
  using Out = msgs::ParticleFields;
  using In = msgs::FluidFields;
};

struct Options {
  std::string checkpoint_dir;  // where checkpoint_dir(k) lies (--checkpoint-dir)
  // The particle side also sends the record its particles (ParticleSnapshot) on recorded steps:
  // then send() leaves the record's copies to send_record(), which sends the step's fields and
  // snapshot together, when the side chooses (after its own step, say, off its critical path).
  bool snapshots = false;
};

template <Role R>
class Participant {
 public:
  using Out = typename Fields<R>::Out;
  using In = typename Fields<R>::In;

  Participant(msgs::Bus& bus, const scene::Scene& scene, Options options = {});

  // Waits for the coupler and the peer's endpoints, then says ready to start at `first_step`
  // (not 0 when resumed from a checkpoint). Throws runtime::LinkError when the coupler refuses or
  // never comes.
  void initialize(uint64_t first_step = 0);
  // The coupler's command for the next step into `s`; false when it says stop.
  bool advance(Step& s);
  // The peer's fields of step k into `in`, checked against this run, step and grid (a refused
  // sample is logged with its reason and skipped). Throws past coupling.step_deadline or when the
  // coupler stops the run, unless `stop_ends`: then returns false on a stop (for work done ahead
  // of a step the coupler may never release).
  bool receive(uint64_t k, In& in, bool stop_ends = false);
  // Stamps `out`'s header as this side's fields of step k at t_k = time and sends a copy, with
  // the coupler's copy on the steps the scene records (unless send_record() sends it). The fluid
  // sends only the cells the particle side asked for, and its pressure (FluidFields.pressure)
  // only in the record's copy. send_consuming may leave `out` holding an earlier step's sample (it
  // swaps instead of copying).
  void send(uint64_t k, double time, Out& out);
  void send_consuming(uint64_t k, double time, Out& out);
  // The same, with `for_record` filling what only the record's copy carries (the fluid's pressure)
  // after the exchange's sample has gone, off the peer's critical path; called only on the steps
  // the record keeps.
  void send_consuming(uint64_t k, double time, Out& out,
                      const std::function<void(Out&)>& for_record);
  // The particle side: the cells its next exchange (of step k) reads from the fluid.
  void request_cells(uint64_t k, msgs::CellRange cells) requires(R == Role::dem);
  // The particle side with Options.snapshots: the record's copies of step k (its fields as sent,
  // and its particles at t_k on the steps whose snapshot is recorded), on recorded steps only.
  // Swaps: both then hold an earlier step's samples, which the caller rebuilds before their next
  // use.
  void send_record(uint64_t k, double time, msgs::ParticleFields& fields,
                   msgs::ParticleSnapshot& snapshot) requires(R == Role::dem);
  // Step k done, with the impulse as this side applied it (docs/protocol.md "The momentum
  // audit"). The status goes out from a sender thread.
  void complete(uint64_t k, const msgs::AppliedImpulse& impulse);
  // The run is over (advance() returned false): the record's copies go out, then `report`
  // (metrics, counters, timings; docs/protocol.md "Stop and finish") with state done.
  void finalize(nlohmann::json report);

  // The side's cumulative seconds in its solver, sent with every status from now on.
  void set_solver_s(double s, double exchange_s = 0.0) { link_.set_solver_s(s, exchange_s); }
  std::string checkpoint_dir(uint64_t k) const;
  const Grid& grid() const { return grid_; }
  const ExchangedFields& exchanged() const { return exchanged_; }
  uint64_t steps() const { return steps_; }
  // The record keeps step k's fields, and its particles (common/record_cadence.hpp).
  bool recorded(uint64_t k) const { return cadence_.fields_at(k); }
  bool snapshot_recorded(uint64_t k) const { return cadence_.snapshot_at(k); }
  bool checkpoint_due(uint64_t k) const;
  std::chrono::milliseconds deadline() const { return deadline_; }
  msgs::Bus& bus() { return bus_; }
  // The fluid's sends that carried only the cells the particle side asked for, and their cells.
  uint64_t partial_sends() const { return partial_sends_; }
  uint64_t cells_sent() const { return cells_sent_; }

 private:
  void stamp(msgs::Header& h, uint64_t k, double time) const;
  void prepare_send(Out& out, uint64_t k, double time);
  msgs::Expected expected(uint64_t k) const;

  msgs::Bus& bus_;
  const scene::Scene& scene_;
  Options options_;
  Grid grid_;
  ExchangedFields exchanged_;
  RecordCadence cadence_;
  uint64_t steps_ = 0, first_step_ = 0, next_ = 0, checkpoint_every_ = 0;
  std::chrono::milliseconds deadline_, ready_timeout_;
  runtime::NodeLink link_;
  // The particle side's fields and requests go out from sender threads: the fluid waits for them,
  // and their writes would otherwise take the particle side's CPU (common/bounded_worker.hpp).
  std::conditional_t<R == Role::dem, msgs::ThreadedPublisher<Out>, msgs::Publisher<Out>> out_;
  msgs::Subscriber<In> in_;
  std::unique_ptr<runtime::RecordCopy<Out>> record_out_;
  std::unique_ptr<ParticleRecordCopy> record_pair_out_;  // the particle side with snapshots
  // The fluid reads the particle side's cell requests; the particle side sends them.
  std::unique_ptr<msgs::Subscriber<msgs::FieldRequest>> requests_in_;
  std::unique_ptr<msgs::ThreadedPublisher<msgs::FieldRequest>> requests_out_;
  std::optional<msgs::FieldRequest> last_request_;
  uint64_t partial_sends_ = 0, cells_sent_ = 0;
  uint64_t refused_malformed_ = 0, refused_seen_ = 0, requests_refused_seen_ = 0;
};

extern template class Participant<Role::fluid>;
extern template class Participant<Role::dem>;

}  // namespace coflux::participant
