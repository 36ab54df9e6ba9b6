// bus_injector: a test program that joins a run's bus as an intruder and, at each of the first
// --count coupling steps, publishes one malformed FluidFields and one malformed ParticleFields for
// that step: of the wrong length, with a NaN, of a stale step or of a foreign run id (in turn).
// The nodes must refuse every one, say why, and go on with the real samples (faults_test). It also
// reads what it can of the run (its scene, commands and fluid fields) and says so at the end: on a
// run with DDS Security it must reach nothing (docs/security.md).
//   bus_injector --run-id RUN --scene SCENE.toml [--count N] [--give-up-after S]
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
  double give_up_s = 60;
  app.add_option("--run-id", run_id)->required();
  app.add_option("--scene", scene_file)->required();
  app.add_option("--count", count);
  app.add_option("--give-up-after", give_up_s, "seconds to try for (default 60)");
  CLI11_PARSE(app, argc, argv);
  const auto scene = scene::Scene::load_file(scene_file);
  const Grid grid = grid_from_scene(scene);
  const uint32_t cells = uint32_t(grid.cells());

  msgs::Bus bus(run_id);
  msgs::Subscriber<msgs::StepCommand> commands(bus);
  // What an eavesdropper would read: the run's scene (kept for late joiners) and its fields.
  msgs::Subscriber<msgs::Scene> scenes(bus);
  msgs::Subscriber<msgs::FluidFields> fluid_in(bus);
  size_t commands_seen = 0, scenes_seen = 0, fields_seen = 0;
  auto read_all = [&] {
    scenes_seen += scenes.take().size();
    fields_seen += fluid_in.take().size();
  };
  const auto give_up = std::chrono::milliseconds(int64_t(1000 * give_up_s));
  msgs::Publisher<msgs::FluidFields> fluid_out(bus);
  msgs::Publisher<msgs::ParticleFields> particles_out(bus);

  // A volatile writer's samples reach only the readers it has matched by then: inject only once
  // both writers have matched readers and their counts held for 0.3 s (the nodes' readers and
  // any other). Before, a first injection could go out ahead of discovery and be lost.
  const auto start = std::chrono::steady_clock::now();
  // The FluidFields reader above is this program's own: its writer's other readers are the run's.
  auto counts = [&] {
    return std::pair{fluid_out.matched_readers() - 1, particles_out.matched_readers()};
  };
  auto seen = counts();
  auto steady_since = std::chrono::steady_clock::now();
  while (std::chrono::steady_clock::now() - start <
         std::min<std::chrono::milliseconds>(std::chrono::seconds(20), give_up)) {
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
    read_all();
    const auto now = counts();
    if (now != seen) seen = now, steady_since = std::chrono::steady_clock::now();
    if (seen.first > 0 && seen.second > 0 &&
        std::chrono::steady_clock::now() - steady_since > std::chrono::milliseconds(300))
      break;
  }
  commands_seen += commands.take().size();  // the steps released while waiting are past
  int sent = 0;
  while (sent < count && std::chrono::steady_clock::now() - start < give_up) {
    bus.wait(std::chrono::milliseconds(100));
    read_all();
    auto taken = commands.take();
    commands_seen += taken.size();
    for (auto& s : taken) {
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
  read_all();
  // What it reached, for the tests to hold against what a secured run must give away (nothing).
  std::printf(
      "intruder: matched readers %u %u, commands seen %zu, scenes seen %zu, fluid fields "
      "seen %zu, injected %d\n",
      unsigned(counts().first), unsigned(counts().second), commands_seen, scenes_seen, fields_seen,
      sent);
  return sent >= count ? 0 : 1;
}
