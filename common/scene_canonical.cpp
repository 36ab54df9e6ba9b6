// The canonical text of a scene: the resolved values as TOML, sections and keys in schema order,
// numbers in shortest round-trip form, so equal scenes give byte-equal text; and its hash.
#include <string>

#include "common/scene_detail.hpp"

namespace coflux::scene::detail {

namespace {

// As format_number, but always a TOML float (never mistaken for an integer when read back).
std::string format_toml_double(double v) {
  std::string s = format_number(v);
  if (s.find_first_of(".eEn") == std::string::npos) s += ".0";
  return s;
}

std::string to_toml(const Value& value) {
  struct Visitor {
    std::string operator()(double v) const { return format_toml_double(v); }
    std::string operator()(int64_t v) const { return std::to_string(v); }
    std::string operator()(bool v) const { return v ? "true" : "false"; }
    std::string operator()(const std::string& v) const { return quote_toml(v); }
    // Appended piece by piece: the same text as "[" + ... + "]", which GCC 12 wrongly warns
    // about (-Wrestrict) once inlined.
    std::string operator()(const Vec3& v) const {
      std::string out = "[";
      out += format_toml_double(v.x()) + ", " + format_toml_double(v.y()) + ", ";
      out += format_toml_double(v.z()) + "]";
      return out;
    }
    std::string operator()(const std::array<int64_t, 3>& v) const {
      std::string out = "[";
      out += std::to_string(v[0]) + ", " + std::to_string(v[1]) + ", ";
      out += std::to_string(v[2]) + "]";
      return out;
    }
    std::string operator()(const std::vector<std::string>& v) const {
      std::string out = "[";
      for (size_t i = 0; i < v.size(); ++i) out += (i ? ", " : "") + quote_toml(v[i]);
      return out + "]";
    }
    std::string operator()(const std::vector<Vec3>& v) const {
      std::string out = "[";
      for (size_t i = 0; i < v.size(); ++i) out += (i ? ", " : "") + (*this)(v[i]);
      return out + "]";
    }
    std::string operator()(const std::vector<double>& v) const {
      std::string out = "[";
      for (size_t i = 0; i < v.size(); ++i) out += (i ? ", " : "") + format_toml_double(v[i]);
      return out + "]";
    }
  };
  return std::visit(Visitor{}, value);
}

}  // namespace

std::string build_canonical(const Scene::Impl& impl) {
  std::string out;
  for (const auto& section : all_sections()) {
    std::string body;
    for (const auto& key : all_keys()) {
      if (key.section() != section.name) continue;
      const auto it = impl.entries.find(key.path);
      if (it == impl.entries.end()) continue;
      body += std::string(key.name()) + " = " + to_toml(it->second.value) + "\n";
    }
    if (body.empty()) continue;
    if (!out.empty()) out += "\n";
    out += "[" + section.name + "]\n" + body;
  }
  return out;
}

uint64_t fnv1a64(std::string_view s) {
  uint64_t h = 0xcbf29ce484222325ULL;
  for (const char c : s) {
    h ^= static_cast<unsigned char>(c);
    h *= 0x100000001b3ULL;
  }
  return h;
}

}  // namespace coflux::scene::detail
