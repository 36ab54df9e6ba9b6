#pragma once
// Helpers for the integration tests: run the real launcher (which starts the real coupler,
// fluid_node and dem_node over DDS on loopback) and read what it produced.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

#include "runtime/child_process.hpp"

namespace coflux::test {

inline std::string bin(const std::string& prog) { return std::string(COFLUX_BIN_DIR) + "/" + prog; }
inline std::string source(const std::string& rel) {
  return std::string(COFLUX_SOURCE_DIR) + "/" + rel;
}

// The run folders a test process made. A run's record and checkpoints are up to a few hundred
// MB, and the suite makes dozens: they go when the process ends with every test passed, and stay
// (named in the failure's output) for a look when one failed.
class TestDirs {
 public:
  static TestDirs& instance() {
    static TestDirs dirs;  // made after gtest's UnitTest, so gone before it
    return dirs;
  }
  void add(const std::filesystem::path& d) { dirs_.push_back(d); }
  ~TestDirs() {
    const auto* unit = ::testing::UnitTest::GetInstance();
    if (unit == nullptr || !unit->Passed()) return;
    for (const auto& d : dirs_) {
      std::error_code ignored;
      std::filesystem::remove_all(d, ignored);
    }
  }

 private:
  std::vector<std::filesystem::path> dirs_;
};

inline std::string fresh_dir(const std::string& name) {
  const auto d = std::filesystem::temp_directory_path() /
                 ("coflux-test-" + name + "-" + std::to_string(::getpid()));
  std::filesystem::remove_all(d);
  std::filesystem::create_directories(d);
  TestDirs::instance().add(d);
  return d.string();
}

inline std::string read_file(const std::string& path) {
  std::ifstream f(path);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

inline nlohmann::json read_json(const std::string& path) {
  std::ifstream f(path);
  if (!f) return nlohmann::json();
  // A file being written (by a process that does not rename it into place) reads as absent.
  auto j = nlohmann::json::parse(f, nullptr, /*allow_exceptions=*/false);
  return j.is_discarded() ? nlohmann::json() : j;
}

inline std::map<std::string, std::string> loopback_env() {
  return {{"CYCLONEDDS_URI", "file://" + source("launch/cyclonedds-loopback.xml")}};
}

struct RunResult {
  int exit_code = -1;
  std::string output;  // the launcher's stdout and stderr
  nlohmann::json summary;
};

// Starts `coflux run ARGS... --out DIR --quiet` without waiting.
inline std::unique_ptr<runtime::ChildProcess> start_run(const std::vector<std::string>& args,
                                                        const std::string& out) {
  std::vector<std::string> argv{bin("coflux"), "run"};
  argv.insert(argv.end(), args.begin(), args.end());
  argv.insert(argv.end(), {"--out", out, "--quiet"});
  runtime::SpawnOptions o;
  o.stdout_file = out + "/launcher.out";
  o.stderr_file = "=stdout";
  o.env = loopback_env();
  return std::make_unique<runtime::ChildProcess>(argv, o);
}

inline RunResult finish_run(runtime::ChildProcess& p, const std::string& out,
                            std::chrono::seconds timeout) {
  RunResult r;
  const auto code = p.wait_for(timeout);
  r.exit_code = code ? *code : -1;
  r.output = read_file(out + "/launcher.out");
  r.summary = read_json(out + "/summary.json");
  return r;
}

inline RunResult run(const std::vector<std::string>& args, const std::string& out,
                     std::chrono::seconds timeout = std::chrono::seconds(120)) {
  auto p = start_run(args, out);
  return finish_run(*p, out, timeout);
}

// Terminal velocity of the paper's drag law, from its formula alone (docs/reference.md), by
// bisection on  C_D(Re) pi rho_f d^2 v^2 / 8 * eps^(-mn) = (rho_p - rho_f) g pi d^3 / 6, Re = eps
// rho_f d v / mu. Written apart from the solver's code on purpose.
inline double paper_terminal_velocity(double d, double rho_p, double rho_f, double mu, double g,
                                      double eps, double mn) {
  const double pi = std::numbers::pi;
  auto excess_drag = [&](double v) {
    const double re = eps * rho_f * d * v / mu;
    const double cd = re < 1000.0 ? 24.0 / re * (1.0 + 0.15 * std::pow(re, 0.687)) : 0.44;
    return cd * pi * rho_f * d * d * v * v / 8.0 * std::pow(eps, -mn) -
           (rho_p - rho_f) * g * pi * d * d * d / 6.0;
  };
  double lo = 1e-9, hi = 100.0;
  for (int i = 0; i < 200; ++i) {
    const double mid = 0.5 * (lo + hi);
    (excess_drag(mid) > 0 ? hi : lo) = mid;
  }
  return 0.5 * (lo + hi);
}

}  // namespace coflux::test
