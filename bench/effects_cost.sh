#!/usr/bin/env bash
# What each effect costs: the default scene (two-way fluidized bed) run with every effect, then
# with effects dropped one group at a time, printing each side's solver seconds (time inside the
# solvers, from summary.json) and the total wall seconds. Simulating only the effects a scene
# calls for should show up here as less time; tests/bed/effects_called_test.cpp proves, by
# counting, that a dropped effect did no work.
#   bench/effects_cost.sh [DURATION_S]      (default 0.2 s simulated per variant)
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
bin="${COFLUX_BUILD_DIR:-$root/build}/bin/coflux"
duration="${1:-0.2}"
out="$(mktemp -d /tmp/coflux-effects-cost.XXXXXX)"
export CYCLONEDDS_URI="file://$root/launch/cyclonedds-loopback.xml"

variant() {
  local name="$1"; shift
  "$bin" run --out "$out/$name" --quiet --set scene.duration="$duration" --set output.record_every=0 "$@"
  /usr/bin/python3 - "$out/$name/summary.json" "$name" <<'PY'
import json, sys
s = json.load(open(sys.argv[1]))
solver = s.get("solver_s", {}) or s.get("wall_s", {})
print(f"{sys.argv[2]:<28} dem {solver.get('dem', float('nan')):7.2f} s  "
      f"fluid {solver.get('fluid', float('nan')):7.2f} s  total {s['wall_s']['total']:7.2f} s")
PY
}

echo "variant                      solver seconds (simulated ${duration} s each)"
variant all_effects
variant no_pressure_gradient --set 'dem.effects=["gravity", "drag"]'
variant fluid_no_advection --set 'fluid.effects=["viscosity", "gravity", "particle_coupling"]'
variant one_way --set 'coupling.scheme="one_way"'
echo "runs in $out"
