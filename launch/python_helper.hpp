#pragma once
// The launcher's plots are drawn by Python helpers in launch/plot/ (matplotlib, h5py): this finds
// the interpreter and the scripts and runs one.
#include <string>
#include <vector>

namespace coflux::launch {

// $COFLUX_PYTHON, else Debian's /usr/bin/python3 (where apt puts python3-h5py and
// python3-matplotlib; a pyenv python first on PATH has neither), else python3 found on PATH.
std::string python_program();

// The path of launch/plot/<name> in the source tree the launcher was built from.
std::string plot_script(const std::string& name);

// Runs `python script args...` with the launcher's stdout and stderr and waits; returns its exit
// code (127 when the interpreter or the script is missing, with a message on stderr).
int run_python(const std::string& script, const std::vector<std::string>& args);

// Replaces the launcher with `python script args...` (`coflux plot`: Ctrl-C then reaches the
// script itself); returns only when that fails, with 127.
int exec_python(const std::string& script, const std::vector<std::string>& args);

}  // namespace coflux::launch
