// NSCD's pour of 5,000 beads into the 42.3 mm column, stage by stage, with what its sweeps cost:
// the dense bed that forms is the hard case of the Gauss-Seidel solver (dem_node/solver/nscd.hpp),
// and this prints, every few coupling intervals, the sweeps per step, the last residual, the
// contacts, the unconverged steps so far, the kinetic energy and the wall time.
//   build/bin/nscd_pour_bench --first-until 0.1 --first-set contacts.nscd_max_sweeps=60
//                             --then-set contacts.nscd_solver=gauss_seidel --until 0.11
#include <CLI/CLI.hpp>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "common/scene.hpp"
#include "common/scene_grid.hpp"
#include "common/state_block.hpp"
#include "dem_node/solver/dem_solver.hpp"
#include "dem_node/solver/nscd.hpp"
#include "tests/dem/pour_column_scene.hpp"
using namespace coflux;

// The deepest overlap of two beads (all pairs: only at printing).
double deepest_overlap(const dem::Particles& p) {
  double o = 0;
  for (size_t i = 0; i < p.size(); ++i)
    for (size_t j = i + 1; j < p.size(); ++j) {
      const double dx = p.x[j] - p.x[i], dy = p.y[j] - p.y[i], dz = p.z[j] - p.z[i],
                   r = 0.5 * (p.diameter[i] + p.diameter[j]);
      if (dx * dx + dy * dy + dz * dz < r * r)
        o = std::max(o, r - std::sqrt(dx * dx + dy * dy + dz * dz));
    }
  return o;
}

// The bead with the fastest point, |v| + r |w| (a bead may barely move and still spin).
size_t fastest(const dem::Particles& p) {
  size_t b = 0;
  double top = -1;
  for (size_t i = 0; i < p.size(); ++i) {
    const double q = std::hypot(p.vx[i], p.vy[i], p.vz[i]) +
                     0.5 * p.diameter[i] * std::hypot(p.wx[i], p.wy[i], p.wz[i]);
    if (q > top) top = q, b = i;
  }
  return b;
}

// Advances to T, printing every `every` coupling intervals.
void run(dem::DemSolver& d, double T, int every) {
  auto t0 = std::chrono::steady_clock::now();
  const dem::Particles start = d.particles();
  double moved = 0;  // the largest distance of any bead from where it was at the start
  uint64_t last = d.nscd()->counters_json()["sweeps_total"];
  uint64_t last_calls = d.nscd()->counters_json()["calls"];
  int k = 0;
  while (d.time() < T - 1e-9) {
    d.advance(1e-3);
    const dem::Particles& p = d.particles();
    for (size_t i = 0; i < p.size(); ++i)
      moved = std::max(moved,
                       std::hypot(p.x[i] - start.x[i], p.y[i] - start.y[i], p.z[i] - start.z[i]));
    if (++k % every) continue;
    const size_t f = fastest(p);
    auto j = d.nscd()->counters_json();
    const uint64_t tot = j["sweeps_total"], calls = j["calls"];
    double w = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    std::printf(
        "t %.3f wall %.1f sweeps/step %.1f last %d res %.2e contacts %lu unconv %lu KE %.3e "
        "vmax %.2e m/s moved %.2e m overlap %.2e m\n  fastest bead at (%.5f %.5f %.5f) m, %.2e m "
        "from the wall, v "
        "(%.2e %.2e %.2e) m/s, w (%.2e %.2e %.2e) 1/s\n",
        d.time(), w, double(tot - last) / double(calls - last_calls), d.nscd()->last_sweeps(),
        d.nscd()->last_residual(), (unsigned long)d.nscd()->touching(),
        (unsigned long)j["unconverged_steps"].get<uint64_t>(), d.kinetic_energy(),
        std::hypot(p.vx[f], p.vy[f], p.vz[f]), moved, deepest_overlap(p), p.x[f], p.y[f], p.z[f],
        0.02115 - std::hypot(p.x[f] - 0.02115, p.y[f] - 0.02115) - 0.5 * p.diameter[f], p.vx[f],
        p.vy[f], p.vz[f], p.wx[f], p.wy[f], p.wz[f]);
    std::fflush(stdout);
    last = tot;
    last_calls = calls;
  }
}
int main(int argc, char** argv) {
  CLI::App app{
      "NSCD's pour of 5,000 beads into the 42.3 mm column (tests/dem/pour_test.cpp's scene), in "
      "two stages: to --first-until, then on to --until. Prints the sweeps per step, residual, "
      "contacts, fastest bead, deepest overlap and wall time as it goes."};
  std::vector<std::string> both = {"contacts.model=nscd", "contacts.neighbour_skin=4e-4",
                                   "dem.substeps=5", "contacts.nscd_tolerance=1e-3",
                                   "contacts.nscd_bounce_speed=0.01"};
  std::vector<std::string> sets, first_sets, then_sets, last_sets;
  double first_until = 0.1, until = 0.12, last_until = 0;
  int every = 2;
  app.add_option("--set", sets, "scene overrides of both stages");
  app.add_option("--first-set", first_sets, "scene overrides of the first stage only");
  app.add_option("--then-set", then_sets, "scene overrides of the second stage only");
  app.add_option("--first-until", first_until, "end of the first stage, s")
      ->check(CLI::PositiveNumber);
  app.add_option("--until", until, "end of the second stage, s")->check(CLI::PositiveNumber);
  app.add_option("--last-set", last_sets, "scene overrides of a third stage only");
  app.add_option("--last-until", last_until, "end of a third stage, s (none unless given)");
  app.add_option("--every", every, "coupling intervals (1 ms) per printed line of the second stage")
      ->check(CLI::PositiveNumber);
  CLI11_PARSE(app, argc, argv);
  auto with = [&](std::vector<std::string> a, const std::vector<std::string>& b) {
    a.insert(a.end(), sets.begin(), sets.end());
    a.insert(a.end(), b.begin(), b.end());
    return a;
  };
  // A solver for the stage with these overrides, starting from the state `from` left (if any).
  auto stage = [&](const std::vector<std::string>& stage_sets, const dem::DemSolver* from) {
    const auto sc =
        scene::Scene::load_text(dem::test::pour_column(), "pour.toml", with(both, stage_sets));
    auto d = std::make_unique<dem::DemSolver>(sc, grid_from_scene(sc));
    if (from) {
      StateBlock st;
      from->save_state(st);
      d->load_state(st);
    }
    return d;
  };
  auto first = stage(first_sets, nullptr);
  run(*first, first_until, 10);
  auto second = stage(then_sets, first.get());
  std::printf("-- second stage\n");
  run(*second, until, every);
  if (last_until <= until) return 0;
  auto third = stage(last_sets, second.get());
  std::printf("-- third stage\n");
  run(*third, last_until, every);
}
