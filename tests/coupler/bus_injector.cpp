// bus_injector: a test program that joins a run's bus as an intruder and, at each of the first
// --count coupling steps, publishes one malformed FluidFields and one malformed ParticleFields for
// that step: of the wrong length, with a NaN, of a stale step or of a foreign run id (in turn).
// The nodes must refuse every one, say why, and go on with the real samples (faults_test).
//   bus_injector --run-id RUN --scene SCENE.toml [--count N]
#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <thread>

#include "common/exchanged_fields.hpp"
#include "common/scene.hpp"
#include "common/scene_grid.hpp"
#include "msgs/bus.hpp"

using namespace coflux;

namespace {

enum Fault { wrong_length = 0, not_finite = 1, stale = 2, foreign = 3 };
const char* fault_name(int f) {
  static const char* names[] = {"wrong_length", "nan", "stale", "foreign"};
  return names[f];
}

template <class T>
void spoil(T& m, Fault f, std::vector<double>& first_array, const std::string& run_id, uint64_t k) {
  m.header.run_id = run_id;
  m.header.step = k;
  switch (f) {
    case wrong_length:
      first_array.resize(3);
      break;
    case not_finite:
      first_array[first_array.size() / 2] = std::numeric_limits<double>::quiet_NaN();
      break;
    case stale:
      m.header.step = k - 1;
      break;
    case foreign:
      m.header.run_id = "intruder-run";
      break;
  }
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Publishes malformed coupling samples into a run (a fault-injection test program)"};
  std::string run_id, scene_file;
  int count = 40;
  app.add_option("--run-id", run_id)->required();
  app.add_option("--scene", scene_file)->required();
  app.add_option("--count", count);
  CLI11_PARSE(app, argc, argv);
  const auto scene = scene::Scene::load_file(scene_file);
  const Grid grid = grid_from_scene(scene);
  const uint32_t cells = uint32_t(grid.cells());

  msgs::Bus bus(run_id);
  msgs::Subscriber<msgs::StepCommand> commands(bus);
  msgs::Publisher<msgs::FluidFields> fluid_out(bus);
  msgs::Publisher<msgs::ParticleFields> particles_out(bus);

  // A volatile writer's samples reach only the readers it has matched by then: inject only once
  // both writers have matched readers and their counts held for 0.3 s (the nodes' readers and
  // any other). Before, a first injection could go out ahead of discovery and be lost.
  const auto start = std::chrono::steady_clock::now();
  auto counts = [&] {
    return std::pair{fluid_out.matched_readers(), particles_out.matched_readers()};
  };
  auto seen = counts();
  auto steady_since = std::chrono::steady_clock::now();
  while (std::chrono::steady_clock::now() - start < std::chrono::seconds(20)) {
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
    const auto now = counts();
    if (now != seen) seen = now, steady_since = std::chrono::steady_clock::now();
    if (seen.first > 0 && seen.second > 0 &&
        std::chrono::steady_clock::now() - steady_since > std::chrono::milliseconds(300))
      break;
  }
  commands.take();  // the steps released while waiting are past
  int sent = 0;
  while (sent < count && std::chrono::steady_clock::now() - start < std::chrono::seconds(60)) {
    bus.wait(std::chrono::milliseconds(100));
    for (auto& s : commands.take()) {
      if (!s.valid || s.data.command != msgs::Command::advance || s.data.header.step == 0) continue;
      const uint64_t k = s.data.header.step;
      const Fault f = Fault(sent % 4);
      msgs::FluidFields ff;
      ff.header = {run_id, k, s.data.header.time, grid.hash(), scene.hash()};
      ff.cells = cells;
      ff.density = 1000.0;
      ff.viscosity = 1e-3;
      // A fluid rushing upward at 10 m/s: a DEM that used it would not settle as it should.
      ff.velocity.assign(3 * cells, 10.0);
      // The optional arrays as the scene's exchange carries them, so that the spoiled one is the
      // sample's only defect.
      const ExchangedFields x = exchanged_fields(scene);
      if (x.pressure_gradient) ff.pressure_gradient.assign(3 * cells, 0.0);
      spoil(ff, f, ff.velocity, run_id, k);
      fluid_out.write(ff);

      msgs::ParticleFields pf;
      pf.header = {run_id, k, s.data.header.time, grid.hash(), scene.hash()};
      pf.cells = cells;
      pf.porosity.assign(cells, 0.5);
      if (x.implicit_drag) pf.solid_velocity.assign(3 * cells, 0.0);
      pf.force_on_fluid.assign(3 * cells, 1.0);
      if (x.implicit_drag) pf.beta.assign(cells, 0.0);
      spoil(pf, f, pf.porosity, run_id, k);
      particles_out.write(pf);
      std::printf("injected %s at step %llu\n", fault_name(f), (unsigned long long)k);
      std::fflush(stdout);
      if (++sent >= count) break;
    }
  }
  return sent >= count ? 0 : 1;
}
