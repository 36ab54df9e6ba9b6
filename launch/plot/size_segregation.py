#!/usr/bin/env python3
"""The course of a two-size bed's segregation from a run's record (docs/polydisperse.md).

    launch/plot/size_segregation.py RUN_DIR [EVERY]

For every EVERY-th particle snapshot of RUN_DIR/run.h5: the mean height of the beads smaller than
the midpoint of the smallest and largest sizes, that of the others, their ratio (the metric
size_segregation), and the share of the large beads among the lower half of all beads. Reads the
record with h5dump (Debian's hdf5-tools), so it needs no Python HDF5 module.
"""
import re
import subprocess
import sys


def dump(path, dataset, start, count):
    out = subprocess.run(["h5dump", "-d", dataset, "-s", start, "-c", count, path],
                         capture_output=True, text=True, check=True).stdout
    body = re.sub(r"\(\d+(,\d+)*\):", " ", out.split("DATA {", 1)[1])
    return [float(x) for x in re.findall(r"(?<=[ ,])(-?\d+\.?\d*(?:e[-+]?\d+)?)(?=,|\s*\n)", body)]


def dims(path, dataset):
    out = subprocess.run(["h5dump", "-H", "-d", dataset, path], capture_output=True, text=True,
                         check=True).stdout
    return [int(v) for v in re.search(r"DATASPACE\s+SIMPLE \{ \( ([\d, ]+) \)", out).group(1).split(",")]


def main():
    run = sys.argv[1] + "/run.h5"
    every = int(sys.argv[2]) if len(sys.argv) > 2 else 50
    rows, beads = dims(run, "/particles/diameter")
    times = dump(run, "/particles/time", "0", str(rows))
    picked = list(range(0, rows, every)) + ([rows - 1] if (rows - 1) % every else [])
    print("t_s mean_z_small_mm mean_z_large_mm index lower_half_large_share")
    for r in picked:
        d = dump(run, "/particles/diameter", f"{r},0", f"1,{beads}")
        z = dump(run, "/particles/position", f"{r},0,0", f"1,{beads},3")[2::3]
        live = [(zi, di) for zi, di in zip(z, d) if di == di]  # NaN past the count
        split = 0.5 * (min(di for _, di in live) + max(di for _, di in live))
        small = [zi for zi, di in live if di < split]
        large = [zi for zi, di in live if di >= split]
        lower = sorted(live)[: len(live) // 2]
        share = sum(1 for _, di in lower if di >= split) / len(lower)
        zs, zl = sum(small) / len(small), sum(large) / len(large)
        print(f"{times[r]:.3f} {zs * 1e3:.2f} {zl * 1e3:.2f} {zs / zl:.3f} {share:.3f}")


if __name__ == "__main__":
    main()
