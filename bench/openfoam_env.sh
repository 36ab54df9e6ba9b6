# Sourced by the OpenFOAM benchmarks (bench/sphere_vs_openfoam.sh, bench/bed_vs_dpmfoam.sh):
# openfoam_env SOLVER installs the Debian package openfoam (1912) when SOLVER is missing, and points
# WM_PROJECT_DIR at the installation. The tools need the project's etc/ (its controlDict) even with
# the binaries on the PATH; the package's etc/bashrc works it out from BASH_SOURCE only, wrongly
# under a POSIX sh, and nothing else of it is needed here.
openfoam_env() {
  if ! command -v "$1" > /dev/null 2>&1 && [ ! -d /usr/share/openfoam ]; then
    echo "installing the Debian package openfoam (1912)" >&2
    if [ "$(id -u)" = 0 ]; then apt-get install -y openfoam >&2; else sudo apt-get install -y openfoam >&2; fi
  fi
  if [ ! -f "${WM_PROJECT_DIR:-/nonexistent}/etc/controlDict" ]; then
    for d in /usr/lib/openfoam/openfoam1912 /usr/share/openfoam; do
      if [ -f "$d/etc/controlDict" ]; then WM_PROJECT_DIR=$d; export WM_PROJECT_DIR; break; fi
    done
  fi
  command -v "$1" > /dev/null 2>&1 || { echo "$1 not found after installing openfoam" >&2; exit 1; }
}
