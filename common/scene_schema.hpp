// The one declarative list of every key a scene file may contain: the keys of common/schema/ and
// those the styles declare beside their code (common/scene_keys.hpp), collected by the build. The
// loader validates against it, fills defaults from it and builds "did you mean" suggestions from
// it, and `coflux scene-keys` prints it, so declaring a key is the whole job of adding one.
#pragma once

#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace coflux::scene {

enum class Kind { Double, Int, Bool, String, Vec3, Int3, StringList, Vec3List, DoubleList };

struct Bound {
  double value = 0.0;
  bool exclusive = false;  // true: the bound itself is refused (> rather than >=)
};

struct KeySpec {
  std::string path;  // "section.name"
  Kind kind = Kind::Double;
  // Applied to every number of the value (each component of a Vec3/Int3, each list element).
  std::optional<Bound> min;
  std::optional<Bound> max;
  // Allowed values of a String, or of each element of a StringList; empty means any.
  std::vector<std::string> choices;
  // The default written as a TOML value ("3.0", "[0.0, 0.0, -9.81]", "\"explicit\""), so that the
  // help text can print it verbatim and it goes through the same validation as a file value.
  std::optional<std::string> default_toml;
  bool required = false;  // must appear whenever its section is present
  bool unique = false;    // StringList: a repeated element is an error
  std::string unit;       // SI unit for messages and help; empty when dimensionless
  std::string description;

  std::string_view section() const;  // part before the first dot
  std::string_view name() const;     // part after the first dot
};

struct SectionSpec {
  std::string name;
  bool required = false;  // the scene is refused without it
  std::string description;
};

// In the order the canonical text and the help list them.
const std::vector<SectionSpec>& all_sections();
const std::vector<KeySpec>& all_keys();

// nullptr when unknown.
const KeySpec* find_key(std::string_view path);
const SectionSpec* find_section(std::string_view name);

// "a number", "an array of 3 integers", ...: the phrase messages use for what a kind expects.
std::string_view kind_phrase(Kind kind);
// "Double", "Vec3", ...: for help output and programming-error messages.
std::string_view kind_name(Kind kind);

}  // namespace coflux::scene
