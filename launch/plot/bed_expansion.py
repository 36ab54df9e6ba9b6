#!/usr/bin/python3
"""bed_expansion: the paper's figure 8, bed height against superficial velocity for several runs
of one column that differ in the drag law's m·n (or in the law), with the references each is
judged by:

  * the 1-D homogeneous-bed balance of each run's own drag law (docs/reference.md): a bead at rest in
    a uniform bed at superficial velocity U, whose drag at the slip U/ε carries its buoyant
    weight, gives ε(U); a coupled run must land on its own law's curve;
  * Richardson–Zaki, U = v_i ε^n, with Garside & Al-Dibouni's n and the wall correction
    log10 v_i = log10 v_t − d/D: a correlation of measured expansions, the stand-in for the
    paper's measurements, which it does not tabulate (it found the measured heights best matched
    between m·n = 2.8 and 3.0).

Heights from porosities use each run's own solid volume: H = V_s / (A (1 − ε)). Every plateau of
a run's inlet table above the packed bed is one point (mean over its second half, as coflux plot
and metrics.bed_height take it); runs may be sweeps (both branches) or stepped-down expansions.

  /usr/bin/python3 launch/plot/bed_expansion.py --out docs/img/fig8_42mm.png [--branch BRANCH] \
      RUN_DIR [RUN_DIR...]

prints a Markdown table of every point with its error against both references and writes the
PNG (and, with --csv FILE, the table as CSV)."""
import argparse
import json
import math
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import coflux_plot as cp  # noqa: E402  (the run reader, and the solvers' formulas via coflux eval)

np = cp.np
plt = cp.plt


def label_of(run):
    law = run.key("drag.law", "paper")
    return f"m·n = {float(run.key('drag.mn', 4.7)):g}" if law == "paper" else f"drag '{law}'"


def points(run):
    """Plateau means (U, ΔP, H) of the run, fluidized ones only: a point is kept when its ΔP
    carries at least 95% of the buoyant bed weight (a packed bed's height is its packing's, not the
    drag law's). From the record; for a run whose record holds no pressure drop (older builds did
    not record it under model B), from the per-plateau tables of its summary's metrics, which
    average every step of the same windows."""
    dp, h = cp.pressure_drop(run), cp.bed_height(run)
    if dp is None:
        up, down = metric_plateaus(run)
    elif h is None:
        raise cp.PlotError(f"{run.dir}: the run recorded no particles")
    else:
        up, down = cp.plateau_averages(run, dp, h)
    vs = float(run.solid_volume[0]) if run.solid_volume is not None else \
        float(np.sum(math.pi * run.first_diameters ** 3 / 6.0))
    rho_p, rho_f = float(run.key("particles.density")), float(run.key("fluid.density"))
    weight = (rho_p - rho_f) * abs(run.g_z) * vs / run.cross_section()
    out = []
    for branch, rows in (("fluidization", up), ("defluidization", down[1:])):
        for p in rows:
            if p["u"] > 0 and p["dp"] >= 0.95 * weight:
                out.append(dict(p, branch=branch))
    return out, vs


def metric_plateaus(run):
    """The summary's metrics.pressure_drop and metrics.bed_height tables as plateau_averages gives
    them: the fluidization branch up to the largest velocity, the defluidization one from it."""
    path = os.path.join(run.dir, "summary.json")
    try:
        with open(path) as fh:
            metrics = json.load(fh).get("metrics", {})
    except (OSError, ValueError):
        metrics = {}
    dp, h = metrics.get("pressure_drop"), metrics.get("bed_height")
    if not isinstance(dp, list) or not isinstance(h, list) or len(dp) != len(h) or not dp:
        raise cp.PlotError(f"{run.dir}: the run recorded no pressure drop, and {path} holds no "
                           "per-plateau metrics.pressure_drop and bed_height")
    rows = [{"u": a["velocity"], "dp": a["pressure_drop"], "h": b["bed_height"]}
            for a, b in zip(dp, h)]
    top = int(np.argmax([r["u"] for r in rows]))
    return rows[:top + 1], rows[top:]


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("runs", nargs="+", help="run folders (coflux run --out DIR)")
    ap.add_argument("--out", required=True, help="PNG to write")
    ap.add_argument("--csv", help="also write the table as CSV here")
    ap.add_argument("--title", default=None)
    ap.add_argument("--branch", choices=["both", "fluidization", "defluidization"], default="both",
                    help="which plateaus to show: U rising to the largest plateau (which it "
                         "ends), U falling after it, or both")
    a = ap.parse_args(argv)
    try:
        runs = [cp.Run(d) for d in a.runs]
    except cp.PlotError as e:
        sys.exit(f"bed_expansion: {e}")
    first = runs[0]
    d = float(first.key("particles.diameter"))
    area = first.cross_section()
    for r in runs[1:]:
        if abs(r.cross_section() - area) > 1e-9 * area or float(r.key("particles.diameter")) != d:
            sys.exit(f"bed_expansion: {r.dir} is not of the same column and beads as {first.dir}")

    radius = first.key("walls.cylinder_radius")
    try:
        rz = cp.evaluate(first.scene_text, richardson_zaki={})["richardson_zaki"]
    except cp.PlotError as e:
        sys.exit(f"bed_expansion: {e}")
    if rz is None:
        sys.exit(f"bed_expansion: {first.dir}: the drag law gives no terminal velocity")
    n, vi = rz["n"], rz["v_i"]

    fig, ax = plt.subplots(figsize=(8, 5.5))
    colours = ["tab:blue", "tab:orange", "tab:green", "tab:red", "tab:purple"]
    table = []
    umax = 0.0
    vs_all = []
    for i, run in enumerate(runs):
        pts, vs = points(run)
        pts = [p for p in pts if a.branch in ("both", p["branch"])]
        vs_all.append(vs)
        c = colours[i % len(colours)]
        for br, marker in (("fluidization", "o"), ("defluidization", "s")):
            sel = [p for p in pts if p["branch"] == br]
            if sel:
                ax.plot([p["u"] for p in sel], [p["h"] * 1e3 for p in sel], marker, color=c,
                        mfc="none" if br == "defluidization" else c, ls="none",
                        label=f"coflux, {label_of(run)} ({br})")
        umax = max([umax] + [p["u"] for p in pts])
        uu = np.linspace(0.015, 0.06, 90)
        balance = cp.evaluate(run.scene_text, bed_porosity={"velocity": list(uu) + [p["u"] for p in pts]})
        eps_bed = balance["bed_porosity"]
        hb = [vs / (area * (1 - e)) * 1e3 if e is not None and e > 0.4 else np.nan
              for e in eps_bed[:len(uu)]]
        ax.plot(uu, hb, color=c, lw=1, ls=":", label=f"1-D balance, {label_of(run)}")
        for p, e in zip(pts, eps_bed[len(uu):]):
            h1 = vs / (area * (1 - e)) if e is not None else float("nan")
            e_rz = (p["u"] / vi) ** (1.0 / n)
            h_rz = vs / (area * (1 - e_rz)) if e_rz < 1 else float("nan")
            table.append((label_of(run), p["branch"], p["u"], p["h"], h1, h_rz, run.dir))
    # Richardson-Zaki with the first run's solid volume (all runs hold the same beads)
    eps = np.linspace(0.42, 0.8, 200)
    ax.plot(vi * eps ** n, vs_all[0] / (area * (1 - eps)) * 1e3, color="gray", lw=1.5,
            label=f"Richardson–Zaki, n = {n:.2f} (Garside & Al-Dibouni), v_i = {vi:.3f} m/s")
    ax.set_xlim(0.015, max(0.06, 1.1 * umax))
    hmax = max([row[3] for row in table] + [0.1])
    ax.set_ylim(90, 1.2 * hmax * 1e3)
    ax.set_xlabel("superficial velocity U (m/s)")
    ax.set_ylabel("bed height H (mm, 99% of the bead centres + a radius)")
    diam = f"{2 * radius * 1e3:.1f} mm column" if radius is not None else "box"
    ax.set_title(a.title or f"Bed height against superficial velocity, {diam} (paper's figure 8)")
    cp.finish(fig, ax, a.out, [])

    print("| drag | branch | U (m/s) | H computed (mm) | H, 1-D balance (mm) | error | "
          "H, Richardson–Zaki (mm) | error |")
    print("|---|---|---|---|---|---|---|---|")
    for lab, br, u, h, h1, hrz, _ in table:
        print(f"| {lab} | {br} | {u:.3f} | {h * 1e3:.1f} | {h1 * 1e3:.1f} | {100 * (h / h1 - 1):+.1f}% "
              f"| {hrz * 1e3:.1f} | {100 * (h / hrz - 1):+.1f}% |")
    if a.csv:
        with open(a.csv, "w") as fh:
            fh.write("drag,branch,u_m_s,h_m,h_balance_m,h_richardson_zaki_m,run\n")
            for row in table:
                fh.write(",".join(str(x) for x in row) + "\n")
    print(f"wrote {a.out}" + (f" and {a.csv}" if a.csv else ""), file=sys.stderr)


if __name__ == "__main__":
    main()
