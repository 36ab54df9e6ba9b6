#pragma once
// The output folder of one run (`coflux run --out DIR`): made if missing, refused with a reason
// when it cannot be (a file of that name, a parent that does not exist or is not writable), and
// locked for this run alone while the launcher lives, so that a second run into the same folder is
// refused before it touches the first's record (an flock on DIR/.coflux-run.lock, released by the
// kernel however the launcher ends). It also sets aside room for the run's summary on a disk that
// fills up during the run.
#include <string>

namespace coflux::launch {

class RunFolder {
 public:
  // Throws std::runtime_error naming the folder and what is wrong.
  explicit RunFolder(const std::string& path);
  ~RunFolder();
  RunFolder(const RunFolder&) = delete;
  RunFolder& operator=(const RunFolder&) = delete;

  const std::string& path() const { return path_; }
  // Space set aside in the folder when it was locked (DIR/.coflux-reserve), given back when the
  // disk is full, so that the run's summary can still say why it failed.
  void release_reserve();

 private:
  std::string path_;
  int lock_fd_ = -1;
};

}  // namespace coflux::launch
