#!/usr/bin/env bash
# Both particle engines on the same scene (docs/liggghts.md, "coflux's DEM and LIGGGHTS on the
# same bed"): the scene as it is with dem.engine = "coflux" on 1 and 2 OpenMP threads, and with
# dem.engine = "liggghts" on 1 and 2 MPI ranks. Prints one row per run: wall seconds per
# simulated second, the plateau's pressure drop against the buoyant weight per area, the bed's
# height and porosity, and the momentum audit's largest relative imbalance (bench/engines_table.py;
# a scene with an inlet table gives the figures of its last fluidized plateau).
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

python3 "$here/engines_table.py" "$out" "$scene"
