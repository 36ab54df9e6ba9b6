#pragma once
// The `coflux plot RUN_DIR` subcommand: hands the run folder to launch/plot/coflux_plot.py.
#include <CLI/CLI.hpp>
#include <string>

namespace coflux::launch {

struct PlotRequest {
  std::string run_dir;
  std::string out_dir;  // empty: RUN_DIR/plots
  std::string csv;      // empty: no CSV
};

CLI::App* add_plot_command(CLI::App& app, PlotRequest& req);

// Runs the script in the launcher's place; returns only when it cannot be started.
int plot_run(const PlotRequest& req);

}  // namespace coflux::launch
