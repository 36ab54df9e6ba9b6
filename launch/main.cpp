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
#include <filesystem>
#include <iostream>

#include "common/scene_schema.hpp"
#include "launch/plot_command.hpp"
#include "launch/replay_launcher.hpp"
#include "launch/run_credentials.hpp"
#include "launch/run_launcher.hpp"
#include "launch/side_scene_check.hpp"
#include "launch/study_command.hpp"

int main(int argc, char** argv) {
  CLI::App app{"coflux: CFD-DEM co-simulation over Cyclone DDS"};
  app.require_subcommand(1);

  coflux::launch::RunRequest run;
  run.bin_dir = std::filesystem::read_symlink("/proc/self/exe").parent_path().string();
  auto* r = app.add_subcommand(
      "run", "Run a scene: coupler, fluid_node and dem_node as separate processes");
  r->add_option("scene", run.scene_file, "Scene file (TOML); default: the embedded default scene")
      ->check(CLI::ExistingFile);
  r->add_option("--out", run.out_dir, "Output folder (default: runs/<scene>-<date>-<time>)");
  r->add_option("--set", run.overrides,
                "Override a scene key, e.g. --set particles.diameter=3e-3 (repeatable)")
      ->take_all();
  r->add_option(
       "--dds-config", run.dds_config,
       "Cyclone DDS configuration (default: launch/cyclonedds-loopback.xml, loopback only)")
      ->check(CLI::ExistingFile);
  r->add_flag("--quiet", run.quiet, "No progress or summary on the terminal");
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
                 "(repeatable)")
      ->take_all();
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

  CLI11_PARSE(app, argc, argv);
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
