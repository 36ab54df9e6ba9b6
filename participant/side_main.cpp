#include "participant/side_main.hpp"

#include "runtime/node_link.hpp"

namespace coflux::participant {

int side_main(int argc, char** argv, const char* name, const char* description, msgs::Role role,
              const SideBody& body) {
  CLI::App app{description};
  runtime::NodeOptions opt;
  runtime::add_node_options(app, opt, true);
  runtime::CheckpointOptions ck;
  runtime::add_checkpoint_options(app, ck);
  CLI11_PARSE(app, argc, argv);
  runtime::setup_logging(name, opt.log_level);
  runtime::install_interrupt_handlers();
  return runtime::run_node(opt, role,
                           [&](msgs::Bus& bus, const scene::Scene& s) { body(bus, s, ck); });
}

}  // namespace coflux::participant
