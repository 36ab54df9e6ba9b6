// The type checker of the scene loader: one TOML value against its KeySpec (kind, range,
// choices, repeated elements), converted to the value the getters return, every problem recorded
// with the line it sits on.
#include <algorithm>
#include <cmath>

#include "common/scene_detail.hpp"

namespace coflux::scene::detail {

namespace {

std::string with_unit(std::string_view phrase, std::string_view unit) {
  std::string out(phrase);
  if (!unit.empty()) {
    out += " (";
    out += unit;
    out += ")";
  }
  return out;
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
  // Appended rather than "[" + ... + "]", which GCC 12 wrongly warns about (-Wrestrict) once
  // inlined.
  static std::string index(size_t i) {
    std::string out = "[";
    out += std::to_string(i);
    out += "]";
    return out;
  }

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

}  // namespace

std::optional<Value> check_value(const KeySpec& spec, const Origin& origin, const toml::node& node,
                                 std::vector<Issue>& issues) {
  Checker checker(spec, origin, issues);
  return checker.convert(node);
}

}  // namespace coflux::scene::detail
