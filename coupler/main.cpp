// coupler: owns the clock of a coflux run. Started by `coflux run`, or by hand:
//   coupler --run-id RUN --scene SCENE.toml [--set key=value]... [--out DIR]
#include <spdlog/spdlog.h>

#include <filesystem>
#include <fstream>

#include "coupler/coupler.hpp"
#include "runtime/node_link.hpp"
#include "runtime/node_options.hpp"

int main(int argc, char** argv) {
  CLI::App app{"coflux coupler: releases each coupling step and audits the exchanged momentum"};
  coflux::runtime::NodeOptions opt;
  coflux::coupler::CouplerOptions copt;
  coflux::runtime::add_node_options(app, opt, false);
  app.add_option("--out", copt.out_dir,
                 "Folder for coupler.json and the record run.h5 + run.xdmf (created if missing)");
  app.add_flag("--progress", copt.progress, "Print machine-readable progress lines on stdout");
  app.add_flag("--audit-only", copt.audit_only,
               "Report the momentum balance without enforcing it (a replay with a changed live "
               "side, whose recorded side cannot answer it)");
  coflux::runtime::CheckpointOptions ck;
  coflux::runtime::add_checkpoint_options(app, ck);
  CLI11_PARSE(app, argc, argv);
  copt.checkpoint_dir = ck.dir;
  copt.resume = ck.resume;
  coflux::runtime::setup_logging("coupler", opt.log_level);
  coflux::runtime::install_interrupt_handlers();
  if (!copt.out_dir.empty()) std::filesystem::create_directories(copt.out_dir);
  coflux::runtime::tune_allocator_for_large_samples();
  try {
    coflux::msgs::Bus bus(opt.run_id);
    const auto scene = coflux::runtime::obtain_scene(bus, opt);
    coflux::coupler::Coupler c(bus, scene, copt);
    return c.run();
  } catch (const std::exception& e) {
    spdlog::error("{}", e.what());
    if (!copt.out_dir.empty()) {
      std::ofstream f(copt.out_dir + "/coupler.json");
      f << nlohmann::json{{"status", "error"}, {"error", e.what()}}.dump(2) << "\n";
    }
    return 2;
  }
}
