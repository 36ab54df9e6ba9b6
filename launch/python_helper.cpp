#include "launch/python_helper.hpp"

#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <sstream>

#include "runtime/child_process.hpp"

namespace coflux::launch {

namespace fs = std::filesystem;

std::string python_program() {
  if (const char* p = std::getenv("COFLUX_PYTHON"); p && *p) return p;
  if (::access("/usr/bin/python3", X_OK) == 0) return "/usr/bin/python3";
  if (const char* path = std::getenv("PATH")) {
    std::stringstream s(path);
    for (std::string dir; std::getline(s, dir, ':');)
      if (!dir.empty() && ::access((fs::path(dir) / "python3").c_str(), X_OK) == 0)
        return (fs::path(dir) / "python3").string();
  }
  return "/usr/bin/python3";
}

std::string plot_script(const std::string& name) {
  return (fs::path(COFLUX_SOURCE_DIR) / "launch" / "plot" / name).string();
}

namespace {
// The scripts draw the solvers' formulas with `dem_eval`, found beside the launcher.
void tell_scripts_where_the_programs_are() {
  const auto bin = fs::read_symlink("/proc/self/exe").parent_path().string();
  ::setenv("COFLUX_BIN_DIR", bin.c_str(), 0);
}

bool check_runnable(const std::string& py, const std::string& script) {
  tell_scripts_where_the_programs_are();
  if (::access(py.c_str(), X_OK) != 0) {
    std::cerr << "coflux: no Python interpreter at " << py
              << " (install python3, python3-h5py and python3-matplotlib: launch/setup.sh)\n";
    return false;
  }
  if (!fs::exists(script)) {
    std::cerr << "coflux: " << script
              << " is missing (the launcher runs it from its source tree)\n";
    return false;
  }
  return true;
}
}  // namespace

int exec_python(const std::string& script, const std::vector<std::string>& args) {
  const std::string py = python_program();
  if (!check_runnable(py, script)) return 127;
  std::vector<std::string> argv{py, script};
  argv.insert(argv.end(), args.begin(), args.end());
  std::vector<char*> cargv;
  for (auto& a : argv) cargv.push_back(a.data());
  cargv.push_back(nullptr);
  ::execv(py.c_str(), cargv.data());
  std::cerr << "coflux: cannot run " << py << "\n";
  return 127;
}

int run_python(const std::string& script, const std::vector<std::string>& args) {
  const std::string py = python_program();
  if (!check_runnable(py, script)) return 127;
  std::vector<std::string> argv{py, script};
  argv.insert(argv.end(), args.begin(), args.end());
  runtime::ChildProcess p(argv, runtime::SpawnOptions{});
  for (;;)
    if (auto code = p.wait_for(std::chrono::milliseconds(200))) return *code;
}

}  // namespace coflux::launch
