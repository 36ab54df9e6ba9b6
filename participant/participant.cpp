#include "participant/participant.hpp"

#include <spdlog/spdlog.h>

#include <filesystem>

#include "common/h5/checkpoint_file.hpp"
#include "common/scene_grid.hpp"
#include "msgs/validate.hpp"
#include "runtime/node_options.hpp"

namespace coflux::participant {

namespace {
std::chrono::milliseconds seconds_key(const scene::Scene& s, const char* key) {
  return std::chrono::milliseconds(int64_t(s.get_double(key) * 1000));
}
}  // namespace

template <Role R>
Participant<R>::Participant(msgs::Bus& bus, const scene::Scene& scene, Options options)
    : bus_(bus),
      scene_(scene),
      options_(std::move(options)),
      grid_(grid_from_scene(scene)),
      exchanged_(exchanged_fields(scene)),
      cadence_(RecordCadence::from_scene(scene)),
      steps_(runtime::coupling_steps(scene)),
      checkpoint_every_(uint64_t(scene.get_int("output.checkpoint_every"))),
      deadline_(seconds_key(scene, "coupling.step_deadline")),
      ready_timeout_(seconds_key(scene, "coupling.ready_timeout")),
      link_(bus, R, grid_.hash(), scene.hash()),
      out_(bus, msgs::Channel::exchange),
      in_(bus, msgs::Channel::exchange,
          R == Role::dem ? msgs::Taking::on_arrival : msgs::Taking::on_take) {
  // The coupler reads its copies when it records; volatile samples written before its reader
  // matched would be lost, so initialize() waits for it.
  const bool pair = R == Role::dem && options_.snapshots;
  if (cadence_.fields > 0 && !pair) record_out_ = std::make_unique<runtime::RecordCopy<Out>>(bus);
  if (cadence_.fields > 0 && pair) record_pair_out_ = std::make_unique<ParticleRecordCopy>(bus);
  if constexpr (R == Role::fluid) {
    requests_in_ = std::make_unique<msgs::Subscriber<msgs::FieldRequest>>(bus);
  } else {
    requests_out_ =
        std::make_unique<msgs::ThreadedPublisher<msgs::FieldRequest>>(bus, msgs::Channel::exchange);
  }
}

template <Role R>
void Participant<R>::initialize(uint64_t first_step) {
  first_step_ = next_ = first_step;
  link_.handshake(
      ready_timeout_,
      [&] {
        return out_.matched_readers() >= 1 && in_.matched_writers() >= 1 &&
               (!record_out_ || record_out_->matched_readers() >= 1) &&
               (!record_pair_out_ || record_pair_out_->matched());
      },
      first_step);
  // The peer's fields, and the particle side's cell requests, come from the peer's participant
  // alone from now on (docs/protocol.md "Who may write").
  const auto peer =
      runtime::accept_only_the_one_writer(in_, R == Role::fluid ? "ParticleFields" : "FluidFields",
                                          R == Role::fluid ? "particle side" : "fluid side");
  if (requests_in_) requests_in_->accept_only({peer});
}

template <Role R>
bool Participant<R>::advance(Step& s) {
  const uint64_t k = next_;
  const msgs::StepCommand cmd = link_.next_command(k, deadline_);
  if (cmd.command == msgs::Command::stop) return false;
  ++next_;
  s.k = k;
  s.time = cmd.header.time;
  s.dt = cmd.dt;
  s.checkpoint = cmd.command == msgs::Command::checkpoint;
  s.momentum_source = cmd.momentum_source;
  return true;
}

template <Role R>
msgs::Expected Participant<R>::expected(uint64_t k) const {
  msgs::Expected e{bus_.run_id(), k, grid_.hash(), uint32_t(grid_.cells()), exchanged_, {}};
  if constexpr (R == Role::dem)
    if (last_request_ && last_request_->header.step == k) e.needed = last_request_->cells;
  return e;
}

template <Role R>
bool Participant<R>::receive(uint64_t k, In& in, bool stop_ends) {
  const msgs::Expected e = expected(k);
  bool got = false;
  auto take = [&] {
    const char* topic = R == Role::fluid ? "ParticleFields" : "FluidFields";
    got = runtime::take_checked(in_, e, topic, in, &refused_malformed_) || got;
    runtime::warn_refused_writers(in_, topic, refused_seen_);
    return got;
  };
  const std::string what = std::string(R == Role::fluid ? "ParticleFields" : "FluidFields") +
                           " for step " + std::to_string(k);
  if (stop_ends) return link_.wait_unless_stopped(take, deadline_, what);
  link_.wait(take, deadline_, what);
  return true;
}

template <Role R>
void Participant<R>::stamp(msgs::Header& h, uint64_t k, double time) const {
  h.run_id = bus_.run_id();
  h.step = k;
  h.time = time;
  h.grid_hash = grid_.hash();
  h.scene_hash = scene_.hash();
  h.protocol_version = msgs::kProtocolVersion;
}

template <Role R>
void Participant<R>::prepare_send(Out& out, uint64_t k, double time) {
  stamp(out.header, k, time);
  out.cells = uint32_t(grid_.cells());
  if constexpr (R == Role::fluid) {
    // The last valid request for this step or a later one; none in time: every cell.
    out.sent = {};
    const msgs::Expected e{bus_.run_id(), k, grid_.hash(), uint32_t(grid_.cells()), {}, {}};
    for (auto& s : requests_in_->take()) {
      if (!s.valid || (s.data.header.run_id == e.run_id && s.data.header.step < k)) continue;
      if (auto why = msgs::check(s.data, e); !why.empty()) {
        spdlog::warn("refused FieldRequest: {}", why);
        ++refused_malformed_;
        continue;
      }
      out.sent = s.data.cells;
    }
    runtime::warn_refused_writers(*requests_in_, "FieldRequest", requests_refused_seen_);
    if (!out.sent.all()) ++partial_sends_, cells_sent_ += out.sent.count;
  }
}

template <Role R>
void Participant<R>::send(uint64_t k, double time, Out& out) {
  if constexpr (R == Role::dem) {
    // The sender thread takes a copy; `out` stays the caller's (and the record's).
    prepare_send(out, k, time);
    out_.post(out);
    if (record_out_ && recorded(k)) record_out_->post(out);
  } else {
    Out copy = out;
    send_consuming(k, time, copy);
  }
}

template <Role R>
void Participant<R>::send_consuming(uint64_t k, double time, Out& out) {
  send_consuming(k, time, out, {});
}

template <Role R>
void Participant<R>::send_consuming(uint64_t k, double time, Out& out,
                                    const std::function<void(Out&)>& for_record) {
  prepare_send(out, k, time);
  if constexpr (R == Role::dem) {
    out_.post(out);
  } else {
    // The pressure is the record's: the particles do not read it.
    std::vector<double> pressure;
    pressure.swap(out.pressure);
    out_.write(out);
    out.pressure.swap(pressure);
    out.sent = {};  // the record's copy carries every cell
  }
  if (!record_out_ || !recorded(k)) return;
  if (for_record) for_record(out);
  record_out_->post_swapping(out);
}

template <Role R>
void Participant<R>::request_cells(uint64_t k, msgs::CellRange cells) requires(R == Role::dem) {
  msgs::FieldRequest r;
  stamp(r.header, k, double(k) * scene_.get_double("coupling.interval"));
  r.cells = cells;
  requests_out_->post(r);
  last_request_ = r;
}

template <Role R>
void Participant<R>::send_record(uint64_t k, double time, msgs::ParticleFields& fields,
                                 msgs::ParticleSnapshot& snapshot) requires(R == Role::dem) {
  if (!record_pair_out_ || !recorded(k)) return;
  stamp(snapshot.header, k, time);
  record_pair_out_->post_swapping(fields, snapshot, snapshot_recorded(k));
}

template <Role R>
void Participant<R>::complete(uint64_t k, const msgs::AppliedImpulse& impulse) {
  link_.announce(msgs::NodeState::stepped, k, impulse);
}

template <Role R>
void Participant<R>::finalize(nlohmann::json report) {
  if constexpr (R == Role::dem) {
    out_.flush();
    requests_out_->flush();
  }
  if (record_out_) record_out_->flush();  // the coupler's record is complete before "done"
  if (record_pair_out_) record_pair_out_->flush();
  if (!report.contains("timing")) report["timing"] = nlohmann::json::object();
  report["timing"]["wakeups"] = bus_.wakeups();
  // What this side refused (summary.json "refused"): samples of writers that are not the run's
  // peers, and malformed ones of any writer.
  report["refused"] = {{"foreign_writer", in_.refused_writers() + link_.refused_foreign() +
                                              (requests_in_ ? requests_in_->refused_writers() : 0)},
                       {"malformed", refused_malformed_ + link_.refused_malformed()}};
  link_.announce(msgs::NodeState::done, 0, {}, {}, report.dump());
}

template <Role R>
std::string Participant<R>::checkpoint_dir(uint64_t k) const {
  return (std::filesystem::path(options_.checkpoint_dir) / checkpoint::step_dir_name(k)).string();
}

template <Role R>
bool Participant<R>::checkpoint_due(uint64_t k) const {
  return runtime::checkpoint_due(k, first_step_, checkpoint_every_);
}

template class Participant<Role::fluid>;
template class Participant<Role::dem>;

}  // namespace coflux::participant
