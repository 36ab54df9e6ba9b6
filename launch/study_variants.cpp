#include "launch/study_variants.hpp"

#include <set>
#include <stdexcept>

namespace coflux::launch {

Vary parse_vary(const std::string& text) {
  const auto eq = text.find('=');
  if (eq == std::string::npos || eq == 0)
    throw std::invalid_argument("--vary '" + text + "': expected KEY=V1,V2,...");
  Vary v{text.substr(0, eq), {}};
  std::string cur;
  int depth = 0;
  char quote = 0;
  auto push = [&] {
    if (cur.empty())
      throw std::invalid_argument("--vary '" + text + "': an empty value (two commas in a row?)");
    v.values.push_back(cur);
    cur.clear();
  };
  for (size_t i = eq + 1; i < text.size(); ++i) {
    const char c = text[i];
    if (quote) {
      if (c == quote) quote = 0;
    } else if (c == '"' || c == '\'') {
      quote = c;
    } else if (c == '[') {
      ++depth;
    } else if (c == ']') {
      if (--depth < 0) throw std::invalid_argument("--vary '" + text + "': unbalanced ']'");
    } else if (c == ',' && depth == 0) {
      push();
      continue;
    }
    cur += c;
  }
  if (quote || depth != 0)
    throw std::invalid_argument("--vary '" + text + "': unbalanced brackets or quotes");
  push();
  return v;
}

std::vector<Variant> expand_variants(const std::vector<Vary>& varies) {
  std::set<std::string> keys;
  for (const auto& v : varies)
    if (!keys.insert(v.key).second)
      throw std::invalid_argument("--vary " + v.key +
                                  " given twice: put every value in one --vary");
  std::vector<Variant> out{Variant{}};
  for (const auto& v : varies) {
    std::vector<Variant> next;
    next.reserve(out.size() * v.values.size());
    for (const auto& partial : out)
      for (const auto& value : v.values) {
        Variant w = partial;
        w.emplace_back(v.key, value);
        next.push_back(std::move(w));
      }
    out = std::move(next);
  }
  if (varies.empty()) return {};
  return out;
}

std::string describe(const Variant& v) {
  std::string s;
  for (const auto& [k, val] : v) s += (s.empty() ? "" : " ") + k + "=" + val;
  return s;
}

}  // namespace coflux::launch
