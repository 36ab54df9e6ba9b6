#include "common/scene.hpp"

#include <toml++/toml.h>

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <deque>
#include <fstream>
#include <map>
#include <optional>
#include <set>
#include <sstream>
#include <variant>

#include "common/default_scene.hpp"
#include "common/scene_schema.hpp"

namespace coflux::scene {

namespace {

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

}  // namespace

struct Scene::Impl {
  std::string source_name;
  std::string original_text;
  std::vector<std::string> overrides;
  std::map<std::string, Entry, std::less<>> entries;
  std::map<std::string, Origin, std::less<>> sections;  // present sections and where they start
  std::string canonical;
  uint64_t hash = 0;
};

namespace {

// ---------------------------------------------------------------------------------------------
// Message formatting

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

// Shortest text that reads back to the same double, so canonical text is stable across round
// trips and messages show what the user wrote rather than 17 digits of noise.
std::string format_number(double v) {
  if (std::isnan(v)) return "nan";
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  char buf[64];
  const auto res = std::to_chars(buf, buf + sizeof(buf), v);
  return std::string(buf, res.ptr);
}

// As format_number, but always a TOML float (never mistaken for an integer when read back).
std::string format_toml_double(double v) {
  std::string s = format_number(v);
  if (s.find_first_of(".eEn") == std::string::npos) s += ".0";
  return s;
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

std::string count(size_t n, std::string_view one, std::string_view many) {
  return std::to_string(n) + " " + std::string(n == 1 ? one : many);
}

std::string with_unit(std::string_view phrase, std::string_view unit) {
  std::string out(phrase);
  if (!unit.empty()) {
    out += " (";
    out += unit;
    out += ")";
  }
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

// ---------------------------------------------------------------------------------------------
// "Did you mean": optimal string alignment distance (Levenshtein plus adjacent transpositions,
// since swapped letters are the commonest typo).

size_t edit_distance(std::string_view a, std::string_view b) {
  std::vector<std::vector<size_t>> d(a.size() + 1, std::vector<size_t>(b.size() + 1));
  for (size_t i = 0; i <= a.size(); ++i) d[i][0] = i;
  for (size_t j = 0; j <= b.size(); ++j) d[0][j] = j;
  for (size_t i = 1; i <= a.size(); ++i) {
    for (size_t j = 1; j <= b.size(); ++j) {
      const size_t cost = a[i - 1] == b[j - 1] ? 0 : 1;
      d[i][j] = std::min({d[i - 1][j] + 1, d[i][j - 1] + 1, d[i - 1][j - 1] + cost});
      if (i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1]) {
        d[i][j] = std::min(d[i][j], d[i - 2][j - 2] + 1);
      }
    }
  }
  return d[a.size()][b.size()];
}

std::string_view last_segment(std::string_view path) {
  const auto dot = path.rfind('.');
  return dot == std::string_view::npos ? path : path.substr(dot + 1);
}

// Scales the tolerance with the length of the misspelt part, so "x" is not "corrected" to an
// unrelated one-letter key while "restitusion" still finds "restitution".
size_t suggestion_tolerance(std::string_view wrong) {
  const size_t n = last_segment(wrong).size();
  return std::clamp<size_t>((n + 1) / 2, 1, 3);
}

std::string best_match(std::string_view wrong, const std::vector<std::string_view>& candidates) {
  const size_t tolerance = suggestion_tolerance(wrong);
  std::string best;
  size_t best_distance = tolerance + 1;
  for (const auto c : candidates) {
    const size_t dist = edit_distance(wrong, c);
    if (dist < best_distance) {
      best_distance = dist;
      best = std::string(c);
    }
  }
  return best;
}

std::string did_you_mean(std::string_view suggestion) {
  if (suggestion.empty()) return "";
  return " (did you mean '" + std::string(suggestion) + "'?)";
}

// For an unknown "section.name" or bare name: the closest full key, else the one key elsewhere
// with exactly that name (a key put in the wrong section, or at top level without its section).
std::string suggest_key(std::string_view wrong) {
  std::vector<std::string_view> paths;
  for (const auto& k : all_keys()) paths.push_back(k.path);
  std::string best = best_match(wrong, paths);
  if (!best.empty()) return best;
  const auto leaf = last_segment(wrong);
  const KeySpec* unique = nullptr;
  for (const auto& k : all_keys()) {
    if (k.name() == leaf) {
      if (unique != nullptr) return "";
      unique = &k;
    }
  }
  return unique != nullptr ? unique->path : "";
}

std::string suggest_section(std::string_view wrong) {
  std::vector<std::string_view> names;
  for (const auto& s : all_sections()) names.push_back(s.name);
  return best_match(wrong, names);
}

// ---------------------------------------------------------------------------------------------
// Recovering the key of a TOML syntax error. toml++ only reports a position, but "line 12" alone
// makes the user count lines, so replay the text far enough to know which table header and which
// key-value statement the line belongs to. Tolerant by design: the text is known to be broken.

std::string trim(std::string_view s) {
  const auto b = s.find_first_not_of(" \t\r\n");
  if (b == std::string_view::npos) return "";
  const auto e = s.find_last_not_of(" \t\r\n");
  return std::string(s.substr(b, e - b + 1));
}

// `a . "b.c" . d` -> `a.b.c.d`: quotes dropped, segments joined, as the user thinks of the key.
std::string normalize_key(std::string_view raw) {
  std::string out;
  std::string segment;
  char quote = 0;
  auto flush = [&] {
    if (!out.empty()) out += '.';
    out += trim(segment);
    segment.clear();
  };
  for (const char c : raw) {
    if (quote != 0) {
      if (c == quote) {
        quote = 0;
      } else {
        segment += c;
      }
    } else if (c == '"' || c == '\'') {
      quote = c;
    } else if (c == '.') {
      flush();
    } else {
      segment += c;
    }
  }
  flush();
  return out;
}

std::string join_key(const std::string& table, const std::string& key) {
  if (table.empty()) return key;
  if (key.empty()) return table;
  return table + "." + key;
}

std::string key_at_syntax_error(std::string_view text, int64_t error_line) {
  std::string table;          // current [table] header
  std::string statement_key;  // key of the statement being read
  int depth = 0;              // open [ and { inside a value
  enum class Ml { None, Basic, Literal } multiline = Ml::None;

  int64_t line_no = 0;
  size_t pos = 0;
  while (pos <= text.size()) {
    const size_t end = std::min(text.find('\n', pos), text.size());
    const std::string_view line = text.substr(pos, end - pos);
    ++line_no;
    size_t i = 0;
    if (multiline == Ml::None && depth == 0) {
      // A new statement starts on this line.
      const std::string t = trim(line);
      if (!t.empty() && t[0] == '[') {
        std::string name = t.substr(std::min(t.find_first_not_of('['), t.size()));
        name = name.substr(0, name.find(']'));
        table = normalize_key(name);
        statement_key = table;
        i = line.size();  // a header holds no value whose brackets could span lines
      } else if (!t.empty() && t[0] != '#') {
        // The key runs to the first '=' outside quotes; without one, to the first blank.
        size_t k = 0;
        char quote = 0;
        while (k < line.size()) {
          const char c = line[k];
          if (quote != 0) {
            if (c == quote) quote = 0;
          } else if (c == '"' || c == '\'') {
            quote = c;
          } else if (c == '=' || c == '#') {
            break;
          }
          ++k;
        }
        std::string raw = trim(line.substr(0, k));
        if (k == line.size() || line[k] == '#') raw = raw.substr(0, raw.find_first_of(" \t"));
        statement_key = join_key(table, normalize_key(raw));
        i = k < line.size() && line[k] == '=' ? k + 1 : line.size();
      }
    }
    if (line_no == error_line) return statement_key;
    // Track strings and brackets through the rest of the line.
    while (i < line.size()) {
      const char c = line[i];
      if (multiline == Ml::Basic) {
        if (c == '\\') {
          i += 2;
          continue;
        }
        if (line.substr(i, 3) == "\"\"\"") {
          multiline = Ml::None;
          i += 3;
          continue;
        }
        ++i;
        continue;
      }
      if (multiline == Ml::Literal) {
        if (line.substr(i, 3) == "'''") {
          multiline = Ml::None;
          i += 3;
          continue;
        }
        ++i;
        continue;
      }
      if (c == '#') break;
      if (line.substr(i, 3) == "\"\"\"") {
        multiline = Ml::Basic;
        i += 3;
        continue;
      }
      if (line.substr(i, 3) == "'''") {
        multiline = Ml::Literal;
        i += 3;
        continue;
      }
      if (c == '"' || c == '\'') {
        ++i;
        while (i < line.size() && line[i] != c) i += (c == '"' && line[i] == '\\') ? 2 : 1;
        ++i;
        continue;
      }
      if (c == '[' || c == '{') ++depth;
      if ((c == ']' || c == '}') && depth > 0) --depth;
      ++i;
    }
    if (end == text.size()) break;
    pos = end + 1;
  }
  return statement_key;
}

// ---------------------------------------------------------------------------------------------
// Validation

struct Issue {
  Origin origin;
  std::string key;
  std::string message;
};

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

// A problem inside an array points at the element's own line when the array spans several.
Origin at_node(const Origin& origin, const toml::node& node) {
  Origin o = origin;
  if (o.where == Origin::Where::File && node.source().begin.line > 0) {
    o.line = node.source().begin.line;
  }
  return o;
}

class Checker {
 public:
  Checker(const KeySpec& spec, const Origin& origin, std::vector<Issue>& issues)
      : spec_(spec), origin_(origin), issues_(issues) {}

  std::optional<Value> convert(const toml::node& node) {
    switch (spec_.kind) {
      case Kind::Double: {
        const auto v = number(node, "");
        if (!v) return std::nullopt;
        return Value{*v};
      }
      case Kind::Int: {
        const auto v = integer(node, "");
        if (!v) return std::nullopt;
        return Value{*v};
      }
      case Kind::Bool:
        if (const auto* b = node.as_boolean()) return Value{b->get()};
        type_error(node, "", kind_phrase(spec_.kind));
        return std::nullopt;
      case Kind::String: {
        auto s = string(node, "");
        if (!s) return std::nullopt;
        return Value{std::move(*s)};
      }
      case Kind::Vec3: {
        auto v = vec3(node, "");
        if (!v) return std::nullopt;
        return Value{*v};
      }
      case Kind::Int3: {
        const auto* arr = array_of(node, "", 3);
        if (arr == nullptr) return std::nullopt;
        std::array<int64_t, 3> out{};
        bool ok = true;
        for (size_t i = 0; i < 3; ++i) {
          const auto v = integer(*arr->get(i), index(i));
          ok = ok && v.has_value();
          if (v) out[i] = *v;
        }
        if (!ok) return std::nullopt;
        return Value{out};
      }
      case Kind::StringList: {
        const auto* arr = array_of(node, "", std::nullopt);
        if (arr == nullptr) return std::nullopt;
        std::vector<std::string> out;
        bool ok = true;
        for (size_t i = 0; i < arr->size(); ++i) {
          auto s = string(*arr->get(i), index(i));
          if (!s) {
            ok = false;
            continue;
          }
          if (spec_.unique && std::find(out.begin(), out.end(), *s) != out.end()) {
            report(at_node(origin_, *arr->get(i)),
                   prefixed(index(i), quote_toml(*s) + " is listed twice"));
            ok = false;
          }
          out.push_back(std::move(*s));
        }
        if (!ok) return std::nullopt;
        return Value{std::move(out)};
      }
      case Kind::Vec3List: {
        const auto* arr = array_of(node, "", std::nullopt);
        if (arr == nullptr) return std::nullopt;
        std::vector<Vec3> out;
        bool ok = true;
        for (size_t i = 0; i < arr->size(); ++i) {
          const auto v = vec3(*arr->get(i), index(i));
          ok = ok && v.has_value();
          if (v) out.push_back(*v);
        }
        if (!ok) return std::nullopt;
        return Value{std::move(out)};
      }
      case Kind::DoubleList: {
        const auto* arr = array_of(node, "", std::nullopt);
        if (arr == nullptr) return std::nullopt;
        std::vector<double> out;
        bool ok = true;
        for (size_t i = 0; i < arr->size(); ++i) {
          const auto v = number(*arr->get(i), index(i));
          ok = ok && v.has_value();
          if (v) out.push_back(*v);
        }
        if (!ok) return std::nullopt;
        return Value{std::move(out)};
      }
    }
    return std::nullopt;
  }

 private:
  static std::string index(size_t i) { return "[" + std::to_string(i) + "]"; }

  static std::string prefixed(const std::string& where, std::string_view message) {
    return where.empty() ? std::string(message) : "element " + where + ": " + std::string(message);
  }

  void report(const Origin& origin, std::string message) {
    issues_.push_back(Issue{origin, spec_.path, std::move(message)});
  }

  void type_error(const toml::node& node, const std::string& where, std::string_view expected) {
    report(at_node(origin_, node), prefixed(where, "expected " + with_unit(expected, spec_.unit) +
                                                       ", found " + describe_found(node)));
  }

  bool check_range(const toml::node& node, const std::string& where, double v) {
    const bool low_ok =
        !spec_.min || (spec_.min->exclusive ? v > spec_.min->value : v >= spec_.min->value);
    const bool high_ok =
        !spec_.max || (spec_.max->exclusive ? v < spec_.max->value : v <= spec_.max->value);
    if (low_ok && high_ok) return true;
    std::string rule;
    if (spec_.min && spec_.max) {
      rule = std::string("in ") + (spec_.min->exclusive ? "(" : "[") +
             format_number(spec_.min->value) + ", " + format_number(spec_.max->value) +
             (spec_.max->exclusive ? ")" : "]");
    } else if (spec_.min) {
      rule = (spec_.min->exclusive ? "> " : ">= ") + format_number(spec_.min->value);
    } else {
      rule = (spec_.max->exclusive ? "< " : "<= ") + format_number(spec_.max->value);
    }
    const std::string unit = spec_.unit.empty() ? "" : " " + spec_.unit;
    report(at_node(origin_, node),
           prefixed(where, "must be " + rule + unit + ", got " + format_number(v) + unit));
    return false;
  }

  std::optional<double> number(const toml::node& node, const std::string& where) {
    double v = 0;
    if (const auto* i = node.as_integer()) {
      v = static_cast<double>(i->get());
    } else if (const auto* f = node.as_floating_point()) {
      v = f->get();
      if (!std::isfinite(v)) {
        report(at_node(origin_, node),
               prefixed(where, "must be a finite number, found " + format_number(v)));
        return std::nullopt;
      }
    } else {
      type_error(node, where, "a number");
      return std::nullopt;
    }
    if (!check_range(node, where, v)) return std::nullopt;
    return v;
  }

  std::optional<int64_t> integer(const toml::node& node, const std::string& where) {
    const auto* i = node.as_integer();
    if (i == nullptr) {
      type_error(node, where, "an integer");
      return std::nullopt;
    }
    if (!check_range(node, where, static_cast<double>(i->get()))) return std::nullopt;
    return i->get();
  }

  std::optional<std::string> string(const toml::node& node, const std::string& where) {
    const auto* s = node.as_string();
    if (s == nullptr) {
      type_error(node, where, "a string");
      return std::nullopt;
    }
    const std::string& v = s->get();
    if (!spec_.choices.empty() &&
        std::find(spec_.choices.begin(), spec_.choices.end(), v) == spec_.choices.end()) {
      std::string list;
      std::vector<std::string_view> candidates;
      for (const auto& c : spec_.choices) {
        list += (list.empty() ? "" : ", ") + quote_toml(c);
        candidates.push_back(c);
      }
      std::string suggestion = best_match(v, candidates);
      if (suggestion.empty() && !v.empty()) {
        // "hertz" for "hertz_mindlin": a truncated choice is far in edit distance but unambiguous.
        const auto starts = [&](const std::string& c) { return c.starts_with(v); };
        if (std::count_if(spec_.choices.begin(), spec_.choices.end(), starts) == 1) {
          suggestion = *std::find_if(spec_.choices.begin(), spec_.choices.end(), starts);
        }
      }
      report(at_node(origin_, node), prefixed(where, "must be one of " + list + ", got " +
                                                         quote_toml(v) + did_you_mean(suggestion)));
      return std::nullopt;
    }
    return v;
  }

  const toml::array* array_of(const toml::node& node, const std::string& where,
                              std::optional<size_t> size) {
    const auto* arr = node.as_array();
    const std::string_view expected =
        where.empty() ? kind_phrase(spec_.kind) : kind_phrase(Kind::Vec3);
    if (arr == nullptr || (size && arr->size() != *size)) {
      type_error(node, where, expected);
      return nullptr;
    }
    return arr;
  }

  std::optional<Vec3> vec3(const toml::node& node, const std::string& where) {
    const auto* arr = array_of(node, where, 3);
    if (arr == nullptr) return std::nullopt;
    Vec3 out;
    bool ok = true;
    for (size_t i = 0; i < 3; ++i) {
      const auto v = number(*arr->get(i), where + index(i));
      ok = ok && v.has_value();
      if (v) out[static_cast<Eigen::Index>(i)] = *v;
    }
    if (!ok) return std::nullopt;
    return out;
  }

  const KeySpec& spec_;
  const Origin& origin_;
  std::vector<Issue>& issues_;
};

bool section_has_required_keys(std::string_view section) {
  return std::any_of(all_keys().begin(), all_keys().end(),
                     [&](const KeySpec& k) { return k.required && k.section() == section; });
}

const toml::node* single_value(const toml::table& table) {
  if (table.size() != 1) return nullptr;
  return table.get("v");
}

// ---------------------------------------------------------------------------------------------
// Canonical text

std::string to_toml(const Value& value) {
  struct Visitor {
    std::string operator()(double v) const { return format_toml_double(v); }
    std::string operator()(int64_t v) const { return std::to_string(v); }
    std::string operator()(bool v) const { return v ? "true" : "false"; }
    std::string operator()(const std::string& v) const { return quote_toml(v); }
    std::string operator()(const Vec3& v) const {
      return "[" + format_toml_double(v.x()) + ", " + format_toml_double(v.y()) + ", " +
             format_toml_double(v.z()) + "]";
    }
    std::string operator()(const std::array<int64_t, 3>& v) const {
      return "[" + std::to_string(v[0]) + ", " + std::to_string(v[1]) + ", " +
             std::to_string(v[2]) + "]";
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

// ---------------------------------------------------------------------------------------------
// Loading

struct RawEntry {
  const toml::node* node;
  Origin origin;
};

Scene::Impl load(std::string_view text, std::string_view source_name,
                 const std::vector<std::string>& overrides) {
  Scene::Impl impl;
  impl.source_name = std::string(source_name);
  impl.original_text = std::string(text);
  impl.overrides = overrides;
  const std::string_view source = impl.source_name;

  toml::table root;
  try {
    root = toml::parse(text, source);
  } catch (const toml::parse_error& e) {
    const int64_t line = e.source().begin.line;
    Origin origin{Origin::Where::File, line, ""};
    const std::string key = line > 0 ? key_at_syntax_error(text, line) : "";
    throw SceneError(
        format_error(source, origin, key, "syntax error: " + std::string(e.description())));
  }

  // Phase 1: structure. Only known sections and keys get through; everything past this point can
  // trust that a path names a schema key.
  std::vector<Issue> issues;
  std::map<std::string, RawEntry, std::less<>> raw;
  for (auto&& [section_key, section_node] : root) {
    const std::string section(section_key.str());
    const Origin key_origin{Origin::Where::File, section_key.source().begin.line, ""};
    if (find_section(section) == nullptr) {
      if (section_node.is_table()) {
        issues.push_back(
            {key_origin, section,
             "unknown section [" + section + "]" + did_you_mean(suggest_section(section))});
      } else {
        const std::string suggestion = suggest_key(section);
        issues.push_back({key_origin, section,
                          suggestion.empty()
                              ? "unknown key (every key belongs under a section such as [scene])"
                              : "unknown key" + did_you_mean(suggestion)});
      }
      continue;
    }
    const auto* table = section_node.as_table();
    if (table == nullptr) {
      issues.push_back(
          {key_origin, section,
           "expected a table [" + section + "], found " + describe_found(section_node)});
      continue;
    }
    Origin section_origin = key_origin;
    if (table->source().begin.line > 0) section_origin.line = table->source().begin.line;
    impl.sections[section] = section_origin;
    for (auto&& [name_key, value_node] : *table) {
      const std::string path = section + "." + std::string(name_key.str());
      const Origin origin{Origin::Where::File, name_key.source().begin.line, ""};
      if (find_key(path) == nullptr) {
        issues.push_back({origin, path,
                          std::string(value_node.is_table() ? "unknown table" : "unknown key") +
                              did_you_mean(suggest_key(path))});
        continue;
      }
      raw[path] = RawEntry{&value_node, origin};
    }
  }

  // Overrides replace or add values. Their parsed nodes must outlive `raw`, hence the deque.
  std::deque<toml::table> override_values;
  for (const auto& text_kv : overrides) {
    const Origin origin{Origin::Where::Override, 0, text_kv};
    const auto eq = text_kv.find('=');
    const std::string path =
        eq == std::string::npos ? "" : trim(std::string_view(text_kv).substr(0, eq));
    if (path.empty()) {
      issues.push_back({origin, "", "expected KEY=VALUE"});
      continue;
    }
    const std::string value_text = trim(std::string_view(text_kv).substr(eq + 1));
    const KeySpec* spec = find_key(path);
    if (spec == nullptr) {
      if (find_section(path) != nullptr) {
        issues.push_back({origin, "", "'" + path + "' is a section; set its keys one at a time"});
      } else {
        issues.push_back(
            {origin, "", "unknown key '" + path + "'" + did_you_mean(suggest_key(path))});
      }
      continue;
    }
    const toml::node* node = nullptr;
    try {
      override_values.push_back(toml::parse("v = " + value_text, std::string_view("--set")));
      node = single_value(override_values.back());
    } catch (const toml::parse_error&) {
    }
    // A string key takes the text as written whatever it looks like, so `scene.name=2` names the
    // scene "2" instead of failing as an integer.
    if (node == nullptr || (spec->kind == Kind::String && !node->is_string())) {
      override_values.emplace_back();
      override_values.back().insert("v", value_text);
      node = single_value(override_values.back());
    }
    raw[path] = RawEntry{node, origin};
    const std::string section(spec->section());
    if (impl.sections.find(section) == impl.sections.end()) impl.sections[section] = origin;
  }
  if (!issues.empty()) throw_first(source, issues);

  // Phase 2: each value on its own: type, range, choices.
  for (const auto& [path, entry] : raw) {
    const KeySpec& spec = *find_key(path);
    Checker checker(spec, entry.origin, issues);
    if (auto value = checker.convert(*entry.node)) {
      impl.entries[path] = Entry{std::move(*value), entry.origin};
    }
  }
  if (!issues.empty()) throw_first(source, issues);

  // Phase 3: what must be there, and checks across keys.
  for (const auto& section : all_sections()) {
    const auto present = impl.sections.find(section.name);
    if (present == impl.sections.end()) {
      if (section.required) {
        issues.push_back(
            {Origin{}, section.name, "missing required section [" + section.name + "]"});
      }
      continue;
    }
    for (const auto& key : all_keys()) {
      if (key.section() != section.name || !key.required) continue;
      if (impl.entries.find(key.path) != impl.entries.end()) continue;
      std::string what = std::string(kind_phrase(key.kind));
      if (!key.unit.empty()) what += " in " + key.unit;
      issues.push_back(
          {present->second, key.path,
           "missing required key in [" + section.name + "]: " + key.description + ", " + what});
    }
  }
  const auto positions = impl.entries.find("particles.positions");
  const auto velocities = impl.entries.find("particles.velocities");
  if (positions != impl.entries.end() && velocities != impl.entries.end()) {
    const auto np = std::get<std::vector<Vec3>>(positions->second.value).size();
    const auto nv = std::get<std::vector<Vec3>>(velocities->second.value).size();
    if (np != nv) {
      issues.push_back({velocities->second.origin, "particles.velocities",
                        "has " + count(nv, "entry", "entries") + " but particles.positions has " +
                            count(np, "entry", "entries") + "; give one velocity per particle"});
    }
  }
  if (!issues.empty()) throw_first(source, issues);

  // Defaults: in every present section, and in absent sections that need nothing from the user
  // (so an absent [gravity] still means standard gravity). A section with required keys stays
  // absent as a whole, so callers can tell "no particles" from "particles with defaults".
  for (const auto& key : all_keys()) {
    if (!key.default_toml || impl.entries.find(key.path) != impl.entries.end()) continue;
    const std::string section(key.section());
    const auto present = impl.sections.find(section);
    if (present == impl.sections.end() && section_has_required_keys(section)) continue;
    Origin origin{Origin::Where::Default, 0, ""};
    if (present != impl.sections.end() && present->second.where == Origin::Where::File) {
      origin.line = present->second.line;
    }
    toml::table parsed;
    try {
      parsed = toml::parse("v = " + *key.default_toml, std::string_view("<schema>"));
    } catch (const toml::parse_error& e) {
      throw SceneError("<schema>: " + key.path +
                       ": default does not parse: " + std::string(e.description()));
    }
    const toml::node* node = single_value(parsed);
    std::vector<Issue> default_issues;
    Checker checker(key, origin, default_issues);
    auto value = node != nullptr ? checker.convert(*node) : std::nullopt;
    if (!value) {
      throw SceneError("<schema>: " + key.path + ": default " + *key.default_toml + " is invalid" +
                       (default_issues.empty() ? "" : ": " + default_issues.front().message));
    }
    impl.entries[key.path] = Entry{std::move(*value), origin};
  }

  impl.canonical = build_canonical(impl);
  impl.hash = fnv1a64(impl.canonical);
  return impl;
}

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
  return Scene(std::make_shared<const Impl>(load(text, source_name, overrides)));
}

Scene Scene::embedded_default(const std::vector<std::string>& overrides) {
  return load_text(kDefaultSceneText, "<default scene>", overrides);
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
