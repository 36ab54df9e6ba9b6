#pragma once
// What a lapsed DDS lease cannot tell: whether the process behind it is dead or only starved of
// CPU (a loaded 2-core machine can hold a node off the CPU longer than its 0.5 s lease). A node
// on the coupler's own host is asked of the kernel instead; one on another host is taken at its
// lease.
#include <string>

namespace coflux::runtime {

std::string this_host();

enum class ProcessState {
  running,  // runnable or sleeping: alive, whatever its lease says
  stopped,  // stopped by a signal (SIGSTOP) or a tracer: alive but will not step
  gone,     // no such process, or a zombie: dead
};

// From /proc/<pid>/stat on this host.
ProcessState local_process_state(int pid);

}  // namespace coflux::runtime
