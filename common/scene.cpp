// Scene's public face (common/scene.hpp): loading entry points, the typed getters and fail();
// the work is done in scene_loader.cpp and its helpers.
#include "common/scene.hpp"

#include <cerrno>
#include <cstring>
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

Scene Scene::load_file(const std::string& path, const std::vector<std::string>& overrides) {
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
