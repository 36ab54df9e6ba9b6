#!/usr/bin/python3
"""Minimum fluidization by measurement (docs/validation.md, "v_mf by measurement").

Two kinds of run, both through `coflux run` (real processes over DDS):

* sweeps: the bed fluidized at 0.04 m/s, stepped down to 0.005 m/s (the defluidization branch
  the paper reads v_mf from) and back up to 0.035 m/s (the fluidization branch), for one column,
  wall friction and contact model each. The defluidization's v_mf is metrics.v_mf, the rising
  branch's metrics.v_mf_rising.
* packed beds: the bed each sweep leaves at the end of its 0.005 m/s plateau (its checkpoint),
  held still (dem.fixed) under each drag law at three velocities below fluidization. The packed
  line's slope under law X gives law X's v_mf on that very packing, the buoyant weight per area
  over the slope (the fluidized plateau is the weight: the sweeps measure it). Beside it, the
  law's own v_mf at the packing's porosity (`coflux eval`, the 1-D balance) and Ergun's and
  Kozeny-Carman's.

Each run is skipped when its summary.json exists and resumed from its checkpoints when it
stopped; so the study can be continued across sessions. Figures land in bench-results/vmf_study.csv.

  bench/vmf_study.py [--runs DIR] [--only NAME ...] [--no-packed] [--list] [--table]
"""
import argparse
import csv
import json
import math
import os
import subprocess
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
COFLUX = os.path.join(os.environ.get("COFLUX_BUILD_DIR", os.path.join(ROOT, "build")), "bin", "coflux")
SCENES = os.path.join(ROOT, "launch", "scenes")

# (time s, U m/s): 1 s fluidized at 0.04, then each velocity after a 0.1 s ramp; the holds just
# below fluidization are longest, where the bed has furthest to settle.
HOLDS = [(0.03, 0.5), (0.025, 0.5), (0.02, 0.9), (0.015, 0.9), (0.01, 0.6), (0.005, 0.5),
         (0.01, 0.5), (0.015, 0.5), (0.02, 0.7), (0.025, 0.7), (0.03, 0.6), (0.035, 0.5)]
INTERVAL = 2.0e-4  # s, the scenes' coupling interval
PACKED_AT = 0.005  # the plateau whose end is the packing the fixed beds take


def sweep_table():
    t, u = 1.0, 0.04
    table = [0.0, 0.04, 1.0, 0.04]
    packed_end = None
    for i, (v, hold) in enumerate(HOLDS):
        t += 0.1
        table += [round(t, 6), v]
        t += hold
        table += [round(t, 6), v]
        if v == PACKED_AT and packed_end is None:
            packed_end = t
    return table, round(t, 6), packed_end


TABLE, DURATION, PACKED_END = sweep_table()
PACKED_STEP = round(PACKED_END / INTERVAL)
CHECKPOINT_EVERY = 500  # 0.1 s; PACKED_STEP is a multiple of it

COLUMNS = {
    "42mm": {"scene": "fluidization_sweep_42mm.toml", "spacing": 2.06e-3, "measured": 0.02966},
    "97mm": {"scene": "defluidization_97mm.toml", "spacing": 2.08e-3, "measured": 0.02256},
}

# Contact variants: name -> --set pairs. NSCD at one 2e-4 s step per interval (the 42.3 mm bed's
# study in bench-results/dem_solver_notes.txt).
CONTACTS = {
    "soft": [],
    "nscd": [("contacts.model", '"nscd"'), ("dem.substeps", "1"),
             ("contacts.nscd_tolerance", "1e-3"), ("contacts.max_impact_speed", "0.5")],
}

# Drag laws the packed beds are held under: name -> --set pairs. Gidaspow and Beetstra are
# two-fluid-model coefficients (model A); the paper's law and Di Felice's are model-B laws.
LAWS = {
    "paper_2.8": [("drag.law", '"paper"'), ("drag.mn", "2.8")],
    "paper_3.0": [("drag.law", '"paper"'), ("drag.mn", "3.0")],
    "paper_3.2": [("drag.law", '"paper"'), ("drag.mn", "3.2")],
    "di_felice": [("drag.law", '"di_felice"')],
    "gidaspow": [("drag.law", '"gidaspow"'), ("fluid.vans_model", '"A"')],
    "beetstra": [("drag.law", '"beetstra"'), ("fluid.vans_model", '"A"')],
}


def sweep_name(column, wall_friction, contact):
    return f"sweep-{column}-wall{wall_friction}-{contact}"


def sweeps():
    """Every sweep of the study, in the order they are run (cheapest, most telling first)."""
    out = []
    for column in ("42mm", "97mm"):
        for contact in ("soft", "nscd"):
            for wf in ("0.3", "0.0", "0.6"):
                out.append((column, wf, contact))
    return out


def sweep_sets(column, wall_friction, contact):
    c = COLUMNS[column]
    sets = [
        ("scene.duration", repr(DURATION)),
        ("fluid.inlet_table", json.dumps(TABLE)),
        ("particles.lattice_spacing", repr(c["spacing"])),
        ("contacts.wall_friction", wall_friction),
        ("output.record_every", "250"),
        ("output.checkpoint_every", str(CHECKPOINT_EVERY)),
        ("output.progress_every", "2500"),
    ]
    return sets + CONTACTS[contact]


def fixed_name(sweep, law):
    return f"packed-{sweep[len('sweep-'):]}-{law}"


PACKED_VELOCITIES = [0.005, 0.01, 0.015]
NEAR_OWN = [0.9, 1.05, 1.2, 1.35]  # times the law's own v_mf at the packing


def fixed_sets(column, sweep_dir, law, velocities=None):
    velocities = velocities or PACKED_VELOCITIES
    table = [0.0, velocities[0]]
    t = 0.0
    for i, v in enumerate(velocities):
        if i:
            t += 0.05
            table += [round(t, 6), v]
        t += 0.25 if i == 0 else 0.15  # the first hold also carries the start's transient
        table += [round(t, 6), v]
    bed = os.path.join(sweep_dir, "checkpoints", f"step_{PACKED_STEP:09d}", "dem.h5")
    return [
        ("scene.duration", repr(round(t, 6))),
        ("fluid.inlet_table", json.dumps(table)),
        ("particles.init", '"file"'),
        ("particles.file", json.dumps(bed)),
        ("dem.fixed", "true"),
        ("output.record_every", "0"),
        ("output.metrics", '["pressure_drop", "bed_height", "bed_porosity", "particle_count"]'),
    ] + LAWS[law]


def run(scene, out, sets):
    sets = [s for s in sets if s]
    done = os.path.join(out, "summary.json")
    if os.path.exists(done) and json.load(open(done)).get("status") == "ok":
        return json.load(open(done))
    if os.path.isdir(os.path.join(out, "checkpoints")) and os.listdir(os.path.join(out, "checkpoints")):
        cmd = [COFLUX, "run", "--resume", out, "--quiet"]
    else:
        cmd = [COFLUX, "run", scene, "--out", out, "--quiet"]
        for k, v in sets:
            cmd += ["--set", f"{k}={v}"]
    print("$", " ".join(cmd), flush=True)
    subprocess.run(cmd, check=False)
    path = os.path.join(out, "summary.json")
    s = json.load(open(path)) if os.path.exists(path) else None
    return s if s and s.get("status") == "ok" else None


# The packings each law's own v_mf is evaluated at (the 1-D balance, `coflux eval`), besides each
# sweep's own settled porosity.
POROSITIES = [0.36, 0.40, 0.414, 0.423, 0.44, 0.46]


def law_scene_text(column, law):
    text = open(os.path.join(SCENES, COLUMNS[column]["scene"])).read()
    import tomllib
    # The scene with the law's keys, as --set would give them, for `coflux eval`.
    lines = []
    for k, v in LAWS[law]:
        lines.append((k, v))
    doc = tomllib.loads(text)
    for k, v in lines:
        table, key = k.split(".")
        doc.setdefault(table, {})[key] = tomllib.loads(f"x = {v}")["x"]
    if "mn" in doc.get("drag", {}) and doc["drag"]["law"] != "paper":
        del doc["drag"]["mn"]
    return dump_toml(doc)


def dump_toml(doc):
    out = []
    for table, keys in doc.items():
        out.append(f"[{table}]")
        for k, v in keys.items():
            out.append(f"{k} = {json.dumps(v)}")
    return "\n".join(out) + "\n"


def eval_law(column, law, porosities):
    req = {"scene": law_scene_text(column, law), "min_fluidization_velocity": {"porosity": porosities}}
    r = subprocess.run([COFLUX, "eval"], input=json.dumps(req), capture_output=True, text=True, check=True)
    return json.loads(r.stdout)["min_fluidization_velocity"]


def packed_slope(summary):
    """The packed line through the origin, as common/min_fluidization.cpp fits it: sum U dP / sum U^2."""
    pts = [(p["velocity"], p["pressure_drop"]) for p in summary["metrics"]["pressure_drop"]]
    return sum(u * dp for u, dp in pts) / sum(u * u for u, _ in pts), pts


def record_plateau(sweep_dir):
    """The defluidization branch from a sweep's record (every recorded step's pressure drop), for
    a sweep still running or stopped: [(U, mean dP over the hold's second half)], holds up to the
    packed one."""
    import h5py
    os.environ.setdefault("HDF5_USE_FILE_LOCKING", "FALSE")
    f = h5py.File(os.path.join(sweep_dir, "run.h5"), "r")
    t = f["steps/time"][:]
    dp = f["fields/fluid/pressure_drop"][:].ravel()
    out = []
    for i in range(0, len(TABLE) - 2, 2):
        t0, u0, t1, u1 = TABLE[i:i + 4]
        if u0 != u1 or t0 < 1.0 or t1 > PACKED_END + 1e-9 or t1 > t[-1]:
            continue
        m = (t >= 0.5 * (t0 + t1) - 1e-9) & (t <= t1 + 1e-9)
        out.append((u0, float(dp[m].mean())))
    return out


def held_bed_vmf(summary, plateau):
    """Where a held bed's pressure drop, at velocities about v_mf, reaches the plateau."""
    pts = [(p["velocity"], p["pressure_drop"]) for p in summary["metrics"]["pressure_drop"]]
    for (u0, p0), (u1, p1) in zip(pts, pts[1:]):
        if p0 <= plateau <= p1:
            return u0 + (plateau - p0) * (u1 - u0) / (p1 - p0)
    return None


def table(runs_dir):
    """bench-results/vmf_study.csv: per column, sweep and law, v_mf from every source there is."""
    rows = []
    for column in COLUMNS:
        for law in LAWS:
            own = eval_law(column, law, POROSITIES)
            row = {"column": column, "law": law, "sweep": "", "eps_mf": "", "plateau_pa": "",
                   "v_mf_sweep": "", "v_mf_rising": "", "v_mf_held_bed": "",
                   "v_mf_held_bed_line_fit": "", "v_mf_law_at_eps_mf": "",
                   "v_mf_ergun_at_eps_mf": "", "v_mf_kozeny_carman_at_eps_mf": "",
                   "measured": COLUMNS[column]["measured"]}
            for i, e in enumerate(POROSITIES):
                row[f"v_mf_law_at_{e}"] = own["law"][i]
            rows.append(row)
            for column_, wf, contact in sweeps():
                if column_ != column:
                    continue
                name = sweep_name(column, wf, contact)
                sdir = os.path.join(runs_dir, name)
                fp = os.path.join(runs_dir, fixed_name(name, law), "summary.json")
                if not os.path.exists(os.path.join(sdir, "run.h5")):
                    continue
                r = dict(row, sweep=name)
                sp = os.path.join(sdir, "summary.json")
                s = json.load(open(sp)) if os.path.exists(sp) else None
                if s and s.get("status") == "ok":
                    plateau = s["metrics"].get("dp_fluidized")
                    if law == "paper_3.0":
                        r["v_mf_sweep"] = s["metrics"].get("v_mf")
                        r["v_mf_rising"] = s["metrics"].get("v_mf_rising")
                else:  # from the record: the defluidization branch is complete before PACKED_END
                    down = record_plateau(sdir)
                    req = {"scene": law_scene_text(column, "paper_3.0"),
                           "min_fluidization": {"velocity": [d[0] for d in down],
                                                "pressure_drop": [d[1] for d in down]}}
                    m = json.loads(subprocess.run([COFLUX, "eval"], input=json.dumps(req),
                                                  capture_output=True, text=True, check=True).stdout)
                    m = m["min_fluidization"]
                    plateau = m["dp_fluidized"] if m else None
                    if law == "paper_3.0" and m:
                        r["v_mf_sweep"] = m["v_mf"]
                r["plateau_pa"] = plateau
                if os.path.exists(fp) and plateau:
                    f = json.load(open(fp))
                    eps_f = f["metrics"]["bed_porosity"]
                    eps_f = eps_f[0]["bed_porosity"] if isinstance(eps_f, list) else eps_f
                    r["eps_mf"] = eps_f
                    a, _ = packed_slope(f)
                    r["v_mf_held_bed_line_fit"] = plateau / a
                    near = fp.replace("/summary.json", "-near/summary.json")
                    if os.path.exists(near):
                        r["v_mf_held_bed"] = held_bed_vmf(json.load(open(near)), plateau)
                    e = eval_law(column, law, [eps_f])
                    r["v_mf_law_at_eps_mf"] = e["law"][0]
                    r["v_mf_ergun_at_eps_mf"] = e["ergun"][0]
                    r["v_mf_kozeny_carman_at_eps_mf"] = e["kozeny_carman"][0]
                rows.append(r)
    out = os.path.join(ROOT, "bench-results", "vmf_study.csv")
    keys = list(rows[0].keys())
    with open(out, "w", newline="") as fh:
        w = csv.DictWriter(fh, fieldnames=keys)
        w.writeheader()
        w.writerows(rows)
    print(f"wrote {out} ({len(rows)} rows)")


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--runs", default=os.path.join(ROOT, "runs", "vmf_study"))
    ap.add_argument("--only", nargs="*", help="sweep names to run (default: all, in order)")
    ap.add_argument("--list", action="store_true", help="list the sweeps and stop")
    ap.add_argument("--no-packed", action="store_true", help="run the sweeps only")
    ap.add_argument("--packed-only", action="store_true",
                    help="the packed beds of the named sweeps (--only), from their checkpoint at the "
                    "end of the 0.005 m/s hold, whether or not the sweep has ended")
    ap.add_argument("--table", action="store_true", help="write bench-results/vmf_study.csv from the runs there are, and stop")
    args = ap.parse_args()
    os.environ["CYCLONEDDS_URI"] = "file://" + os.path.join(ROOT, "launch", "cyclonedds-loopback.xml")
    if args.table:
        table(args.runs)
        return
    todo = sweeps()
    if args.list:
        for s in todo:
            print(sweep_name(*s))
        return
    if args.only:
        todo = [s for s in todo if sweep_name(*s) in args.only]
    os.makedirs(args.runs, exist_ok=True)
    for column, wf, contact in todo:
        name = sweep_name(column, wf, contact)
        out = os.path.join(args.runs, name)
        scene = os.path.join(SCENES, COLUMNS[column]["scene"])
        s = None if args.packed_only else run(scene, out, sweep_sets(column, wf, contact))
        if args.packed_only:
            bed = os.path.join(out, "checkpoints", f"step_{PACKED_STEP:09d}", "coupler.h5")
            if not os.path.exists(bed):
                print(f"{name}: no checkpoint at step {PACKED_STEP} yet", file=sys.stderr)
                continue
        elif s is None:
            print(f"{name}: no summary", file=sys.stderr)
            continue
        if s:
            print(f"{name}: v_mf {s['metrics'].get('v_mf')} rising {s['metrics'].get('v_mf_rising')}", flush=True)
        if args.no_packed:
            continue
        for law in LAWS:
            fout = os.path.join(args.runs, fixed_name(name, law))
            f = run(scene, fout, fixed_sets(column, out, law))
            if not f:
                continue
            print(f"  {law}: {f['metrics'].get('pressure_drop')}", flush=True)
            # Then about the law's own v_mf at this packing, where the held bed's pressure drop
            # reaches the fluidized plateau: v_mf on the packing itself, no line extrapolated.
            eps = f["metrics"]["bed_porosity"][0]["bed_porosity"]
            own = eval_law(column, law, [eps])["law"][0]
            near = [round(own * x, 6) for x in NEAR_OWN]
            f2 = run(scene, fout + "-near", fixed_sets(column, out, law, near))
            if f2:
                print(f"  {law} near {near}: {f2['metrics'].get('pressure_drop')}", flush=True)


if __name__ == "__main__":
    main()
