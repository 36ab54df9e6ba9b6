#include "launch/study_command.hpp"

namespace coflux::launch {

CLI::App* add_study_command(CLI::App& app, StudyRequest& req) {
  auto* s = app.add_subcommand(
      "study",
      "Run variants of a scene (every combination of the --vary values) and tabulate the error "
      "of figures of merit against wall time, with the Pareto front");
  s->add_option("scene", req.scene_file, "Scene file (TOML)")->required()->check(CLI::ExistingFile);
  s->add_option("--vary", req.varies,
                "KEY=V1,V2,...: a scene key and its values (repeatable; commas inside [] or "
                "quotes belong to a value)")
      ->required()
      ->allow_extra_args(false);
  s->add_option("--metric", req.metrics,
                "A figure of merit, summary.json metrics.NAME (repeatable; default: the names of "
                "--reference NAME=VALUE)")
      ->allow_extra_args(false);
  s->add_option("--reference", req.references,
                "What the error is against: 'finest' (the --finest variant, else the last) or "
                "NAME=VALUE, an analytic or correlation value (repeatable)")
      ->required()
      ->allow_extra_args(false);
  s->add_option("--finest", req.finest, "KEY=V: the variant --reference finest means (repeatable)")
      ->allow_extra_args(false);
  s->add_option("--set", req.overrides, "Override a scene key in every variant (repeatable)")
      ->allow_extra_args(false);
  s->add_option("--out", req.out_dir,
                "Output folder (default: runs/study-<scene>-<date>-<time>); variant_NN/ in it");
  s->add_option("--dds-config", req.dds_config, "Cyclone DDS configuration (default: loopback)")
      ->check(CLI::ExistingFile);
  s->add_flag("--no-plot", req.no_plot, "Write study.csv and study.md only");
  return s;
}

}  // namespace coflux::launch
