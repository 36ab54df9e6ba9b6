// A lapsed lease on the coupler's host is judged by the node's process: this test's own process
// runs, a child held by SIGSTOP is stopped, a child that exited and was reaped is gone, and so is
// one that exited and was not yet reaped (a zombie).
#include "runtime/local_process.hpp"

#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <thread>

namespace coflux::runtime {
namespace {

pid_t sleeping_child() {
  const pid_t pid = ::fork();
  if (pid == 0) {
    ::pause();
    ::_exit(0);
  }
  return pid;
}

// The kernel changes a child's state asynchronously to the signal's sending.
ProcessState settled_state(pid_t pid, ProcessState want) {
  ProcessState s = local_process_state(pid);
  for (int i = 0; i < 200 && s != want; ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
    s = local_process_state(pid);
  }
  return s;
}

TEST(LocalProcess, RunningStoppedZombieAndReaped) {
  EXPECT_EQ(local_process_state(::getpid()), ProcessState::running);
  EXPECT_FALSE(this_host().empty());

  const pid_t child = sleeping_child();
  ASSERT_GT(child, 0);
  EXPECT_EQ(settled_state(child, ProcessState::running), ProcessState::running);
  ASSERT_EQ(::kill(child, SIGSTOP), 0);
  EXPECT_EQ(settled_state(child, ProcessState::stopped), ProcessState::stopped);
  ASSERT_EQ(::kill(child, SIGKILL), 0);
  EXPECT_EQ(settled_state(child, ProcessState::gone), ProcessState::gone);  // a zombie
  int status = 0;
  ASSERT_EQ(::waitpid(child, &status, 0), child);
  EXPECT_EQ(local_process_state(child), ProcessState::gone);
  EXPECT_EQ(local_process_state(0), ProcessState::gone);
}

}  // namespace
}  // namespace coflux::runtime
