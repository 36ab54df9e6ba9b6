// fluid_step_bench: cells per second of one vans fluid step (advection, viscosity, gravity, and
// the pressure solve to a relative residual of 1e-8) on ~50,000 and ~400,000 cells, with the
// reference pressure path (CG + incomplete Cholesky) and the fast one (CG + multigrid V-cycle).
//
// The flow: water in a box with an inlet below and an outlet above, started from a swirling
// field that is far from divergence-free, so every step's projection has real work to do.
//
//   build/bin/fluid_step_bench            # both sizes, both solvers
//   build/bin/fluid_step_bench --steps 5  # median over more steps
#include <spdlog/spdlog.h>
#include <time.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "common/scene.hpp"
#include "fluid_node/solver/models/vans/vans_solver.hpp"

namespace {

coflux::scene::Scene box(int nx, int ny, int nz, const std::string& solver) {
  const std::string text =
      "[scene]\nname = \"fluid_step_bench\"\nduration = 1.0\n"
      "[domain]\nlo = [0.0, 0.0, 0.0]\nhi = [" +
      std::to_string(0.002 * nx) + ", " + std::to_string(0.002 * ny) + ", " +
      std::to_string(0.002 * nz) + "]\ncells = [" + std::to_string(nx) + ", " + std::to_string(ny) +
      ", " + std::to_string(nz) +
      "]\n[coupling]\ninterval = 1e-3\n"
      "[fluid]\nmodel = \"vans\"\ndensity = 1000.0\nviscosity = 1e-3\n"
      "effects = [\"advection\", \"viscosity\", \"gravity\"]\n"
      "boundary_z_lo = \"inlet\"\nboundary_z_hi = \"outlet\"\ninlet_velocity = 0.02\n"
      "pressure_tolerance = 1e-8\npressure_solver = \"" +
      solver + "\"\n";
  return coflux::scene::Scene::load_text(text, "fluid_step_bench.toml");
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"cells per second of one vans fluid step"};
  int steps = 3;
  app.add_option("--steps", steps, "timed steps per case (median reported)")
      ->check(CLI::PositiveNumber);
  CLI11_PARSE(app, argc, argv);
  spdlog::set_level(spdlog::level::warn);

  struct Case {
    int nx, ny, nz;
  };
  // Wall time and the thread's CPU time: on a shared machine the CPU time is what the step cost.
  std::printf("%10s %10s %10s %10s %14s %10s %12s\n", "cells", "solver", "step_s", "cpu_s",
              "cells_per_cpu_s", "press_cpu_s", "iterations");
  for (const Case c : {Case{40, 40, 32}, Case{80, 80, 64}}) {
    for (const std::string solver : {"cg", "multigrid"}) {
      coflux::fluid::vans::VansSolver s(box(c.nx, c.ny, c.nz, solver));
      const double lx = 0.002 * c.nx, lz = 0.002 * c.nz, pi = 3.141592653589793;
      s.set_velocity([&](const Eigen::Vector3d& x) {
        return Eigen::Vector3d(
            0.02 * std::sin(2 * pi * x.z() / lz), 0.02 * std::cos(2 * pi * x.x() / lx),
            0.02 + 0.01 * std::sin(2 * pi * x.x() / lx) * std::sin(2 * pi * x.y() / lx));
      });
      const double dt = 0.02;  // advective CFL ~ 0.3 on 2 mm cells
      s.step(dt);              // the first step also sets up the matrix and its preconditioner
      std::vector<double> times, cpu;
      auto thread_cpu = [] {
        timespec t{};
        clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
        return double(t.tv_sec) + 1e-9 * double(t.tv_nsec);
      };
      const auto c0 = s.report()["counters"];
      const uint64_t it0 = c0["pressure_iterations"].get<uint64_t>();
      const double p0 = c0["pressure_cpu_s"].get<double>();
      for (int i = 0; i < steps; ++i) {
        const auto t0 = std::chrono::steady_clock::now();
        const double k0 = thread_cpu();
        s.step(dt);
        cpu.push_back(thread_cpu() - k0);
        times.push_back(
            std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
      }
      const auto c1 = s.report()["counters"];
      const uint64_t it1 = c1["pressure_iterations"].get<uint64_t>();
      const double p1 = c1["pressure_cpu_s"].get<double>();
      std::sort(times.begin(), times.end());
      std::sort(cpu.begin(), cpu.end());
      const double median = times[times.size() / 2], median_cpu = cpu[cpu.size() / 2];
      const double cells = double(c.nx) * c.ny * c.nz;
      std::printf("%10.0f %10s %10.4f %10.4f %14.4g %10.4f %12.1f\n", cells, solver.c_str(), median,
                  median_cpu, cells / median_cpu, (p1 - p0) / steps, double(it1 - it0) / steps);
    }
  }
}
