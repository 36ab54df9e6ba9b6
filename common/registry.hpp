#pragma once
// Name -> factory maps for everything a scene picks by name (effects, drag laws, fluid models,
// metrics), in the manner of LAMMPS styles. A style registers itself from its own file with
// COFLUX_REGISTER, and the solver libraries take every source under their solver/ folder, so adding
// one is one file; they are CMake OBJECT libraries so the linker never drops a registration.
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

namespace coflux {

template <class Base, class... Args>
class Registry {
 public:
  using Factory = std::function<std::unique_ptr<Base>(Args...)>;

  static Registry& instance() {
    static Registry r;
    return r;
  }
  bool add(const std::string& name, Factory f) {
    factories_[name] = std::move(f);
    return true;
  }
  bool has(const std::string& name) const { return factories_.count(name) > 0; }
  std::vector<std::string> names() const {
    std::vector<std::string> out;
    for (const auto& [k, v] : factories_) out.push_back(k);
    return out;
  }
  std::string names_joined() const {
    std::string s;
    for (const auto& k : names()) s += (s.empty() ? "" : ", ") + k;
    return s;
  }
  // Throws std::invalid_argument naming the known styles when `name` is not one of them.
  std::unique_ptr<Base> make(const std::string& name, Args... args) const {
    auto it = factories_.find(name);
    if (it == factories_.end())
      throw std::invalid_argument("unknown " + std::string(Base::kind) + " '" + name +
                                  "' (known: " + names_joined() + ")");
    ++built_[name];
    return it->second(std::forward<Args>(args)...);
  }
  // How many objects of each registered style this process built, zeros included: a style a
  // scene left out shows 0, the proof that it did no work (summary.json counters.*.built).
  std::map<std::string, uint64_t> built() const {
    std::map<std::string, uint64_t> out;
    for (const auto& [k, v] : factories_) {
      const auto it = built_.find(k);
      out[k] = it == built_.end() ? 0 : it->second;
    }
    return out;
  }

 private:
  std::map<std::string, Factory> factories_;
  mutable std::map<std::string, uint64_t> built_;
};

}  // namespace coflux

#define COFLUX_CONCAT_INNER(a, b) a##b
#define COFLUX_CONCAT(a, b) COFLUX_CONCAT_INNER(a, b)
// COFLUX_REGISTER(RegistryType, "name", expression building a std::unique_ptr<Base> from `scene`)
#define COFLUX_REGISTER(REGISTRY, NAME, CLASS)                                                   \
  namespace {                                                                                    \
  [[maybe_unused]] const bool COFLUX_CONCAT(registered_, __LINE__) = REGISTRY::instance().add(   \
      NAME, [](const ::coflux::scene::Scene& scene) { return std::make_unique<CLASS>(scene); }); \
  }
