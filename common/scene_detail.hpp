// Private to the scene loader (common/scene*.cpp): what a loaded scene holds and the helpers its
// files share. Not part of the scene API; include common/scene.hpp instead.
#pragma once

#include <toml++/toml.h>

#include <array>
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

#include "common/scene.hpp"
#include "common/scene_schema.hpp"

namespace coflux::scene {

namespace detail {

// Where a value came from, so that every message can point the user at the line to edit.
struct Origin {
  enum class Where { File, Override, Default, Nowhere };
  Where where = Where::Nowhere;
  int64_t line = 0;           // File: 1-based; 0 when toml++ gave none
  std::string override_text;  // Override: the --set argument exactly as given
};

using Value = std::variant<double, int64_t, bool, std::string, Vec3, std::array<int64_t, 3>,
                           std::vector<std::string>, std::vector<Vec3>, std::vector<double>>;

struct Entry {
  Value value;
  Origin origin;
};

// One problem found while loading; the loader gathers them and reports the first (throw_first).
struct Issue {
  Origin origin;
  std::string key;
  std::string message;
};

}  // namespace detail

struct Scene::Impl {
  std::string source_name;
  std::string original_text;
  std::vector<std::string> overrides;
  std::map<std::string, detail::Entry, std::less<>> entries;
  // Present sections and where they start.
  std::map<std::string, detail::Origin, std::less<>> sections;
  std::string canonical;
  uint64_t hash = 0;
};

namespace detail {

// scene_loader.cpp: parse, validate and default-fill a scene. Throws SceneError.
Scene::Impl load_scene(std::string_view text, std::string_view source_name,
                       const std::vector<std::string>& overrides);

// scene_messages.cpp: "FILE:LINE: KEY: message", and the pieces messages are made of.
std::string format_error(std::string_view source, const Origin& origin, std::string_view key,
                         std::string_view message);
[[noreturn]] void throw_first(std::string_view source, std::vector<Issue>& issues);
std::string format_number(double v);
std::string quote_toml(std::string_view s);
std::string describe_found(const toml::node& node);

// scene_suggestions.cpp: "did you mean".
std::string best_match(std::string_view wrong, const std::vector<std::string_view>& candidates);
std::string did_you_mean(std::string_view suggestion);
std::string suggest_key(std::string_view wrong);
std::string suggest_section(std::string_view wrong);

// scene_syntax_error.cpp: the key a TOML syntax error belongs to.
std::string trim(std::string_view s);
std::string key_at_syntax_error(std::string_view text, int64_t error_line);

// scene_value_checker.cpp: a TOML value checked against its KeySpec and converted; std::nullopt
// with the problems appended to `issues` when it does not fit.
std::optional<Value> check_value(const KeySpec& spec, const Origin& origin, const toml::node& node,
                                 std::vector<Issue>& issues);

// scene_canonical.cpp: the canonical text of a loaded scene, and its hash.
std::string build_canonical(const Scene::Impl& impl);
uint64_t fnv1a64(std::string_view s);

}  // namespace detail

}  // namespace coflux::scene
