#pragma once
// The record's pace behind the steps: collects the nodes' copies of the recorded fields (the
// record partition, docs/protocol.md), validated like the nodes do, and hands each done step to
// the record writer once its copies are in. The coupler releases the next step without waiting
// for them; the record follows at most kLag steps behind.
#include <chrono>
#include <cstdint>
#include <deque>
#include <functional>
#include <map>
#include <memory>
#include <string>

#include "common/exchanged_fields.hpp"
#include "common/scene.hpp"
#include "common/state_block.hpp"
#include "coupler/record_writer.hpp"
#include "msgs/bus.hpp"

namespace coflux::coupler {

class RecordPacing {
 public:
  static constexpr size_t kLag = 8;

  // Creates the record in OUT_DIR (continued from `resume`, a coupler checkpoint's state) and the
  // readers of the copies: before the Scene goes out, since the nodes wait for these readers
  // before they announce ready. `step_deadline`: how long a step's copies may take.
  RecordPacing(msgs::Bus& bus, const scene::Scene& scene, const std::string& out_dir,
               const StateBlock* resume, std::chrono::milliseconds step_deadline);

  // Step k is done: its record waits for its copies.
  void add(uint64_t k, const msgs::Balance& balance) { pending_.push_back({k, balance}); }
  // Takes the copies that arrived, of a step the record still waits for up to the one after
  // `steps_done`, and hands every pending step whose copies are in, in order, to the record.
  void flush(uint64_t steps_done);
  // Until at most `left` steps wait for their copies; `between` runs at every look (the coupler
  // takes the nodes' statuses meanwhile, and a node that died fails the run). Copies missing past
  // the step deadline fail it too.
  void wait(size_t left, uint64_t steps_done, const std::function<void()>& between);

  // The copies come from these nodes' participants alone from now on (the handshake's).
  void accept_only(const msgs::ParticipantId& fluid, const msgs::ParticipantId& dem);
  uint64_t refused_foreign() const;
  uint64_t refused_malformed() const { return refused_malformed_; }

  RecordWriter& writer() { return *writer_; }
  const RecordWriter& writer() const { return *writer_; }

 private:
  void take_copies(uint64_t steps_done);
  bool have_copies(uint64_t k) const;
  void record(uint64_t k, const msgs::Balance& b);

  msgs::Bus& bus_;
  uint64_t grid_hash_;
  uint32_t grid_cells_;
  ExchangedFields exchanged_;  // which optional arrays the fields samples carry
  std::chrono::milliseconds step_deadline_;
  // The record, written on its own thread.
  std::unique_ptr<RecordWriter> writer_;
  std::unique_ptr<msgs::Subscriber<msgs::FluidFields>> fluid_in_;
  std::unique_ptr<msgs::Subscriber<msgs::ParticleFields>> particles_in_;
  std::unique_ptr<msgs::Subscriber<msgs::ParticleSnapshot>> snapshots_in_;
  uint64_t refused_malformed_ = 0;
  uint64_t fluid_refused_seen_ = 0, particles_refused_seen_ = 0, snapshots_refused_seen_ = 0;
  std::map<uint64_t, msgs::FluidFields> fluid_by_step_;
  std::map<uint64_t, msgs::ParticleFields> particles_by_step_;
  std::map<uint64_t, msgs::ParticleSnapshot> snapshot_by_step_;
  // Done steps whose record waits for their copies, which the nodes send after the peer has its
  // own.
  struct PendingRecord {
    uint64_t step;
    msgs::Balance balance;
  };
  std::deque<PendingRecord> pending_;
};

}  // namespace coflux::coupler
