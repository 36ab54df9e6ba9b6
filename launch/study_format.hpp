// Private to coflux study (study.cpp, study_results.cpp): how a variant is named and a number
// shown, the same in the tables and on the terminal.
#pragma once

#include <cmath>
#include <cstddef>
#include <cstdio>
#include <string>

namespace coflux::launch::study_detail {

inline std::string short_num(double v, int digits = 4) {
  if (!std::isfinite(v)) return "-";
  char b[40];
  std::snprintf(b, sizeof b, "%.*g", digits, v);
  return b;
}

inline std::string variant_name(size_t i) {
  char b[32];
  std::snprintf(b, sizeof b, "variant_%02zu", i);
  return b;
}

}  // namespace coflux::launch::study_detail
