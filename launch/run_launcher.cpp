#include "launch/run_launcher.hpp"

#include <signal.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <random>
#include <sstream>
#include <thread>

#include "common/h5/checkpoint_file.hpp"
#include "common/scene.hpp"
#include "common/scene_grid.hpp"
#include "launch/default_scene.hpp"
#include "launch/run_credentials.hpp"
#include "launch/run_folder.hpp"
#include "launch/side_scene_check.hpp"
#include "runtime/child_process.hpp"

namespace coflux::launch {

namespace fs = std::filesystem;
using namespace std::chrono;
using nlohmann::json;

namespace {

volatile sig_atomic_t g_interrupts = 0;
void on_interrupt(int) { g_interrupts = g_interrupts + 1; }

std::string fresh_run_id() {
  std::random_device rd;
  std::ostringstream s;
  s << "coflux-" << std::hex << ((uint64_t(rd()) << 32) ^ rd() ^ uint64_t(::getpid())) << "-"
    << duration_cast<milliseconds>(system_clock::now().time_since_epoch()).count() % 100000000;
  return s.str();
}

std::string default_out_dir(const std::string& scene_name) {
  const std::time_t now = std::time(nullptr);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y%m%d-%H%M%S", std::localtime(&now));
  return "runs/" + scene_name + "-" + buf;
}

std::string tail_of(const std::string& path, size_t lines) {
  std::ifstream f(path);
  std::vector<std::string> all;
  for (std::string l; std::getline(f, l);) all.push_back(l);
  std::string out;
  for (size_t i = all.size() > lines ? all.size() - lines : 0; i < all.size(); ++i)
    out += all[i] + "\n";
  return out;
}

void write_json(const std::string& path, const json& j) {
  // Written beside and renamed, so a reader (a test, a monitor) never sees half a file.
  const std::string tmp = path + ".tmp";
  {
    std::ofstream f(tmp);
    // Whatever a scene or a message holds, the summary is written (a byte that is not UTF-8
    // becomes U+FFFD rather than an exception).
    f << j.dump(2, ' ', false, json::error_handler_t::replace) << "\n";
  }
  fs::rename(tmp, path);
}

// Parses the coupler's "progress step K/N t=T s wall=W s eta=E s" line.
bool render_progress(const std::string& line, bool tty) {
  unsigned long long k = 0, n = 0;
  double t = 0, wall = 0, eta = 0;
  if (std::sscanf(line.c_str(), "progress step %llu/%llu t=%lf s wall=%lf s eta=%lf s", &k, &n, &t,
                  &wall, &eta) != 5)
    return false;
  char buf[160];
  std::snprintf(buf, sizeof buf, "  step %llu/%llu  t = %.4g s  wall %.1f s  ETA %.1f s", k, n, t,
                wall, eta);
  if (tty) {
    std::fprintf(stderr, "\r%-78s", buf);
    if (k == n) std::fprintf(stderr, "\n");
  } else {
    std::fprintf(stderr, "%s\n", buf);
  }
  return true;
}

// liggghts_node's command line: its LIGGGHTS log in the run folder, and with several ranks under
// mpirun, which keeps its own traffic on this host (shared memory, the loopback for its daemons)
// and leaves the cores unbound so the fluid shares them.
std::vector<std::string> liggghts_argv(std::vector<std::string> node, const std::string& out,
                                       int ranks) {
  node.insert(node.end(), {"--liggghts-log", fs::absolute(fs::path(out) / "liggghts.log")});
  if (ranks <= 1) return node;
  const std::string mpirun = runtime::program_in_path("mpirun");
  if (mpirun.empty())
    throw std::runtime_error("--dem-ranks needs mpirun (Debian openmpi-bin; launch/setup.sh)");
  std::vector<std::string> a{mpirun,
                             "-np",
                             std::to_string(ranks),
                             "--bind-to",
                             "none",
                             "--oversubscribe",
                             "--mca",
                             "btl",
                             "self,vader",
                             "--mca",
                             "oob_tcp_if_include",
                             "lo"};
  if (::geteuid() == 0) a.push_back("--allow-run-as-root");
  a.insert(a.end(), node.begin(), node.end());
  return a;
}

}  // namespace

int resume_run(const std::string& run_dir, RunRequest req) {
  std::string step_dir;
  uint64_t step = 0;
  try {
    if (!req.scene_file.empty() || !req.overrides.empty())
      throw std::runtime_error(
          "--resume continues with the scene stored in the checkpoint; a scene file or --set "
          "would make it another run (start a new one instead)");
    const auto found =
        checkpoint::complete_checkpoints((fs::path(run_dir) / "checkpoints").string());
    if (found.empty())
      throw std::runtime_error("no complete checkpoint in " + run_dir +
                               "/checkpoints (did the run set output.checkpoint_every, and reach "
                               "its first checkpoint?)");
    step = found.back().first;
    step_dir = found.back().second;
    const auto c = checkpoint::read(checkpoint::file_in(step_dir, "coupler"));
    // The checkpoint's own scene, as the coupler resolved it: every process of the resumed run
    // reads this file.
    const std::string scene_file = (fs::path(step_dir) / "scene.toml").string();
    std::ofstream(scene_file) << c.header.scene_text;
    const auto sc = scene::Scene::load_file(scene_file);
    if (sc.hash() != c.header.scene_hash) {
      // Most often another build: one that knows a key the checkpoint's did not fills in its
      // default, and the resolved scene (and its hash) changes. Name what differs.
      std::string added;
      std::istringstream now(sc.canonical_text());
      const std::string stored = "\n" + c.header.scene_text + "\n";
      for (std::string line; std::getline(now, line);)
        if (!line.empty() && stored.find("\n" + line + "\n") == std::string::npos)
          added += (added.empty() ? "" : ", ") + line;
      throw std::runtime_error(
          step_dir + ": the stored scene does not reproduce its hash" +
          (added.empty() ? std::string()
                         : " (this build resolves it with lines the checkpoint's build did not "
                           "write: " +
                               added + "); resume it with the build that wrote the checkpoint"));
    }
    req.scene_file = scene_file;
    // Keep the logs of the run that stopped beside the new ones.
    for (const char* log : {"coupler.log", "fluid_node.log", "dem_node.log"}) {
      const fs::path p = fs::path(run_dir) / log;
      if (fs::exists(p)) fs::rename(p, p.string() + ".before-step-" + std::to_string(step));
    }
  } catch (const std::exception& e) {
    std::cerr << "coflux: cannot resume " << run_dir << ": " << e.what() << "\n";
    return 2;
  }
  if (!req.quiet) std::cerr << "coflux: resuming " << run_dir << " from step " << step << "\n";
  req.out_dir = run_dir;
  req.resume_step_dir = step_dir;
  return run_scene(req);
}

std::string default_dds_config() {
  for (const fs::path& p :
       {fs::path(COFLUX_SOURCE_DIR) / "launch" / "cyclonedds-loopback.xml",
        fs::read_symlink("/proc/self/exe").parent_path() / "cyclonedds-loopback.xml"})
    if (fs::exists(p)) return fs::absolute(p).string();
  throw std::runtime_error("cyclonedds-loopback.xml not found beside the launcher or in launch/");
}

int run_scene(const RunRequest& given) {
  const auto t0 = steady_clock::now();
  RunRequest req = given;  // without a scene file, the default scene becomes a file of the run
  json summary = {{"scene", req.scene_file.empty() ? "<default scene>" : req.scene_file},
                  {"status", "error"},
                  {"error", ""},
                  {"steps", 0},
                  {"sim_time", 0.0},
                  {"wall_s", {{"total", 0.0}}},
                  {"balance", json::object()},
                  {"metrics", json::object()}};

  // The scene is checked here first, so a bad key fails at once with its file, line and key.
  std::unique_ptr<scene::Scene> sc;
  std::string out = req.out_dir;
  std::unique_ptr<RunFolder> folder;  // the run's folder, locked for it alone
  try {
    if (!out.empty()) folder = std::make_unique<RunFolder>(out);
    sc = std::make_unique<scene::Scene>(
        req.scene_file.empty() ? default_scene(req.overrides)
                               : scene::Scene::load_file(req.scene_file, req.overrides));
    summary["scene"] = sc->get_string("scene.name");
    grid_from_scene(*sc);
    if (out.empty()) {
      out = default_out_dir(sc->get_string("scene.name"));
      folder = std::make_unique<RunFolder>(out);
    }
    if (req.scene_file.empty()) {
      // Every process is given its scene: the default one as a file of the run, which also shows
      // the user what ran.
      req.scene_file = (fs::path(out) / "default_scene.toml").string();
      std::ofstream(req.scene_file) << default_scene_text();
    }
    check_scene_with_sides(req, *sc);
  } catch (const std::exception& e) {
    std::cerr << "coflux: " << e.what() << "\n";
    if (folder) {  // a folder of this run's own, which another run's summary is not in
      summary["error"] = e.what();
      try {
        write_json(out + "/summary.json", summary);
      } catch (const std::exception& w) {
        std::cerr << "coflux: could not write " << out << "/summary.json: " << w.what() << "\n";
      }
    }
    return 2;
  }
  const std::string particle_side = particle_program(*sc);
  if (req.dem_ranks > 1 && particle_side != "liggghts_node") {
    std::cerr << "coflux: --dem-ranks is for dem.engine = \"liggghts\" (dem_node takes its "
                 "threads from OMP_NUM_THREADS)\n";
    return 2;
  }
  const std::string run_id = fresh_run_id();
  const std::string dds = req.dds_config.empty() ? default_dds_config() : req.dds_config;

  runtime::SpawnOptions base;
  base.env["CYCLONEDDS_URI"] = "file://" + fs::absolute(dds).string();
  if (req.insecure) {
    if (!req.quiet)
      std::cerr << "coflux: UNSECURED run (--insecure): its bus has no authentication, access "
                   "control or encryption; any process on this host can read and steer it\n";
  } else {
    // The run's own authority, identity and signed documents (docs/security.md): only the
    // processes given them join the run's bus, and all it carries is encrypted.
    try {
      const RunCredentials creds =
          make_run_credentials((fs::path(out) / "security").string(), run_id);
      base.env["CYCLONEDDS_URI"] = secured_dds_uri(dds, creds);
    } catch (const std::exception& e) {
      std::cerr << "coflux: " << e.what() << "\n";
      summary["error"] = e.what();
      write_json(out + "/summary.json", summary);
      return 2;
    }
  }
  // Both solvers advance at once in the explicit scheme, so each gets its share of the cores:
  // OpenMP teams of all cores in two processes spin against each other (bench-results/
  // coupling_overhead.txt). A user's own OMP_NUM_THREADS wins.
  if (!std::getenv("OMP_NUM_THREADS"))
    base.env["OMP_NUM_THREADS"] =
        std::to_string(std::max(1u, std::thread::hardware_concurrency() / 2));
  // The DEM's exchange takes the fluid's core too while the fluid waits for it; a GNU OpenMP
  // worker spins for a while after its team ends, and on a machine the two nodes share that spin
  // takes the core the fluid's step then needs (bench-results/coupling_overhead.txt, "OpenMP wait
  // policy"). Idle workers sleep instead.
  if (!std::getenv("OMP_WAIT_POLICY")) base.env["OMP_WAIT_POLICY"] = "passive";
  base.env["COFLUX_RUN_ID"] = run_id;

  std::vector<std::string> scene_args;
  if (!req.scene_file.empty()) scene_args = {"--scene", fs::absolute(req.scene_file).string()};
  for (const auto& o : req.overrides) scene_args.insert(scene_args.end(), {"--set", o});

  auto argv_of = [&](const std::string& prog, std::vector<std::string> extra) {
    std::vector<std::string> a{(fs::path(req.bin_dir) / prog).string(), "--run-id", run_id};
    a.insert(a.end(), scene_args.begin(), scene_args.end());
    a.insert(a.end(), extra.begin(), extra.end());
    return a;
  };
  // Every process writes its checkpoints into the run folder and, resumed, starts from one.
  std::vector<std::string> checkpoint_args{"--checkpoint-dir",
                                           fs::absolute(fs::path(out) / "checkpoints").string()};
  if (!req.resume_step_dir.empty())
    checkpoint_args.insert(checkpoint_args.end(),
                           {"--resume", fs::absolute(req.resume_step_dir).string()});

  struct sigaction sa {};
  sa.sa_handler = on_interrupt;
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);

  if (!req.quiet)
    std::cerr << "coflux: run " << run_id << " of '" << sc->get_string("scene.name") << "' into "
              << out << "\n";
  runtime::SpawnOptions copt = base;
  copt.capture_stdout = true;
  copt.stderr_file = out + "/coupler.log";
  runtime::SpawnOptions fopt = base, dopt = base;
  fopt.stdout_file = fopt.stderr_file = out + "/fluid_node.log";
  fopt.stderr_file = "=stdout";
  dopt.stdout_file = out + "/dem_node.log";
  dopt.stderr_file = "=stdout";
  fs::remove(out + "/coupler.json");

  std::vector<std::string> coupler_args{"--out", out, "--progress"};
  coupler_args.insert(coupler_args.end(), req.coupler_args.begin(), req.coupler_args.end());
  coupler_args.insert(coupler_args.end(), checkpoint_args.begin(), checkpoint_args.end());
  runtime::ChildProcess coupler(argv_of("coupler", coupler_args), copt);
  // The nodes share the coupler's host: a lapse of its lease is then told from its death by the
  // kernel (runtime/node_link.cpp), so a coupler starved of CPU on a loaded machine is waited for.
  for (runtime::SpawnOptions* o : {&fopt, &dopt})
    o->env["COFLUX_COUPLER_PID"] = std::to_string(coupler.pid());
  auto node_argv = [&](const std::string& node, runtime::SpawnOptions& o) {
    if ((!req.stand_in || req.stand_in->node != node) && node == "dem_node" &&
        particle_side == "liggghts_node")
      return liggghts_argv(argv_of(particle_side, checkpoint_args), out, req.dem_ranks);
    if (!req.stand_in || req.stand_in->node != node) return argv_of(node, checkpoint_args);
    o.stdout_file = out + "/" + fs::path(req.stand_in->program).filename().string() + ".log";
    if (req.stand_in->as_node) return argv_of(req.stand_in->program, checkpoint_args);
    return argv_of(req.stand_in->program, req.stand_in->args);
  };
  runtime::ChildProcess fluid(node_argv("fluid_node", fopt), fopt);
  runtime::ChildProcess dem(node_argv("dem_node", dopt), dopt);
  write_json(out + "/processes.json", {{"run_id", run_id},
                                       {"coupler", coupler.pid()},
                                       {"fluid_node", fluid.pid()},
                                       {"dem_node", dem.pid()}});

  const bool tty = ::isatty(STDERR_FILENO) && !req.quiet;
  int forwarded = 0;
  std::optional<steady_clock::time_point> coupler_end;
  while (coupler.running() || fluid.running() || dem.running()) {
    if (auto line = coupler.read_line(milliseconds(100))) {
      if (!req.quiet && !render_progress(*line, tty)) std::cerr << *line << "\n";
    }
    // Ctrl-C: first the coupler (it stops the nodes cleanly), a second one kills everything.
    if (g_interrupts > forwarded) {
      forwarded = g_interrupts;
      if (forwarded == 1) {
        std::cerr << "\ncoflux: interrupted, stopping the run (Ctrl-C again to kill)\n";
        coupler.signal(SIGINT);
      } else {
        for (auto* p : {&coupler, &fluid, &dem}) p->signal(SIGKILL);
      }
    }
    if (!coupler.running() && !coupler_end) coupler_end = steady_clock::now();
    // A node outliving the coupler by a few seconds is stuck: it is told, then made, to stop.
    if (coupler_end && steady_clock::now() - *coupler_end > seconds(5))
      for (auto* p : {&fluid, &dem})
        p->signal(steady_clock::now() - *coupler_end > seconds(8) ? SIGKILL : SIGTERM);
  }
  while (coupler.read_line(milliseconds(0))) {
  }

  const int cc = *coupler.poll(), fc = *fluid.poll(), dc = *dem.poll();
  std::ifstream cj(out + "/coupler.json");
  json result;
  if (cj) try {
      result = json::parse(cj);
    } catch (const std::exception&) {
    }
  for (const auto& [k, v] : result.items()) summary[k] = v;
  summary["wall_s"]["total"] = duration<double>(steady_clock::now() - t0).count();
  summary["exit_codes"] = {{"coupler", cc}, {"fluid_node", fc}, {"dem_node", dc}};
  summary["out_dir"] = out;
  const bool ok = result.value("status", "") == "ok" && cc == 0 && fc == 0 && dc == 0;
  summary["status"] = ok ? "ok" : "error";
  if (!ok && summary.value("error", "").empty()) {
    std::string why;
    for (auto [name, code] : {std::pair{"coupler", cc}, {"fluid_node", fc}, {"dem_node", dc}})
      if (code != 0)
        why += std::string(why.empty() ? "" : "; ") + name + " exited with code " +
               std::to_string(code);
    if (why.empty()) why = "the coupler wrote no result";
    summary["error"] = why + "; see the logs in " + out;
  }
  write_json(out + "/summary.json", summary);

  if (!req.quiet) {
    if (ok) {
      std::cerr << "coflux: done, " << summary["steps"] << " steps, " << summary["sim_time"]
                << " s simulated in " << summary["wall_s"]["total"].get<double>() << " s\n";
      for (const auto& [k, v] : summary["metrics"].items())
        std::cerr << "  metrics." << k << " = " << v << "\n";
      std::cerr << "  balance.max_rel_imbalance = "
                << summary["balance"].value("max_rel_imbalance", 0.0) << "\n";
    } else {
      std::cerr << "coflux: run failed: " << summary["error"].get<std::string>() << "\n";
      for (const char* log : {"coupler.log", "fluid_node.log", "dem_node.log", "replay_node.log"}) {
        const auto t = tail_of(out + "/" + log, 3);
        if (!t.empty()) std::cerr << "--- " << log << " (last lines)\n" << t;
      }
    }
    std::cerr << "coflux: summary in " << out << "/summary.json\n";
    if (std::filesystem::exists(out + "/run.xdmf"))
      std::cerr << "coflux: open " << out << "/run.xdmf in ParaView (fields and particles over "
                << "time); draw the plots with: ./launch/coflux plot " << out << "\n";
  }
  return ok ? 0 : 1;
}

}  // namespace coflux::launch
