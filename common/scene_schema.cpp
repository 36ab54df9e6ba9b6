#include "common/scene_schema.hpp"

#include <algorithm>
#include <utility>

#include "common/schema/key_builder.hpp"

namespace coflux::scene {

std::string_view KeySpec::section() const {
  std::string_view p = path;
  return p.substr(0, p.find('.'));
}

std::string_view KeySpec::name() const {
  std::string_view p = path;
  const auto dot = p.find('.');
  return dot == std::string_view::npos ? std::string_view{} : p.substr(dot + 1);
}

namespace {
struct Schema {
  std::vector<SectionSpec> sections;
  std::vector<KeySpec> keys;
  Schema() {
    schema::add_run_keys(sections, keys);
    schema::add_fluid_keys(sections, keys);
    schema::add_dem_keys(sections, keys);
    schema::add_output_keys(sections, keys);
    schema::add_style_keys(keys);
  }
};
const Schema& schema_table() {
  static const Schema s;
  return s;
}
}  // namespace

const std::vector<SectionSpec>& all_sections() { return schema_table().sections; }
const std::vector<KeySpec>& all_keys() { return schema_table().keys; }

const KeySpec* find_key(std::string_view path) {
  const auto& keys = all_keys();
  const auto it =
      std::find_if(keys.begin(), keys.end(), [&](const KeySpec& k) { return k.path == path; });
  return it == keys.end() ? nullptr : &*it;
}

const SectionSpec* find_section(std::string_view name) {
  const auto& sections = all_sections();
  const auto it = std::find_if(sections.begin(), sections.end(),
                               [&](const SectionSpec& s) { return s.name == name; });
  return it == sections.end() ? nullptr : &*it;
}

std::string_view kind_phrase(Kind kind) {
  switch (kind) {
    case Kind::Double:
      return "a number";
    case Kind::Int:
      return "an integer";
    case Kind::Bool:
      return "a boolean";
    case Kind::String:
      return "a string";
    case Kind::Vec3:
      return "an array of 3 numbers";
    case Kind::Int3:
      return "an array of 3 integers";
    case Kind::StringList:
      return "an array of strings";
    case Kind::Vec3List:
      return "an array of [x, y, z] arrays";
    case Kind::DoubleList:
      return "an array of numbers";
  }
  return "a value";
}

std::string_view kind_name(Kind kind) {
  switch (kind) {
    case Kind::Double:
      return "Double";
    case Kind::Int:
      return "Int";
    case Kind::Bool:
      return "Bool";
    case Kind::String:
      return "String";
    case Kind::Vec3:
      return "Vec3";
    case Kind::Int3:
      return "Int3";
    case Kind::StringList:
      return "StringList";
    case Kind::Vec3List:
      return "Vec3List";
    case Kind::DoubleList:
      return "DoubleList";
  }
  return "?";
}

}  // namespace coflux::scene
