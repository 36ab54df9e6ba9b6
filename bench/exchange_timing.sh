#!/usr/bin/env bash
# What the exchange's timing costs (docs/accuracy-vs-time.md, "The exchange's timing"): the
# default scene's two-way bed with the coupling interval halved twice at a fixed DEM step
# (dem.substeps = interval / step), once with the drag held at each bead's velocity of the
# interval's start (dem.drag_update = "interval", the default) and once evaluated every substep
# ("substep"). The fluid's porosity is one interval old in both; the drag's hold only in the
# first. Prints per run the pressure drop against the buoyant weight, the bed height and porosity,
# and the wall seconds.
#   bench/exchange_timing.sh [DURATION_S] [DEM_STEP_S]   (defaults 1.0 s simulated, 2e-5 s)
#   INTERVALS="3.2e-3 1.6e-3 8e-4" bench/exchange_timing.sh   (other intervals)
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
bin="${COFLUX_BUILD_DIR:-$root/build}/bin/coflux"
duration="${1:-1.0}"
step="${2:-2e-5}"
out="$(mktemp -d /tmp/coflux-exchange-timing.XXXXXX)"
export CYCLONEDDS_URI="file://$root/launch/cyclonedds-loopback.xml"

echo "drag held  interval (s)  substeps  dP (Pa)  dP/W - 1   H (m)     eps      wall (s)"
for update in interval substep; do
  for interval in ${INTERVALS:-4e-4 2e-4 1e-4}; do
    substeps=$(/usr/bin/python3 -c "print(round($interval / $step))")
    name="${update}_${interval}"
    "$bin" run --out "$out/$name" --quiet --set scene.duration="$duration" \
      --set output.record_every=0 --set coupling.interval="$interval" \
      --set dem.substeps="$substeps" --set dem.drag_update="\"$update\""
    /usr/bin/python3 - "$out/$name/summary.json" "$update" "$interval" "$substeps" <<'PY'
import json, sys
s = json.load(open(sys.argv[1]))
m = s["metrics"]
c = next(c for c in s["checks"] if c["figure"] == "pressure_drop")
print(f"{sys.argv[2]:<10} {float(sys.argv[3]):<12.3g} {sys.argv[4]:<9} {m['pressure_drop']:8.2f} "
      f"{c['error']:+9.4%} {m['bed_height']:.5f}  {m['bed_porosity']:.4f}  {s['wall_s']['total']:8.1f}")
PY
  done
done
echo "runs in $out"
