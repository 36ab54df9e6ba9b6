// DEM contact throughput: wall time per substep of the contact pipeline (neighbour list, pair and
// wall forces, integration) for N settling 2 mm beads in a walled box, on 1 and 2 threads.
// Prints one line per (N, threads): microseconds per substep, per particle-substep, contacts and
// neighbour rebuilds. The 20,000 case is the paper's 42.3 mm bed (docs/reference.md: about 20,100).
//
//   build/bin/dem_contacts_bench                  # N = 2000 and 20000, Hertz-Mindlin
//   build/bin/dem_contacts_bench --n 5000 --model linear_spring_dashpot --steps 400
#include <omp.h>

#include <CLI/CLI.hpp>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <random>
#include <sstream>

#include "common/scene.hpp"
#include "common/scene_grid.hpp"
#include "dem_node/solver/contacts.hpp"
#include "dem_node/solver/dem_solver.hpp"

namespace {

// Beads on a jittered cubic lattice of 1.999 mm pitch (about 1 micrometre overlaps, so each bead
// touches its six neighbours, as in a packed bed) filling a square box from the floor up.
std::string scene_text(int n, const std::string& model) {
  const int side = int(std::ceil(std::sqrt(n / 10.0)));  // about 10 layers
  const double pitch = 1.999e-3, width = side * pitch;
  const int layers = (n + side * side - 1) / (side * side);
  std::mt19937 rng(1);
  std::uniform_real_distribution<double> jitter(-2e-7, 2e-7);
  std::ostringstream t;
  t.precision(9);
  t << "[scene]\nname = \"dem_contacts_bench\"\nduration = 1.0\n[domain]\nlo = [0.0, 0.0, 0.0]\nhi "
       "= ["
    << width << ", " << width << ", " << (layers + 2) * pitch << "]\ncells = ["
    << std::max(1, int(width / 6e-3)) << ", " << std::max(1, int(width / 6e-3)) << ", "
    << std::max(1, int((layers + 2) * pitch / 6e-3))
    << "]\n[coupling]\ninterval = 1.0e-3\n[fluid]\ndensity = 1000.0\nviscosity = 1.0e-3\n"
    << "[particles]\ndiameter = 2.0e-3\ndensity = 2442.0\npositions = [";
  for (int i = 0; i < n; ++i) {
    const int a = i % side, b = (i / side) % side, c = i / (side * side);
    t << (i ? "," : "") << "[" << (a + 0.5) * pitch + jitter(rng) << ","
      << (b + 0.5) * pitch + jitter(rng) << "," << (c + 0.5) * pitch + jitter(rng) << "]";
  }
  t << "]\n[dem]\nsubsteps = 150\neffects = [\"gravity\"]\n[contacts]\nmodel = \"" << model
    << "\"\nmax_impact_speed = 0.5\n[walls]\nplanes = [\"x_lo\", \"x_hi\", \"y_lo\", \"y_hi\", "
       "\"z_lo\", \"z_hi\"]\n";
  return t.str();
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"DEM contact pipeline throughput"};
  std::vector<int> sizes{2000, 20000};
  std::string model = "hertz_mindlin";
  int intervals = 4;
  app.add_option("--n", sizes, "particle counts");
  app.add_option("--model", model, "contact model");
  app.add_option("--intervals", intervals,
                 "coupling intervals of 150 substeps to time (after one of warm-up)");
  CLI11_PARSE(app, argc, argv);

  std::printf("%-8s %-8s %14s %22s %10s %10s\n", "N", "threads", "us/substep",
              "ns/(particle substep)", "contacts", "rebuilds");
  for (int n : sizes)
    for (int threads : {1, 2}) {
      omp_set_num_threads(threads);
      const auto s =
          coflux::scene::Scene::load_text(scene_text(n, model), "dem_contacts_bench.toml");
      coflux::dem::DemSolver solver(s, coflux::grid_from_scene(s));
      solver.advance(1e-3);  // warm-up: first list, first touches
      const auto before = solver.report();
      const auto t0 = std::chrono::steady_clock::now();
      for (int k = 0; k < intervals; ++k) solver.advance(1e-3);
      const double wall =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      const auto after = solver.report();
      const double steps = double(intervals) * 150;
      std::printf("%-8d %-8d %14.1f %22.1f %10llu %10llu\n", n, threads, 1e6 * wall / steps,
                  1e9 * wall / (steps * n),
                  (unsigned long long)after["counters"]["contacts"].get<uint64_t>(),
                  (unsigned long long)(after["counters"]["neighbour_rebuilds"].get<uint64_t>() -
                                       before["counters"]["neighbour_rebuilds"].get<uint64_t>()));
    }
  return 0;
}
