#!/usr/bin/python3
"""sphere_front.py CSV OUT_PNG: the fixed sphere's accuracy against its cost, coflux against
OpenFOAM, from the CSV that bench/sphere_vs_openfoam.sh writes (code,variant,re,cd,rel_error,
wall_s).

For each Reynolds number it draws |C_D error| against wall time, log-log, every run labelled with
its variant, and each code's Pareto front (the runs no other run of the same code beats in both
error and time) joined by a line. It prints, per Re, whether coflux's front lies at or below
OpenFOAM's: for every OpenFOAM run, a coflux run at least as accurate in no more time (the
sphere-drag study's target), naming the run that answers each OpenFOAM point or saying that none does. Exit code 0
when the CSV was read, whatever the verdict.
"""

import argparse
import csv
import math
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

STYLE = {"coflux": ("tab:blue", "o"), "openfoam": ("tab:red", "s")}


def read_runs(path):
    runs = []
    with open(path, newline="") as fh:
        for n, row in enumerate(csv.DictReader(fh), start=2):
            try:
                run = {
                    "code": row["code"],
                    "variant": row["variant"],
                    "re": float(row["re"]),
                    "error": abs(float(row["rel_error"])),
                    "wall": float(row["wall_s"]),
                }
            except (KeyError, TypeError, ValueError) as e:
                raise ValueError(f"{path}:{n}: not a code,variant,re,cd,rel_error,wall_s row ({e})")
            if not (math.isfinite(run["error"]) and run["wall"] > 0):
                raise ValueError(f"{path}:{n}: error or wall time is not a finite positive number")
            runs.append(run)
    if not runs:
        raise ValueError(f"{path}: no run")
    return runs


def pareto_front(runs):
    """The runs that no other run beats in both error and wall time, fastest first."""
    front = [
        r
        for r in runs
        if not any(
            o is not r and o["error"] <= r["error"] and o["wall"] <= r["wall"]
            and (o["error"] < r["error"] or o["wall"] < r["wall"])
            for o in runs
        )
    ]
    return sorted(front, key=lambda r: r["wall"])


def answers(coflux, peer_run):
    """coflux runs at least as accurate as the peer's run in no more time, fastest first."""
    return sorted(
        (r for r in coflux if r["error"] <= peer_run["error"] and r["wall"] <= peer_run["wall"]),
        key=lambda r: r["wall"],
    )


def verdict(runs, peer="openfoam"):
    """Per Re: (met, lines) where each line says which coflux run answers a peer's run."""
    out = {}
    for re in sorted({r["re"] for r in runs}):
        at = [r for r in runs if r["re"] == re]
        mine = [r for r in at if r["code"] == "coflux"]
        theirs = [r for r in at if r["code"] == peer]
        lines, met = [], bool(theirs)
        for t in sorted(theirs, key=lambda r: r["wall"]):
            a = answers(mine, t)
            if a:
                lines.append(
                    f"{peer} {t['variant']} ({100 * t['error']:.2f}% in {t['wall']:g} s): "
                    f"coflux {a[0]['variant']} ({100 * a[0]['error']:.2f}% in {a[0]['wall']:g} s)"
                )
            else:
                met = False
                lines.append(
                    f"{peer} {t['variant']} ({100 * t['error']:.2f}% in {t['wall']:g} s): "
                    "no coflux run as accurate in no more time"
                )
        out[re] = (met, lines)
    return out


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("csv")
    ap.add_argument("png")
    a = ap.parse_args(argv)
    try:
        runs = read_runs(a.csv)
    except (OSError, ValueError) as e:
        print(f"sphere_front: {e}", file=sys.stderr)
        return 2
    res = sorted({r["re"] for r in runs})
    fig, axes = plt.subplots(1, len(res), figsize=(6 * len(res), 4.8), squeeze=False)
    for ax, re in zip(axes[0], res):
        for code in sorted({r["code"] for r in runs}):
            at = [r for r in runs if r["re"] == re and r["code"] == code]
            colour, marker = STYLE.get(code, ("tab:gray", "^"))
            # A run on the curve itself (error 0 to four digits) is drawn at 0.01%.
            floor = 1e-4
            ax.scatter([r["wall"] for r in at], [max(r["error"], floor) for r in at],
                       color=colour, marker=marker, label=code)
            front = pareto_front(at)
            ax.plot([r["wall"] for r in front], [max(r["error"], floor) for r in front],
                    color=colour, lw=1.2)
            for r in at:
                ax.annotate(r["variant"], (r["wall"], max(r["error"], floor)), fontsize=7,
                            xytext=(4, 3), textcoords="offset points")
        ax.set_xscale("log")
        ax.set_yscale("log")
        ax.set_xlabel("wall time (s)")
        ax.set_ylabel("|C_D error| against the standard curve")
        ax.set_title(f"fixed sphere, Re = {re:g}")
        ax.grid(True, which="both", alpha=0.3)
        ax.legend()
    fig.tight_layout()
    fig.savefig(a.png, dpi=120)
    for re, (met, lines) in verdict(runs).items():
        print(f"Re {re:g}: coflux's front {'at or below' if met else 'NOT at or below'} OpenFOAM's")
        for line in lines:
            print(f"  {line}")
    print(f"wrote {a.png}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
