#include "common/scene_schema.hpp"

#include <algorithm>
#include <utility>

namespace coflux::scene {

namespace {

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

}  // namespace

std::string_view KeySpec::section() const {
  std::string_view p = path;
  return p.substr(0, p.find('.'));
}

std::string_view KeySpec::name() const {
  std::string_view p = path;
  const auto dot = p.find('.');
  return dot == std::string_view::npos ? std::string_view{} : p.substr(dot + 1);
}

const std::vector<SectionSpec>& all_sections() {
  static const std::vector<SectionSpec> sections = {
      {"scene", true, "what the run is and how long it lasts"},
      {"domain", true, "the fluid grid: box corners and cells"},
      {"coupling", true, "how and how often fluid and DEM exchange data"},
      {"fluid", false, "the continuous phase"},
      {"gravity", false, "body acceleration"},
      {"particles", false, "the particles' properties and initial state"},
      {"dem", false, "the DEM integrator and the forces it applies"},
      {"drag", false, "fluid-particle drag law"},
      {"contacts", false, "particle-particle contact model"},
      {"output", false, "what a run reports"},
  };
  return sections;
}

const std::vector<KeySpec>& all_keys() {
  using K = Kind;
  static const std::vector<KeySpec> keys = {
      Key("scene.name", K::String, "name of the scene, used in run records").mandatory(),
      Key("scene.duration", K::Double, "simulated time to run").gt(0).mandatory().in("s"),
      Key("scene.description", K::String, "free text about the scene"),

      Key("domain.lo", K::Vec3, "lower corner of the fluid domain").mandatory().in("m"),
      Key("domain.hi", K::Vec3, "upper corner of the fluid domain").mandatory().in("m"),
      Key("domain.cells", K::Int3, "number of fluid cells along x, y, z")
          .ge(1)
          .le(4096)
          .mandatory(),

      Key("coupling.scheme", K::String, "coupling scheme between fluid and DEM")
          .one_of({"explicit", "semi_implicit", "one_way"})
          .or_default(R"("explicit")"),
      Key("coupling.interval", K::Double, "simulated time between two data exchanges")
          .gt(0)
          .le(1)
          .mandatory()
          .in("s"),
      Key("coupling.ready_timeout", K::Double,
          "how long the coupler waits for the nodes to come up")
          .gt(0)
          .or_default("30.0")
          .in("s"),
      Key("coupling.step_deadline", K::Double, "longest wall time one coupling step may take")
          .gt(0)
          .or_default("60.0")
          .in("s"),

      Key("fluid.model", K::String,
          "fluid solver: prescribed reservoir or volume-averaged Navier-Stokes")
          .one_of({"reservoir", "vans"})
          .or_default(R"("reservoir")"),
      Key("fluid.density", K::Double, "fluid density").gt(0).mandatory().in("kg/m^3"),
      Key("fluid.viscosity", K::Double, "dynamic viscosity of the fluid")
          .gt(0)
          .mandatory()
          .in("Pa s"),
      Key("fluid.velocity", K::Vec3, "the reservoir's prescribed interstitial velocity")
          .or_default("[0.0, 0.0, 0.0]")
          .in("m/s"),

      Key("gravity.g", K::Vec3, "gravitational acceleration")
          .or_default("[0.0, 0.0, -9.81]")
          .in("m/s^2"),

      Key("particles.diameter", K::Double, "particle diameter").gt(0).le(1).mandatory().in("m"),
      Key("particles.density", K::Double, "particle material density")
          .gt(0)
          .mandatory()
          .in("kg/m^3"),
      Key("particles.positions", K::Vec3List, "initial particle centres").mandatory().in("m"),
      Key("particles.velocities", K::Vec3List,
          "initial particle velocities, one per position (at rest if absent)")
          .in("m/s"),

      Key("dem.substeps", K::Int, "DEM steps per coupling interval")
          .ge(1)
          .le(100000)
          .or_default("10"),
      Key("dem.effects", K::StringList, "forces the DEM applies to the particles")
          .one_of({"gravity", "pressure_gradient", "drag"})
          .or_default(R"(["gravity", "pressure_gradient", "drag"])")
          .no_repeats(),

      Key("drag.law", K::String, "drag correlation").one_of({"paper"}).or_default(R"("paper")"),
      Key("drag.mn", K::Double, "exponent m*n of the porosity function eps^(-m*n)")
          .gt(0)
          .le(10)
          .or_default("3.0"),

      Key("contacts.model", K::String, "particle-particle contact model")
          .one_of({"none", "linear_spring_dashpot", "hertz_mindlin", "nscd"})
          .or_default(R"("none")"),
      Key("contacts.restitution", K::Double, "normal coefficient of restitution")
          .ge(0)
          .le(1)
          .or_default("0.9"),
      Key("contacts.friction", K::Double, "Coulomb friction coefficient")
          .ge(0)
          .le(10)
          .or_default("0.3"),

      // A metric listed twice would be computed and recorded twice under one name.
      Key("output.metrics", K::StringList, "metrics the run computes and records")
          .one_of({"terminal_velocity", "particle_count", "kinetic_energy"})
          .or_default("[]")
          .no_repeats(),
      Key("output.progress_every", K::Int, "coupling steps between progress reports")
          .ge(1)
          .or_default("1"),
  };
  return keys;
}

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
