#include "runtime/child_process.hpp"

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <sstream>
#include <stdexcept>
#include <thread>

namespace coflux::runtime {

std::string program_in_path(const std::string& name) {
  const char* path = std::getenv("PATH");
  std::istringstream dirs(path ? path : "/usr/bin:/bin");
  for (std::string d; std::getline(dirs, d, ':');) {
    const auto p = std::filesystem::path(d) / name;
    if (!d.empty() && ::access(p.c_str(), X_OK) == 0) return p.string();
  }
  return {};
}

namespace {
int open_out(const std::string& path) {
  const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) throw std::runtime_error("cannot open " + path + ": " + std::strerror(errno));
  return fd;
}
}  // namespace

ChildProcess::ChildProcess(const std::vector<std::string>& argv, const SpawnOptions& opt) {
  if (argv.empty()) throw std::invalid_argument("ChildProcess: empty command line");
  int pipe_fds[2] = {-1, -1};
  if (opt.capture_stdout && ::pipe2(pipe_fds, O_CLOEXEC) != 0)
    throw std::runtime_error(std::string("pipe: ") + std::strerror(errno));
  // Everything the child needs is prepared before fork: after it only async-signal-safe calls.
  const int out =
      opt.capture_stdout ? pipe_fds[1] : (opt.stdout_file.empty() ? -1 : open_out(opt.stdout_file));
  const int err = opt.stderr_file == "=stdout"
                      ? out
                      : (opt.stderr_file.empty() ? -1 : open_out(opt.stderr_file));
  std::vector<char*> args;
  for (const auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  std::vector<std::string> env_strings;
  for (char** e = environ; *e; ++e) {
    std::string s(*e);
    const auto eq = s.find('=');
    if (eq != std::string::npos && opt.env.count(s.substr(0, eq))) continue;
    env_strings.push_back(std::move(s));
  }
  for (const auto& [k, v] : opt.env) env_strings.push_back(k + "=" + v);
  std::vector<char*> envp;
  for (auto& s : env_strings) envp.push_back(s.data());
  envp.push_back(nullptr);

  const pid_t parent = ::getpid();
  pid_ = ::fork();
  if (pid_ < 0) throw std::runtime_error(std::string("fork: ") + std::strerror(errno));
  if (pid_ == 0) {
    // The child leaves the launcher's process group so that the launcher alone decides when
    // Ctrl-C reaches it (the coupler first, then the nodes).
    ::setpgid(0, 0);
    if (opt.parent_death_signal != 0) {
      ::prctl(PR_SET_PDEATHSIG, opt.parent_death_signal);
      if (::getppid() != parent) ::raise(opt.parent_death_signal);  // it died before the prctl
    }
    if (out >= 0) ::dup2(out, STDOUT_FILENO);
    if (err >= 0) ::dup2(err, STDERR_FILENO);
    if (!opt.cwd.empty() && ::chdir(opt.cwd.c_str()) != 0) ::_exit(127);
    ::execve(args[0], args.data(), envp.data());
    const char msg[] = "exec failed\n";
    (void)!::write(STDERR_FILENO, msg, sizeof msg - 1);
    ::_exit(127);
  }
  if (opt.capture_stdout) {
    ::close(pipe_fds[1]);
    out_fd_ = pipe_fds[0];
  } else if (out >= 0) {
    ::close(out);
  }
  if (err >= 0 && err != out) ::close(err);
}

ChildProcess::~ChildProcess() {
  if (!poll()) {
    ::kill(pid_, SIGKILL);
    wait_for(std::chrono::milliseconds(2000));
  }
  if (out_fd_ >= 0) ::close(out_fd_);
}

std::optional<int> ChildProcess::poll() {
  if (code_) return code_;
  int status = 0;
  const pid_t r = ::waitpid(pid_, &status, WNOHANG);
  if (r == pid_) {
    code_ = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
    exit_time_ = std::chrono::steady_clock::now();
  }
  return code_;
}

std::optional<int> ChildProcess::wait_for(std::chrono::milliseconds timeout) {
  const auto end = std::chrono::steady_clock::now() + timeout;
  while (!poll()) {
    if (std::chrono::steady_clock::now() >= end) return std::nullopt;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return code_;
}

void ChildProcess::signal(int sig) {
  if (!poll()) ::kill(pid_, sig);
}

std::optional<std::string> ChildProcess::read_line(std::chrono::milliseconds timeout) {
  const auto end = std::chrono::steady_clock::now() + timeout;
  for (;;) {
    if (const auto nl = buffer_.find('\n'); nl != std::string::npos) {
      std::string line = buffer_.substr(0, nl);
      buffer_.erase(0, nl + 1);
      return line;
    }
    if (out_fd_ < 0) return std::nullopt;
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(
        end - std::chrono::steady_clock::now());
    if (left.count() <= 0) return std::nullopt;
    pollfd p{out_fd_, POLLIN, 0};
    const int r = ::poll(&p, 1, int(left.count()));
    if (r < 0 && errno == EINTR) return std::nullopt;
    if (r <= 0) return std::nullopt;
    char buf[4096];
    const ssize_t n = ::read(out_fd_, buf, sizeof buf);
    if (n <= 0) {
      ::close(out_fd_);
      out_fd_ = -1;
      return std::nullopt;
    }
    buffer_.append(buf, size_t(n));
  }
}

std::vector<std::string> local_mpirun(int ranks) {
  const std::string mpirun = program_in_path("mpirun");
  if (mpirun.empty())
    throw std::runtime_error("several ranks need mpirun (Debian openmpi-bin; launch/setup.sh)");
  std::vector<std::string> a{mpirun,
                             "-np",
                             std::to_string(ranks),
                             "--bind-to",
                             "none",
                             "--oversubscribe",
                             "--mca",
                             "btl",
                             "self,vader",
                             "--mca",
                             "oob_tcp_if_include",
                             "lo"};
  if (::geteuid() == 0) a.push_back("--allow-run-as-root");
  return a;
}

}  // namespace coflux::runtime
