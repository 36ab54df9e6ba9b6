// The settled 20,000-bead bed of the 42.3 mm column (the benchmark against LIGGGHTS,
// bench-results/dem_vs_liggghts.txt): glass beads d = 2 mm, rho = 2442 kg/m^3, Hertz-Mindlin with E
// = 5e6 Pa and nu = 0.25, e = 0.9, mu = 0.3 (particle-particle and particle-wall), the column's
// cylinder wall and floor, gravity, no fluid, step 2e-5 s. The dem_node library alone (no DDS), on
// OMP_NUM_THREADS threads.
//
//   dem_settled_bed_bench settle --out bed.csv          # pour 20,000 beads and let them settle
//   dem_settled_bed_bench run --bed bed.csv --steps 10000
//   dem_settled_bed_bench run --bed bed.csv --steps 50000                          # 1 s, soft
//   dem_settled_bed_bench run --bed bed.csv --model nscd --step 1e-3 --steps 1000  # 1 s, hard
//
// `settle` pours the beads at random into the column (particles.init = "pour") and lets them fall
// with a low restitution (0.3: the bounces die out sooner, and a bed at rest does not remember how
// it was damped on the way), then writes x,y,z,vx,vy,vz per bead. `run` starts from that file
// with the benchmark's contact parameters and prints the particle-steps per second of the time
// loop (from the first step, so the first neighbour search is timed too), as
// bench/dem_vs_liggghts.sh reads it, and how far the bed moved, which shows it was settled.
#include <omp.h>

#include <CLI/CLI.hpp>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "common/scene.hpp"
#include "common/scene_grid.hpp"
#include "dem_node/solver/dem_solver.hpp"

namespace {

constexpr double kRadius =
    0.02115;  // the 42.3 mm column, axis at x = y = 0 (as in the LIGGGHTS input)
constexpr double kStep = 2e-5;
constexpr int kSubsteps = 50;  // steps per advance() call

std::string scene_text(double height, const std::string& particles, const std::string& contacts,
                       const std::string& model = "hertz_mindlin", int substeps = kSubsteps) {
  std::ostringstream t;
  t.precision(10);
  t << "[scene]\nname = \"dem_settled_bed_bench\"\nduration = 1.0\n[domain]\nlo = [" << -kRadius
    << ", " << -kRadius << ", 0.0]\nhi = [" << kRadius << ", " << kRadius << ", " << height
    << "]\ncells = [4, 4, 8]\n[coupling]\ninterval = " << kSubsteps * kStep
    << "\n[fluid]\ndensity = 1000.0\nviscosity = 1.0e-3\n[particles]\ndiameter = 2.0e-3\ndensity = "
       "2442.0\n"
    << particles << "\n[dem]\nsubsteps = " << substeps
    << "\neffects = [\"gravity\"]\n[contacts]\nmodel = \"" << model
    << "\"\nyoungs_modulus = "
       "5.0e6\npoisson_ratio = 0.25\nfriction = 0.3\nwall_friction = 0.3\nneighbour_skin = 2.0e-4\n"
    << contacts
    << "\n[walls]\nplanes = [\"z_lo\"]\ncylinder_axis = [0.0, 0.0]\ncylinder_radius = " << kRadius
    << "\n";
  return t.str();
}

double max_speed(const coflux::dem::Particles& p) {
  double v2 = 0;
  for (size_t i = 0; i < p.size(); ++i)
    v2 = std::max(v2, p.vx[i] * p.vx[i] + p.vy[i] * p.vy[i] + p.vz[i] * p.vz[i]);
  return std::sqrt(v2);
}

int settle(int n, double seconds, const std::string& out) {
  // A cloud at a quarter solid fraction (random addition fills that quickly) falls about as far
  // again as the settled bed is tall: impacts below 2 m/s.
  const double area = M_PI * kRadius * kRadius, vol = M_PI * 8e-9 / 6.0;
  const double pour_top = n * vol / (0.25 * area);
  std::ostringstream part;
  part << "init = \"pour\"\ncount = " << n << "\npour_lo = [" << -kRadius << ", " << -kRadius
       << ", 0.0]\npour_hi = [" << kRadius << ", " << kRadius << ", " << pour_top << "]";
  const auto s = coflux::scene::Scene::load_text(
      scene_text(pour_top + 0.01, part.str(),
                 "restitution = 0.3\nwall_restitution = 0.3\nmax_impact_speed = 2.0"),
      "settle.toml");
  coflux::dem::DemSolver solver(s, coflux::grid_from_scene(s));
  const double interval = kSubsteps * kStep;
  const auto t0 = std::chrono::steady_clock::now();
  for (int k = 1; k * interval <= seconds + 1e-12; ++k) {
    solver.advance(interval);
    if (k % 50 == 0)
      std::printf("t %.3f s  kinetic energy %.3e J  max speed %.3e m/s\n", solver.time(),
                  solver.kinetic_energy(), max_speed(solver.particles()));
  }
  const auto& p = solver.particles();
  std::ofstream f(out);
  f << "# " << p.size() << " beads settled for " << seconds << " s (dem_settled_bed_bench)\n";
  char line[256];
  for (size_t i = 0; i < p.size(); ++i) {
    std::snprintf(line, sizeof line, "%.17g,%.17g,%.17g,%.17g,%.17g,%.17g\n", p.x[i], p.y[i],
                  p.z[i], p.vx[i], p.vy[i], p.vz[i]);
    f << line;
  }
  std::printf("settled %zu beads in %.1f s wall; wrote %s\n", p.size(),
              std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(),
              out.c_str());
  return f ? 0 : 1;
}

// `model` is hertz_mindlin (the benchmark) or nscd; `step` the DEM step, s.
int run(const std::string& bed, int steps, const std::string& model, double step) {
  const std::string path = std::filesystem::absolute(bed).string();
  std::ostringstream contacts;
  contacts.precision(10);
  // NSCD's step is limited by the skin only (2 h v below it): a bed at rest moves at most
  // 0.1 m/s (the settled bed's beads, far slower) and the skin is the benchmark's 0.2 mm.
  contacts << "restitution = 0.9\nwall_restitution = 0.9\nmax_impact_speed = "
           << (model == "nscd" ? 0.1 : 1.0);
  const int substeps = std::max(1, int(std::lround(kSubsteps * kStep / step)));
  const std::string text =
      scene_text(0.15, "init = \"file\"\nfile = \"" + path + "\"", contacts.str(), model, substeps);
  const auto s = coflux::scene::Scene::load_text(text, "run.toml");
  coflux::dem::DemSolver solver(s, coflux::grid_from_scene(s));
  const coflux::dem::Particles start = solver.particles();
  const double h = kSubsteps * kStep / substeps;
  const int calls = (steps + substeps - 1) / substeps;
  const auto t0 = std::chrono::steady_clock::now();
  for (int k = 0; k < calls; ++k) solver.advance(kSubsteps * kStep);
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const auto& p = solver.particles();
  double moved = 0;
  for (size_t i = 0; i < p.size(); ++i)
    moved =
        std::max(moved, std::hypot(p.x[i] - start.x[i], p.y[i] - start.y[i], p.z[i] - start.z[i]));
  const auto r = solver.report();
  std::printf(
      "coflux %s threads %d particles %zu step %.3g s steps %d simulated %.4g s wall %.3f s "
      "contacts %llu listed_pairs %llu rebuilds %llu max_displacement %.3e m particle_steps_per_s "
      "%.4e\n",
      model.c_str(), omp_get_max_threads(), p.size(), h, calls * substeps,
      calls * kSubsteps * kStep, wall,
      (unsigned long long)r["counters"]["contacts"].get<uint64_t>(),
      (unsigned long long)r["effects"]["contacts"]["listed_pairs"].get<uint64_t>(),
      (unsigned long long)r["counters"]["neighbour_rebuilds"].get<uint64_t>(), moved,
      double(p.size()) * calls * substeps / wall);
  if (model == "nscd")
    std::printf("nscd sweeps_total %llu unconverged_steps %llu\n",
                (unsigned long long)r["effects"]["nscd"]["sweeps_total"].get<uint64_t>(),
                (unsigned long long)r["effects"]["nscd"]["unconverged_steps"].get<uint64_t>());
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"the settled bed of the 42.3 mm column: settle it, or time it"};
  app.require_subcommand(1);
  int n = 20000, steps = 10000;
  double seconds = 0.8;
  std::string out = "bed.csv", bed = "bed.csv", model = "hertz_mindlin";
  double step = kStep;
  auto* s = app.add_subcommand("settle", "pour the beads, let them settle, write the bed as CSV");
  s->add_option("--n", n, "number of beads");
  s->add_option("--time", seconds, "settling time, s");
  s->add_option("--out", out, "CSV file to write");
  auto* r = app.add_subcommand("run", "time the benchmark steps on a settled bed");
  r->add_option("--bed", bed, "CSV file of the settled bed")->required();
  r->add_option("--steps", steps, "time steps");
  r->add_option("--model", model, "contact model: hertz_mindlin (the benchmark's) or nscd");
  r->add_option("--step", step, "DEM step, s (a divisor of 1e-3 s)");
  CLI11_PARSE(app, argc, argv);
  try {
    return s->parsed() ? settle(n, seconds, out) : run(bed, steps, model, step);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "dem_settled_bed_bench: %s\n", e.what());
    return 1;
  }
}
