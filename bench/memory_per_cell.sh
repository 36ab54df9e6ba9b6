#!/usr/bin/env bash
# Memory a run holds per grid cell: the fluid settling sphere (vans, multigrid) recorded every
# step, at two grid sizes; the peak of the summed resident memory of coupler, fluid_node and
# dem_node (polled from /proc every 0.1 s), and the slope between the two sizes. The figure
# common/run_bounds.hpp's start check uses (docs/reliability.md "Bounds checked at start").
#   bench/memory_per_cell.sh [BUILD_DIR]
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
build=${1:-$here/build}
export CYCLONEDDS_URI=file://$here/launch/cyclonedds-loopback.xml
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

peak_for() {  # cells along x y z
  local out=$work/run-$1-$2-$3
  "$build/bin/coflux" run "$here/launch/scenes/fluid_settling_sphere.toml" --out "$out" --quiet \
    --set scene.duration=0.02 --set "domain.cells=[$1, $2, $3]" --set output.record_every=1 \
    --set output.checkpoint_every=10 &
  local launcher=$! peak=0
  while kill -0 $launcher 2>/dev/null; do
    if [[ -f $out/processes.json ]]; then
      local sum=0
      for p in $(python3 -c "import json,sys; d=json.load(open('$out/processes.json')); print(d['coupler'], d['fluid_node'], d['dem_node'])" 2>/dev/null); do
        kb=$(awk '/^VmRSS/ {print $2}' /proc/$p/status 2>/dev/null || echo 0)
        sum=$((sum + ${kb:-0}))
      done
      ((sum > peak)) && peak=$sum
    fi
    sleep 0.1
  done
  wait $launcher || { echo "run of [$1, $2, $3] failed" >&2; exit 1; }
  echo "$peak"
}

small=$(peak_for 20 20 50)    # 20,000 cells
large=$(peak_for 40 40 100)   # 160,000 cells
per_cell=$(( (large - small) * 1024 / (160000 - 20000) ))
echo "cells 20000: peak resident memory of the run $((small / 1024)) MiB"
echo "cells 160000: peak resident memory of the run $((large / 1024)) MiB"
echo "bytes per cell (slope): $per_cell"
