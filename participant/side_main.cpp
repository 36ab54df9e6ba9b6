#include "participant/side_main.hpp"

#include <cstdio>
#include <iostream>

#include "runtime/node_link.hpp"

namespace coflux::participant {
namespace {

int check_scene(const runtime::NodeOptions& opt, const SceneCheck& check) {
  std::vector<std::string> metrics;
  try {
    const scene::Scene s = runtime::load_given_scene(opt);
    if (check) metrics = check(s);
  } catch (const std::exception& e) {
    std::cerr << e.what() << "\n";
    return 2;
  }
  std::string list;
  for (const auto& m : metrics) list += (list.empty() ? "\"" : ", \"") + m + "\"";
  std::printf("{\"metrics\": [%s]}\n", list.c_str());
  return 0;
}

}  // namespace

int side_main(int argc, char** argv, const char* name, const char* description, msgs::Role role,
              const SideBody& body, const SceneCheck& check, const StyleList& styles,
              const ExtraOptions& extra) {
  CLI::App app{description};
  runtime::NodeOptions opt;
  runtime::add_node_options(app, opt, true);
  runtime::CheckpointOptions ck;
  runtime::add_checkpoint_options(app, ck);
  bool check_only = false;
  app.add_flag("--check-scene", check_only,
               "Check the scene (--scene, --set) against this side's styles and keys, print the "
               "figures of merit it computes as JSON and exit: 0 good, 2 refused (no bus)");
  bool list_styles = false;
  app.add_flag("--list-styles", list_styles,
               "Print the styles this side has registered, per scene key that names them, as JSON, "
               "and exit");
  app.get_option("--run-id")->required(false);
  if (extra) extra(app);
  CLI11_PARSE(app, argc, argv);
  if (list_styles) {
    std::string out;
    if (styles)
      for (const auto& [key, names] : styles()) {
        out += std::string(out.empty() ? "" : ", ") + "\"" + key + "\": [";
        for (size_t i = 0; i < names.size(); ++i)
          out += std::string(i ? ", " : "") + "\"" + names[i] + "\"";
        out += "]";
      }
    std::printf("{%s}\n", out.c_str());
    return 0;
  }
  if (check_only) return check_scene(opt, check);
  if (opt.run_id.empty()) return app.exit(CLI::RequiredError("--run-id"));
  runtime::setup_logging(name, opt.log_level);
  runtime::install_interrupt_handlers();
  return runtime::run_node(opt, role,
                           [&](msgs::Bus& bus, const scene::Scene& s) { body(bus, s, ck); });
}

}  // namespace coflux::participant
