#!/bin/sh
# bed_vs_dpmfoam.sh [OUT.csv]: the whole coupled system against OpenFOAM 1912's DPMFoam on the
# fluidized bed of the 42.3 mm column: 20,000 glass beads of 2 mm from a lattice, two-way, water
# in at a superficial 0.05 m/s from t = 0, fluid step 1e-4 s, Ergun/Wen-Yu drag, Hertz contacts
# (E = 1e6 Pa, nu = 0.25, e = 0.9, mu = 0.3). One CSV line per run to stdout and OUT.csv (default
# bench-results/bed_vs_dpmfoam.csv):
#   code,variant,t_start,t_end,wall_s,wall_per_sim_s,cpu_per_sim_s,dp_mean_pa,dp_fluct_pa,
#   weight_pa,dp_rel_error,load_start,load_end
# then a line per code with its wall seconds per simulated second, and on the last line
# `ratio R`: DPMFoam's wall seconds per simulated second over coflux's (variant round).
#   coflux  round   bench/scenes/bed_vs_dpmfoam.toml (the 42.3 mm round column, 9 x 9 x 64 cells)
#                   for COFLUX_DURATION (1 s) simulated; wall_s is the launcher's whole run
#                   (process start-up and the settling from the lattice included) over the
#                   simulated time; dP averaged from COFLUX_AVERAGE_FROM (0.5 s) on.
#           window  the same scene run to DPM_END and averaged from DPM_START: the pressure drop
#                   over DPMFoam's window, from the same start (its s/s includes the start-up).
#           square  the peer's geometry: a 37.5 mm square column with side walls, 8 x 8 x 64
#                   cells, no cylinder; as round otherwise.
#   dpmfoam square  bench/openfoam_bed/make_case.sh, blockMesh, DPMFoam serially from 0 to DPM_END
#                   (0.2 s); the timed window is DPM_START (0.05 s) to DPM_END: the difference
#                   of the log's ClockTime (wall, whole seconds) and ExecutionTime (CPU) between
#                   the two steps; dP = rho (p_bottom - p_top) - rho g H from the area averages
#                   on the patches every step in the window (DPMFoam's p is kinematic and
#                   hydrostatic, see make_case.sh).
# dp_fluct_pa is the standard deviation of the per-step pressure drop over the averaging window;
# weight_pa the buoyant bed weight per area, N (rho_p - rho_f) V_p g / A, with A = pi R^2 for
# the round column and the 37.5 mm square otherwise; dp_rel_error = (dp_mean - weight) / weight.
# cpu_per_sim_s: coflux's user + system time of the launcher and its three processes, DPMFoam's
# ExecutionTime, per simulated second. load_start, load_end: the 1-minute load average.
# Environment: COFLUX_BIN (default build/bin; the launcher, the nodes and the DDS file are
# copied to the work directory first, so a rebuild during the run does not matter),
# COFLUX_VARIANTS (default "round window square"), COFLUX_DURATION (1.0), COFLUX_AVERAGE_FROM
# (0.5), COFLUX_SUBSTEPS (DEM steps per fluid step, default 3: 3.3e-5 s; DPMFoam's collision
# sub-cycling took 3 or 4 per step in this bed; coflux's own stability check asks for >= 2),
# DPM_START (0.05), DPM_END (0.2), CODES (default "coflux dpmfoam"). The work directory
# (/tmp/bed_vs_dpmfoam.XXXXXX, printed at the end) keeps every run's logs and the DPMFoam case.
#   CODES=dpmfoam DPM_START=0.002 DPM_END=0.005 bench/bed_vs_dpmfoam.sh /tmp/smoke.csv  # a look
# The Debian package openfoam (1912) is installed with apt-get when missing (needs root).
set -eu
root=$(cd "$(dirname "$0")/.." && pwd)
out=${1:-$root/bench-results/bed_vs_dpmfoam.csv}
cbin=${COFLUX_BIN:-$root/build/bin}
variants=${COFLUX_VARIANTS:-round window square}
cof_dur=${COFLUX_DURATION:-1.0}
cof_avg=${COFLUX_AVERAGE_FROM:-0.5}
cof_sub=${COFLUX_SUBSTEPS:-3}
t1=${DPM_START:-0.05}
t2=${DPM_END:-0.2}
codes=${CODES:-coflux dpmfoam}
scene=$root/bench/scenes/bed_vs_dpmfoam.toml
work=$(mktemp -d /tmp/bed_vs_dpmfoam.XXXXXX)
mkdir -p "$(dirname "$out")"
echo "code,variant,t_start,t_end,wall_s,wall_per_sim_s,cpu_per_sim_s,dp_mean_pa,dp_fluct_pa,weight_pa,dp_rel_error,load_start,load_end" | tee "$out"

load() { cut -d' ' -f1 /proc/loadavg; }
weight() { # count area: the buoyant weight per area, Pa
  awk -v n="$1" -v a="$2" 'BEGIN { printf "%.2f", n * 3.14159265358979 / 6 * 0.002 ^ 3 * (2442 - 1000) * 9.81 / a }'
}
line() { # code variant t_start t_end wall sim cpu dp fluct weight load0 load1
  awk -v c="$1" -v v="$2" -v ta="$3" -v tb="$4" -v w="$5" -v s="$6" -v cpu="$7" -v dp="$8" \
    -v f="$9" -v wt="${10}" -v l0="${11}" -v l1="${12}" 'BEGIN {
    printf "%s,%s,%s,%s,%.1f,%.1f,%.1f,%.1f,%.2f,%s,%.4f,%s,%s\n", c, v, ta, tb, w, w / s,
      cpu / s, dp, f, wt, (dp - wt) / wt, l0, l1 }' | tee -a "$out"
}

run_coflux() { # variant
  case $1 in
    round) dur=$cof_dur avg=$cof_avg sc=$scene area=$(awk 'BEGIN { print 3.14159265358979 * 0.02115 ^ 2 }') ;;
    window) dur=$t2 avg=$t1 sc=$scene area=$(awk 'BEGIN { print 3.14159265358979 * 0.02115 ^ 2 }') ;;
    square)
      dur=$cof_dur avg=$cof_avg sc=$work/bed_vs_dpmfoam_square.toml area=$(awk 'BEGIN { print 0.0375 ^ 2 }')
      sed -e '/^cylinder_/d' -e 's/^name = "bed_vs_dpmfoam"/name = "bed_vs_dpmfoam_square"/' \
        -e 's/^hi = .*/hi = [0.0375, 0.0375, 0.3]/' -e 's/^cells = .*/cells = [8, 8, 64]/' \
        -e 's/^lattice_hi = .*/lattice_hi = [0.0375, 0.0375, 0.3]/' \
        -e 's/^planes = .*/planes = ["x_lo", "x_hi", "y_lo", "y_hi", "z_lo", "z_hi"]/' "$scene" > "$sc" ;;
    *) echo "bed_vs_dpmfoam.sh: unknown coflux variant '$1'" >&2; exit 2 ;;
  esac
  dir=$work/coflux-$1
  l0=$(load)
  # A failed run is tried once more (on a loaded machine a node's DDS liveliness has lapsed);
  # the failure is reported on stderr and the first run's folder kept as $dir.failed.
  for try in 1 2; do
    if /usr/bin/time -f '%U %S' -o "$dir.time" "$bin/coflux" run "$sc" --out "$dir" --quiet \
      --set "scene.duration=$dur" --set "output.average_from=$avg" --set "dem.substeps=$cof_sub" \
      > "$dir.log" 2>&1; then break; fi
    echo "coflux $1 failed (try $try): $(grep -o '"error": "[^"]*"' "$dir/summary.json" 2>/dev/null)" >&2
    [ "$try" = 2 ] && { echo "see $dir.log and $dir/" >&2; exit 1; }
    mv "$dir" "$dir.failed"
    l0=$(load)
  done
  l1=$(load)
  # shellcheck disable=SC2046
  set -- "$1" $(/usr/bin/python3 - "$dir/summary.json" <<'PY'
import json, sys
s = json.load(open(sys.argv[1]))
m = s["metrics"]
print(s["wall_s"]["total"], s["sim_time"], m["pressure_drop"], m["pressure_drop_fluctuation"],
      m["particle_count"])
PY
  ) "$(awk '{ print $1 + $2 }' "$dir.time")"
  # $1 variant $2 wall $3 sim $4 dp $5 fluct $6 count $7 cpu
  t0=0
  [ "$1" = window ] && t0=$t1
  line coflux "$1" "$t0" "$dur" "$2" "$3" "$7" "$4" "$5" "$(weight "$6" "$area")" "$l0" "$l1"
  [ "$1" = round ] && cof_sps=$(awk -v w="$2" -v s="$3" 'BEGIN { print w / s }')
  return 0
}

. "$root/bench/openfoam_env.sh"

run_dpmfoam() {
  case_dir=$work/dpmfoam
  END_TIME=$t2 "$root/bench/openfoam_bed/make_case.sh" "$case_dir"
  (cd "$case_dir" && blockMesh > log.blockMesh 2>&1)
  l0=$(load)
  (cd "$case_dir" && DPMFoam > log.DPMFoam 2>&1) ||
    { echo "DPMFoam failed, see $case_dir/log.DPMFoam" >&2; tail -n 20 "$case_dir/log.DPMFoam" >&2; exit 1; }
  l1=$(load)
  # ExecutionTime and ClockTime after the step that ends at t1 and after the last one.
  # shellcheck disable=SC2046
  set -- $(awk -v t1="$t1" '
    /^Time = / { t = $3 }
    /^ExecutionTime/ { if (!done && t >= t1 - 1e-9) { c0 = $3; w0 = $7; t0 = t; done = 1 }
                       c1 = $3; w1 = $7; tl = t }
    /Current number of parcels/ { n = $NF }
    END { print t0, tl, w1 - w0, c1 - c0, n }' "$case_dir/log.DPMFoam")
  ta=$1 tb=$2 wall=$3 cpu=$4 count=$5
  dp=$(paste "$case_dir/postProcessing/pBottom/0/surfaceFieldValue.dat" \
    "$case_dir/postProcessing/pTop/0/surfaceFieldValue.dat" | awk -v ta="$ta" -v tb="$tb" '
    !/^#/ && $1 > ta + 1e-9 && $1 <= tb + 1e-9 {
      x = 1000 * ($2 - $4) - 1000 * 9.81 * 0.3; s += x; q += x * x; ++n }
    END { m = s / n; v = q / n - m * m; printf "%.6g %.6g", m, (v > 0 ? sqrt(v) : 0) }')
  [ -n "$dp" ] || { echo "no pressure samples in the window in $case_dir/postProcessing" >&2; exit 1; }
  sim=$(awk -v a="$ta" -v b="$tb" 'BEGIN { print b - a }')
  line dpmfoam square "$ta" "$tb" "$wall" "$sim" "$cpu" "${dp% *}" "${dp#* }" \
    "$(weight "$count" "$(awk 'BEGIN { print 0.0375 ^ 2 }')")" "$l0" "$l1"
  dpm_sps=$(awk -v w="$wall" -v s="$sim" 'BEGIN { print w / s }')
  echo "dpmfoam: $count parcels at the end, collision sub-cycles per step in the window:" \
    "$(awk -v t1="$ta" '/^Time = / { t = $3 } /move-collide subCycles/ && t > t1 { c[$1]++ }
      END { for (k in c) printf "%s x%d  ", k, c[k] }' "$case_dir/log.DPMFoam")" >&2
}

cof_sps="" dpm_sps=""
for code in $codes; do
  case $code in
    coflux)
      bin=$work/bin
      mkdir -p "$bin"
      for f in coflux coupler fluid_node dem_node cyclonedds-loopback.xml; do cp -a "$cbin/$f" "$bin/"; done
      for v in $variants; do run_coflux "$v"; done ;;
    dpmfoam) openfoam_env DPMFoam; run_dpmfoam ;;
    *) echo "bed_vs_dpmfoam.sh: unknown code '$code'" >&2; exit 2 ;;
  esac
done
echo "written: $out (work dir $work)" >&2
[ -n "$cof_sps" ] && echo "coflux wall s per simulated s: $(awk -v x="$cof_sps" 'BEGIN { printf "%.1f", x }')"
[ -n "$dpm_sps" ] && echo "dpmfoam wall s per simulated s: $(awk -v x="$dpm_sps" 'BEGIN { printf "%.1f", x }')"
if [ -n "$cof_sps" ] && [ -n "$dpm_sps" ]; then
  echo "ratio $(awk -v a="$dpm_sps" -v b="$cof_sps" 'BEGIN { printf "%.2f", a / b }')"
fi
