// The scene loader: TOML text and --set overrides in, a validated and default-filled scene out.
// It runs in steps (structure, values, completeness, defaults); each step gathers every problem it
// finds and throws the first in reading order before the next step runs, since a later step trusts
// what the earlier ones checked.
#include <algorithm>
#include <deque>
#include <optional>

#include "common/scene_detail.hpp"

namespace coflux::scene::detail {

namespace {

// A value as read, not yet checked against its KeySpec.
struct RawEntry {
  const toml::node* node;
  Origin origin;
};

using RawEntries = std::map<std::string, RawEntry, std::less<>>;

std::string count(size_t n, std::string_view one, std::string_view many) {
  return std::to_string(n) + " " + std::string(n == 1 ? one : many);
}

bool section_has_required_keys(std::string_view section) {
  return std::any_of(all_keys().begin(), all_keys().end(),
                     [&](const KeySpec& k) { return k.required && k.section() == section; });
}

const toml::node* single_value(const toml::table& table) {
  if (table.size() != 1) return nullptr;
  return table.get("v");
}

toml::table parse_scene_text(std::string_view text, std::string_view source) {
  try {
    return toml::parse(text, source);
  } catch (const toml::parse_error& e) {
    const int64_t line = e.source().begin.line;
    Origin origin{Origin::Where::File, line, ""};
    const std::string key = line > 0 ? key_at_syntax_error(text, line) : "";
    throw SceneError(
        format_error(source, origin, key, "syntax error: " + std::string(e.description())));
  }
}

// Structure of the file. Only known sections and keys get through; everything past this point can
// trust that a path names a schema key.
void read_file_structure(const toml::table& root, Scene::Impl& impl, RawEntries& raw,
                         std::vector<Issue>& issues) {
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
}

// Overrides replace or add values. Their parsed nodes must outlive `raw`, hence the deque.
void read_overrides(const std::vector<std::string>& overrides, Scene::Impl& impl, RawEntries& raw,
                    std::deque<toml::table>& override_values, std::vector<Issue>& issues) {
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
}

// Each value on its own: type, range, choices.
void check_values(const RawEntries& raw, Scene::Impl& impl, std::vector<Issue>& issues) {
  for (const auto& [path, entry] : raw) {
    const KeySpec& spec = *find_key(path);
    if (auto value = check_value(spec, entry.origin, *entry.node, issues)) {
      impl.entries[path] = Entry{std::move(*value), entry.origin};
    }
  }
}

// What must be there: every required section, and in every present section its required keys.
void check_required(const Scene::Impl& impl, std::vector<Issue>& issues) {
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
}

// Checks across keys.
void check_across_keys(const Scene::Impl& impl, std::vector<Issue>& issues) {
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
}

// A schema default goes through the same checks as a file value; one that fails is a bug in the
// schema, reported as such.
Value default_value(const KeySpec& key, const Origin& origin) {
  toml::table parsed;
  try {
    parsed = toml::parse("v = " + *key.default_toml, std::string_view("<schema>"));
  } catch (const toml::parse_error& e) {
    throw SceneError("<schema>: " + key.path +
                     ": default does not parse: " + std::string(e.description()));
  }
  const toml::node* node = single_value(parsed);
  std::vector<Issue> default_issues;
  auto value = node != nullptr ? check_value(key, origin, *node, default_issues) : std::nullopt;
  if (!value) {
    throw SceneError("<schema>: " + key.path + ": default " + *key.default_toml + " is invalid" +
                     (default_issues.empty() ? "" : ": " + default_issues.front().message));
  }
  return std::move(*value);
}

// Defaults: in every present section, and in absent sections that need nothing from the user
// (so an absent [gravity] still means standard gravity). A section with required keys stays
// absent as a whole, so callers can tell "no particles" from "particles with defaults".
void fill_defaults(Scene::Impl& impl) {
  for (const auto& key : all_keys()) {
    if (!key.default_toml || impl.entries.find(key.path) != impl.entries.end()) continue;
    const std::string section(key.section());
    const auto present = impl.sections.find(section);
    if (present == impl.sections.end() && section_has_required_keys(section)) continue;
    Origin origin{Origin::Where::Default, 0, ""};
    if (present != impl.sections.end() && present->second.where == Origin::Where::File) {
      origin.line = present->second.line;
    }
    impl.entries[key.path] = Entry{default_value(key, origin), origin};
  }
}

}  // namespace

Scene::Impl load_scene(std::string_view text, std::string_view source_name,
                       const std::vector<std::string>& overrides) {
  Scene::Impl impl;
  impl.source_name = std::string(source_name);
  impl.original_text = std::string(text);
  impl.overrides = overrides;
  const std::string_view source = impl.source_name;

  const toml::table root = parse_scene_text(text, source);

  std::vector<Issue> issues;
  RawEntries raw;
  std::deque<toml::table> override_values;  // the override nodes `raw` points into
  read_file_structure(root, impl, raw, issues);
  read_overrides(overrides, impl, raw, override_values, issues);
  if (!issues.empty()) throw_first(source, issues);

  check_values(raw, impl, issues);
  if (!issues.empty()) throw_first(source, issues);

  check_required(impl, issues);
  check_across_keys(impl, issues);
  if (!issues.empty()) throw_first(source, issues);

  fill_defaults(impl);
  impl.canonical = build_canonical(impl);
  impl.hash = fnv1a64(impl.canonical);
  return impl;
}

}  // namespace coflux::scene::detail
