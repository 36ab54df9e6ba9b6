#!/usr/bin/env bash
# coflux's DEM against LIGGGHTS 3.8 (Debian package liggghts) on the same settled bed: the
# 20,000 beads of the 42.3 mm column, Hertz-Mindlin E = 5e6 Pa, nu = 0.25, e = 0.9, mu = 0.3,
# dt = 2e-5 s, gravity, no fluid, 10,000 steps (bench/liggghts/in.settled_bed and
# bench/dem_settled_bed_bench.cpp). Prints each code's particle-steps per second, the median of
# RUNS runs (3 unless set; the runs take turns, see below), for 1 and 2 threads (coflux:
# OMP_NUM_THREADS; LIGGGHTS: serial, and mpirun -np 2 when mpirun is there), and on its last line
# `ratio R`, coflux over LIGGGHTS on one thread each.
#
#   bench/dem_vs_liggghts.sh [BUILD_DIR] [WORK_DIR]     # defaults: build, /tmp/coflux-dem-vs-liggghts
#   STEPS=2000 RUNS=1 bench/dem_vs_liggghts.sh           # a quick look
#
# The bed is poured and settled once by coflux (dem_settled_bed_bench settle, a few minutes) and
# kept in WORK_DIR/bed.csv; both codes start from that file (LIGGGHTS from the data file written
# from it), so both time the same bed at rest. Delete the file to settle a new one.
set -euo pipefail

here=$(cd "$(dirname "$0")" && pwd)
root=$(dirname "$here")
build=$(realpath -m "${1:-$root/build}")
work=$(realpath -m "${2:-/tmp/coflux-dem-vs-liggghts}")
steps=${STEPS:-10000}
runs=${RUNS:-3}
mkdir -p "$work"

if ! command -v liggghts > /dev/null; then
  echo "installing the Debian package liggghts (the benchmark's reference code)" >&2
  if [ "$(id -u)" -eq 0 ]; then
    DEBIAN_FRONTEND=noninteractive apt-get install -y liggghts > "$work/apt.log" 2>&1
  else
    sudo DEBIAN_FRONTEND=noninteractive apt-get install -y liggghts > "$work/apt.log" 2>&1
  fi
fi

bench=$build/bin/dem_settled_bed_bench
if [ ! -x "$bench" ]; then
  cmake --build "$build" --target dem_settled_bed_bench > "$work/build.log" 2>&1 ||
    { echo "cannot build dem_settled_bed_bench in $build (see $work/build.log)" >&2; exit 1; }
fi

bed=$work/bed.csv
if [ ! -s "$bed" ]; then
  echo "settling the bed once (coflux, pour + 0.8 s): $bed" >&2
  OMP_NUM_THREADS=${OMP_NUM_THREADS:-2} "$bench" settle --out "$bed" --time 0.8 > "$work/settle.log"
fi

# LIGGGHTS data file of the same beads (atom_style granular: id type diameter density x y z).
data=$work/bed.data
awk -F, '
  /^#/ { next }
  { n++; x[n] = $1; y[n] = $2; z[n] = $3; u[n] = $4; v[n] = $5; w[n] = $6 }
  END {
    printf "LIGGGHTS data file: the settled bed of %s\n\n%d atoms\n1 atom types\n\n", FILENAME, n
    printf "-0.02115 0.02115 xlo xhi\n-0.02115 0.02115 ylo yhi\n0.0 0.15 zlo zhi\n\nAtoms\n\n"
    for (i = 1; i <= n; i++) printf "%d 1 0.002 2442 %s %s %s\n", i, x[i], y[i], z[i]
    printf "\nVelocities\n\n"
    for (i = 1; i <= n; i++) printf "%d %s %s %s 0 0 0\n", i, u[i], v[i], w[i]
  }' "$bed" > "$data"

median() { sort -g | awk '{ a[NR] = $1 } END { print a[int((NR + 1) / 2)] }'; }

# Each run prints "W C": particle-steps per second of wall time (the figure compared) and per
# second of CPU time of the whole process (user + sys, set-up included), which stays meaningful
# when the machine is shared and the wall time is not.
cpu_rate() {  # particles steps time-file
  awk -v n="$1" -v s="$2" '{ print n * s / ($1 + $2) }' "$3"
}

coflux() {  # threads
  local out
  out=$(OMP_NUM_THREADS=$1 /usr/bin/time -f "%U %S" -o "$work/time.txt" \
    "$bench" run --bed "$bed" --steps "$steps")
  echo "$out" >> "$work/coflux.log"
  local n
  n=$(sed -n 's/.*particles \([0-9]*\).*/\1/p' <<< "$out")
  echo "$(sed -n 's/.*particle_steps_per_s \([0-9.e+-]*\).*/\1/p' <<< "$out")" \
    "$(cpu_rate "$n" "$steps" "$work/time.txt")"
}

liggghts_run() {  # procs
  local cmd=(liggghts)
  if [ "$1" -gt 1 ]; then
    local extra=()
    [ "$(id -u)" -eq 0 ] && extra=(--allow-run-as-root)
    cmd=(mpirun "${extra[@]}" -np "$1" liggghts)
  fi
  local out
  out=$(cd "$work" && OMP_NUM_THREADS=1 /usr/bin/time -f "%U %S" -o "$work/time.txt" \
    "${cmd[@]}" -in "$here/liggghts/in.settled_bed" -var bed "$data" -var steps "$steps" \
    -log none -echo none)
  echo "$out" >> "$work/liggghts.log"
  local n
  n=$(awk '/^Loop time of/ { print $12 }' <<< "$out")
  # mpirun's children are counted in its CPU time (it waits for them).
  echo "$(awk '/^Loop time of/ { print $9 * $12 / $4 }' <<< "$out")" \
    "$(cpu_rate "$n" "$steps" "$work/time.txt")"
}

# The runs of the four configurations take turns (coflux 1, LIGGGHTS 1, coflux 2, LIGGGHTS 2, then
# again), so that a change in the machine's load (a shared host: the same run can vary by 30% from
# one minute to the next here) falls on all of them alike rather than on whichever ran then.
declare -A figure rows
names=(coflux1 liggghts1 coflux2)
command -v mpirun > /dev/null && names+=(liggghts2)
run_one() {
  case $1 in
    coflux1) coflux 1 ;;
    coflux2) coflux 2 ;;
    liggghts1) liggghts_run 1 ;;
    liggghts2) liggghts_run 2 ;;
  esac
}
for k in $(seq "$runs"); do
  for name in "${names[@]}"; do rows[$name]+="$(run_one "$name")"$'\n'; done
done
declare -A label=([coflux1]="coflux 1 thread:" [coflux2]="coflux 2 threads:"
  [liggghts1]="LIGGGHTS serial:" [liggghts2]="LIGGGHTS mpirun -np 2:")

echo "$(grep -c -v '^#' "$bed") beads, $steps steps, load average $(cut -d' ' -f1-3 /proc/loadavg)"
for name in coflux1 coflux2 liggghts1 liggghts2; do
  [ -n "${rows[$name]:-}" ] || continue
  figure[$name]=$(awk 'NF { print $1 }' <<< "${rows[$name]}" | median)
  cpu=$(awk 'NF { print $2 }' <<< "${rows[$name]}" | median)
  printf "%-24s %12.4g particle-steps/s   (per CPU second: %.4g; median of %d; runs: %s)\n" \
    "${label[$name]}" "${figure[$name]}" "$cpu" "$runs" \
    "$(awk 'NF { printf "%s%.3g", sep, $1; sep = " " }' <<< "${rows[$name]}")"
done
awk -v c1="${figure[coflux1]}" -v c2="${figure[coflux2]}" -v l1="${figure[liggghts1]}" \
  -v l2="${figure[liggghts2]:-0}" 'BEGIN {
    printf "speed-up on 2 threads: coflux %.2f", c2 / c1
    if (l2 > 0) printf ", LIGGGHTS %.2f", l2 / l1
    printf "\nratio %.3f\n", c1 / l1
  }'
