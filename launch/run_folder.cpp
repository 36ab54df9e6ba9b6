#include "launch/run_folder.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <stdexcept>

namespace coflux::launch {
namespace fs = std::filesystem;

namespace {
constexpr off_t kReserveBytes = 1 << 20;
}  // namespace

RunFolder::RunFolder(const std::string& path) : path_(path) {
  std::error_code ec;
  if (fs::exists(path, ec) && !fs::is_directory(path, ec))
    throw std::runtime_error("--out " + path +
                             " is a file, not a folder: give a folder for the run");
  fs::create_directories(path, ec);
  if (ec) throw std::runtime_error("cannot make the run's folder " + path + ": " + ec.message());
  const std::string lock = (fs::path(path) / ".coflux-run.lock").string();
  lock_fd_ = ::open(lock.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (lock_fd_ < 0)
    throw std::runtime_error("cannot write in the run's folder " + path + ": " +
                             std::strerror(errno));
  if (::flock(lock_fd_, LOCK_EX | LOCK_NB) != 0) {
    char pid[32] = {};
    const ssize_t n = ::pread(lock_fd_, pid, sizeof pid - 1, 0);
    ::close(lock_fd_);
    lock_fd_ = -1;
    throw std::runtime_error(path + " is the folder of a run still going (launcher pid " +
                             std::string(pid, n > 0 ? size_t(n) : 0) +
                             "): give this run another --out");
  }
  const std::string me = std::to_string(::getpid());
  if (::ftruncate(lock_fd_, 0) != 0 || ::pwrite(lock_fd_, me.data(), me.size(), 0) < 0) {
    // The lock holds without the pid; the pid is only for the message above.
  }
  // Blocks that are the folder's whatever fills the disk later (the summary needs a few KiB; the
  // rest is margin for its copy beside it before the rename).
  const std::string reserve = (fs::path(path) / ".coflux-reserve").string();
  const int fd = ::open(reserve.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0 || ::posix_fallocate(fd, 0, kReserveBytes) != 0) {
    if (fd >= 0) ::close(fd);
    ::unlink(reserve.c_str());
    throw std::runtime_error("no room in the run's folder " + path +
                             " (not even 1 MiB for its summary): the disk is full");
  }
  ::close(fd);
}

void RunFolder::release_reserve() {
  std::error_code ec;
  fs::remove(fs::path(path_) / ".coflux-reserve", ec);
}

RunFolder::~RunFolder() {
  release_reserve();
  if (lock_fd_ >= 0) ::close(lock_fd_);  // releases the lock
}

}  // namespace coflux::launch
