// A scene: the validated, default-filled description of one run, read from a TOML file plus
// command-line overrides. Every key is declared in scene_schema.hpp; nothing outside the schema
// gets in, so a typo in a scene file is an error rather than a silently ignored setting.
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <memory>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace coflux::scene {

using Vec3 = Eigen::Vector3d;

// Thrown for every bad scene; what() is "FILE:LINE: KEY: message" (LINE omitted only when truly
// unknown). When a --set override is the culprit, "--set KEY=VALUE" stands in for "FILE:LINE".
class SceneError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class Scene {
 public:
  // Parse TOML, apply overrides ("key=value", value parsed as a TOML value; if it does not parse
  // as TOML, it is taken as a bare string, so `--set drag.law=paper` works), validate every key
  // against the schema, fill in defaults. Throws SceneError.
  static Scene load_file(const std::string& path, const std::vector<std::string>& overrides = {});
  static Scene load_text(std::string_view text, std::string_view source_name,
                         const std::vector<std::string>& overrides = {});

  // Present in the file, set by an override or filled from a default. Throws SceneError for a key
  // that is not in the schema, since asking about one is always a typo.
  bool has(std::string_view key) const;
  // Getters throw SceneError naming the key if the key is not in the schema, is of another kind
  // than the getter reads, or is absent and has no default.
  double get_double(std::string_view key) const;  // integers in the file are accepted for doubles
  int64_t get_int(std::string_view key) const;
  bool get_bool(std::string_view key) const;
  std::string get_string(std::string_view key) const;
  Vec3 get_vec3(std::string_view key) const;
  std::array<int64_t, 3> get_int3(std::string_view key) const;
  std::vector<std::string> get_strings(std::string_view key) const;
  std::vector<Vec3> get_vec3_list(std::string_view key) const;
  std::vector<double> get_doubles(std::string_view key) const;

  // Throws SceneError "FILE:LINE: KEY: message" pointing at where KEY was set (the file line, or
  // "--set KEY=VALUE" when an override set it; for a default, the line of its section). For
  // cross-key checks done by callers, e.g. scene.fail("domain.hi", "must be above domain.lo").
  [[noreturn]] void fail(std::string_view key, std::string_view message) const;

  // The resolved scene (overrides applied, defaults filled) as TOML, sections and keys in schema
  // order, numbers in shortest round-trip form: equal scenes give byte-equal text.
  std::string canonical_text() const;
  uint64_t hash() const;                     // FNV-1a 64 of canonical_text()
  const std::string& source_name() const;    // file path, "<default scene>" or load_text's name
  const std::string& original_text() const;  // the text as read (comments kept), for the record
  const std::vector<std::string>& overrides() const;

  struct Impl;

 private:
  explicit Scene(std::shared_ptr<const Impl> impl);
  // Shared and immutable, so copying a Scene is cheap and copies never diverge.
  std::shared_ptr<const Impl> impl_;
};

}  // namespace coflux::scene
