#include "saturne_node/node/saturne_node.hpp"

#include <signal.h>
#include <spdlog/spdlog.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <limits>
#include <stdexcept>
#include <thread>

#include "common/scene_grid.hpp"
#include "fluid_node/solver/models/vans/boundaries.hpp"
#include "fluid_node/solver/pressure_drop_probe.hpp"
#include "participant/participant.hpp"
#include "runtime/child_process.hpp"
#include "saturne_node/solver/manometer.hpp"
#include "saturne_node/solver/saturne_case.hpp"
#include "saturne_node/solver/saturne_link.hpp"

namespace coflux::saturne {

namespace fs = std::filesystem;
using namespace std::chrono;

SaturneNode::SaturneNode(msgs::Bus& bus, const scene::Scene& scene,
                         runtime::CheckpointOptions checkpoints, SaturneOptions options)
    : bus_(bus),
      scene_(scene),
      checkpoints_(std::move(checkpoints)),
      options_(std::move(options)),
      grid_(grid_from_scene(scene)) {}

namespace {

// code_saturne's launcher and Open MPI as this side starts them: a user name (the launcher needs
// one), root allowed (containers), the link's folder, one OpenMP thread per rank.
runtime::SpawnOptions saturne_env(const SaturneCase& c, const std::string& log) {
  runtime::SpawnOptions o;
  o.env["USER"] = std::getenv("USER") ? std::getenv("USER") : "coflux";
  o.env["OMPI_ALLOW_RUN_AS_ROOT"] = "1";
  o.env["OMPI_ALLOW_RUN_AS_ROOT_CONFIRM"] = "1";
  o.env["OMP_NUM_THREADS"] = "1";
  o.env["COFLUX_SATURNE_LINK"] = c.link_dir;
  o.stdout_file = log;
  o.stderr_file = "=stdout";
  o.parent_death_signal = SIGKILL;
  return o;
}

// The solver's whole process group (mpiexec and its ranks) is ended with it.
void end_group(runtime::ChildProcess& p) {
  if (!p.running()) return;
  ::kill(-p.pid(), SIGTERM);
  if (!p.wait_for(seconds(5))) ::kill(-p.pid(), SIGKILL);
  p.wait_for(seconds(5));
}

}  // namespace

void SaturneNode::run() {
  if (!checkpoints_.resume.empty())
    throw std::runtime_error("the code_Saturne fluid side cannot resume from a checkpoint");
  const bool one_way = scene_.get_string("coupling.scheme") == "one_way";
  std::string root = options_.case_root;
  if (root.empty())
    root = checkpoints_.dir.empty()
               ? fs::absolute("saturne").string()
               : (fs::path(checkpoints_.dir).parent_path() / "saturne").string();
  const SaturneCase c = write_case(scene_, root, !one_way);
  const std::string cs = runtime::program_in_path("code_saturne");
  if (cs.empty())
    throw std::runtime_error(
        "code_saturne is not on PATH: install Debian's code-saturne "
        "(launch/setup.sh does)");

  // Compiles the user sources into the run's solver and reads the mesh.
  const auto t_prepare = steady_clock::now();
  {
    runtime::SpawnOptions o = saturne_env(c, root + "/prepare.log");
    o.cwd = c.case_dir;
    fs::remove_all(fs::path(c.case_dir) / "RESU" / "run");
    runtime::ChildProcess prep({cs, "run", "--id", "run", "--initialize"}, o);
    const auto code = prep.wait_for(seconds(900));
    if (!code || *code != 0)
      throw std::runtime_error("code_saturne could not compile or prepare the case " + c.case_dir +
                               ": see " + root + "/prepare.log and " + c.case_dir +
                               "/RESU/run/compile.log");
  }
  const std::string exec_dir = c.case_dir + "/RESU/run";
  if (!fs::exists(exec_dir + "/cs_solver"))
    throw std::runtime_error("code_saturne prepared no solver in " + exec_dir);
  spdlog::info("code_Saturne case in {} prepared in {:.1f} s", c.case_dir,
               duration<double>(steady_clock::now() - t_prepare).count());

  std::vector<std::string> argv;
  if (options_.ranks > 1) argv = runtime::local_mpirun(options_.ranks);
  argv.push_back((fs::path(exec_dir) / "cs_solver").string());
  if (options_.ranks > 1) argv.push_back("--mpi");
  runtime::SpawnOptions so = saturne_env(c, root + "/solver.log");
  so.cwd = exec_dir;
  std::unique_ptr<runtime::ChildProcess> solver;
  std::unique_ptr<SaturneLink> link;
  link = std::make_unique<SaturneLink>(
      c.link_dir, [&] { return solver && solver->running(); }, "code_Saturne");
  solver = std::make_unique<runtime::ChildProcess>(argv, so);
  struct Ender {
    std::unique_ptr<runtime::ChildProcess>& p;
    ~Ender() {
      if (p) end_group(*p);
    }
  } ender{solver};
  const auto [cells, ranks] = link->connect(seconds(300));
  if (cells != grid_.cells())
    throw std::runtime_error("code_Saturne has " + std::to_string(cells) +
                             " cells, the coupling grid " + std::to_string(grid_.cells()));
  spdlog::info("code_Saturne on {} rank(s), {} cells, {} scheme", ranks, cells,
               scene_.get_string("coupling.scheme"));

  participant::Participant<msgs::Role::fluid> p(bus_, scene_, {checkpoints_.dir});
  fluid::PressureDropProbe probe(scene_);
  const fluid::vans::Boundaries bc(scene_, grid_.n);
  p.initialize(0);

  const size_t nc = grid_.cells();
  const bool sends_gradient = p.exchanged().pressure_gradient;
  const std::vector<double> ones(nc, 1.0), zeros3(3 * nc, 0.0);
  SaturneFields f;
  msgs::FluidFields out;
  msgs::ParticleFields in;
  double solver_s = 0, wait_s = 0;
  const double rho = scene_.get_double("fluid.density"), mu = scene_.get_double("fluid.viscosity");

  auto publish = [&](uint64_t step, double time) {
    out.density = rho;
    out.viscosity = mu;
    out.velocity = f.velocity;
    if (sends_gradient)
      out.pressure_gradient = f.gradient;
    else
      out.pressure_gradient.clear();
    out.pressure_drop = std::numeric_limits<double>::quiet_NaN();
    if (probe.active()) {
      out.pressure_drop = manometer_pressure_drop(grid_, f.pressure);
      probe.sample(time, out.pressure_drop);
    }
    out.pressure.clear();
    p.send_consuming(step, time, out, [&](msgs::FluidFields& o) { o.pressure = f.pressure; });
  };

  const auto t_first = steady_clock::now();
  link->read_fields(f, nc, p.deadline());
  solver_s += duration<double>(steady_clock::now() - t_first).count();
  for (participant::Step s; p.advance(s);) {
    if (s.checkpoint) throw std::runtime_error("the code_Saturne fluid side writes no checkpoints");
    const auto tw = steady_clock::now();
    if (s.k == 0) publish(s.k, s.time);
    p.receive(s.k, in);
    const auto t0 = steady_clock::now();
    wait_s += duration<double>(t0 - tw).count();
    // one_way: the fluid sees no particle (docs/protocol.md); the fields are still awaited.
    const bool felt = !one_way;
    const std::vector<double>& eps = felt && !in.porosity.empty() ? in.porosity : ones;
    const std::vector<double>& force =
        felt && !in.force_on_fluid.empty() ? in.force_on_fluid : zeros3;
    const double source[3] = {felt ? s.momentum_source[0] : 0.0, felt ? s.momentum_source[1] : 0.0,
                              felt ? s.momentum_source[2] : 0.0};
    const double t_next = double(s.k + 1) * s.dt;
    link->write_step(s.dt, bc.inlet_velocity(t_next), source, eps, force);
    link->read_fields(f, nc, p.deadline());
    solver_s += duration<double>(steady_clock::now() - t0).count();
    publish(s.k + 1, t_next);
    p.set_solver_s(solver_s);
    p.complete(s.k, {{f.impulse[0], f.impulse[1], f.impulse[2]},
                     {0.0, 0.0, 0.0},
                     {f.source_applied[0], f.source_applied[1], f.source_applied[2]},
                     {0.0, 0.0, 0.0}});
  }
  nlohmann::json report = {{"metrics", nlohmann::json::object()}};
  probe.report(report["metrics"]);
  report["solver_s"] = solver_s;
  report["timing"] = {{"wait_s", wait_s}, {"ranks", ranks}};
  report["model"] = "code_saturne";
  p.finalize(std::move(report));
  // After its last step code_Saturne writes its results and ends by itself.
  if (solver->running() && !solver->wait_for(seconds(60)))
    spdlog::warn("code_Saturne did not end within 60 s of its last step; it is stopped");
}

}  // namespace coflux::saturne
