#!/usr/bin/python3
"""coflux plot RUN_DIR: the plots of one run, from RUN_DIR/run.h5 and RUN_DIR/summary.json.

Writes PNGs into RUN_DIR/plots/ (or --out) and prints the path of each:
  bed_and_pressure.png   bed height and pressure drop over time
  balance.png            per-step and cumulative relative momentum imbalance
  kinetic_energy.png     translational kinetic energy of the particles over time
and, when the scene's inlet velocity follows a time table (fluid.inlet_table):
  dp_vs_u.png            pressure drop against superficial velocity, fluidization and
                         defluidization branches (plateau averages), v_mf
  height_vs_u.png        bed height against superficial velocity, with Richardson-Zaki
                         (Garside & Al-Dibouni's n) and the 1-D homogeneous-bed balance of the
                         scene's drag law

--csv FILE writes the time series it plots (step, t, pressure drop, bed height).

The reference curves (drag laws, the bed balance, Ergun, Richardson-Zaki, the plateaus and the v_mf
fit) are the solvers' own code, asked through `coflux eval` (dem_node/node/formula_eval.hpp), so
a law exists once; the C++ is checked against the papers' own numbers in tests/dem/drag_laws_test.cpp.
Debian's python3-h5py, python3-matplotlib and python3-numpy; run with /usr/bin/python3.
"""

import argparse
import math
import os
import sys

import numpy as np

sys.dont_write_bytecode = True  # no __pycache__ in the source tree the launcher runs it from
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from coflux_eval import evaluate, plateau_averages  # noqa: E402,F401  (bed_expansion uses both)
from coflux_run import PlotError, Run, bed_height, kinetic_energy, pressure_drop  # noqa: E402,F401

try:
    import matplotlib

    matplotlib.use("Agg")  # files only: no display on a build machine
    import matplotlib.pyplot as plt
except ImportError as e:  # pragma: no cover - a missing Debian package
    sys.exit(f"coflux plot: {e}; install python3-h5py and python3-matplotlib "
             "(launch/setup.sh) and run with /usr/bin/python3")


# ----------------------------------------------------------------------------------------------
# Figures


def finish(fig, ax, path, written, legend=True):
    if legend and ax.get_legend_handles_labels()[0]:
        ax.legend(fontsize=8)
    ax.grid(True, alpha=0.3)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
    written.append(path)


def plot_time_series(run, dp, height, out, written):
    fig, (a1, a2) = plt.subplots(2, 1, figsize=(8, 6.5), sharex=True)
    if height is not None:
        a1.plot(run.ptime, height * 1e3, color="tab:blue", label="bed height (99% of centres + radius)")
    else:
        a1.text(0.5, 0.5, "no particles recorded", transform=a1.transAxes, ha="center")
    a1.set_ylabel("bed height (mm)")
    a1.set_title(f"{run.name}: bed height and pressure drop")
    a1.grid(True, alpha=0.3)
    if a1.get_legend_handles_labels()[0]:
        a1.legend(fontsize=8)
    if dp is not None:
        a2.plot(run.time, dp, color="tab:red", label="ΔP = −∫(∂p/∂z − ρ_f g_z) dz, column mean")
        sv = run.solid_volume
        if sv is not None and run.key("particles.density") is not None and np.nanmax(sv) > 0:
            w = (float(run.key("particles.density")) - run.rho_f) * abs(run.g_z) * sv / run.cross_section()
            a2.plot(run.time, w, "k--", lw=1, label="buoyant bed weight per area")
    a2.set_xlabel("time (s)")
    a2.set_ylabel("pressure drop (Pa)")
    finish(fig, a2, os.path.join(out, "bed_and_pressure.png"), written)


def plot_balance(run, out, written):
    fig, ax = plt.subplots(figsize=(8, 4.5))
    if run.bal_rel is None or len(run.bal_rel) == 0:
        ax.text(0.5, 0.5, "no balance recorded", transform=ax.transAxes, ha="center")
    else:
        floor = 1e-18  # exact zeros (a balance to the last bit) drawn on this line of a log axis
        for v, label, style in ((run.bal_rel, "per step |I_p + I_f| / max(|I_p|, |I_f|)", "-"),
                                (run.bal_cum, "cumulative", "--")):
            ax.semilogy(run.bal_time, np.maximum(np.abs(v), floor), style, label=label)
        zeros = int(np.sum(run.bal_rel == 0))
        if zeros:
            ax.text(0.01, 0.02, f"{zeros} of {len(run.bal_rel)} steps balance exactly "
                    f"(drawn at {floor:g})", transform=ax.transAxes, fontsize=8)
    ax.set_xlabel("time (s)")
    ax.set_ylabel("relative imbalance (1)")
    ax.set_title(f"{run.name}: momentum exchanged, particles vs fluid (Newton's third law)")
    finish(fig, ax, os.path.join(out, "balance.png"), written)


def plot_kinetic_energy(run, ke, out, written):
    fig, ax = plt.subplots(figsize=(8, 4.5))
    if ke is None:
        ax.text(0.5, 0.5, "no particles recorded", transform=ax.transAxes, ha="center")
    else:
        ax.plot(run.ptime, ke, label="translational, Σ m v²/2")
        if np.nanmax(ke) > 0 and np.nanmin(ke[ke > 0]) < 1e-3 * np.nanmax(ke):
            ax.set_yscale("log")
    ax.set_xlabel("time (s)")
    ax.set_ylabel("kinetic energy (J)")
    ax.set_title(f"{run.name}: particle kinetic energy")
    finish(fig, ax, os.path.join(out, "kinetic_energy.png"), written)


def bed_initial_state(run, fluid_branch, height, defluid_branch=()):
    """Packed-bed height H0 and porosity eps0 = 1 - V_solid / (A H0): of the bed the
    defluidization leaves (its last plateau), which is how the paper reads the packed branch; else
    of the first plateau, else of the first snapshot. (A bed started on a loose lattice is not yet
    the packed bed of the experiment.)"""
    if defluid_branch:
        h0 = defluid_branch[-1]["h"]
    else:
        h0 = fluid_branch[0]["h"] if fluid_branch else float(height[0])
    vs = float(run.solid_volume[0]) if run.solid_volume is not None else \
        float(np.sum(math.pi * run.first_diameters ** 3 / 6.0))
    return h0, 1.0 - vs / (run.cross_section() * h0), vs


def plot_sweep(run, dp, height, out, written):
    up, down = plateau_averages(run, dp, height)
    if not up:
        print("coflux plot: the inlet table has no plateau with a recorded sample; no ΔP-U plots",
              file=sys.stderr)
        return
    rho_p = float(run.key("particles.density"))
    rho_f = float(run.key("fluid.density"))
    g = abs(run.g_z)
    law = run.key("drag.law")
    mn = float(run.key("drag.mn"))
    h0, eps0, vs = bed_initial_state(run, up, height, down if len(down) >= 3 else ())
    weight = (rho_p - rho_f) * g * vs / run.cross_section()
    umax = max(p["u"] for p in up)
    uu = np.linspace(0.0, 1.15 * umax, 200)
    # As metrics.v_mf (fluid_node/solver/pressure_drop_probe.cpp): the defluidization branch, whose
    # packed bed has no memory of how it was filled; the fluidization branch when the sweep only
    # rises.
    branch = down if len(down) >= 3 else up
    ref = evaluate(run.scene_text, ergun={"porosity": eps0, "velocity": uu}, bed_porosity={"velocity": uu},
                   richardson_zaki={}, min_fluidization={"velocity": [p["u"] for p in branch],
                                                         "pressure_drop": [p["dp"] for p in branch]})

    # Delta P vs U
    fig, ax = plt.subplots(figsize=(8, 5))
    ax.plot([p["u"] for p in up], [p["dp"] for p in up], "o-", color="tab:red", label="fluidization (U rising)")
    ax.plot([p["u"] for p in down], [p["dp"] for p in down], "s--", color="tab:blue", mfc="none",
            label="defluidization (U falling)")
    ax.axhline(weight, color="k", lw=1, ls=":", label=f"buoyant bed weight per area, {weight:.0f} Pa")
    ergun = h0 * np.asarray(ref["ergun"])
    keep = ergun <= 1.5 * weight  # the packed-bed law only up to where the bed would lift
    ax.plot(uu[keep], ergun[keep], color="gray", lw=1,
            label=f"Ergun, packed bed (ε0 = {eps0:.3f}, H0 = {h0 * 1e3:.1f} mm)")
    level = float(np.mean([p["dp"] for p in up + down if p["u"] == umax]))
    # The top plateau sets the fluidized level only if the bed carried its weight there.
    fit = ref["min_fluidization"] if level >= 0.9 * weight else None
    if fit is None:
        ax.text(0.02, 0.95, "no v_mf: ΔP at the largest U is below 90% of the bed weight"
                if level < 0.9 * weight else "no v_mf: no packed and fluidized plateaus to fit",
                transform=ax.transAxes, fontsize=8, va="top")
    else:
        vmf = fit["v_mf"]
        uf = np.linspace(0, vmf, 50)
        ax.plot(uf, fit["slope"] * uf, color="tab:green", lw=1,
                label=("defluidization" if branch is down else "fluidization")
                + f" packed branch, fit ({fit['packed_points']} plateaus)")
        ax.axhline(fit["dp_fluidized"], color="tab:green", lw=1, ls=":",
                   label=f"fluidized plateau, fit ({fit['dp_fluidized']:.0f} Pa)")
        ax.axvline(vmf, color="tab:green", lw=1, ls="--", label=f"v_mf = {vmf * 1e3:.2f} mm/s (intersection)")
    reported = run.summary.get("metrics", {}).get("v_mf")
    if isinstance(reported, (int, float)):
        ax.axvline(reported, color="tab:purple", lw=1, ls="-.", label=f"metrics.v_mf = {reported * 1e3:.2f} mm/s")
    ax.set_xlabel("superficial velocity U (m/s)")
    ax.set_ylabel("pressure drop ΔP (Pa)")
    ax.set_title(f"{run.name}: pressure drop vs superficial velocity (plateau means)")
    ax.set_ylim(bottom=0)
    finish(fig, ax, os.path.join(out, "dp_vs_u.png"), written)

    # Bed height vs U
    fig, ax = plt.subplots(figsize=(8, 5))
    ax.plot([p["u"] for p in up], [p["h"] * 1e3 for p in up], "o-", color="tab:red", label="fluidization (U rising)")
    ax.plot([p["u"] for p in down], [p["h"] * 1e3 for p in down], "s--", color="tab:blue", mfc="none",
            label="defluidization (U falling)")
    rz = ref["richardson_zaki"]
    if rz is not None:  # with a column, v_i carries the wall's correction
        n, vi = rz["n"], rz["v_i"]
        eps = np.linspace(eps0, 0.95, 200)
        ax.plot(vi * eps ** n, h0 * (1 - eps0) / (1 - eps) * 1e3, color="gray",
                label=f"Richardson–Zaki, n = {n:.2f} (Garside & Al-Dibouni), v_i = {vi:.3f} m/s")
    hb = [h0 * (1 - eps0) / (1 - max(e, eps0)) * 1e3 if e is not None else h0 * 1e3
          for e in ref["bed_porosity"]]
    ax.plot(uu, hb, color="k", lw=1, ls=":", label=f"1-D homogeneous bed, drag '{law}'"
            + (f" (m·n = {mn:g})" if law == "paper" else ""))
    ax.set_xlim(0, 1.15 * umax)
    ax.set_ylim(0.9 * h0 * 1e3, max([p["h"] for p in up + down] + [h0]) * 1e3 * 1.3)
    ax.set_xlabel("superficial velocity U (m/s)")
    ax.set_ylabel("bed height H (mm)")
    ax.set_title(f"{run.name}: bed height vs superficial velocity (plateau means)")
    finish(fig, ax, os.path.join(out, "height_vs_u.png"), written)


def write_csv(path, run, dp, height):
    with open(path, "w") as fh:
        fh.write("step,time_s,pressure_drop_Pa,bed_height_m\n")
        # The bed height where the step has a snapshot (they have their own cadence), else NaN.
        at = {int(k): j for j, k in enumerate(run.psteps)}
        for i, step in enumerate(run.steps):
            p = dp[i] if dp is not None else float("nan")
            h = height[at[int(step)]] if height is not None and int(step) in at else float("nan")
            fh.write(f"{int(step)},{run.time[i]!r},{float(p)!r},{float(h)!r}\n")


def main(argv=None):
    ap = argparse.ArgumentParser(prog="coflux plot", description=__doc__.split("\n")[0])
    ap.add_argument("run_dir", help="a run folder (holding run.h5 and summary.json)")
    ap.add_argument("--out", help="where the PNGs go (default RUN_DIR/plots)")
    ap.add_argument("--csv", help="also write the pressure-drop and bed-height time series here")
    args = ap.parse_args(argv)
    try:
        run = Run(args.run_dir)
    except PlotError as e:
        print(f"coflux plot: {e}", file=sys.stderr)
        return 2
    out = args.out or os.path.join(args.run_dir, "plots")
    os.makedirs(out, exist_ok=True)
    dp, height, ke = pressure_drop(run), bed_height(run), kinetic_energy(run)
    written = []
    plot_time_series(run, dp, height, out, written)
    plot_balance(run, out, written)
    plot_kinetic_energy(run, ke, out, written)
    if run.key("fluid.inlet_table"):
        plot_sweep(run, dp, height, out, written)
    if args.csv:
        write_csv(args.csv, run, dp, height)
        written.append(args.csv)
    for p in written:
        print(p)
    return 0


if __name__ == "__main__":
    sys.exit(main())
