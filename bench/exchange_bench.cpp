// Benchmark (not a test): the time of one coupling exchange alone, both directions, publish to
// receive, as the nodes do it: FluidFields out, validated on arrival, ParticleFields back,
// validated on arrival. Two processes over Cyclone DDS on loopback; the "DEM" side is a forked
// child that answers each FluidFields of step k with a ParticleFields of step k.
//   build/bin/exchange_bench [--cells 8000,100000] [--exchanges 100]
// Prints, per grid size, the median, p10 and p90 of the round trip in milliseconds.
#include <sys/wait.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <thread>
#include <vector>

#include "msgs/bus.hpp"
#include "msgs/validate.hpp"
#include "runtime/node_options.hpp"

using namespace coflux::msgs;
using namespace std::chrono;

namespace {

constexpr uint64_t kGridHash = 0x1234;

FluidFields make_fluid(const std::string& run, uint32_t cells) {
  FluidFields f;
  f.header = {run, 0, 0.0, kGridHash, 1};
  f.cells = cells;
  f.density = 1000;
  f.viscosity = 1e-3;
  f.velocity.assign(3 * size_t(cells), 0.01);
  f.pressure_gradient.assign(3 * size_t(cells), -9810.0);
  return f;
}

ParticleFields make_particles(const std::string& run, uint32_t cells) {
  ParticleFields p;
  p.header = {run, 0, 0.0, kGridHash, 1};
  p.cells = cells;
  p.porosity.assign(cells, 0.6);
  p.solid_velocity.assign(3 * size_t(cells), 0.0);
  p.force_on_fluid.assign(3 * size_t(cells), 1e-5);
  p.beta.assign(cells, 100.0);
  return p;
}

int echo_side(const std::string& run, uint32_t cells, int exchanges) {
  Bus bus(run);
  Subscriber<FluidFields> in(bus);
  Publisher<ParticleFields> out(bus);
  ParticleFields p = make_particles(run, cells);
  for (int k = 0; k < exchanges; ++k) {
    bool got = false;
    const Expected e{run, uint64_t(k), kGridHash, cells, {}, {}};
    if (!wait_until(bus, seconds(60), [&] {
          for (auto& s : in.take())
            if (s.valid && check(s.data, e).empty()) got = true;
          return got;
        }))
      return 1;
    p.header.step = uint64_t(k);
    out.write(p);
  }
  // Stay until the other side has read the last answer.
  std::this_thread::sleep_for(milliseconds(500));
  return 0;
}

std::vector<double> fluid_side(const std::string& run, uint32_t cells, int exchanges) {
  Bus bus(run);
  Publisher<FluidFields> out(bus);
  Subscriber<ParticleFields> in(bus);
  if (!wait_until(bus, seconds(30),
                  [&] { return out.matched_readers() >= 1 && in.matched_writers() >= 1; }))
    throw std::runtime_error("the echo side did not match");
  FluidFields f = make_fluid(run, cells);
  std::vector<double> ms;
  for (int k = 0; k < exchanges; ++k) {
    f.header.step = uint64_t(k);
    const Expected e{run, uint64_t(k), kGridHash, cells, {}, {}};
    const auto t0 = steady_clock::now();
    out.write(f);
    bool got = false;
    if (!wait_until(bus, seconds(60), [&] {
          for (auto& s : in.take())
            if (s.valid && check(s.data, e).empty()) got = true;
          return got;
        }))
      throw std::runtime_error("no answer for exchange " + std::to_string(k));
    ms.push_back(duration<double, std::milli>(steady_clock::now() - t0).count());
  }
  return ms;
}

double pct(std::vector<double> v, double q) {
  std::sort(v.begin(), v.end());
  return v[size_t(q * double(v.size() - 1) + 0.5)];
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "Round-trip time of one coupling exchange over DDS (FluidFields out, ParticleFields back)"};
  std::vector<uint32_t> sizes{8000, 100000};
  int exchanges = 100;
  app.add_option("--cells", sizes, "Grid sizes in cells")->delimiter(',');
  app.add_option("--exchanges", exchanges, "Exchanges per size (after 5 warm-up ones)")
      ->check(CLI::Range(10, 100000));
  CLI11_PARSE(app, argc, argv);
  if (!std::getenv("CYCLONEDDS_URI")) {
    std::fprintf(stderr,
                 "set CYCLONEDDS_URI=file://.../launch/cyclonedds-loopback.xml (loopback only)\n");
    return 2;
  }
  coflux::runtime::tune_allocator_for_large_samples();
  std::printf("%-10s %-12s %-10s %-10s %-10s %-10s\n", "cells", "payload_MB", "median_ms", "p10_ms",
              "p90_ms", "exchanges");
  for (uint32_t cells : sizes) {
    const std::string run =
        "bench-exchange-" + std::to_string(::getpid()) + "-" + std::to_string(cells);
    const int total = exchanges + 5;
    const pid_t child = ::fork();
    if (child == 0) ::_exit(echo_side(run, cells, total));
    auto ms = fluid_side(run, cells, total);
    int status = 0;
    ::waitpid(child, &status, 0);
    ms.erase(ms.begin(), ms.begin() + 5);
    const double mb = (6.0 + 8.0) * 8.0 * cells / 1e6;
    std::printf("%-10u %-12.2f %-10.3f %-10.3f %-10.3f %-10d\n", cells, mb, pct(ms, 0.5),
                pct(ms, 0.1), pct(ms, 0.9), int(ms.size()));
  }
  return 0;
}
