#include "participant/side_main.hpp"

#include "msgs/node_link.hpp"

namespace coflux::participant {

int side_main(int argc, char** argv, const char* name, const char* description, msgs::Role role,
              const SideBody& body) {
  CLI::App app{description};
  msgs::NodeOptions opt;
  msgs::add_node_options(app, opt, true);
  msgs::CheckpointOptions ck;
  msgs::add_checkpoint_options(app, ck);
  CLI11_PARSE(app, argc, argv);
  msgs::setup_logging(name, opt.log_level);
  msgs::install_interrupt_handlers();
  return msgs::run_node(opt, role,
                        [&](msgs::Bus& bus, const scene::Scene& s) { body(bus, s, ck); });
}

}  // namespace coflux::participant
