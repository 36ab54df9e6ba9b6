#pragma once
// The state a solver needs to continue a run bit for bit, as named flat arrays: what a checkpoint
// (common/h5/checkpoint_file.hpp) writes and reads back. The solvers fill and read it without
// knowing about files, so their libraries need no HDF5; names are dotted paths
// ("particles.x", "contacts.list.shear").
#include <Eigen/Core>
#include <cstdint>
#include <map>
#include <stdexcept>
#include <string>
#include <vector>

namespace coflux {

class StateError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct StateBlock {
  std::map<std::string, std::vector<double>> reals;
  std::map<std::string, std::vector<uint64_t>> counts;

  void put(const std::string& key, std::vector<double> v) { reals[key] = std::move(v); }
  void put(const std::string& key, std::vector<uint64_t> v) { counts[key] = std::move(v); }
  void put_real(const std::string& key, double v) { reals[key] = {v}; }
  void put_count(const std::string& key, uint64_t v) { counts[key] = {v}; }
  void put_vec3(const std::string& key, const Eigen::Vector3d& v) {
    reals[key] = {v.x(), v.y(), v.z()};
  }
  void put_vec3s(const std::string& key, const std::vector<Eigen::Vector3d>& v) {
    auto& out = reals[key];
    out.resize(3 * v.size());
    for (size_t i = 0; i < v.size(); ++i)
      for (int a = 0; a < 3; ++a) out[3 * i + a] = v[i][a];
  }

  bool has(const std::string& key) const { return reals.count(key) || counts.count(key); }

  // The getters throw StateError naming the key when it is missing or has the wrong length, so a
  // checkpoint of another layout is refused instead of read as garbage.
  const std::vector<double>& reals_of(const std::string& key) const {
    auto it = reals.find(key);
    if (it == reals.end()) throw StateError("checkpoint has no real array '" + key + "'");
    return it->second;
  }
  const std::vector<uint64_t>& counts_of(const std::string& key) const {
    auto it = counts.find(key);
    if (it == counts.end()) throw StateError("checkpoint has no count array '" + key + "'");
    return it->second;
  }
  const std::vector<double>& reals_of(const std::string& key, size_t n) const {
    const auto& v = reals_of(key);
    if (v.size() != n)
      throw StateError("checkpoint array '" + key + "' has " + std::to_string(v.size()) +
                       " values, this run needs " + std::to_string(n));
    return v;
  }
  double real(const std::string& key) const { return reals_of(key, 1)[0]; }
  uint64_t count(const std::string& key) const {
    const auto& v = counts_of(key);
    if (v.size() != 1) throw StateError("checkpoint value '" + key + "' is not a scalar");
    return v[0];
  }
  Eigen::Vector3d vec3(const std::string& key) const {
    const auto& v = reals_of(key, 3);
    return {v[0], v[1], v[2]};
  }
  std::vector<Eigen::Vector3d> vec3s(const std::string& key) const {
    const auto& v = reals_of(key);
    if (v.size() % 3 != 0) throw StateError("checkpoint array '" + key + "' is not of 3-vectors");
    std::vector<Eigen::Vector3d> out(v.size() / 3);
    for (size_t i = 0; i < out.size(); ++i) out[i] = {v[3 * i], v[3 * i + 1], v[3 * i + 2]};
    return out;
  }
  // Copies `key` into `dst`, which must already have the size this run expects.
  void get_into(const std::string& key, std::vector<double>& dst) const {
    dst = reals_of(key, dst.size());
  }
};

}  // namespace coflux
