// coflux: the launcher. `coflux run [SCENE] [--out DIR] [--set key=value]...` runs a
// co-simulation as three processes over DDS (see run_launcher.hpp); `coflux replay RUN.h5 --as
// fluid|dem [--out DIR] [--verify]` replays one side of a recorded run (replay_launcher.hpp);
// `coflux plot RUN_DIR` draws a run (plot_command.hpp); `coflux study SCENE --vary ...` measures
// what accuracy costs in time (study.hpp); `coflux eval` evaluates the formulas the plots draw
// (dem_node/node/formula_eval.hpp). The
// shell script beside this file (launch/coflux) installs what is missing and builds before it calls
// this program.
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <filesystem>
#include <iostream>

#include "common/scene_schema.hpp"
#include "launch/plot_command.hpp"
#include "launch/replay_launcher.hpp"
#include "launch/run_credentials.hpp"
#include "launch/run_launcher.hpp"
#include "launch/side_scene_check.hpp"
#include "launch/study_command.hpp"

namespace {

// The commands `./launch/coflux` knows: this program's subcommands, and `test` and `build`, which
// the script runs itself (they build first).
const std::vector<std::string> kCommands{"run",         "replay",     "plot", "study", "eval",
                                         "credentials", "scene-keys", "test", "build"};

// Levenshtein distance, for "did you mean".
size_t edit_distance(const std::string& a, const std::string& b) {
  std::vector<size_t> row(b.size() + 1);
  for (size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (size_t i = 1; i <= a.size(); ++i) {
    size_t diag = row[0];
    row[0] = i;
    for (size_t j = 1; j <= b.size(); ++j) {
      const size_t up = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diag + (a[i - 1] != b[j - 1] ? 1 : 0)});
      diag = up;
    }
  }
  return row[b.size()];
}

std::string closest(const std::string& word, const std::vector<std::string>& among) {
  std::string best;
  size_t best_d = 3;  // a slip of at most two letters
  for (const auto& c : among)
    if (const size_t d = edit_distance(word, c); d < best_d) best_d = d, best = c;
  return best;
}

// The options a subcommand takes, for naming the one an unknown option was meant to be.
std::vector<std::string> option_names(const CLI::App& sub) {
  std::vector<std::string> names;
  for (const CLI::Option* o : sub.get_options())
    for (const auto& n : o->get_lnames()) names.push_back("--" + n);
  return names;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"coflux: CFD-DEM co-simulation over Cyclone DDS"};
  app.set_version_flag("--version", std::string("coflux ") + COFLUX_VERSION);
  app.require_subcommand(1);
  app.footer(
      "Through ./launch/coflux, which installs what is missing and builds first, also:\n"
      "  test    build and run every test (ctest)\n"
      "  build   install what is missing and build");
  // An unknown command is named, with the nearest one, rather than "A subcommand is required".
  if (argc > 1 && argv[1][0] != '-' &&
      std::find(kCommands.begin(), kCommands.end(), argv[1]) == kCommands.end()) {
    const std::string guess = closest(argv[1], kCommands);
    std::cerr << "coflux: unknown command '" << argv[1] << "'"
              << (guess.empty() ? "" : "; did you mean '" + guess + "'?")
              << " The commands: run, replay, plot, study, eval, credentials, scene-keys, test, "
                 "build (coflux --help)\n";
    return 2;
  }
  if (argc > 1 && (std::string(argv[1]) == "test" || std::string(argv[1]) == "build")) {
    std::cerr << "coflux: '" << argv[1] << "' is run by ./launch/coflux " << argv[1]
              << ", which builds first\n";
    return 2;
  }

  coflux::launch::RunRequest run;
  run.bin_dir = std::filesystem::read_symlink("/proc/self/exe").parent_path().string();
  auto* r = app.add_subcommand(
      "run", "Run a scene: coupler, fluid_node and dem_node as separate processes");
  r->add_option("scene", run.scene_file, "Scene file (TOML); default: the embedded default scene")
      ->check(CLI::ExistingFile);
  r->add_option("--out", run.out_dir, "Output folder (default: runs/<scene>-<date>-<time>)");
  r->add_option("--set", run.overrides,
                "Override a scene key, e.g. --set particles.diameter=3e-3 (repeat --set for "
                "more; each takes one key=value)")
      ->allow_extra_args(false);
  r->add_option(
       "--dds-config", run.dds_config,
       "Cyclone DDS configuration (default: launch/cyclonedds-loopback.xml, loopback only)")
      ->check(CLI::ExistingFile);
  r->add_flag("--quiet", run.quiet, "No progress or summary on the terminal");
  r->add_flag("--require-checks", run.require_checks,
              "Exit 3 when a check of the scene's [checks] fails (the run itself ended ok)");
  r->add_flag("--insecure", run.insecure,
              "Run without DDS Security (docs/security.md): any process on the host can then read "
              "and steer the run; every log line says so");
  std::string fluid_program, dem_program;
  auto* fp = r->add_option("--fluid-program", fluid_program,
                           "A program of your own that takes fluid_node's place (it is given the "
                           "same arguments; docs/protocol.md says what it must speak)")
                 ->check(CLI::ExistingFile);
  r->add_option("--dem-program", dem_program, "The same for dem_node's place")
      ->check(CLI::ExistingFile)
      ->excludes(fp);
  r->add_option("--dem-ranks", run.dem_ranks,
                "MPI ranks of the particle side when LIGGGHTS moves the beads (dem.engine = "
                "\"liggghts\"; started under mpirun)")
      ->check(CLI::Range(1, 1024));
  r->add_option("--fluid-ranks", run.fluid_ranks,
                "MPI ranks of the fluid side when code_Saturne solves the fluid (fluid.engine = "
                "\"code_saturne\"; started under mpiexec)")
      ->check(CLI::Range(1, 1024));
  std::string resume_dir;
  r->add_option("--resume", resume_dir,
                "Continue the run in this folder from its latest complete checkpoint (same folder; "
                "run.h5 is continued)")
      ->check(CLI::ExistingDirectory)
      ->excludes("--out");

  coflux::launch::ReplayRequest replay;
  replay.bin_dir = run.bin_dir;
  auto* rp =
      app.add_subcommand("replay", "Replay one side of a recorded run against the live other side");
  rp->add_option("recording", replay.recording, "The record of a run (its run.h5)")
      ->required()
      ->check(CLI::ExistingFile);
  rp->add_option("--as", replay.as, "The side the recording stands in for")
      ->required()
      ->check(CLI::IsMember({"fluid", "dem"}));
  rp->add_option("--out", replay.out_dir, "Output folder (default: runs/replay-<date>-<time>)");
  rp->add_option("--set", replay.overrides,
                 "Override a key of the live side, e.g. --set contacts.model=\"hertz_mindlin\" "
                 "(repeat --set for more)")
      ->allow_extra_args(false);
  rp->add_flag("--verify", replay.verify,
               "Exit non-zero (3) when a field of the live node differs from the recording, naming "
               "the first");
  rp->add_option("--dds-config", replay.dds_config,
                 "Cyclone DDS configuration (default: loopback only)")
      ->check(CLI::ExistingFile);
  rp->add_flag("--quiet", replay.quiet, "No progress or summary on the terminal");

  auto* ev = app.add_subcommand(
      "eval",
      "Evaluate the formulas drawn beside a run (drag laws, bed balance, Ergun, Richardson-Zaki, "
      "plateaus, v_mf) with the solvers' own code: a JSON request on stdin, the answer on stdout "
      "(dem_node/node/formula_eval.hpp)");

  std::string cred_dir, cred_run, cred_base;
  auto* cred = app.add_subcommand(
      "credentials",
      "Make a run's DDS Security credentials in a folder, for processes started by hand on "
      "several hosts (docs/security.md): copy the folder to each host and prefix its "
      "CYCLONEDDS_URI with what this prints");
  cred->add_option("dir", cred_dir, "The folder to make (its keys are readable by you only)")
      ->required();
  cred->add_option("--run-id", cred_run, "The run id every process is given")->required();
  cred->add_option("--dds-config", cred_base,
                   "The host's own Cyclone DDS configuration (default: the loopback one)");

  auto* keys = app.add_subcommand("scene-keys",
                                  "List every scene key with its type, default, range and unit");

  coflux::launch::PlotRequest plot;
  auto* pl = coflux::launch::add_plot_command(app, plot);
  coflux::launch::StudyRequest study;
  study.bin_dir = run.bin_dir;
  auto* st = coflux::launch::add_study_command(app, study);

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    // An unknown option of a subcommand ("--outt") is named with the nearest one: CLI11 would
    // otherwise take the word after it for a positional ("scene: File does not exist: X").
    for (CLI::App* sub : app.get_subcommands([](CLI::App*) { return true; }))
      for (int i = 2; i < argc && std::string(argv[1]) == sub->get_name(); ++i) {
        const std::string a = argv[i];
        if (a.rfind("--", 0) != 0) continue;
        const std::string name = a.substr(0, a.find('='));
        const auto names = option_names(*sub);
        if (name == "--help" || std::find(names.begin(), names.end(), name) != names.end())
          continue;
        const std::string guess = closest(name, names);
        std::cerr << "coflux " << sub->get_name() << ": unknown option " << name
                  << (guess.empty() ? "" : "; did you mean " + guess + "?") << " (coflux "
                  << sub->get_name() << " --help)\n";
        return 2;
      }
    return app.exit(e);
  }
  if (*pl) return coflux::launch::plot_run(plot);
  if (*st) return coflux::launch::run_study(study);
  if (*r && !resume_dir.empty()) return coflux::launch::resume_run(resume_dir, run);
  if (*r) {
    for (const auto& [node, program] :
         {std::pair{"fluid_node", fluid_program}, std::pair{"dem_node", dem_program}})
      if (!program.empty())
        run.stand_in = coflux::launch::StandIn{
            node, std::filesystem::absolute(program).string(), {}, /*as_node=*/true};
    return coflux::launch::run_scene(run);
  }
  if (*rp) return coflux::launch::replay_run(replay);
  if (*cred) {
    try {
      const auto c = coflux::launch::make_run_credentials(cred_dir, cred_run);
      std::cout << "CYCLONEDDS_URI="
                << coflux::launch::secured_dds_uri(
                       cred_base.empty() ? coflux::launch::default_dds_config() : cred_base, c)
                << "\n";
      return 0;
    } catch (const std::exception& e) {
      std::cerr << "coflux credentials: " << e.what() << "\n";
      return 1;
    }
  }
  if (*ev) {
    // The DEM's program holds the formulas; the launcher links no solver (docs/architecture.md).
    const std::string program = (std::filesystem::path(run.bin_dir) / "dem_eval").string();
    char* args[] = {const_cast<char*>(program.c_str()), nullptr};
    ::execv(program.c_str(), args);
    std::cerr << "coflux eval: cannot start " << program << "\n";
    return 1;
  }
  if (*keys) {
    const auto styles = coflux::launch::registered_styles(run.bin_dir);
    for (const auto& k : coflux::scene::all_keys()) {
      std::cout << k.path << "  (" << coflux::scene::kind_name(k.kind)
                << (k.unit.empty() ? "" : ", " + k.unit) << (k.required ? ", required" : "")
                << (k.default_toml ? ", default " + *k.default_toml : "") << ")";
      if (!k.choices.empty()) {
        std::cout << "  one of:";
        for (const auto& c : k.choices) std::cout << " " << c;
      }
      if (const auto it = styles.find(k.path); it != styles.end()) std::cout << "  " << it->second;
      std::cout << "\n    " << k.description << "\n";
    }
    return 0;
  }
  return 1;
}
