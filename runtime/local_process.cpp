#include "runtime/local_process.hpp"

#include <unistd.h>

#include <fstream>
#include <sstream>

namespace coflux::runtime {

std::string this_host() {
  char name[256] = {};
  if (::gethostname(name, sizeof name - 1) != 0) return {};
  return name;
}

ProcessState local_process_state(int pid) {
  if (pid <= 0) return ProcessState::gone;
  std::ifstream f("/proc/" + std::to_string(pid) + "/stat");
  std::string line;
  if (!f || !std::getline(f, line)) return ProcessState::gone;
  // "pid (comm) S ...": the state follows the last ')', since comm may hold spaces and brackets.
  const auto close = line.rfind(')');
  if (close == std::string::npos || close + 2 >= line.size()) return ProcessState::gone;
  switch (line[close + 2]) {
    case 'Z':
    case 'X':
    case 'x':
      return ProcessState::gone;
    case 'T':
    case 't':
      return ProcessState::stopped;
    default:
      return ProcessState::running;
  }
}

}  // namespace coflux::runtime
