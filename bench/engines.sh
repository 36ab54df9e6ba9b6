#!/usr/bin/env bash
# Both particle engines on the same scene (docs/liggghts.md, "coflux's DEM and LIGGGHTS on the
# same bed"): the scene as it is with dem.engine = "coflux" on 1 and 2 OpenMP threads, and with
# dem.engine = "liggghts" on 1 and 2 MPI ranks. Prints one row per run: wall seconds per
# simulated second, the plateau's pressure drop against the buoyant weight per area, the bed's
# height and porosity, and the momentum audit's largest relative imbalance.
#
#   bench/engines.sh [SCENE] [OUT_DIR] [--set KEY=VALUE]...
#   bench/engines.sh launch/scenes/fluidized_bed_42mm.toml /tmp/coflux-engines
#
# SCENE defaults to the default scene (launch/scenes/fluidized_bed_small.toml); the runs go to
# OUT_DIR/<engine>-<n> (default /tmp/coflux-engines). The buoyant weight per area is computed from
# the scene's particle count, diameter and densities and the column's section (coflux eval).
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
root=$(dirname "$here")
scene=$(realpath "${1:-$root/launch/scenes/fluidized_bed_small.toml}")
out=$(realpath -m "${2:-/tmp/coflux-engines}")
shift $(( $# > 2 ? 2 : $# ))
extra=("$@")
export CYCLONEDDS_URI="file://$root/launch/cyclonedds-loopback.xml"
mkdir -p "$out"

runs=("coflux 1" "coflux 2" "liggghts 1" "liggghts 2")
for r in "${runs[@]}"; do
  read -r engine n <<< "$r"
  dir="$out/$engine-$n"
  rm -rf "$dir"
  if [ "$engine" = coflux ]; then
    OMP_NUM_THREADS=$n "$root/build/bin/coflux" run "$scene" --out "$dir" --quiet \
      --set "dem.engine=\"coflux\"" "${extra[@]}" || true
  else
    "$root/build/bin/coflux" run "$scene" --out "$dir" --quiet --dem-ranks "$n" \
      --set "dem.engine=\"liggghts\"" "${extra[@]}" || true
  fi
done

python3 - "$out" "$scene" <<'PY'
import json, math, sys, tomllib
out, scene = sys.argv[1], sys.argv[2]
with open(scene, "rb") as f:
    sc = tomllib.load(f)
p, fl, w = sc["particles"], sc["fluid"], sc.get("walls", {})
lo, hi = sc["domain"]["lo"], sc["domain"]["hi"]
area = math.pi * w["cylinder_radius"] ** 2 if "cylinder_radius" in w else (hi[0] - lo[0]) * (hi[1] - lo[1])
n = p.get("count", len(p.get("positions", [])))
weight = n * math.pi * p["diameter"] ** 3 / 6 * (p["density"] - fl["density"]) * 9.81 / area
print(f"{sc['scene']['name']}: {n} beads, buoyant weight per area {weight:.2f} Pa")
print(f"{'engine':<22}{'wall s/sim s':>13}{'dP (Pa)':>10}{'dP err':>9}{'height (mm)':>13}{'porosity':>10}{'audit':>10}")
for name in ["coflux-1", "coflux-2", "liggghts-1", "liggghts-2"]:
    try:
        s = json.load(open(f"{out}/{name}/summary.json"))
    except (OSError, ValueError):
        print(f"{name:<22} no summary"); continue
    if s.get("status") != "ok":
        print(f"{name:<22} {s.get('status')}: {s.get('error', '')[:80]}"); continue
    m = s["metrics"]
    label = name.replace("-1", " (1 thread)" if "coflux" in name else " (1 rank)").replace(
        "-2", " (2 threads)" if "coflux" in name else " (2 ranks)")
    rate = s["wall_s"]["total"] / s["sim_time"]
    dp = m["pressure_drop"]
    print(f"{label:<22}{rate:>13.1f}{dp:>10.2f}{100 * (dp / weight - 1):>8.2f}%"
          f"{1000 * m['bed_height']:>13.2f}{m['bed_porosity']:>10.4f}"
          f"{s['balance'].get('max_rel_imbalance', float('nan')):>10.1e}")
PY
