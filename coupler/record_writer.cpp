#include "coupler/record_writer.hpp"

#include <chrono>

namespace coflux::coupler {

using clock_type = std::chrono::steady_clock;

RecordWriter::RecordWriter(std::unique_ptr<Recorder> recorder)
    : recorder_(std::move(recorder)), thread_([this] { work(); }) {}

RecordWriter::~RecordWriter() {
  {
    std::lock_guard lock(m_);
    stopping_ = true;
  }
  changed_.notify_all();
  thread_.join();
}

void RecordWriter::rethrow_failure() {
  if (failure_) std::rethrow_exception(failure_);
}

void RecordWriter::push(Step step) {
  const auto t0 = clock_type::now();
  std::unique_lock lock(m_);
  changed_.wait(lock, [&] { return queue_.size() < kDepth || failure_; });
  rethrow_failure();
  queue_.push_back(std::move(step));
  waited_s_ += std::chrono::duration<double>(clock_type::now() - t0).count();
  lock.unlock();
  changed_.notify_all();
}

Recorder& RecordWriter::drain() {
  const auto t0 = clock_type::now();
  std::unique_lock lock(m_);
  changed_.wait(lock, [&] { return (queue_.empty() && !writing_) || failure_; });
  waited_s_ += std::chrono::duration<double>(clock_type::now() - t0).count();
  rethrow_failure();
  return *recorder_;
}

double RecordWriter::busy_s() const {
  std::lock_guard lock(m_);
  return busy_s_;
}

void RecordWriter::work() {
  std::unique_lock lock(m_);
  for (;;) {
    changed_.wait(lock, [&] { return !queue_.empty() || stopping_; });
    if (queue_.empty()) return;  // stopping, nothing left
    Step s = std::move(queue_.front());
    queue_.pop_front();
    writing_ = true;
    lock.unlock();
    const auto t0 = clock_type::now();
    std::exception_ptr failed;
    try {
      if (s.fluid && s.particles)
        recorder_->add_fields(*s.fluid, *s.particles, s.snapshot ? &*s.snapshot : nullptr);
      recorder_->add_balance(s.balance);
    } catch (...) {
      failed = std::current_exception();
    }
    const double busy = std::chrono::duration<double>(clock_type::now() - t0).count();
    lock.lock();
    busy_s_ += busy;
    writing_ = false;
    if (failed) {
      failure_ = failed;
      queue_.clear();  // later steps would leave a gap in the record
    }
    changed_.notify_all();
  }
}

}  // namespace coflux::coupler
