#include "saturne_node/solver/saturne_link.hpp"

#include <fcntl.h>
#include <poll.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <stdexcept>
#include <thread>

namespace coflux::saturne {
namespace {

// coflux_link.c's tags and header.
constexpr uint32_t kHello = 0x4f4c4548, kFields = 0x53444c46, kStep = 0x50455453;
struct Header {
  uint32_t tag, pad;
  uint64_t a;
  double b, c;
};

void make_fifo(const std::string& path) {
  ::unlink(path.c_str());
  if (::mkfifo(path.c_str(), 0600) != 0)
    throw std::runtime_error("cannot make the FIFO " + path + ": " + std::strerror(errno));
}

}  // namespace

SaturneLink::SaturneLink(const std::string& dir, std::function<bool()> alive, std::string what)
    : dir_(dir), what_(std::move(what)), alive_(std::move(alive)) {
  make_fifo(dir_ + "/to_saturne");
  make_fifo(dir_ + "/from_saturne");
  // Ours first, non-blocking: the read end opens at once; the write end once code_Saturne reads.
  from_ = ::open((dir_ + "/from_saturne").c_str(), O_RDONLY | O_NONBLOCK);
  if (from_ < 0) throw std::runtime_error("cannot open " + dir_ + "/from_saturne");
}

SaturneLink::~SaturneLink() {
  if (to_ >= 0) ::close(to_);
  if (from_ >= 0) ::close(from_);
}

std::pair<uint64_t, int> SaturneLink::connect(std::chrono::milliseconds timeout) {
  const auto end = std::chrono::steady_clock::now() + timeout;
  while (to_ < 0) {
    to_ = ::open((dir_ + "/to_saturne").c_str(), O_WRONLY | O_NONBLOCK);
    if (to_ >= 0) break;
    if (errno != ENXIO)
      throw std::runtime_error("cannot open " + dir_ + "/to_saturne: " + std::strerror(errno));
    if (!alive_()) throw std::runtime_error(what_ + " ended before it opened the link");
    if (std::chrono::steady_clock::now() > end)
      throw std::runtime_error(what_ + " did not open the link within " +
                               std::to_string(timeout.count() / 1000) + " s");
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  ::fcntl(to_, F_SETFL, ::fcntl(to_, F_GETFL) & ~O_NONBLOCK);
  Header h{};
  read_all(&h, sizeof h,
           std::chrono::duration_cast<std::chrono::milliseconds>(end -
                                                                 std::chrono::steady_clock::now()));
  if (h.tag != kHello) throw std::runtime_error(what_ + " greeted with an unknown message");
  return {h.a, int(h.b)};
}

void SaturneLink::read_all(void* p, size_t n, std::chrono::milliseconds timeout) {
  auto* c = static_cast<char*>(p);
  const auto end = std::chrono::steady_clock::now() + timeout;
  while (n > 0) {
    pollfd pf{from_, POLLIN, 0};
    const int r = ::poll(&pf, 1, 200);
    if (r < 0 && errno == EINTR) continue;
    if (r == 0) {
      if (!alive_()) throw std::runtime_error(what_ + " ended in the middle of a step");
      if (std::chrono::steady_clock::now() > end)
        throw std::runtime_error(what_ + " sent nothing within " +
                                 std::to_string(timeout.count() / 1000) +
                                 " s (coupling.step_deadline)");
      continue;
    }
    const ssize_t got = ::read(from_, c, n);
    if (got < 0 && (errno == EAGAIN || errno == EINTR)) continue;
    if (got == 0) {
      // No writer (yet, or any more): code_Saturne has not opened its end, or closed it.
      if (!alive_()) throw std::runtime_error(what_ + " ended in the middle of a step");
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
      if (std::chrono::steady_clock::now() > end)
        throw std::runtime_error(what_ + " closed the link");
      continue;
    }
    if (got < 0) throw std::runtime_error("reading the link: " + std::string(std::strerror(errno)));
    c += got;
    n -= size_t(got);
  }
}

void SaturneLink::write_all(const void* p, size_t n) {
  const auto* c = static_cast<const char*>(p);
  while (n > 0) {
    const ssize_t w = ::write(to_, c, n);
    if (w < 0 && errno == EINTR) continue;
    if (w <= 0) throw std::runtime_error(what_ + " closed the link (" + std::strerror(errno) + ")");
    c += w;
    n -= size_t(w);
  }
}

void SaturneLink::read_fields(SaturneFields& f, size_t cells, std::chrono::milliseconds timeout) {
  Header h{};
  read_all(&h, sizeof h, timeout);
  if (h.tag != kFields) throw std::runtime_error(what_ + " sent an unknown message for its fields");
  f.time_step = h.a;
  f.time = h.b;
  f.velocity.resize(3 * cells);
  f.gradient.resize(3 * cells);
  f.pressure.resize(cells);
  read_all(f.velocity.data(), 3 * cells * sizeof(double), timeout);
  read_all(f.gradient.data(), 3 * cells * sizeof(double), timeout);
  read_all(f.pressure.data(), cells * sizeof(double), timeout);
  double imp[6];
  read_all(imp, sizeof imp, timeout);
  for (int d = 0; d < 3; ++d) {
    f.impulse[d] = imp[d];
    f.source_applied[d] = imp[3 + d];
  }
}

void SaturneLink::write_step(double dt, double inlet_velocity, const double source[3],
                             const std::vector<double>& porosity,
                             const std::vector<double>& force) {
  const Header h{kStep, 0, 0, dt, inlet_velocity};
  write_all(&h, sizeof h);
  write_all(source, 3 * sizeof(double));
  write_all(porosity.data(), porosity.size() * sizeof(double));
  write_all(force.data(), force.size() * sizeof(double));
}

}  // namespace coflux::saturne
