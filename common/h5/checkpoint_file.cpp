#include "common/h5/checkpoint_file.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <sstream>

#include "common/h5/file.hpp"

namespace coflux::checkpoint {

namespace fs = std::filesystem;

std::string step_dir_name(uint64_t step) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "step_%09llu", static_cast<unsigned long long>(step));
  return buf;
}

std::string file_in(const std::string& step_dir, const std::string& role) {
  return (fs::path(step_dir) / (role + ".h5")).string();
}

namespace {

// The rename below is atomic only for data already on disk; without the fsync a crash of the
// machine (not just of the process) could leave the new name on an empty file.
void sync_file(const std::string& path) {
  const int fd = ::open(path.c_str(), O_RDONLY);
  if (fd < 0) throw StateError(path + ": cannot open to sync");
  const int rc = ::fsync(fd);
  ::close(fd);
  if (rc != 0) throw StateError(path + ": fsync failed");
}

// FNV-1a, 64 bits, over everything the file holds: a bit flipped anywhere in the state, the scene
// or the header changes it (docs/reliability.md).
class Checksum {
 public:
  void add(const void* data, size_t n) {
    const auto* b = static_cast<const unsigned char*>(data);
    for (size_t i = 0; i < n; ++i) h_ = (h_ ^ b[i]) * 0x100000001b3ULL;
  }
  void add(const std::string& s) {
    add_count(s.size());
    add(s.data(), s.size());
  }
  void add_count(uint64_t v) { add(&v, sizeof v); }
  uint64_t value() const { return h_; }

 private:
  uint64_t h_ = 0xcbf29ce484222325ULL;
};

uint64_t checksum_of(const Header& h, const StateBlock& state) {
  Checksum c;
  c.add(h.role);
  c.add_count(h.step);
  c.add(&h.time, sizeof h.time);
  c.add_count(h.scene_hash);
  c.add_count(h.grid_hash);
  c.add(h.scene_text);
  c.add(h.run_id);
  for (const auto& [k, v] : state.reals) {
    c.add(k);
    c.add_count(v.size());
    c.add(v.data(), v.size() * sizeof(double));
  }
  for (const auto& [k, v] : state.counts) {
    c.add(k);
    c.add_count(v.size());
    c.add(v.data(), v.size() * sizeof(uint64_t));
  }
  return c.value();
}

std::vector<std::string> split_lines(const std::string& s) {
  std::vector<std::string> out;
  std::istringstream in(s);
  for (std::string l; std::getline(in, l);)
    if (!l.empty()) out.push_back(l);
  return out;
}

}  // namespace

std::string write(const std::string& step_dir, const Header& h, const StateBlock& state) {
  // Names become dataset names in one group: a '/' would name a group that is not there.
  for (const auto& [k, v] : state.reals)
    if (k.empty() || k.find('/') != std::string::npos)
      throw StateError("checkpoint array name '" + k + "' is empty or holds a '/'");
  for (const auto& [k, v] : state.counts)
    if (k.empty() || k.find('/') != std::string::npos)
      throw StateError("checkpoint array name '" + k + "' is empty or holds a '/'");
  fs::create_directories(step_dir);
  const std::string path = file_in(step_dir, h.role), tmp = path + ".tmp";
  {
    h5::File f = h5::File::create(tmp);
    h5::Group& root = f.root();
    root.set_attribute("format", std::string(kFormat));
    root.set_attribute("role", h.role);
    root.set_attribute("step", std::vector<uint64_t>{h.step});
    root.set_attribute("time", std::vector<double>{h.time});
    root.set_attribute("scene_hash", std::vector<uint64_t>{h.scene_hash});
    root.set_attribute("grid_hash", std::vector<uint64_t>{h.grid_hash});
    root.set_attribute("scene", h.scene_text);
    root.set_attribute("run_id", h.run_id);
    root.set_attribute("what", "the " + h.role +
                                   " state of a coflux run after `step` coupling steps (t = "
                                   "`time` s); `coflux run --resume RUN_DIR` continues from it");
    // Two lists, so a reader knows each array's type without asking HDF5 (which would convert a
    // double to an integer on request).
    std::string reals, counts;
    h5::Group g = root.create_group("state");
    for (const auto& [k, v] : state.reals) {
      g.write_array(k, v);
      reals += k + "\n";
    }
    for (const auto& [k, v] : state.counts) {
      g.write_array(k, v);
      counts += k + "\n";
    }
    root.set_attribute("real_keys", reals);
    root.set_attribute("count_keys", counts);
    root.set_attribute("checksum", std::vector<uint64_t>{checksum_of(h, state)});
    f.flush();
  }
  sync_file(tmp);
  fs::rename(tmp, path);
  return path;
}

Contents read(const std::string& file) {
  const h5::File f = h5::File::open_read(file);
  const h5::Group& root = f.root();
  Contents c;
  const std::string format = root.string_attribute("format");
  if (format != kFormat)
    throw StateError(file + ": format '" + format + "', expected '" + kFormat + "'");
  c.header.role = root.string_attribute("role");
  c.header.step = root.u64_attribute("step").at(0);
  c.header.time = root.double_attribute("time").at(0);
  c.header.scene_hash = root.u64_attribute("scene_hash").at(0);
  c.header.grid_hash = root.u64_attribute("grid_hash").at(0);
  c.header.scene_text = root.string_attribute("scene");
  c.header.run_id = root.string_attribute("run_id");
  const h5::Group g = root.open_group("state");
  for (const auto& k : split_lines(root.string_attribute("real_keys")))
    c.state.reals[k] = g.read_array_double(k);
  for (const auto& k : split_lines(root.string_attribute("count_keys")))
    c.state.counts[k] = g.read_array_u64(k);
  const uint64_t stored = root.u64_attribute("checksum").at(0),
                 now = checksum_of(c.header, c.state);
  if (stored != now) {
    char buf[160];
    std::snprintf(buf, sizeof buf,
                  ": damaged (its checksum is %016llx, what it holds gives %016llx)",
                  static_cast<unsigned long long>(stored), static_cast<unsigned long long>(now));
    throw StateError(file + buf);
  }
  return c;
}

void check_matches(const std::string& file, const Header& h, const std::string& role,
                   uint64_t scene_hash, uint64_t grid_hash) {
  if (h.role != role)
    throw StateError(file + ": a checkpoint of the " + h.role + " side, not of the " + role);
  if (h.scene_hash != scene_hash) {
    char buf[160];
    std::snprintf(buf, sizeof buf,
                  ": written for scene %016llx, this process runs scene %016llx (a resumed run "
                  "takes the checkpoint's own scene, without --set)",
                  static_cast<unsigned long long>(h.scene_hash),
                  static_cast<unsigned long long>(scene_hash));
    throw StateError(file + buf);
  }
  if (h.grid_hash != grid_hash) throw StateError(file + ": written for another grid");
}

std::vector<std::pair<uint64_t, std::string>> complete_checkpoints(const std::string& root) {
  std::vector<std::pair<uint64_t, std::string>> out;
  if (!fs::is_directory(root)) return out;
  for (const auto& e : fs::directory_iterator(root)) {
    if (!e.is_directory()) continue;
    const std::string name = e.path().filename().string();
    unsigned long long step = 0;
    char rest = 0;
    if (std::sscanf(name.c_str(), "step_%llu%c", &step, &rest) != 1) continue;
    const bool all = std::all_of(kRoles.begin(), kRoles.end(), [&](const std::string& r) {
      return fs::is_regular_file(file_in(e.path().string(), r));
    });
    if (all) out.emplace_back(step, e.path().string());
  }
  std::sort(out.begin(), out.end());
  return out;
}

std::optional<std::pair<uint64_t, std::string>> newest_intact_checkpoint(
    const std::string& root, std::vector<std::string>* skipped) {
  auto found = complete_checkpoints(root);
  for (auto it = found.rbegin(); it != found.rend(); ++it) {
    std::string why;
    for (const auto& role : kRoles) {
      try {
        const Contents c = read(file_in(it->second, role));
        if (c.header.role != role || c.header.step != it->first)
          why = file_in(it->second, role) + ": holds the " + c.header.role + " side's step " +
                std::to_string(c.header.step);
      } catch (const std::exception& e) {
        why = e.what();
      }
      if (!why.empty()) break;
    }
    if (why.empty()) return *it;
    if (skipped) skipped->push_back(why);
  }
  return std::nullopt;
}

}  // namespace coflux::checkpoint
