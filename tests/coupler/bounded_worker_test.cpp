// The queue behind the coupler's record and the nodes' record copies (common/bounded_worker.hpp):
// nothing pushed is lost or reordered, and a handler's failure reaches the caller instead of
// vanishing on the worker's thread.
#include "common/bounded_worker.hpp"

#include <gtest/gtest.h>
#include <pthread.h>
#include <sched.h>

#include <algorithm>
#include <functional>
#include <stdexcept>
#include <vector>

namespace coflux::test {
namespace {

TEST(BoundedWorker, HandlesEveryItemInOrderThroughAShallowQueue) {
  std::vector<int> seen;  // only the worker's thread touches it before drain()
  BoundedWorker<int> w(2, [&](int& i) { seen.push_back(i); });
  for (int i = 0; i < 5000; ++i) w.push(i);
  w.drain();
  ASSERT_EQ(seen.size(), 5000u);
  for (int i = 0; i < 5000; ++i) ASSERT_EQ(seen[i], i);
}

// A handler that notes the sum of each item it handles, in order.
std::function<void(std::vector<double>&)> summing_into(std::vector<double>& sums) {
  return [&sums](std::vector<double>& v) {
    double s = 0;
    for (double x : v) s += x;
    sums.push_back(s);
  };
}

TEST(BoundedWorker, OffTheCallersCpuTheWorkerRunsElsewhere) {
  cpu_set_t allowed;
  ASSERT_EQ(sched_getaffinity(0, sizeof(allowed), &allowed), 0);
  if (CPU_COUNT(&allowed) < 2) GTEST_SKIP() << "one CPU: there is no other to keep the worker on";
  int caller = 0;
  while (!CPU_ISSET(caller, &allowed)) ++caller;
  std::vector<int> cpus;
  {
    // Started with every CPU; the caller then held on one, so that the CPU it pushes from is known.
    BoundedWorker<int> w(
        2, [&](int&) { cpus.push_back(sched_getcpu()); }, false, Placement::off_callers_cpu);
    cpu_set_t one;
    CPU_ZERO(&one);
    CPU_SET(caller, &one);
    ASSERT_EQ(pthread_setaffinity_np(pthread_self(), sizeof(one), &one), 0);
    for (int i = 0; i < 200; ++i) w.push(i);
    w.drain();
  }
  pthread_setaffinity_np(pthread_self(), sizeof(allowed), &allowed);
  ASSERT_EQ(cpus.size(), 200u);
  for (int c : cpus) EXPECT_NE(c, caller);
}

TEST(BoundedWorker, RecycledCopiesCarryTheirOwnContent) {
  // push_copy assigns into a handled item's buffers: each copy must still hold what was pushed.
  std::vector<double> sums;
  BoundedWorker<std::vector<double>> w(3, summing_into(sums), true);
  std::vector<double> v;
  for (int i = 0; i < 200; ++i) {
    v.assign(size_t(1000 + i), double(i));  // the length changes too
    w.push_copy(v);
  }
  w.drain();
  ASSERT_EQ(sums.size(), 200u);
  for (int i = 0; i < 200; ++i) EXPECT_EQ(sums[i], double(i) * (1000 + i)) << i;
}

TEST(BoundedWorker, SwappedItemsArriveWholeAndTheCallerGetsAnEarlierOnesBuffersBack) {
  // push_swap trades the caller's buffers for a handled item's: the handler sees exactly what
  // was pushed, and the caller's item, once a spare existed, holds an earlier pushed item (whose
  // buffers it reuses: no allocation once warm).
  std::vector<double> sums;
  BoundedWorker<std::vector<double>> w(2, summing_into(sums), true);
  std::vector<double> v;
  size_t reused = 0;
  for (int i = 0; i < 300; ++i) {
    if (!v.empty()) {
      // An earlier item's content, never a later one's, nor a torn mix.
      const double first = v.front();
      EXPECT_LT(first, double(i));
      EXPECT_EQ(v.size(), size_t(1000 + first));
      EXPECT_TRUE(std::all_of(v.begin(), v.end(), [&](double x) { return x == first; }));
      ++reused;
    }
    v.assign(size_t(1000 + i), double(i));
    w.push_swap(v);
  }
  w.drain();
  ASSERT_EQ(sums.size(), 300u);
  for (int i = 0; i < 300; ++i) EXPECT_EQ(sums[i], double(i) * (1000 + i)) << i;
  EXPECT_GT(reused, 0u);
}

TEST(BoundedWorker, AFailingHandlerStopsTheWorkAndTheCallerHearsWhy) {
  std::vector<int> seen;
  BoundedWorker<int> w(4, [&](int& i) {
    if (i == 7) throw std::runtime_error("disk full at item 7");
    seen.push_back(i);
  });
  bool threw = false;
  try {
    for (int i = 0; i < 1000; ++i) w.push(i);  // a later push meets the failure...
    w.drain();                                 // ...or drain does
  } catch (const std::runtime_error& e) {
    threw = true;
    EXPECT_STREQ(e.what(), "disk full at item 7");
  }
  EXPECT_TRUE(threw);
  // Nothing after the failed item was handled: a record with a gap would look complete.
  ASSERT_EQ(seen.size(), 7u);
  for (int i = 0; i < 7; ++i) EXPECT_EQ(seen[i], i);
  EXPECT_THROW(w.drain(), std::runtime_error);  // and it stays failed
}

}  // namespace
}  // namespace coflux::test
