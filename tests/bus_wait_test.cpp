// The bus's waits over real DDS (one participant on loopback, its own partition): a wait blocks
// until something it has not seen arrives, however long another Subscriber's samples stay untaken,
// and a Subscriber that takes its samples on arrival (msgs::Taking::on_arrival) wakes the waits and
// hands over every sample, whole and in order.
#include <gtest/gtest.h>
#include <unistd.h>

#include <chrono>
#include <string>

#include "msgs/bus.hpp"

namespace coflux::msgs {
namespace {

using namespace std::chrono;

std::string run_id(const char* what) {
  return std::string("bus-wait-test-") + what + "-" + std::to_string(::getpid());
}

FluidFields fields(const std::string& run, uint64_t step, size_t cells) {
  FluidFields m;
  m.header = {run, step, 1e-3 * double(step), 0xabc, 0xdef};
  m.cells = uint32_t(cells);
  m.density = 1000;
  m.viscosity = 1e-3;
  m.velocity.resize(3 * cells);
  for (size_t i = 0; i < m.velocity.size(); ++i) m.velocity[i] = double(step) + 1e-6 * double(i);
  return m;
}

template <class Sub, class Pub>
void wait_matched(Bus& bus, Sub& sub, Pub& pub) {
  ASSERT_TRUE(wait_until(bus, seconds(10),
                         [&] { return sub.matched_writers() >= 1 && pub.matched_readers() >= 1; }));
}

TEST(BusWait, ASampleNoWaitTakesWakesTheWaitsOnceNotOnEveryTurn) {
  const std::string run = run_id("untaken");
  Bus bus(run);
  Subscriber<FluidFields> untaken(bus);  // gets a sample nobody takes while we wait
  Subscriber<StepCommand> awaited(bus);  // what the wait is for: nothing comes
  Publisher<FluidFields> out(bus);
  wait_matched(bus, untaken, out);
  out.write(fields(run, 1, 100));
  const uint64_t before = bus.wakeups();
  const auto t0 = steady_clock::now();
  EXPECT_FALSE(wait_until(bus, milliseconds(400), [&] { return !awaited.take().empty(); }));
  // Waited out its time (it did not return early), woken a few times at most: the sample and
  // perhaps a liveliness change. Before Bus::wait consumed what woke it, an untaken sample made
  // the waitset return at once, tens of thousands of times in 0.4 s.
  EXPECT_GE(duration<double>(steady_clock::now() - t0).count(), 0.39);
  EXPECT_LE(bus.wakeups() - before, 5u);
  // The sample is still there for the Subscriber that wants it.
  const auto got = untaken.take();
  ASSERT_EQ(got.size(), 1u);
  EXPECT_EQ(got[0].data.header.step, 1u);
}

TEST(BusWait, SamplesTakenOnArrivalWakeTheWaitAndArriveWholeInOrder) {
  const std::string run = run_id("on-arrival");
  Bus bus(run);
  Subscriber<FluidFields> in(bus, Channel::exchange, Taking::on_arrival);
  Publisher<FluidFields> out(bus);
  wait_matched(bus, in, out);
  constexpr size_t kCells = 8000;  // the bench's grid: 192 KB of velocity a sample
  constexpr uint64_t kSamples = 40;
  std::vector<Sample<FluidFields>> got;
  for (uint64_t k = 1; k <= kSamples; ++k) {
    out.write(fields(run, k, kCells));
    // Half of them one at a time, each awaited: the wait must wake for what the thread took.
    if (k <= kSamples / 2) {
      const size_t had = got.size();
      ASSERT_TRUE(wait_until(bus, seconds(5),
                             [&] {
                               for (auto& s : in.take()) got.push_back(std::move(s));
                               return got.size() > had;
                             }))
          << "sample " << k;
    }
  }
  ASSERT_TRUE(wait_until(bus, seconds(5), [&] {
    for (auto& s : in.take()) got.push_back(std::move(s));
    return got.size() >= kSamples;
  }));
  ASSERT_EQ(got.size(), kSamples);
  for (uint64_t k = 1; k <= kSamples; ++k) {
    const auto& s = got[k - 1];
    ASSERT_TRUE(s.valid);
    EXPECT_EQ(s.data.header.step, k);
    EXPECT_EQ(s.data.velocity, fields(run, k, kCells).velocity) << "sample " << k;
  }
  EXPECT_TRUE(in.take().empty());
}

}  // namespace
}  // namespace coflux::msgs
