#!/usr/bin/python3
"""coflux_plot.py's fluidization analysis on a recording made up here with known answers, and its
reference curves against the numbers docs/reference.md computed.

The made-up run: a column (cylinder in a box, so the cell mask matters) whose pressure gradient
holds the packed-bed Ergun drop below v_mf and the buoyant bed weight above, over an inlet table
of plateaus up and down. Its v_mf is therefore the root of Ergun(U) = W, known in closed form,
and the script must find it from the plateau means. (Real sweeps need the 42.3 mm bed scene and
minutes of run; this checks the arithmetic on the way there.)
"""

import json
import math
import os
import subprocess
import sys
import tempfile
import unittest

import h5py
import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
SCRIPT = os.path.join(HERE, "..", "..", "launch", "plot", "coflux_plot.py")
sys.dont_write_bytecode = True  # no __pycache__ in the source tree
sys.path.insert(0, os.path.dirname(SCRIPT))
import coflux_plot as cp  # noqa: E402

D, RHO_P, RHO_F, MU, G = 2e-3, 2442.0, 1000.0, 1e-3, 9.81


def darcy_dp(u, eps, h):
    """Ergun's viscous term alone: a packed branch linear in U, which the two-line v_mf fit
    (common/min_fluidization.hpp) meets exactly."""
    return h * 150 * MU * (1 - eps) ** 2 * u / (eps ** 3 * D * D)


def ergun_dp(u, eps, h):
    return h * (150 * MU * (1 - eps) ** 2 * u / (eps ** 3 * D * D)
                + 1.75 * RHO_F * (1 - eps) * u * u / (eps ** 3 * D))


def scene_text(law="paper", extra=""):
    """A scene of the paper's beads in water (docs/reference.md's numbers are for it)."""
    return (f'[scene]\nname = "references"\nduration = 3.0\n'
            f'[domain]\nlo = [0.0, 0.0, 0.0]\nhi = [0.05, 0.05, 0.4]\ncells = [4, 4, 40]\n'
            f'[coupling]\ninterval = 1e-3\n'
            f'[fluid]\nmodel = "vans"\ndensity = {RHO_F}\nviscosity = {MU}\n{extra}'
            f'[gravity]\ng = [0.0, 0.0, -{G}]\n'
            f'[particles]\ndiameter = {D}\ndensity = {RHO_P}\n'
            f'[drag]\nlaw = "{law}"\n' + ('mn = 3.0\n' if law == "paper" else ''))


class References(unittest.TestCase):
    """The reference curves come from the solvers' C++ (`coflux eval`); here they meet the numbers
    docs/reference.md computed by hand."""

    def test_terminal_velocity_and_garside_n(self):
        rz = cp.evaluate(scene_text(), richardson_zaki={})["richardson_zaki"]
        vt = rz["v_t"]
        re_t = RHO_F * D * vt / MU
        self.assertAlmostEqual(vt, 0.261, delta=0.0005)  # docs/reference.md: 0.261 m/s, Re_t 522
        self.assertAlmostEqual(re_t, 522, delta=1.0)
        self.assertAlmostEqual(rz["n"], 2.78, delta=0.005)
        self.assertEqual(rz["v_i"], vt)  # no column, no wall correction

    def test_homogeneous_bed_of_the_paper_law(self):
        # docs/reference.md: m n = 3.0, eps0 = 0.4, U = 0.05 m/s -> eps ~ 0.59, H ~ 147 mm.
        eps = cp.evaluate(scene_text(), bed_porosity={"velocity": [0.05]})["bed_porosity"][0]
        self.assertAlmostEqual(eps, 0.59, delta=0.005)
        self.assertAlmostEqual(100 * 0.6 / (1 - eps), 147, delta=1.0)
        # The balance holds at the root, for every law: the drag there is the buoyant weight,
        # computed here from the scene's numbers.
        w = (RHO_P - RHO_F) * G * math.pi * D ** 3 / 6
        for law in ("paper", "di_felice", "wen_yu", "gidaspow", "beetstra"):
            e = cp.evaluate(scene_text(law), bed_porosity={"velocity": [0.05]})["bed_porosity"][0]
            self.assertIsNotNone(e, law)
            f = cp.evaluate(scene_text(law), drag={"porosity": [e], "slip": [0.05 / e]})["drag"][0]
            self.assertAlmostEqual(f / w, 1.0, 6, law)
        # Too little flow to lift the bed: no porosity below 1 balances it... except a packed one.
        self.assertIsNone(
            cp.evaluate(scene_text(), bed_porosity={"velocity": [1e-6]})["bed_porosity"][0])

    def test_ergun_of_a_packed_bed(self):
        got = cp.evaluate(scene_text(), ergun={"porosity": 0.4, "velocity": [0.01]})["ergun"][0]
        self.assertAlmostEqual(got / ergun_dp(0.01, 0.4, 1.0), 1.0, 12)

    def test_plateaus_of_a_table(self):
        # The first velocity is held from t = 0 and the last to the end of the run: each hold is
        # one plateau, averaged over its second half.
        extra = "inlet_table = [0.5, 0.01, 1.0, 0.01, 1.2, 0.02, 2.0, 0.02]\n"
        got = cp.evaluate(scene_text(extra=extra), plateaus={})["plateaus"]
        self.assertEqual([(p["begin"], p["end"], p["velocity"]) for p in got],
                         [(0.5, 1.0, 0.01), (2.1, 3.0, 0.02)])


class Sweep(unittest.TestCase):
    def make_run(self, folder):
        n, h0 = 2000, 0.1
        vs = n * math.pi * D ** 3 / 6
        area = vs / (0.6 * h0)  # a 40%-porous packed bed of height h0
        r = math.sqrt(area / math.pi)
        side = 2.1 * r
        nx, nz = 4, 40
        eps0 = 1 - vs / (area * h0)
        w = (RHO_P - RHO_F) * G * vs / area
        # v_mf: Darcy(U) = W.
        vmf = w / darcy_dp(1.0, eps0, h0)
        us = [0.3, 0.5, 0.7, 0.9, 1.2, 1.6, 2.0, 1.6, 1.2, 0.9, 0.7, 0.5, 0.3]
        table, t = [], 0.0
        for f in us:
            table += [t, f * vmf, t + 1.0, f * vmf]
            t += 1.2
        scene = (f'[scene]\nname = "made_up_sweep"\nduration = {t}\n'
                 f'[domain]\nlo = [0.0, 0.0, 0.0]\nhi = [{side}, {side}, 0.4]\ncells = [{nx}, {nx}, {nz}]\n'
                 f'[coupling]\ninterval = 1e-3\n'
                 f'[fluid]\nmodel = "vans"\ndensity = {RHO_F}\nviscosity = {MU}\ninlet_table = {table}\n'
                 f'[gravity]\ng = [0.0, 0.0, -{G}]\n'
                 f'[particles]\ndiameter = {D}\ndensity = {RHO_P}\n'
                 f'[drag]\nlaw = "paper"\nmn = 3.0\n'
                 f'[walls]\ncylinder_axis = [{side / 2}, {side / 2}]\ncylinder_radius = {r}\n')
        times = np.arange(0.0, t, 0.05)
        h = side / nx
        xc = (np.arange(nx) + 0.5) * h - side / 2
        inside = (xc[None, :] ** 2 + xc[:, None] ** 2 < r * r)  # [j, i]
        self.assertFalse(inside.all())  # the corner cells are outside: the mask is tested
        zc = (np.arange(nz) + 0.5) * 0.01
        grad = np.zeros((len(times), nx * nx * nz, 3))
        pos = np.zeros((len(times), n, 3))
        want_dp = []
        rng = np.random.default_rng(7)
        for s, ts in enumerate(times):
            u = float(np.interp(ts, table[0::2], table[1::2]))
            dp = min(darcy_dp(u, eps0, h0), w)
            want_dp.append(dp)
            # Cells flattened as i + nx (j + ny k); outside the column they are solid: there the
            # value is garbage that the mask must skip.
            column = -RHO_F * G - np.where(zc < h0, dp / h0, 0.0)  # [nz]
            grad[s, :, 2] = np.where(inside[None, :, :], column[:, None, None], 1e6).ravel()
            pos[s, :, 2] = rng.uniform(D / 2, h0 - D / 2, n)
        with h5py.File(os.path.join(folder, "run.h5"), "w") as f:
            f.create_group("scene").attrs["canonical"] = scene
            g = f.create_group("grid")
            g.attrs["lo"], g.attrs["hi"] = [0.0, 0.0, 0.0], [side, side, 0.4]
            g.attrs["cells"] = np.array([nx, nx, nz], dtype=np.uint64)
            f["steps/step"] = np.arange(len(times), dtype=np.uint64)
            f["steps/time"] = times
            f["fields/fluid/pressure_gradient"] = grad
            f["fields/fluid/density"] = np.full(len(times), RHO_F)
            f["fields/particles/solid_volume"] = np.full(len(times), vs)
            f["particles/position"] = pos
            f["particles/velocity"] = np.zeros_like(pos)
            f["particles/diameter"] = np.full((len(times), n), D)
            f["balance/step"] = np.arange(len(times), dtype=np.uint64)
            f["balance/time"] = times
            f["balance/rel_imbalance"] = np.full(len(times), 1e-15)
            f["balance/cum_rel_imbalance"] = np.full(len(times), 1e-16)
        with open(os.path.join(folder, "summary.json"), "w") as fh:
            fh.write('{"status": "ok", "metrics": {}}')
        return vmf, w, np.array(want_dp)

    def test_dp_series_plateaus_and_vmf(self):
        with tempfile.TemporaryDirectory() as d:
            vmf, w, want_dp = self.make_run(d)
            run = cp.Run(d)
            dp = cp.pressure_drop(run)
            np.testing.assert_allclose(dp, want_dp, rtol=1e-9, atol=1e-9 * RHO_F * G * 0.4)
            up, down = cp.plateau_averages(run, dp, cp.bed_height(run))
            self.assertEqual(len(up), 7)  # 0.3 ... 2.0 v_mf
            self.assertEqual(len(down), 7)  # 2.0 ... 0.3 v_mf
            self.assertAlmostEqual(up[-1]["dp"], w, delta=1e-6 * w)
            fit = cp.evaluate(run.scene_text, min_fluidization={
                "velocity": [p["u"] for p in down], "pressure_drop": [p["dp"] for p in down]})
            # The plateaus below v_mf lie on a line through the origin, those above on W.
            self.assertAlmostEqual(fit["min_fluidization"]["v_mf"] / vmf, 1.0, delta=1e-6)
            self.assertAlmostEqual(fit["min_fluidization"]["dp_fluidized"] / w, 1.0, delta=1e-6)

            out = subprocess.run([sys.executable, SCRIPT, d, "--csv", os.path.join(d, "s.csv")],
                                 capture_output=True, text=True, check=True).stdout.split()
            for name in ("bed_and_pressure", "balance", "kinetic_energy", "dp_vs_u", "height_vs_u"):
                path = os.path.join(d, "plots", name + ".png")
                self.assertIn(path, out)
                with open(path, "rb") as fh:
                    self.assertEqual(fh.read(8), b"\x89PNG\r\n\x1a\n")
                self.assertGreater(os.path.getsize(path), 15000, path)

    def test_bed_expansion_takes_the_summary_where_the_record_has_no_pressure_drop(self):
        sys.path.insert(0, os.path.dirname(SCRIPT))
        import bed_expansion as be
        with tempfile.TemporaryDirectory() as d:
            self.make_run(d)
            run = cp.Run(d)
            want, vs = be.points(run)
            self.assertEqual(len(want), 5)  # fluidized: 1.2, 1.6, 2.0 v_mf up; 1.6, 1.2 down
            up, down = cp.plateau_averages(run, cp.pressure_drop(run), cp.bed_height(run))
            rows = [dict(r, branch="fluidization") for r in up] + \
                [dict(r, branch="defluidization") for r in down[1:]]
            metrics = {"pressure_drop": [{"velocity": r["u"], "branch": r["branch"],
                                          "pressure_drop": r["dp"]} for r in rows],
                       "bed_height": [{"velocity": r["u"], "branch": r["branch"],
                                       "bed_height": r["h"]} for r in rows]}
            with h5py.File(os.path.join(d, "run.h5"), "a") as f:
                del f["fields/fluid/pressure_gradient"]
            with open(os.path.join(d, "summary.json"), "w") as fh:
                json.dump({"status": "ok", "metrics": {}}, fh)
            with self.assertRaisesRegex(cp.PlotError, "no per-plateau metrics.pressure_drop"):
                be.points(cp.Run(d))
            with open(os.path.join(d, "summary.json"), "w") as fh:
                json.dump({"status": "ok", "metrics": metrics}, fh)
            got, _ = be.points(cp.Run(d))
            self.assertEqual([(p["branch"], p["u"]) for p in got],
                             [(p["branch"], p["u"]) for p in want])
            for a, b in zip(got, want):
                self.assertEqual((a["dp"], a["h"]), (b["dp"], b["h"]))


if __name__ == "__main__":
    unittest.main()
