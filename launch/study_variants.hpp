#pragma once
// The variants of a study (`coflux study`): each --vary KEY=V1,V2,... names one scene key and its
// values; the variants are every combination of them (the cartesian product), the first --vary
// varying slowest, as nested loops written in the order given.
#include <string>
#include <utility>
#include <vector>

namespace coflux::launch {

struct Vary {
  std::string key;
  std::vector<std::string> values;  // TOML value texts, as --set takes them
};

// One variant: (key, value) per --vary, in --vary order.
using Variant = std::vector<std::pair<std::string, std::string>>;

// Parses "KEY=V1,V2,...". Commas inside brackets or quotes belong to a value, so a list or a
// string value may be varied: domain.cells=[5,5,50],[10,10,100]. Throws std::invalid_argument on
// a missing '=', an empty key or value, or unbalanced brackets or quotes.
Vary parse_vary(const std::string& text);

// Every combination of the values; throws std::invalid_argument when a key is varied twice.
std::vector<Variant> expand_variants(const std::vector<Vary>& varies);

// "key=value key=value": a variant on one line.
std::string describe(const Variant& v);

}  // namespace coflux::launch
