// replay_node: stands in for fluid_node or dem_node with a recorded run (see replay_node.hpp).
// Started by `coflux replay`, or by hand beside a coupler and the live other node:
//   replay_node --run-id RUN --recording RUN.h5 --as fluid|dem --scene SCENE.toml [--verdict FILE]
// SCENE.toml must be the recorded scene (its hash is checked); `coflux replay` writes it out.
#include <spdlog/spdlog.h>

#include <fstream>

#include "launch/replay_node.hpp"
#include "runtime/node_options.hpp"

int main(int argc, char** argv) {
  CLI::App app{
      "coflux replay_node: publishes one side of a recorded run, in lockstep with a live coupler"};
  coflux::runtime::NodeOptions opt;
  std::string recording, as, verdict_file;
  coflux::runtime::add_node_options(app, opt, false);
  app.add_option("--recording", recording, "The record of the run (run.h5)")
      ->required()
      ->check(CLI::ExistingFile);
  app.add_option("--as", as, "The side to replay")
      ->required()
      ->check(CLI::IsMember({"fluid", "dem"}));
  app.add_option("--verdict", verdict_file, "Where to write the comparison with the record (JSON)");
  CLI11_PARSE(app, argc, argv);
  coflux::runtime::setup_logging("replay_node", opt.log_level);
  coflux::runtime::install_interrupt_handlers();
  const auto role = as == "fluid" ? coflux::msgs::Role::fluid : coflux::msgs::Role::dem;
  if (opt.scene_file.empty()) {
    spdlog::error(
        "--scene is required: the recorded scene (coflux replay writes it to DIR/scene.toml)");
    return 2;
  }
  std::unique_ptr<coflux::launch::Recording> rec;
  try {
    rec = std::make_unique<coflux::launch::Recording>(recording);
  } catch (const std::exception& e) {
    spdlog::error("{}", e.what());
    return 2;
  }
  return coflux::runtime::run_node(
      opt, role, [&](coflux::msgs::Bus& bus, const coflux::scene::Scene& s) {
        coflux::launch::ReplayNode node(bus, s, *rec, role);
        try {
          node.run();
        } catch (...) {
          if (!verdict_file.empty()) std::ofstream(verdict_file) << node.verdict().dump(2) << "\n";
          throw;
        }
        if (!verdict_file.empty()) std::ofstream(verdict_file) << node.verdict().dump(2) << "\n";
      });
}
