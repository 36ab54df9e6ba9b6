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
import json
import math
import os
import subprocess
import sys
import tomllib

import numpy as np

try:
    import h5py
    import matplotlib

    matplotlib.use("Agg")  # files only: no display on a build machine
    import matplotlib.pyplot as plt
except ImportError as e:  # pragma: no cover - a missing Debian package
    sys.exit(f"coflux plot: {e}; install python3-h5py and python3-matplotlib "
             "(launch/setup.sh) and run with /usr/bin/python3")


class PlotError(Exception):
    """A run folder that cannot be plotted, with a message for the user."""


# ----------------------------------------------------------------------------------------------
# Reading a run


def dataset(f, path, rows):
    """The first `rows` rows of a dataset (a killed run may hold a row more in some datasets than
    complete_rows says is whole), or None when the run did not record it."""
    if path not in f:
        return None
    return np.asarray(f[path][:rows])


class Run:
    def __init__(self, run_dir):
        self.dir = run_dir
        summary_path = os.path.join(run_dir, "summary.json")
        h5_path = os.path.join(run_dir, "run.h5")
        if not os.path.isdir(run_dir):
            raise PlotError(f"{run_dir}: no such folder")
        self.summary = {}
        if os.path.exists(summary_path):
            with open(summary_path) as fh:
                self.summary = json.load(fh)
        if not os.path.exists(h5_path):
            if not self.summary:
                raise PlotError(f"{run_dir}: neither run.h5 nor summary.json; is this a coflux "
                                "run folder?")
            if "record" in self.summary:
                raise PlotError(f"{run_dir}: the run recorded {self.summary['record'].get('file')}"
                                ", which is not in the folder (moved or deleted?)")
            if self.summary.get("steps", 0) > 0 or self.summary.get("status") == "ok":
                # The coupler reports "record" in its summary whenever it records.
                raise PlotError(f"{run_dir}: the run was not recorded (output.record_every = 0); "
                                "run it again with output.record_every >= 1 to plot it")
            raise PlotError(f"{run_dir}: no run.h5: the run stopped before recording "
                            f"({self.summary.get('error', 'no error given')})")
        with h5py.File(h5_path, "r") as f:
            canonical = f["scene"].attrs["canonical"]
            self.scene_text = canonical.decode() if isinstance(canonical, bytes) else canonical
            self.scene = tomllib.loads(self.scene_text)
            if self.scene.get("output", {}).get("record_every", 1) == 0:
                raise PlotError(f"{run_dir}: the run was not recorded (output.record_every = 0)")
            g = f["grid"].attrs
            self.lo = np.asarray(g["lo"], float)
            self.hi = np.asarray(g["hi"], float)
            self.cells = [int(c) for c in g["cells"]]
            # A killed run's datasets may run ahead of their data (HDF5 can write a grown extent
            # before its chunk): the root attribute complete_rows counts the rows flushed whole.
            complete = f.attrs.get("complete_rows", None)
            s = len(f["steps/step"])
            k = len(f["balance/step"]) if "balance/step" in f else 0
            if complete is not None:
                s, k = min(s, int(complete[0])), min(k, int(complete[1]))
            self.steps = np.asarray(f["steps/step"][:s])
            if s == 0:
                raise PlotError(f"{run_dir}: run.h5 holds no recorded step yet")
            self.time = dataset(f, "/steps/time", s)
            self.rho_f = dataset(f, "/fields/fluid/density", s)
            if self.rho_f is None:
                self.rho_f = np.full(s, float(self.key("fluid.density")))
            self.solid_volume = dataset(f, "/fields/particles/solid_volume", s)
            # The fluid's own figure (fluid_node/solver/pressure_drop_probe.hpp), NaN where it measured
            # none: a run whose particles do not read the pressure gradient does not record it.
            self.recorded_dp = dataset(f, "/fields/fluid/pressure_drop", s)
            self._reduce_rows(f, s)
            self.bal_time = dataset(f, "/balance/time", k)
            self.bal_rel = dataset(f, "/balance/rel_imbalance", k)
            self.bal_cum = dataset(f, "/balance/cum_rel_imbalance", k)
        self.name = self.scene.get("scene", {}).get("name", os.path.basename(run_dir))

    def _reduce_rows(self, f, s, rows_per_read=32):
        """Reads the fields and particles a few rows at a time and keeps only what is plotted: a
        20,000-bead bed recorded at every step is gigabytes, its series kilobytes.
          column_excess [S, ny, nx]: sum over k of (dp/dz - rho_f g_z) (Pa/m), per column
          z_top [P]: 99th percentile of the particle centre heights (m); r_max [P] (m)
          kinetic [P]: sum of m v^2 / 2 (J); first_diameters [N] (m)
        P counts the particle snapshots, which have their own cadence (output.snapshot_every):
        ptime and psteps are their times and steps."""
        nx, ny, nz = self.cells
        self.column_excess = self.z_top = self.r_max = self.kinetic = self.first_diameters = None
        self.ptime, self.psteps = self.time, self.steps
        if "fields/fluid/pressure_gradient" in f:
            ds = f["fields/fluid/pressure_gradient"]
            out = np.empty((s, ny, nx))
            for a in range(0, s, rows_per_read):
                b = min(s, a + rows_per_read)
                dpdz = ds[a:b, :, 2].reshape(b - a, nz, ny, nx)  # cells are i + nx (j + ny k)
                out[a:b] = (dpdz - (self.rho_f[a:b] * self.g_z)[:, None, None, None]).sum(axis=1)
            self.column_excess = out
        if "particles/position" in f and f["particles/position"].shape[1] > 0:
            pos, dia = f["particles/position"], f["particles/diameter"]
            vel = f["particles/velocity"] if "particles/velocity" in f else None
            rho_p = float(self.key("particles.density"))
            if "particles/time" in f:  # a snapshot per row of its own; a record before: per step
                n = min(len(f["particles/time"]), len(f["particles/step"]), pos.shape[0])
                self.ptime = np.asarray(f["particles/time"][:n], dtype=float)
                self.psteps = np.asarray(f["particles/step"][:n])
                # A killed run: no snapshot beyond the last complete step.
                keep = self.psteps <= (self.steps[-1] if len(self.steps) else -1)
                self.ptime, self.psteps = self.ptime[keep], self.psteps[keep]
                s = len(self.ptime)
            self.z_top, self.r_max, self.kinetic = np.empty(s), np.empty(s), np.empty(s)
            self.first_diameters = np.asarray(dia[0], dtype=float)
            for a in range(0, s, rows_per_read):
                b = min(s, a + rows_per_read)
                # Snapshots are single precision: the sums are taken in double.
                z, d = np.asarray(pos[a:b, :, 2], dtype=float), np.asarray(dia[a:b], dtype=float)
                # A removed particle may be recorded as NaN: nan* ignore it.
                self.z_top[a:b] = np.nanpercentile(z, 99.0, axis=1)
                self.r_max[a:b] = 0.5 * np.nanmax(d, axis=1)
                if vel is not None:
                    v2 = np.sum(np.asarray(vel[a:b], dtype=float) ** 2, axis=2)
                    self.kinetic[a:b] = np.nansum(0.5 * rho_p * math.pi * d ** 3 / 6.0 * v2, axis=1)
                else:
                    self.kinetic[a:b] = np.nan

    def key(self, dotted, default=None):
        node = self.scene
        for part in dotted.split("."):
            if not isinstance(node, dict) or part not in node:
                return default
            node = node[part]
        return node

    @property
    def g_z(self):
        return float(self.key("gravity.g", [0.0, 0.0, -9.81])[2])

    @property
    def spacing(self):
        return (self.hi - self.lo) / np.asarray(self.cells, float)

    def column_mask(self):
        """[ny, nx] True for the columns of fluid cells: all of them in a box, those whose centre
        lies inside the cylinder when the scene has one (the cells vans makes solid are outside)."""
        nx, ny, _ = self.cells
        h = self.spacing
        x = self.lo[0] + (np.arange(nx) + 0.5) * h[0]
        y = self.lo[1] + (np.arange(ny) + 0.5) * h[1]
        r = self.key("walls.cylinder_radius")
        axis = self.key("walls.cylinder_axis")
        if r is None or axis is None:
            return np.ones((ny, nx), bool)
        xx, yy = np.meshgrid(x - axis[0], y - axis[1])
        return xx * xx + yy * yy < r * r

    def cross_section(self):
        r = self.key("walls.cylinder_radius")
        if r is not None and self.key("walls.cylinder_axis") is not None:
            return math.pi * r * r
        return float((self.hi[0] - self.lo[0]) * (self.hi[1] - self.lo[1]))


# ----------------------------------------------------------------------------------------------
# What is plotted


def pressure_drop(run):
    """Delta P(t) = -integral over z of (dp/dz - rho_f g_z) dz, the pressure drop beyond the
    hydrostatic one over the whole height of the domain (the clear water above a bed adds next to
    nothing), for every column of fluid cells, averaged over those columns. g_z is the scene's
    (negative, -9.81 m/s^2, for gravity along -z), so in still water dp/dz = rho_f g_z and
    Delta P = 0. Pa, one value per recorded step.
    Without a recorded gradient (under model B the particles do not read it, so it is not sent),
    the fluid's own measure of the same integral, recorded per step, when it made one."""
    if run.column_excess is None:
        dp = run.recorded_dp
        return dp if dp is not None and np.isfinite(dp).all() else None
    per_column = -run.column_excess * run.spacing[2]  # [S, ny, nx]
    return per_column[:, run.column_mask()].mean(axis=1)


def bed_height(run):
    """Bed height: the height above the domain floor below which 99% of the particle centres lie,
    plus one particle radius (the largest, for a polydisperse bed). The 99th percentile keeps a
    few particles thrown up by a burst from setting it. m, one value per recorded step; None
    without particles."""
    if run.z_top is None:
        return None
    return run.z_top + run.r_max - run.lo[2]


def kinetic_energy(run):
    """Translational kinetic energy of the particles, sum of m v^2 / 2 with m = rho_p pi d^3 / 6
    (J). The spins are not recorded, so the rotational part (in metrics.kinetic_energy) is not in
    it."""
    return run.kinetic


# ----------------------------------------------------------------------------------------------
# Reference curves (docs/reference.md, "Drag laws", "Correlations"), from the solvers' code


def dem_eval_program():
    """The program that evaluates the solvers' own formulas (dem_node/node/formula_eval.hpp):
    beside the launcher ($COFLUX_BIN_DIR, which `coflux plot` sets), else in the build folder."""
    here = os.path.dirname(os.path.abspath(__file__))
    for d in (os.environ.get("COFLUX_BIN_DIR"), os.path.join(here, "..", "..", "build", "bin")):
        if d and os.access(os.path.join(d, "dem_eval"), os.X_OK):
            return os.path.join(d, "dem_eval")
    raise PlotError("dem_eval not found: build coflux first, or set COFLUX_BIN_DIR to the folder "
                    "of its programs")


def evaluate(scene_text, **questions):
    """Asks the C++ for the formulas drawn beside a run (drag laws, the 1-D bed balance, terminal
    velocity, Ergun, Richardson-Zaki, the plateaus, the v_mf fit), with the run's own scene, so
    the plots hold no second copy of any (docs/reference.md)."""
    request = {"scene": scene_text}
    for question, fields in questions.items():
        request[question] = {
            name: [float(x) for x in value] if isinstance(value, (list, tuple, np.ndarray))
            else value for name, value in fields.items()}
    p = subprocess.run([dem_eval_program()], input=json.dumps(request), capture_output=True,
                       text=True)
    if p.returncode != 0:
        raise PlotError(p.stderr.strip() or f"dem_eval failed with code {p.returncode}")
    return json.loads(p.stdout)


# ----------------------------------------------------------------------------------------------
# The inlet table's plateaus


def plateau_averages(run, dp, height):
    """Per plateau: U, mean Delta P and bed height over its second half (the bed settles in the
    first), and its branch: fluidization while U rises to its largest plateau (which ends the
    branch), defluidization after it (starting from that same plateau)."""
    rows = []
    for p in evaluate(run.scene_text, plateaus={})["plateaus"]:
        t0, t1, u = p["begin"], p["end"], p["velocity"]
        sel = (run.time >= t0) & (run.time <= t1)
        psel = (run.ptime >= t0) & (run.ptime <= t1)
        if not sel.any():
            continue
        rows.append({"u": u, "t0": t0, "t1": t1,
                     "dp": float(np.mean(dp[sel])) if dp is not None else float("nan"),
                     "h": float(np.mean(height[psel])) if height is not None and psel.any()
                     else float("nan")})
    if not rows:
        return [], []
    top = int(np.argmax([r["u"] for r in rows]))
    return rows[:top + 1], rows[top:]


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
