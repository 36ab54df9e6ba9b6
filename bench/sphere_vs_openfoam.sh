#!/bin/sh
# sphere_vs_openfoam.sh [OUT.csv]: the fixed sphere at Re 20 and 100, coflux against OpenFOAM 1912,
# one CSV line per run to stdout and to OUT.csv (default bench-results/sphere_vs_openfoam.csv):
#   code,variant,re,cd,rel_error,wall_s
# rel_error is against the standard drag curve (docs/reference.md, Clift, Grace & Weber: 24/Re (1 +
# 0.1935 Re^0.6305) for 20 <= Re <= 260); wall_s is the wall time of the whole run (mesh included
# for OpenFOAM; both stages of --coarse-first for coflux).
#   coflux    build/bin/sphere_drag_bench on launch/scenes/sphere_drag.toml (the vans solver of
#             `coflux run`, alone, stopped when C_D changes by less than 1e-3 over 2 d/U):
#             moderate (8 cells per d) and fine (16 per d, started from its own 8-per-d flow) on
#             the uniform grid, and stretched_moderate / stretched_fine: the same cells per d in a
#             core 1.5 d long around the sphere (0.75 d from its axis), growing outside it
#             (domain.core_*, by 1.18 and 1.10 per cell), 16x16x36 and 31x31x69 cells (the fine
#             one started from its own flow at half the cells); box24_moderate / box24_fine:
#             the paper's box (24 d wide and long, the sphere in its middle) stretched about the
#             same core, 18x18x36 and 42x42x84 cells, with the interpolated wall
#             (fluid.sphere_mask = "interpolated"), substeps at 0.9 of the explicit bound (C_D
#             -0.3% at 8 per d: the forcing layer's slip grows with the step) and the pressure
#             solved to 1e-4 (C_D as with 1e-5 to five digits: the warm-started solve of a
#             nearly settled flow starts nearly converged); box24_9 and box24_14: 9 and 14
#             cells per d in the core, 20x20x40 and 30x30x60 cells;
#   openfoam  bench/openfoam_sphere/make_case.sh: blockMesh + snappyHexMesh (searchableSphere,
#             3 prism layers), simpleFoam to residuals 1e-5, moderate (~8 cells per d) and fine
#             (~16).
# Environment: COFLUX_BUILD (default build), COFLUX_VARIANTS (default "box24_moderate box24_9
# box24_14 box24_fine": the paper's box, as OpenFOAM's; the 8 d box's "moderate fine
# stretched_moderate stretched_fine" on request, the uniform fine one taking an hour of CPU at
# Re 20), OPENFOAM_VARIANTS (default "moderate fine"), RES (default
# "20 100"), CODES (default "coflux openfoam"), NPROCS for OpenFOAM (default 1).
# The Debian package openfoam (1912) is installed with apt-get when missing (needs root).
set -eu
root=$(cd "$(dirname "$0")/.." && pwd)
out=${1:-$root/bench-results/sphere_vs_openfoam.csv}
build=${COFLUX_BUILD:-$root/build}
variants_coflux=${COFLUX_VARIANTS:-box24_moderate box24_9 box24_14 box24_fine}
variants_openfoam=${OPENFOAM_VARIANTS:-moderate fine}
res=${RES:-20 100}
codes=${CODES:-coflux openfoam}
nprocs=${NPROCS:-1}
work=$(mktemp -d /tmp/sphere_vs_openfoam.XXXXXX)
mkdir -p "$(dirname "$out")"
echo "code,variant,re,cd,rel_error,wall_s" | tee "$out"

standard() { awk -v re="$1" 'BEGIN { printf "%.6g", 24 / re * (1 + 0.1935 * re ^ 0.6305) }'; }
line() { # code variant re cd wall
  std=$(standard "$3")
  err=$(awk -v cd="$4" -v s="$std" 'BEGIN { printf "%.4f", (cd - s) / s }')
  echo "$1,$2,$3,$4,$err,$5" | tee -a "$out"
}

run_coflux() { # variant re
  u=$(awk -v re="$2" 'BEGIN { printf "%.6g", re * 1e-3 }')
  dt=$(awk -v re="$2" 'BEGIN { printf "%.3g", (re > 50 ? 5e-4 : 1e-3) }')
  set -- "$1" "$2" --set "fluid.inlet_velocity=$u" --set "fluid.velocity=[0.0,0.0,$u]" \
    --set "coupling.interval=$dt" --set "scene.duration=$(awk -v u="$u" 'BEGIN { print 30e-3 / u }')"
  variant=$1 re=$2
  shift 2
  core="--set domain.core_lo=[0.0,0.0,3.25e-3] --set domain.core_hi=[0.75e-3,0.75e-3,4.75e-3]"
  case $variant in
    fine) set -- "$@" --set "domain.cells=[64,64,192]" --coarse-first ;;
    stretched_moderate)
      set -- "$@" $core --set "domain.cells=[16,16,36]" --set "domain.core_cells=[6,6,12]" ;;
    stretched_fine)
      set -- "$@" $core --set "domain.cells=[31,31,69]" --set "domain.core_cells=[12,12,24]" \
        --coarse-first ;;
    box24_*)
      set -- "$@" --set "domain.hi=[12.0e-3,12.0e-3,24.0e-3]" \
        --set "fluid.sphere_centre=[0.0,0.0,12.0e-3]" --set 'fluid.sphere_mask="interpolated"' \
        --set fluid.cfl=0.9 --set fluid.pressure_tolerance=1e-4
      # The core is 1.5 d along the flow and 0.75 d from the axis at 8 and 16 cells per d; at 9
      # and 14 its width and length are the nearest whole numbers of cells (7 x 14 and 10 x 20).
      core() {
        echo "--set domain.core_lo=[0.0,0.0,$(awk -v l="$2" 'BEGIN { printf "%.7g", 12e-3 - l / 2 }')]" \
          "--set domain.core_hi=[$1,$1,$(awk -v l="$2" 'BEGIN { printf "%.7g", 12e-3 + l / 2 }')]" \
          "--set domain.core_cells=$3"
      }
      case $variant in
        box24_moderate) set -- "$@" $(core 0.75e-3 1.5e-3 "[6,6,12]") --set "domain.cells=[18,18,36]" ;;
        box24_9) set -- "$@" $(core 0.7777778e-3 1.5555556e-3 "[7,7,14]") --set "domain.cells=[20,20,40]" ;;
        box24_14)
          set -- "$@" $(core 0.7142857e-3 1.4285714e-3 "[10,10,20]") --set "domain.cells=[30,30,60]"
          # At Re 100 the explicit bound is just above 2e-4 s: two substeps per 4e-4 s interval
          # instead of three shorter ones per 5e-4 s.
          [ "$re" -gt 50 ] && set -- "$@" --set coupling.interval=4e-4 ;;
        box24_fine) set -- "$@" $(core 0.75e-3 1.5e-3 "[12,12,24]") --set "domain.cells=[42,42,84]" \
          --coarse-first ;;
      esac ;;
  esac
  log=$work/coflux-$variant-$re.log
  "$build/bin/sphere_drag_bench" "$root/launch/scenes/sphere_drag.toml" "$@" > "$log" 2>&1
  r=$(grep '^result' "$log")
  cd=$(echo "$r" | sed 's/.* cd=\([^ ]*\).*/\1/')
  wall=$(echo "$r" | sed 's/.* wall_s=\([^ ]*\).*/\1/')
  line coflux "$variant" "$re" "$cd" "$wall"
}

. "$root/bench/openfoam_env.sh"

run_openfoam() { # variant re
  case_dir=$work/openfoam-$1-$2
  "$root/bench/openfoam_sphere/make_case.sh" "$case_dir" "$2" "$1"
  t0=$(date +%s.%N)
  (
    cd "$case_dir"
    blockMesh > log.blockMesh 2>&1
    snappyHexMesh -overwrite > log.snappyHexMesh 2>&1
    checkMesh > log.checkMesh 2>&1 || true
    if [ "$nprocs" -gt 1 ]; then
      sed -i "s/numberOfSubdomains 2/numberOfSubdomains $nprocs/" system/decomposeParDict
      decomposePar > log.decomposePar 2>&1
      mpirun -np "$nprocs" simpleFoam -parallel > log.simpleFoam 2>&1
    else
      simpleFoam > log.simpleFoam 2>&1
    fi
  )
  t1=$(date +%s.%N)
  dat=$(find "$case_dir/postProcessing" -name 'coefficient.dat' -o -name 'forceCoeffs.dat' | head -n 1)
  # The column headed Cd, last line.
  cd=$(awk '/^#/ { for (i = 2; i <= NF; ++i) if ($i == "Cd") col = i - 1 } !/^#/ { last = $col } END { print last }' "$dat")
  line openfoam "$1" "$2" "$cd" "$(awk -v a="$t0" -v b="$t1" 'BEGIN { printf "%.1f", b - a }')"
  cells=$(grep -m1 'cells:' "$case_dir/log.checkMesh" | awk '{ print $2 }')
  iters=$(grep -c '^Time = ' "$case_dir/log.simpleFoam" || true)
  echo "openfoam $1 Re $2: $cells cells, $iters SIMPLE iterations (case in $case_dir)" >&2
}

for code in $codes; do
  [ "$code" = openfoam ] && openfoam_env simpleFoam
  for re in $res; do
    if [ "$code" = coflux ]; then variants=$variants_coflux; else variants=$variants_openfoam; fi
    for v in $variants; do
      "run_$code" "$v" "$re"
    done
  done
done
echo "written: $out" >&2
# The fronts, drawn beside the CSV, and the verdict on them (launch/plot/sphere_front.py).
/usr/bin/python3 "$root/launch/plot/sphere_front.py" "$out" "${out%.csv}.png" >&2 ||
  echo "sphere_front.py failed: no plot" >&2
