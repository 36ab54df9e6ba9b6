#include "coupler/checkpoint.hpp"

#include <filesystem>

namespace coflux::coupler {

std::string write_checkpoint(const std::string& step_dir, const checkpoint::Header& header,
                             const BalanceAudit& audit, const Recorder* recorder) {
  StateBlock s;
  audit.save_state(s);
  s.put_count("record.present", recorder ? 1 : 0);
  if (recorder) recorder->save_state(s);
  return checkpoint::write(step_dir, header, s);
}

checkpoint::Contents read_checkpoint(const std::string& step_dir, const scene::Scene& scene,
                                     uint64_t grid_hash) {
  const std::string file = checkpoint::file_in(step_dir, "coupler");
  auto c = checkpoint::read(file);
  checkpoint::check_matches(file, c.header, "coupler", scene.hash(), grid_hash);
  const std::string name = std::filesystem::path(step_dir).filename().string();
  if (name != checkpoint::step_dir_name(c.header.step))
    throw StateError(file + ": holds step " + std::to_string(c.header.step) +
                     ", not that of its folder " + name);
  return c;
}

}  // namespace coflux::coupler
