#pragma once
// A child process started with fork/exec, its output sent to a file or a pipe, waited for without
// blocking. Used by the launcher to run the three nodes of a run and by the integration tests.
#include <sys/types.h>

#include <chrono>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace coflux::runtime {

struct SpawnOptions {
  std::string stdout_file;                 // empty: inherit (unless capture_stdout)
  std::string stderr_file;                 // empty: inherit; "=stdout" to share stdout's target
  bool capture_stdout = false;             // stdout to a pipe readable with read_line()
  std::map<std::string, std::string> env;  // added to (or replacing in) the inherited environment
  // A signal the child gets when its parent dies (prctl PR_SET_PDEATHSIG), however it dies; 0:
  // none. The launcher's coupler gets SIGTERM and ends the run with its nodes.
  int parent_death_signal = 0;
  std::string cwd;  // the child's working folder; empty: the parent's
};

// The program `name` as the shell would find it on PATH (ChildProcess execs without a search), or
// empty when no executable of that name is there.
std::string program_in_path(const std::string& name);

// mpirun's command line for `ranks` ranks on this host, the program and its arguments to follow:
// its own traffic kept on the host (shared memory, the loopback for its daemons), the cores left
// unbound so the other side shares them, root allowed. Throws when Open MPI's mpirun is missing.
std::vector<std::string> local_mpirun(int ranks);

class ChildProcess {
 public:
  ChildProcess(const std::vector<std::string>& argv, const SpawnOptions& opt);
  ~ChildProcess();  // kills a child still running
  ChildProcess(const ChildProcess&) = delete;
  ChildProcess& operator=(const ChildProcess&) = delete;

  pid_t pid() const { return pid_; }
  // Non-blocking: the exit code once the child ended (128 + signal when killed by a signal).
  std::optional<int> poll();
  // Waits at most `timeout`; returns the exit code, or nothing if still running.
  std::optional<int> wait_for(std::chrono::milliseconds timeout);
  void signal(int sig);
  bool running() { return !poll().has_value(); }
  std::optional<std::chrono::steady_clock::time_point> exit_time() const { return exit_time_; }

  // With capture_stdout: reads one line, waiting at most `timeout`; nothing on timeout or EOF.
  std::optional<std::string> read_line(std::chrono::milliseconds timeout);
  int stdout_fd() const { return out_fd_; }

 private:
  pid_t pid_ = -1;
  int out_fd_ = -1;
  std::string buffer_;
  std::optional<int> code_;
  std::optional<std::chrono::steady_clock::time_point> exit_time_;
};

}  // namespace coflux::runtime
