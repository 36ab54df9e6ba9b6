#include "launch/run_launcher.hpp"

#include <signal.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <random>
#include <sstream>
#include <thread>

#include "common/atomic_file.hpp"
#include "common/h5/checkpoint_file.hpp"
#include "common/run_bounds.hpp"
#include "common/scene.hpp"
#include "common/scene_grid.hpp"
#include "launch/default_scene.hpp"
#include "launch/run_credentials.hpp"
#include "launch/run_folder.hpp"
#include "launch/side_scene_check.hpp"
#include "msgs/bus.hpp"
#include "runtime/child_process.hpp"
#include "runtime/local_process.hpp"

namespace coflux::launch {

namespace fs = std::filesystem;
using namespace std::chrono;
using nlohmann::json;

namespace {

volatile sig_atomic_t g_interrupts = 0, g_hung_up = 0;
void on_interrupt(int sig) {
  g_interrupts = g_interrupts + 1;
  if (sig == SIGHUP) g_hung_up = 1;
}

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

// "  check pressure_drop = 296.9 Pa, expected 296.2 Pa (buoyant_weight): error +0.24%, within 2%:
// pass", and what the reference is.
std::string check_line(const json& c) {
  char buf[400];
  const std::string given = c.value("unit", std::string());
  const std::string unit = given.empty() ? given : " " + given;  // "0.40, expected" for no unit
  auto num = [](const json& v) { return v.is_number() ? v.get<double>() : std::nan(""); };
  if (c["error"].is_number())
    std::snprintf(buf, sizeof buf,
                  "  check %s = %.6g%s, expected %.6g%s (%s): error %+.2f%%, within %.3g%%: %s\n"
                  "        %s\n",
                  c.value("figure", "").c_str(), num(c["computed"]), unit.c_str(),
                  num(c["expected"]), unit.c_str(), c.value("reference", "").c_str(),
                  100 * num(c["error"]), 100 * num(c["tolerance"]),
                  c.value("pass", false) ? "pass" : "FAIL", c.value("what", "").c_str());
  else
    std::snprintf(buf, sizeof buf, "  check %s (%s): FAIL, %s\n", c.value("figure", "").c_str(),
                  c.value("reference", "").c_str(), c.value("why", "").c_str());
  return buf;
}

// The SI unit of a figure the solvers report, as printed after it.
std::string metric_unit(const std::string& name) {
  static const std::map<std::string, std::string> units{{"pressure_drop", " Pa"},
                                                        {"pressure_drop_fluctuation", " Pa"},
                                                        {"dp_fluidized", " Pa"},
                                                        {"bed_height", " m"},
                                                        {"bed_height_uniform", " m"},
                                                        {"terminal_velocity", " m/s"},
                                                        {"v_mf", " m/s"},
                                                        {"kinetic_energy", " J"},
                                                        {"drag_force", " N"},
                                                        {"bed_porosity", " (fluid fraction)"},
                                                        {"bed_core_porosity", " (fluid fraction)"},
                                                        {"particle_count", " beads"},
                                                        {"size_segregation", " (height ratio)"},
                                                        {"drag_coefficient", ""},
                                                        {"reynolds", ""}};
  const auto it = units.find(name);
  return it == units.end() ? "" : it->second;
}

std::string fmt_seconds(milliseconds d) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g s", double(d.count()) / 1000.0);
  return buf;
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

// Whatever a scene or a message holds, the JSON is written (a byte that is not UTF-8 becomes
// U+FFFD rather than an exception), whole or not at all (common/atomic_file.hpp).
void write_json(const std::string& path, const json& j) {
  write_file_atomically(path, j.dump(2, ' ', false, json::error_handler_t::replace) + "\n");
}

// The run's summary.json. On a full disk the folder's reserve is given back and the summary
// written into it; false (with the reason on stderr) when even that fails.
bool write_summary(RunFolder* folder, const std::string& out, const json& summary) {
  const std::string path = out + "/summary.json";
  try {
    write_json(path, summary);
    return true;
  } catch (const std::exception& first) {
    if (folder) {
      folder->release_reserve();
      try {
        write_json(path, summary);
        return true;
      } catch (const std::exception&) {
      }
    }
    std::cerr << "coflux: " << first.what() << " (the run's status was "
              << summary.value("status", "?") << ": " << summary.value("error", "") << ")\n";
    return false;
  }
}

// Parses the coupler's "progress step K/N t=T s wall=W s eta=E s" line; K and T into `steps` and
// `sim_time` (what the summary says of a coupler that could say nothing more).
bool render_progress(const std::string& line, bool print, bool tty, uint64_t& steps,
                     double& sim_time) {
  unsigned long long k = 0, n = 0;
  double t = 0, wall = 0, eta = 0;
  if (std::sscanf(line.c_str(), "progress step %llu/%llu t=%lf s wall=%lf s eta=%lf s", &k, &n, &t,
                  &wall, &eta) != 5)
    return false;
  steps = k;
  sim_time = t;
  if (!print) return true;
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
// mpirun on this host (runtime::local_mpirun).
std::vector<std::string> liggghts_argv(std::vector<std::string> node, const std::string& out,
                                       int ranks) {
  node.insert(node.end(), {"--liggghts-log", fs::absolute(fs::path(out) / "liggghts.log")});
  if (ranks <= 1) return node;
  std::vector<std::string> a = runtime::local_mpirun(ranks);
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
    // The newest checkpoint that reads back intact: one damaged (a bit flipped, a file cut short)
    // is passed over, saying why, for the one before it.
    std::vector<std::string> skipped;
    const auto found = checkpoint::newest_intact_checkpoint(
        (fs::path(run_dir) / "checkpoints").string(), &skipped);
    for (const auto& why : skipped)
      std::cerr << "coflux: passing over a damaged checkpoint: " << why << "\n";
    if (!found)
      throw std::runtime_error(
          "no complete and intact checkpoint in " + run_dir +
          "/checkpoints (did the run set output.checkpoint_every, and reach its first "
          "checkpoint?)" +
          (skipped.empty() ? std::string() : "; " + std::to_string(skipped.size()) + " damaged"));
    step = found->first;
    step_dir = found->second;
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
    bounded_coupling_steps(*sc);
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
      write_summary(folder.get(), out, summary);
    }
    return 2;
  }
  const std::string particle_side = particle_program(*sc);
  const std::string fluid_side = fluid_program(*sc);
  if (req.fluid_ranks > 1 && fluid_side != "saturne_node") {
    std::cerr << "coflux: --fluid-ranks is for fluid.engine = \"code_saturne\" (fluid_node takes "
                 "its threads from OMP_NUM_THREADS)\n";
    return 2;
  }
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
      write_summary(folder.get(), out, summary);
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
  // The run's own DDS domain (msgs/bus.hpp), unless the user chose one.
  const char* chosen_domain = std::getenv("COFLUX_DDS_DOMAIN");
  const std::string dds_domain = chosen_domain && *chosen_domain
                                     ? std::string(chosen_domain)
                                     : std::to_string(msgs::run_domain(run_id));
  base.env["COFLUX_DDS_DOMAIN"] = dds_domain;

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
  // A closed terminal ends the run as Ctrl-C does, and its summary says so.
  sigaction(SIGHUP, &sa, nullptr);

  if (!req.quiet)
    std::cerr << "coflux: run " << run_id << " of '" << sc->get_string("scene.name") << "' into "
              << out << "\n";
  runtime::SpawnOptions copt = base;
  copt.capture_stdout = true;
  // The coupler ends the run, and writes its summary, if the launcher is killed.
  copt.parent_death_signal = SIGTERM;
  copt.env["COFLUX_LAUNCHER_PID"] = std::to_string(::getpid());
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
    if ((!req.stand_in || req.stand_in->node != node) && node == "fluid_node" &&
        fluid_side == "saturne_node") {
      auto a = argv_of(fluid_side, checkpoint_args);
      a.insert(a.end(), {"--case-dir", fs::absolute(fs::path(out) / "saturne").string(), "--ranks",
                         std::to_string(req.fluid_ranks)});
      return a;
    }
    if (!req.stand_in || req.stand_in->node != node) return argv_of(node, checkpoint_args);
    o.stdout_file = out + "/" + fs::path(req.stand_in->program).filename().string() + ".log";
    if (req.stand_in->as_node) return argv_of(req.stand_in->program, checkpoint_args);
    return argv_of(req.stand_in->program, req.stand_in->args);
  };
  runtime::ChildProcess fluid(node_argv("fluid_node", fopt), fopt);
  runtime::ChildProcess dem(node_argv("dem_node", dopt), dopt);
  try {
    write_json(out + "/processes.json", {{"run_id", run_id},
                                         {"dds_domain", dds_domain},
                                         {"coupler", coupler.pid()},
                                         {"fluid_node", fluid.pid()},
                                         {"dem_node", dem.pid()}});
  } catch (const std::exception& e) {
    std::cerr << "coflux: " << e.what() << "\n";  // for tools only: the run goes on
  }

  const bool tty = ::isatty(STDERR_FILENO) && !req.quiet;
  int forwarded = 0;
  std::string result_line, watch_error;
  bool started = false;  // the handshake is done: the coupler watches its nodes
  uint64_t progress_steps = 0;
  double progress_time = 0.0;
  const auto step_deadline = milliseconds(int64_t(1000 * sc->get_double("coupling.step_deadline")));
  auto last_watch = steady_clock::now();
  // When the coupler was first seen stopped, both nodes ended, the watch gave up: none yet.
  constexpr steady_clock::time_point kNever{};
  steady_clock::time_point coupler_stopped_since = kNever, nodes_end = kNever, watch_since = kNever;
  std::optional<steady_clock::time_point> coupler_end;
  while (coupler.running() || fluid.running() || dem.running()) {
    if (auto line = coupler.read_line(milliseconds(100))) {
      // The coupler's account comes over this pipe too: on a full disk its coupler.json (and its
      // log) may not be written.
      if (line->rfind("result ", 0) == 0)
        result_line = line->substr(7);
      else if (line->rfind("started ", 0) == 0)
        started = true;
      else if (!render_progress(*line, !req.quiet, tty, progress_steps, progress_time) &&
               !req.quiet)
        std::cerr << *line << "\n";
    }
    // Ctrl-C: first the coupler (it stops the nodes cleanly), a second one kills everything.
    if (g_interrupts > forwarded) {
      forwarded = g_interrupts;
      if (forwarded == 1) {
        std::cerr << "\ncoflux: interrupted, stopping the run (Ctrl-C again to kill)\n";
        coupler.signal(g_hung_up ? SIGHUP : SIGINT);
      } else {
        for (auto* p : {&coupler, &fluid, &dem}) p->signal(SIGKILL);
      }
    }
    // A coupler stopped (SIGSTOP, a debugger) for longer than a step may take holds the run as a
    // stuck node would; one still there well after both nodes ended is stuck itself.
    const auto now = steady_clock::now();
    if (coupler.running() && !watch_error.empty() && watch_since != kNever &&
        now - watch_since > seconds(5)) {
      coupler.signal(SIGKILL);
    } else if (coupler.running() && now - last_watch > milliseconds(500)) {
      last_watch = now;
      if (runtime::local_process_state(coupler.pid()) == runtime::ProcessState::stopped) {
        if (coupler_stopped_since == kNever) coupler_stopped_since = now;
        if (now - coupler_stopped_since > step_deadline) {
          watch_error = "the coupler (pid " + std::to_string(coupler.pid()) +
                        ") was stopped (SIGSTOP or a debugger) for longer than "
                        "coupling.step_deadline = " +
                        fmt_seconds(step_deadline) + ": the run was ended";
          for (auto* p : {&fluid, &dem}) p->signal(SIGTERM);
          coupler.signal(SIGKILL);
        }
      } else {
        coupler_stopped_since = kNever;
      }
      // A node that failed before the handshake, which the coupler would wait for until its ready
      // timeout, ends the run, named.
      for (auto [name, node] : {std::pair{"fluid_node", &fluid}, {"dem_node", &dem}}) {
        const auto code = node->poll();
        if (started || !code || *code == 0 || !watch_error.empty() || !node->exit_time()) continue;
        if (now - *node->exit_time() > seconds(5)) {
          watch_error = std::string(name) +
                        (*code > 128 ? " was killed by signal " + std::to_string(*code - 128)
                                     : " exited with code " + std::to_string(*code)) +
                        " before the run started; see " + out + "/" + name + ".log";
          coupler.signal(SIGTERM);
        }
      }
      if (!fluid.running() && !dem.running()) {
        if (nodes_end == kNever) nodes_end = now;
        if (now - nodes_end > seconds(10) && watch_error.empty()) {
          watch_error = "the coupler (pid " + std::to_string(coupler.pid()) +
                        ") did not end within 10 s of its nodes: it was ended";
          coupler.signal(SIGKILL);
        }
      }
    }
    if (!watch_error.empty() && watch_since == kNever) watch_since = now;
    if (!coupler.running() && !coupler_end) coupler_end = steady_clock::now();
    // A node outliving the coupler by a few seconds is stuck: it is told, then made, to stop.
    if (coupler_end && steady_clock::now() - *coupler_end > seconds(5))
      for (auto* p : {&fluid, &dem})
        p->signal(steady_clock::now() - *coupler_end > seconds(8) ? SIGKILL : SIGTERM);
  }
  while (auto line = coupler.read_line(milliseconds(0)))
    if (line->rfind("result ", 0) == 0) result_line = line->substr(7);

  const int cc = *coupler.poll(), fc = *fluid.poll(), dc = *dem.poll();
  json result = json::object();  // what the coupler said; nothing when it was killed
  try {
    if (!result_line.empty()) {
      result = json::parse(result_line);
    } else if (std::ifstream cj(out + "/coupler.json"); cj) {
      result = json::parse(cj);
    }
  } catch (const std::exception&) {
  }
  if (!result.is_object()) result = json::object();
  if (result.empty()) {  // the coupler said nothing: the steps its progress last showed
    summary["steps"] = progress_steps;
    summary["sim_time"] = progress_time;
  }
  for (const auto& [k, v] : result.items()) summary[k] = v;
  if (!watch_error.empty()) {
    summary["status"] = "error";
    const std::string said = result.value("error", "");
    summary["error"] = said.empty() ? watch_error : watch_error + " (the coupler: " + said + ")";
  }
  summary["wall_s"]["total"] = duration<double>(steady_clock::now() - t0).count();
  summary["exit_codes"] = {{"coupler", cc}, {"fluid_node", fc}, {"dem_node", dc}};
  summary["out_dir"] = out;
  const bool ok =
      watch_error.empty() && result.value("status", "") == "ok" && cc == 0 && fc == 0 && dc == 0;
  summary["status"] = ok ? "ok" : "error";
  if (!ok && summary.value("error", "").empty()) {
    std::string why;
    for (auto [name, code] : {std::pair{"coupler", cc}, {"fluid_node", fc}, {"dem_node", dc}})
      if (code > 128)  // ChildProcess: 128 + the signal that ended it
        why += std::string(why.empty() ? "" : "; ") + name + " was killed by signal " +
               std::to_string(code - 128) + " (" + ::strsignal(code - 128) + ")";
      else if (code != 0)
        why += std::string(why.empty() ? "" : "; ") + name + " exited with code " +
               std::to_string(code);
    if (why.empty()) why = "the coupler wrote no result";
    summary["error"] = why + "; see the logs in " + out;
  }
  const bool written = write_summary(folder.get(), out, summary);
  if (!written) {
    std::cerr << "coflux: the run's summary could not be written: the run is not reported ok\n";
    return 1;
  }

  if (!req.quiet) {
    if (ok) {
      std::cerr << "coflux: done, " << summary["steps"] << " steps, " << summary["sim_time"]
                << " s simulated in " << summary["wall_s"]["total"].get<double>() << " s\n";
      for (const auto& [k, v] : summary["metrics"].items())
        std::cerr << "  metrics." << k << " = " << v << (v.is_number() ? metric_unit(k) : "")
                  << "\n";
      std::cerr << "  balance.max_rel_imbalance = "
                << summary["balance"].value("max_rel_imbalance", 0.0) << "\n";
      for (const auto& c : summary.value("checks", json::array())) std::cerr << check_line(c);
    } else {
      std::cerr << "coflux: run failed: " << summary["error"].get<std::string>() << "\n";
      for (const char* log : {"coupler.log", "fluid_node.log", "dem_node.log", "replay_node.log"}) {
        const auto t = tail_of(out + "/" + log, 3);
        if (!t.empty()) std::cerr << "--- " << log << " (last lines)\n" << t;
      }
    }
    std::cerr << "coflux: summary in " << out << "/summary.json\n";
    if (ok && std::filesystem::exists(out + "/run.xdmf"))
      std::cerr << "coflux: open " << out << "/run.xdmf in ParaView (fields and particles over "
                << "time); draw the plots with: ./launch/coflux plot " << out << "\n";
  } else if (!ok) {
    // Quiet or not, a failure is said: one line with the reason and where the rest is.
    std::cerr << "coflux: run failed: " << summary["error"].get<std::string>() << " (summary in "
              << out << "/summary.json)\n";
  }
  if (!ok) return 1;
  // A run that ran well but whose figures miss their references: with --require-checks, exit 3
  // (as replay --verify); the verdict is in summary.json and on the terminal either way.
  size_t failed = 0, all = 0;
  for (const auto& c : summary.value("checks", json::array())) {
    ++all;
    if (!c.value("pass", false)) {
      ++failed;
      if (req.quiet && req.require_checks)
        std::cerr << "coflux: a check failed:\n" << check_line(c);
    }
  }
  if (all > 0 && !req.quiet)
    std::cerr << "coflux: checks: " << all - failed << " of " << all << " passed\n";
  return failed > 0 && req.require_checks ? 3 : 0;
}

}  // namespace coflux::launch
