#!/usr/bin/python3
"""The reference curves drawn beside a run, asked of the solvers' own C++ (`coflux eval`,
dem_node/node/formula_eval.hpp) so that no formula has a second copy here, and the plateau means
of a sweep over the C++'s plateaus."""
import json
import os
import subprocess

import numpy as np

from coflux_run import PlotError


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
