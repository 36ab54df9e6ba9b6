// How the scene loader words what it reports: "FILE:LINE: KEY: message", the first of several
// problems, and the way values and TOML nodes are written inside a message.
#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>

#include "common/scene_detail.hpp"

namespace coflux::scene::detail {

namespace {

std::string location(std::string_view source, const Origin& origin) {
  switch (origin.where) {
    case Origin::Where::Override:
      return "--set " + origin.override_text;
    case Origin::Where::File:
    case Origin::Where::Default:
      if (origin.line > 0) return std::string(source) + ":" + std::to_string(origin.line);
      return std::string(source);
    case Origin::Where::Nowhere:
      break;
  }
  return std::string(source);
}

}  // namespace

std::string format_error(std::string_view source, const Origin& origin, std::string_view key,
                         std::string_view message) {
  std::string out = location(source, origin);
  out += ": ";
  if (!key.empty()) {
    out += key;
    out += ": ";
  }
  out += message;
  return out;
}

// Reports the first problem in reading order, so the user can fix the file top to bottom: file
// lines first, then overrides, then problems with no place (a missing section).
[[noreturn]] void throw_first(std::string_view source, std::vector<Issue>& issues) {
  auto rank = [](const Issue& i) {
    if (i.origin.where == Origin::Where::File && i.origin.line > 0) return 0;
    if (i.origin.where == Origin::Where::Override) return 1;
    return 2;
  };
  const auto it =
      std::min_element(issues.begin(), issues.end(), [&](const Issue& a, const Issue& b) {
        if (rank(a) != rank(b)) return rank(a) < rank(b);
        return a.origin.line < b.origin.line;
      });
  throw SceneError(format_error(source, it->origin, it->key, it->message));
}

// Shortest text that reads back to the same double, so canonical text is stable across round
// trips and messages show what the user wrote rather than 17 digits of noise.
std::string format_number(double v) {
  if (std::isnan(v)) return "nan";
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  char buf[64];
  const auto res = std::to_chars(buf, buf + sizeof(buf), v);
  return std::string(buf, res.ptr);
}

std::string quote_toml(std::string_view s) {
  std::string out = "\"";
  for (const char c : s) {
    const auto u = static_cast<unsigned char>(c);
    switch (c) {
      case '"':
        out += "\\\"";
        break;
      case '\\':
        out += "\\\\";
        break;
      case '\b':
        out += "\\b";
        break;
      case '\t':
        out += "\\t";
        break;
      case '\n':
        out += "\\n";
        break;
      case '\f':
        out += "\\f";
        break;
      case '\r':
        out += "\\r";
        break;
      default:
        if (u < 0x20 || u == 0x7f) {
          char buf[8];
          std::snprintf(buf, sizeof(buf), "\\u%04X", u);
          out += buf;
        } else {
          out += c;
        }
    }
  }
  out += '"';
  return out;
}

std::string describe_found(const toml::node& node) {
  switch (node.type()) {
    case toml::node_type::string:
      return "a string";
    case toml::node_type::integer:
      return "an integer";
    case toml::node_type::floating_point:
      return "a floating-point number";
    case toml::node_type::boolean:
      return "a boolean";
    case toml::node_type::array: {
      const auto n = node.as_array()->size();
      return "an array of " + std::to_string(n) + (n == 1 ? " element" : " elements");
    }
    case toml::node_type::table:
      return "a table";
    case toml::node_type::date:
      return "a date";
    case toml::node_type::time:
      return "a time";
    case toml::node_type::date_time:
      return "a date-time";
    case toml::node_type::none:
      break;
  }
  return "nothing";
}

}  // namespace coflux::scene::detail
