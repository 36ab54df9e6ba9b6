// "Did you mean": the schema key, section or choice closest to a misspelt one.
#include <algorithm>

#include "common/scene_detail.hpp"

namespace coflux::scene::detail {

namespace {

// Optimal string alignment distance: Levenshtein plus adjacent transpositions, since swapped
// letters are the commonest typo.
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

}  // namespace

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

}  // namespace coflux::scene::detail
