// Recovering the key of a TOML syntax error. toml++ only reports a position, but "line 12" alone
// makes the user count lines, so replay the text far enough to know which table header and which
// key-value statement the line belongs to. Tolerant by design: the text is known to be broken.
#include <algorithm>

#include "common/scene_detail.hpp"

namespace coflux::scene::detail {

std::string trim(std::string_view s) {
  const auto b = s.find_first_not_of(" \t\r\n");
  if (b == std::string_view::npos) return "";
  const auto e = s.find_last_not_of(" \t\r\n");
  return std::string(s.substr(b, e - b + 1));
}

namespace {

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

}  // namespace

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

}  // namespace coflux::scene::detail
