#pragma once
// Private to the schema files: builds KeySpecs as one chained declaration per row.
#include <utility>
#include <vector>

#include "common/scene_schema.hpp"

namespace coflux::scene::schema {

// Chainable setters so each schema row reads as one declaration; it only ever builds KeySpecs.
struct Key : KeySpec {
  Key(std::string key_path, Kind key_kind, std::string text) {
    path = std::move(key_path);
    kind = key_kind;
    description = std::move(text);
  }
  Key&& gt(double v) && { return bound(min, v, true); }
  Key&& ge(double v) && { return bound(min, v, false); }
  Key&& le(double v) && { return bound(max, v, false); }
  Key&& one_of(std::vector<std::string> values) && {
    choices = std::move(values);
    return std::move(*this);
  }
  Key&& or_default(std::string toml_value) && {
    default_toml = std::move(toml_value);
    return std::move(*this);
  }
  Key&& mandatory() && {
    required = true;
    return std::move(*this);
  }
  Key&& no_repeats() && {
    unique = true;
    return std::move(*this);
  }
  Key&& in(std::string si_unit) && {
    unit = std::move(si_unit);
    return std::move(*this);
  }

 private:
  Key&& bound(std::optional<Bound>& b, double v, bool exclusive) {
    b = Bound{v, exclusive};
    return std::move(*this);
  }
};

// Each area of the scene declares its sections and keys in its own file (run_keys.cpp,
// fluid_keys.cpp, dem_keys.cpp); scene_schema.cpp puts them together in this order.
void add_run_keys(std::vector<SectionSpec>& sections, std::vector<KeySpec>& keys);
void add_fluid_keys(std::vector<SectionSpec>& sections, std::vector<KeySpec>& keys);
void add_dem_keys(std::vector<SectionSpec>& sections, std::vector<KeySpec>& keys);
void add_output_keys(std::vector<SectionSpec>& sections, std::vector<KeySpec>& keys);
// Last: the keys the styles declare beside their code (common/scene_keys.hpp), each after the
// built-in keys of its section.
void add_style_keys(std::vector<KeySpec>& keys);

}  // namespace coflux::scene::schema
