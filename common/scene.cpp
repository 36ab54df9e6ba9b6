// Scene's public face (common/scene.hpp): loading entry points, the typed getters and fail();
// the work is done in scene_loader.cpp and its helpers.
#include "common/scene.hpp"

#include <cerrno>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "common/scene_detail.hpp"

namespace coflux::scene {

using detail::did_you_mean;
using detail::format_error;
using detail::Origin;
using detail::suggest_key;

namespace {

template <typename T>
const T& get_as(const Scene::Impl& impl, std::string_view key, Kind kind, std::string_view getter) {
  const Origin nowhere{};
  const KeySpec* spec = find_key(key);
  if (spec == nullptr) {
    throw SceneError(format_error(impl.source_name, nowhere, key,
                                  "not a scene key" + did_you_mean(suggest_key(key))));
  }
  if (spec->kind != kind) {
    throw SceneError(format_error(impl.source_name, nowhere, key,
                                  "is a " + std::string(kind_name(spec->kind)) +
                                      " key, read with " + std::string(getter) + "() which reads " +
                                      std::string(kind_name(kind))));
  }
  const auto it = impl.entries.find(key);
  if (it == impl.entries.end()) {
    throw SceneError(format_error(impl.source_name, nowhere, key, "not set and has no default"));
  }
  return std::get<T>(it->second.value);
}

}  // namespace

Scene::Scene(std::shared_ptr<const Impl> impl) : impl_(std::move(impl)) {}

namespace {

// Far above any scene (a listed bed of 100,000 beads is about 6 MB), far below what would exhaust
// memory: a device or a runaway file is refused, not read until the allocator gives up.
constexpr std::uintmax_t kMaxSceneBytes = 64u << 20;

bool valid_utf8(std::string_view s) {
  for (size_t i = 0; i < s.size();) {
    const auto c = static_cast<unsigned char>(s[i]);
    const size_t n = c < 0x80           ? 1
                     : (c >> 5) == 0x6  ? 2
                     : (c >> 4) == 0xe  ? 3
                     : (c >> 3) == 0x1e ? 4
                                        : 0;
    if (n == 0 || i + n > s.size()) return false;
    for (size_t k = 1; k < n; ++k)
      if ((static_cast<unsigned char>(s[i + k]) >> 6) != 0x2) return false;
    i += n;
  }
  return true;
}

// The text with every byte outside printable ASCII as \xNN, for a message that must itself be
// valid UTF-8 (summary.json holds it).
std::string escaped(std::string_view s) {
  std::string out;
  char buf[8];
  for (const char ch : s) {
    const auto c = static_cast<unsigned char>(ch);
    if (c >= 0x20 && c < 0x7f) {
      out += ch;
    } else {
      std::snprintf(buf, sizeof buf, "\\x%02x", c);
      out += buf;
    }
  }
  return out;
}

}  // namespace

Scene Scene::load_file(const std::string& path, const std::vector<std::string>& overrides) {
  namespace fs = std::filesystem;
  std::error_code ec;
  const auto status = fs::status(path, ec);
  if (!ec && fs::exists(status) && !fs::is_regular_file(status))
    throw SceneError(path +
                     ": not a regular file (a device, a FIFO or a folder): a scene is a "
                     "TOML file");
  const auto size = fs::file_size(path, ec);
  if (!ec && size > kMaxSceneBytes)
    throw SceneError(path + ": " + std::to_string(size) + " bytes; a scene is at most " +
                     std::to_string(kMaxSceneBytes >> 20) + " MiB (give many beads as " +
                     "particles.file)");
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    throw SceneError(path + ": cannot open scene file: " + std::strerror(errno));
  }
  std::ostringstream text;
  text << in.rdbuf();
  if (in.bad()) throw SceneError(path + ": cannot read scene file");
  return load_text(text.str(), path, overrides);
}

Scene Scene::load_text(std::string_view text, std::string_view source_name,
                       const std::vector<std::string>& overrides) {
  for (const auto& o : overrides)
    if (!valid_utf8(o))
      throw SceneError("--set " + escaped(o) + ": not valid UTF-8 (a scene is UTF-8 text)");
  return Scene(std::make_shared<const Impl>(detail::load_scene(text, source_name, overrides)));
}

bool Scene::has(std::string_view key) const {
  if (find_key(key) == nullptr) {
    throw SceneError(format_error(impl_->source_name, Origin{}, key,
                                  "not a scene key" + did_you_mean(suggest_key(key))));
  }
  return impl_->entries.find(key) != impl_->entries.end();
}

double Scene::get_double(std::string_view key) const {
  return get_as<double>(*impl_, key, Kind::Double, "get_double");
}

int64_t Scene::get_int(std::string_view key) const {
  return get_as<int64_t>(*impl_, key, Kind::Int, "get_int");
}

bool Scene::get_bool(std::string_view key) const {
  return get_as<bool>(*impl_, key, Kind::Bool, "get_bool");
}

std::string Scene::get_string(std::string_view key) const {
  return get_as<std::string>(*impl_, key, Kind::String, "get_string");
}

Vec3 Scene::get_vec3(std::string_view key) const {
  return get_as<Vec3>(*impl_, key, Kind::Vec3, "get_vec3");
}

std::array<int64_t, 3> Scene::get_int3(std::string_view key) const {
  return get_as<std::array<int64_t, 3>>(*impl_, key, Kind::Int3, "get_int3");
}

std::vector<std::string> Scene::get_strings(std::string_view key) const {
  return get_as<std::vector<std::string>>(*impl_, key, Kind::StringList, "get_strings");
}

std::vector<Vec3> Scene::get_vec3_list(std::string_view key) const {
  return get_as<std::vector<Vec3>>(*impl_, key, Kind::Vec3List, "get_vec3_list");
}

std::vector<double> Scene::get_doubles(std::string_view key) const {
  return get_as<std::vector<double>>(*impl_, key, Kind::DoubleList, "get_doubles");
}

void Scene::fail(std::string_view key, std::string_view message) const {
  const auto it = impl_->entries.find(key);
  if (it == impl_->entries.end()) {
    // Not set: the section's line is the closest place the user could add it.
    const KeySpec* spec = find_key(key);
    Origin origin{};
    if (spec != nullptr) {
      const auto section = impl_->sections.find(spec->section());
      if (section != impl_->sections.end()) origin = section->second;
    }
    throw SceneError(format_error(impl_->source_name, origin, key, message));
  }
  const Origin& origin = it->second.origin;
  std::string text(message);
  if (origin.where == Origin::Where::Default) text += " (the value is the default)";
  throw SceneError(format_error(impl_->source_name, origin, key, text));
}

std::string Scene::canonical_text() const { return impl_->canonical; }

uint64_t Scene::hash() const { return impl_->hash; }

const std::string& Scene::source_name() const { return impl_->source_name; }

const std::string& Scene::original_text() const { return impl_->original_text; }

const std::vector<std::string>& Scene::overrides() const { return impl_->overrides; }

}  // namespace coflux::scene
