#pragma once
// A side's copy of its recorded field samples for the coupler (Channel::record), sent from a
// thread of its own (ThreadedPublisher). The sample the peer waits for goes out first (the
// fluid writes it on its main thread, the DEM from a ThreadedPublisher of its own); the copy's
// transmission (a second send per field over loopback) then overlaps the solver's next work
// instead of lying on the exchange's critical path. post() copies the sample into a recycled slot
// (no allocation once warm) and returns; it waits only when kDepth copies are still unsent. (At the
// lowest priority the thread would take only idle time, but another run on the same cores then
// starves it, several times over. Holding the DEM's copies back to its slack at the end of its step
// was slower while the exchange carried twice what it carries now, and is faster since: dem_node does
// it, DemNode::post_record_copies; bench-results/coupling_overhead.txt has the figures.) flush()
// returns once every posted copy is written: a node calls it before it reports done, so the
// coupler's record is complete.
#include "msgs/threaded_publisher.hpp"

namespace coflux::runtime {

using namespace coflux::msgs;  // the runtime speaks the wire's types

template <class T>
class RecordCopy : public ThreadedPublisher<T> {
 public:
  explicit RecordCopy(Bus& bus) : ThreadedPublisher<T>(bus, Channel::record) {}
};

}  // namespace coflux::runtime
