#include "launch/plot_command.hpp"

#include "launch/python_helper.hpp"

namespace coflux::launch {

CLI::App* add_plot_command(CLI::App& app, PlotRequest& req) {
  auto* p = app.add_subcommand(
      "plot",
      "Plot a run (bed height, pressure drop, balance, kinetic energy; with an inlet table also "
      "dP and bed height against U) into RUN_DIR/plots/");
  // Not ExistingDirectory: the script says what is wrong with a folder in its own words.
  p->add_option("run_dir", req.run_dir, "A run folder (run.h5, summary.json)")->required();
  p->add_option("--out", req.out_dir, "Where the PNGs go (default: RUN_DIR/plots)");
  p->add_option("--csv", req.csv, "Also write the pressure-drop and bed-height time series here");
  return p;
}

int plot_run(const PlotRequest& req) {
  std::vector<std::string> args{req.run_dir};
  if (!req.out_dir.empty()) args.insert(args.end(), {"--out", req.out_dir});
  if (!req.csv.empty()) args.insert(args.end(), {"--csv", req.csv});
  return exec_python(plot_script("coflux_plot.py"), args);
}

}  // namespace coflux::launch
