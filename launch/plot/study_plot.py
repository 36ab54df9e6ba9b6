#!/usr/bin/python3
"""study_plot.py STUDY_CSV OUT_PNG [--title T]: error against wall time of a `coflux study`.

Reads the study.csv that `coflux study` writes (launch/study_results.cpp) and draws, log-log, the
relative error of each variant (the worst of its metrics, max_rel_error, and each metric's own
when there are several) against its wall time, the Pareto front (on_front, computed by the
launcher) joined by a line, each point labelled with its varied keys. The reference variant (error
zero by definition) and failed variants are listed below the plot rather than drawn.
"""

import argparse
import csv
import math
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def number(text):
    try:
        v = float(text)
        return v if math.isfinite(v) else None
    except ValueError:
        return None


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("csv")
    ap.add_argument("png")
    ap.add_argument("--title", default="study")
    a = ap.parse_args(argv)
    with open(a.csv, newline="") as fh:
        rows = list(csv.DictReader(fh))
    if not rows:
        print(f"study_plot: {a.csv} has no variant", file=sys.stderr)
        return 2
    header = list(rows[0].keys())
    keys = header[1:header.index("status")]
    metrics = [h[:-len("_rel_error")] for h in header if h.endswith("_rel_error") and h != "max_rel_error"]

    def label(r):
        return ", ".join(f"{k.split('.')[-1]}={r[k]}" for k in keys)

    fig, ax = plt.subplots(figsize=(10, 5.5))
    drawn, notes = [], []
    for r in rows:
        wall, err = number(r["wall_s"]), number(r["max_rel_error"])
        if r["status"] != "ok":
            notes.append(f"{r['variant']} ({label(r)}): failed")
        elif r["is_reference"] == "1":
            notes.append(f"{r['variant']} ({label(r)}): the reference, {wall:.3g} s")
        elif wall is None or err is None or err <= 0 or wall <= 0:
            notes.append(f"{r['variant']} ({label(r)}): error {r['max_rel_error'] or 'n/a'}, not on a log axis")
        else:
            drawn.append((wall, err, r))
    if len(metrics) > 1:
        for m in metrics:
            pts = [(number(r["wall_s"]), number(r[m + "_rel_error"])) for _, _, r in drawn]
            pts = [p for p in pts if p[0] and p[1] and p[1] > 0]
            ax.loglog([p[0] for p in pts], [p[1] for p in pts], ".", alpha=0.6, label=f"error of {m}")
    ax.loglog([d[0] for d in drawn], [d[1] for d in drawn], "o", color="tab:blue", mfc="none",
              label="variant" + (" (worst metric)" if len(metrics) > 1 else f" ({metrics[0]})"))
    front = sorted((d for d in drawn if d[2]["on_front"] == "1"), key=lambda d: d[0])
    if front:
        ax.loglog([d[0] for d in front], [d[1] for d in front], "-*", color="tab:red", ms=12,
                  label="Pareto front")
    # Points are numbered; the key lists what each number ran (full labels overlap when runs
    # cost about the same).
    for wall, err, r in drawn:
        ax.annotate(r["variant"].split("_")[-1], (wall, err), textcoords="offset points",
                    xytext=(4, 3), fontsize=7)
    key = "\n".join(f"{r['variant'].split('_')[-1]}: {label(r)}" for r in rows)
    if drawn:
        for setter, vals in ((ax.set_xlim, [d[0] for d in drawn]), (ax.set_ylim, [d[1] for d in drawn])):
            lo, hi = min(vals), max(vals)
            # Span at least a factor 30, so that a log axis carries a labelled decade.
            mid, half = math.sqrt(lo * hi), max(math.sqrt(hi / lo) * 1.5, math.sqrt(30.0))
            setter(mid / half, mid * half)
    ax.set_xlabel("wall time (s)")
    ax.set_ylabel("relative error |m − ref| / |ref| (1)")
    ax.set_title(f"{a.title}: accuracy against cost")
    ax.grid(True, which="both", alpha=0.3)
    if drawn:
        ax.legend(fontsize=8)
    else:
        ax.text(0.5, 0.5, "no variant with a positive error to draw", transform=ax.transAxes, ha="center")
    bottom = 0.03 * len(notes)
    fig.tight_layout(rect=(0, bottom, 0.7, 1))
    fig.text(0.71, 0.95, key, fontsize=7, va="top", family="monospace")
    if notes:
        fig.text(0.01, 0.01, "\n".join(notes), fontsize=7, va="bottom")
    fig.savefig(a.png, dpi=110)
    print(a.png)
    return 0


if __name__ == "__main__":
    sys.exit(main())
