// sphere_drag_bench: the vans solver alone (no DDS, no other node) on a sphere_drag scene, to see
// the drag settle and what a variant costs. Prints t, C_D and its change per d/U; stops at
// scene.duration or once C_D changed by less than --settle (relative) over the last 2 d/U.
//   build/bin/sphere_drag_bench launch/scenes/sphere_drag.toml --set fluid.inlet_velocity=0.1 ...
// The last line: "result re=.. cd=.. force=.. t=.. wall_s=.. cells=.. substeps=..".
#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <deque>

#include "common/scene.hpp"
#include "fluid_node/solver/models/vans/vans_solver.hpp"

namespace {

struct Settled {
  double cd = 0.0, force = 0.0, re = 0.0, t = 0.0;
  unsigned long long substeps = 0;
};

// Advances until scene.duration or until C_D changed by less than `settle` over the last 2 d/U.
Settled settle_drag(coflux::fluid::vans::VansSolver& solver, const coflux::scene::Scene& s,
                    double settle, double wall0) {
  const double dt = s.get_double("coupling.interval"), end = s.get_double("scene.duration");
  const double d = s.get_double("fluid.sphere_diameter"), u = s.get_double("fluid.inlet_velocity");
  const double d_over_u = d / u;
  const auto t0 = std::chrono::steady_clock::now();
  std::deque<std::pair<double, double>> history;  // (t, C_D)
  Settled r;
  double next_print = 0.0;
  nlohmann::json m;
  while (r.t < end * (1 - 1e-12)) {
    solver.advance(dt, {}, Eigen::Vector3d::Zero());
    r.t += dt;
    m = solver.report()["metrics"];
    r.cd = m["drag_coefficient"].get<double>();
    history.emplace_back(r.t, r.cd);
    while (history.front().first < r.t - 2 * d_over_u) history.pop_front();
    const double change = std::abs(r.cd - history.front().second) / std::abs(r.cd);
    if (r.t >= next_print) {
      std::printf(
          "t=%.4f (%.1f d/U) cd=%.5f change/2dU=%.2e wall=%.1f s\n", r.t, r.t / d_over_u, r.cd,
          change,
          wall0 + std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
      std::fflush(stdout);
      next_print += d_over_u;
    }
    if (r.t > 6 * d_over_u && change < settle) break;
  }
  r.force = m["drag_force"].get<double>();
  r.re = m["reynolds"].get<double>();
  r.substeps = solver.substeps();
  return r;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"drag of the immersed sphere of a sphere_drag scene, vans alone"};
  std::string file;
  std::vector<std::string> sets;
  double settle = 1e-3;
  bool coarse_first = false;
  app.add_option("scene", file, "scene file")->required();
  app.add_option("--set", sets, "key=value override");
  app.add_option("--settle", settle, "stop when C_D changes by less than this over 2 d/U");
  app.add_flag("--coarse-first", coarse_first,
               "settle on half the cells per axis first and start from that flow (the wall time "
               "counts both)");
  CLI11_PARSE(app, argc, argv);
  spdlog::set_level(spdlog::level::warn);
  try {
    const auto s = coflux::scene::Scene::load_file(file, sets);
    const auto t0 = std::chrono::steady_clock::now();
    auto wall = [&] {
      return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    };
    coflux::fluid::vans::VansSolver solver(s);
    if (coarse_first) {
      // Half the cells per axis; on a stretched grid half the core's too, so that the coarse
      // stage has the same core at half its cells per diameter.
      auto half = [](const std::array<int64_t, 3>& n) {
        return "[" + std::to_string(n[0] / 2) + "," + std::to_string(n[1] / 2) + "," +
               std::to_string(n[2] / 2) + "]";
      };
      auto coarse_sets = sets;
      coarse_sets.push_back("domain.cells=" + half(s.get_int3("domain.cells")));
      if (s.has("domain.core_cells"))
        coarse_sets.push_back("domain.core_cells=" + half(s.get_int3("domain.core_cells")));
      const auto sc = coflux::scene::Scene::load_file(file, coarse_sets);
      coflux::fluid::vans::VansSolver coarse(sc);
      const auto& cm = coarse.state().mac;
      std::printf("coarse stage on %d x %d x %d cells\n", cm.n[0], cm.n[1], cm.n[2]);
      const Settled c = settle_drag(coarse, sc, settle, 0.0);
      std::printf("coarse result cd=%.6g t=%.4g wall_s=%.1f\n", c.cd, c.t, wall());
      // Trilinear interpolation between the coarse cell centres (uniform or stretched), clamped
      // at the boundaries.
      std::vector<double> u, gp;
      coarse.fields(u, gp);
      const Eigen::Vector3d lo = sc.get_vec3("domain.lo");
      solver.set_velocity([&](const Eigen::Vector3d& x) {
        int i0[3];
        double w[3];
        for (int a = 0; a < 3; ++a) {
          const auto& xc = cm.centre_x[size_t(a)];
          const double q = x[a] - lo[a];
          const int n = cm.n[a];
          const int hi = int(std::upper_bound(xc.begin(), xc.end(), q) - xc.begin());
          i0[a] = std::clamp(hi - 1, 0, std::max(0, n - 2));
          w[a] = n > 1 ? std::clamp(
                             (q - xc[size_t(i0[a])]) / (xc[size_t(i0[a]) + 1] - xc[size_t(i0[a])]),
                             0.0, 1.0)
                       : 0.0;
        }
        Eigen::Vector3d v = Eigen::Vector3d::Zero();
        for (int c = 0; c < 8; ++c) {
          int id[3];
          double wt = 1.0;
          for (int a = 0; a < 3; ++a) {
            const int bit = (c >> a) & 1;
            id[a] = std::min(i0[a] + bit, cm.n[a] - 1);
            wt *= bit ? w[a] : 1.0 - w[a];
          }
          const size_t cell = cm.cell(id[0], id[1], id[2]);
          for (int a = 0; a < 3; ++a) v[a] += wt * u[3 * cell + a];
        }
        return v;
      });
    }
    const Settled r = settle_drag(solver, s, settle, wall());
    const auto counters = solver.report()["counters"];
    std::printf("pressure solve: %.1f CPU s, %llu iterations; implicit sweeps %llu\n",
                counters["pressure_cpu_s"].get<double>(),
                counters["pressure_iterations"].get<unsigned long long>(),
                counters["implicit_sweeps"].get<unsigned long long>());
    std::printf("result re=%.4g cd=%.6g force=%.6g t=%.4g wall_s=%.1f cells=%zu substeps=%llu\n",
                r.re, r.cd, r.force, r.t, wall(), solver.state().eps.size(), r.substeps);
  } catch (const std::exception& e) {  // a bad scene or override: its message names the key
    std::fprintf(stderr, "sphere_drag_bench: %s\n", e.what());
    return 1;
  }
}
