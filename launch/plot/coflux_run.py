#!/usr/bin/python3
"""Reading a coflux run folder (RUN_DIR/run.h5 and RUN_DIR/summary.json) and the series the plots
draw from it: the pressure drop, the bed height and the particles' kinetic energy. Used by
coflux_plot.py and bed_expansion.py. Debian's python3-h5py and python3-numpy."""
import json
import math
import os
import sys
import tomllib

import numpy as np

try:
    import h5py
except ImportError as e:  # pragma: no cover - a missing Debian package
    sys.exit(f"coflux plot: {e}; install python3-h5py (launch/setup.sh) and run with "
             "/usr/bin/python3")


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
