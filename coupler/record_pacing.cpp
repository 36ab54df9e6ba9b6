// Collecting the nodes' copies of the recorded fields and handing done steps to the record
// (record_pacing.hpp).
#include "coupler/record_pacing.hpp"

#include <spdlog/spdlog.h>

#include "common/scene_grid.hpp"
#include "coupler/run_failure.hpp"
#include "msgs/validate.hpp"
#include "runtime/node_link.hpp"

namespace coflux::coupler {

namespace {
// A sample of a step from `lo` (the oldest the record waits for) to `hi`: the fluid's u_f(t_k + dt)
// goes out at the end of step k, and the DEM exchanges ahead with it in the explicit and one-way
// schemes. Anything else is refused as stale or from the future.
msgs::Expected expected_for(uint64_t sample_step, uint64_t lo, uint64_t hi,
                            const std::string& run_id, uint64_t grid_hash, uint32_t cells,
                            const ExchangedFields& fields) {
  return {run_id,    sample_step < lo ? lo : sample_step > hi ? hi : sample_step,
          grid_hash, cells,
          fields,    {}};
}

// Takes every sample `in` holds and keeps, by its step, each that `why_refused` finds nothing
// wrong with; warns of the others, naming the message as `name`.
template <class T, class WhyRefused>
void take_checked(msgs::Subscriber<T>& in, const char* name, std::map<uint64_t, T>& by_step,
                  WhyRefused why_refused, uint64_t& refused, uint64_t& foreign_seen) {
  auto samples = in.take();
  runtime::warn_refused_writers(in, name, foreign_seen);
  for (auto& s : samples) {
    if (!s.valid) continue;
    if (auto why = why_refused(s.data); !why.empty()) {
      spdlog::warn("record: refused {}: {}", name, why);
      ++refused;
      continue;
    }
    by_step[s.data.header.step] = std::move(s.data);
  }
}
}  // namespace

RecordPacing::RecordPacing(msgs::Bus& bus, const scene::Scene& scene, const std::string& out_dir,
                           const StateBlock* resume, std::chrono::milliseconds step_deadline)
    : bus_(bus),
      grid_hash_(grid_from_scene(scene).hash()),
      grid_cells_(uint32_t(grid_from_scene(scene).cells())),
      exchanged_(exchanged_fields(scene)),
      step_deadline_(step_deadline) {
  writer_ = std::make_unique<RecordWriter>(
      std::make_unique<Recorder>(out_dir, scene, grid_from_scene(scene), bus.run_id(), resume));
  // Taken as they arrive: the loop that releases the steps then only picks them up, and the
  // copies out of DDS, large on every recorded step, stay off its path.
  const auto on_arrival = msgs::Taking::on_arrival;
  fluid_in_ =
      std::make_unique<msgs::Subscriber<msgs::FluidFields>>(bus, msgs::Channel::record, on_arrival);
  particles_in_ = std::make_unique<msgs::Subscriber<msgs::ParticleFields>>(
      bus, msgs::Channel::record, on_arrival);
  snapshots_in_ = std::make_unique<msgs::Subscriber<msgs::ParticleSnapshot>>(
      bus, msgs::Channel::record, on_arrival);
}

void RecordPacing::take_copies(uint64_t steps_done) {
  const uint64_t lo = pending_.empty() ? steps_done : pending_.front().step, hi = steps_done + 1;
  auto expected = [&](uint64_t step, uint32_t cells) {
    return expected_for(step, lo, hi, bus_.run_id(), grid_hash_, cells, exchanged_);
  };
  take_checked(
      *fluid_in_, "FluidFields", fluid_by_step_,
      [&](const msgs::FluidFields& m) {
        return msgs::check(m, expected(m.header.step, grid_cells_));
      },
      refused_malformed_, fluid_refused_seen_);
  take_checked(
      *particles_in_, "ParticleFields", particles_by_step_,
      [&](const msgs::ParticleFields& m) {
        return msgs::check(m, expected(m.header.step, grid_cells_));
      },
      refused_malformed_, particles_refused_seen_);
  take_checked(
      *snapshots_in_, "ParticleSnapshot", snapshot_by_step_,
      [&](const msgs::ParticleSnapshot& m) {
        return msgs::check(m, expected(m.header.step, 0), m.count);
      },
      refused_malformed_, snapshots_refused_seen_);
}

void RecordPacing::accept_only(const msgs::ParticipantId& fluid, const msgs::ParticipantId& dem) {
  fluid_in_->accept_only({fluid});
  particles_in_->accept_only({dem});
  snapshots_in_->accept_only({dem});
}

uint64_t RecordPacing::refused_foreign() const {
  return fluid_in_->refused_writers() + particles_in_->refused_writers() +
         snapshots_in_->refused_writers();
}

bool RecordPacing::have_copies(uint64_t k) const {
  if (!writer_->recorder().records(k)) return true;
  if (!fluid_by_step_.count(k) || !particles_by_step_.count(k)) return false;
  // The snapshot must be there too on the steps whose particles are recorded, unless the DEM side
  // publishes none (a replayed DEM whose recording had no particles, a side of one's own).
  return !writer_->recorder().records_snapshot(k) || snapshot_by_step_.count(k) ||
         snapshots_in_->matched_writers() == 0;
}

void RecordPacing::flush(uint64_t steps_done) {
  take_copies(steps_done);
  while (!pending_.empty() && have_copies(pending_.front().step)) {
    record(pending_.front().step, pending_.front().balance);
    pending_.pop_front();
  }
}

void RecordPacing::wait(size_t left, uint64_t steps_done, const std::function<void()>& between) {
  flush(steps_done);
  if (pending_.size() <= left) return;
  const bool ok = msgs::wait_until(bus_, step_deadline_, [&] {
    between();
    flush(steps_done);
    return pending_.size() <= left;
  });
  if (!ok)
    throw RunFailure(fmt::format(
        "the fields of step {} for the record did not arrive within the step deadline of "
        "{} s (coupling.step_deadline)",
        pending_.front().step, step_deadline_.count() / 1000.0));
}

void RecordPacing::record(uint64_t k, const msgs::Balance& b) {
  RecordWriter::Step s;
  s.balance = b;
  if (writer_->recorder().records(k)) {
    s.fluid = std::move(fluid_by_step_.at(k));
    s.particles = std::move(particles_by_step_.at(k));
    if (auto snap = snapshot_by_step_.find(k); snap != snapshot_by_step_.end())
      s.snapshot = std::move(snap->second);
  }
  writer_->push(std::move(s));
  fluid_by_step_.erase(fluid_by_step_.begin(), fluid_by_step_.upper_bound(k));
  particles_by_step_.erase(particles_by_step_.begin(), particles_by_step_.upper_bound(k));
  snapshot_by_step_.erase(snapshot_by_step_.begin(), snapshot_by_step_.upper_bound(k));
}

}  // namespace coflux::coupler
