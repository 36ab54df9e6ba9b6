"""The table of bench/engines.sh: one row per run of OUT_DIR/<engine>-<n> (coflux-1, coflux-2,
liggghts-1, liggghts-2) with the wall seconds per simulated second, the pressure drop against the
buoyant weight per area of the scene's beads, the bed's height and porosity and the momentum
audit's largest relative imbalance. A scene with an inlet table reports its figures per plateau:
the row then takes the last plateau of the fluidization branch (the fluidized bed).

    python3 bench/engines_table.py OUT_DIR SCENE.toml
"""
import json
import math
import sys
import tomllib


def plateau(value, key):
    """The figure itself, or from a list of plateaus the last one of the fluidization branch."""
    if isinstance(value, list):
        rising = [p for p in value if p.get("branch") == "fluidization"] or value
        return rising[-1][key]
    return value


def main():
    out, scene = sys.argv[1], sys.argv[2]
    with open(scene, "rb") as f:
        sc = tomllib.load(f)
    p, fl, w = sc["particles"], sc["fluid"], sc.get("walls", {})
    lo, hi = sc["domain"]["lo"], sc["domain"]["hi"]
    if "cylinder_radius" in w:
        area = math.pi * w["cylinder_radius"] ** 2
    else:
        area = (hi[0] - lo[0]) * (hi[1] - lo[1])
    n = p.get("count", len(p.get("positions", [])))
    weight = n * math.pi * p["diameter"] ** 3 / 6 * (p["density"] - fl["density"]) * 9.81 / area
    print(f"{sc['scene']['name']}: {n} beads, buoyant weight per area {weight:.2f} Pa")
    print(f"{'engine':<22}{'wall s/sim s':>13}{'dP (Pa)':>10}{'dP err':>9}{'height (mm)':>13}"
          f"{'porosity':>10}{'audit':>10}")
    labels = {"coflux-1": "coflux, 1 thread", "coflux-2": "coflux, 2 threads",
              "liggghts-1": "LIGGGHTS, 1 rank", "liggghts-2": "LIGGGHTS, 2 ranks"}
    for name, label in labels.items():
        try:
            with open(f"{out}/{name}/summary.json") as f:
                s = json.load(f)
        except (OSError, ValueError):
            print(f"{label:<22} no summary")
            continue
        if s.get("status") != "ok":
            print(f"{label:<22} {s.get('status')}: {s.get('error', '')[:80]}")
            continue
        m = s["metrics"]
        dp = plateau(m["pressure_drop"], "pressure_drop")
        height = plateau(m["bed_height"], "bed_height")
        eps = plateau(m["bed_porosity"], "bed_porosity")
        rate = s["wall_s"]["total"] / s["sim_time"]
        audit = s["balance"].get("max_rel_imbalance", float("nan"))
        print(f"{label:<22}{rate:>13.1f}{dp:>10.2f}{100 * (dp / weight - 1):>8.2f}%"
              f"{1000 * height:>13.2f}{eps:>10.4f}{audit:>10.1e}")


if __name__ == "__main__":
    main()
