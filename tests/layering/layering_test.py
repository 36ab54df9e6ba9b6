#!/usr/bin/python3
"""The house's floors (docs/architecture.md): which part may include which. A solver library
never reaches the bus, the participant library never reaches a solver, and nothing reaches the
launcher. Reads every #include of the repository's C++ sources; exits 1 naming each include that
breaks a rule."""
import os
import re
import sys

ROOT = sys.argv[1] if len(sys.argv) > 1 else os.path.join(os.path.dirname(__file__), "..", "..")
PARTS = ("common", "msgs", "participant", "fluid_node", "dem_node", "coupler", "launch",
         "examples", "bench", "tests")

# The parts a part's files may include (its own always). Node files bind a solver to the bus.
MAY = {
    "common": {"common"},
    "msgs": {"common", "msgs"},
    "participant": {"common", "msgs", "participant"},
    "fluid_solver": {"common", "fluid_node"},
    "fluid_node": {"common", "msgs", "participant", "fluid_node"},
    "dem_solver": {"common", "dem_node"},
    "dem_node": {"common", "msgs", "participant", "dem_node"},
    "coupler": {"common", "msgs", "coupler"},
    "examples": {"common", "msgs", "participant"},
}
NODE_FILES = {
    "fluid_node/fluid_node.hpp", "fluid_node/fluid_node.cpp", "fluid_node/main.cpp",
    "dem_node/dem_node.hpp", "dem_node/dem_node.cpp", "dem_node/main.cpp",
    "dem_node/snapshot_worker.hpp",
}
# The one launcher header the tests and the benchmarks still share (to move, issue of the house).
LAUNCH_SHARED = {"launch/child_process.hpp"}
# Cyclone DDS's own headers: the wire's implementation only.
DDS_ALLOWED = {"msgs/bus.cpp", "msgs/wire_traits.hpp", "tests/cell_span_test.cpp"}

INCLUDE = re.compile(r'^\s*#\s*include\s*([<"])([^>"]+)[>"]')


def part_of(rel):
    top = rel.split("/", 1)[0]
    if top == "fluid_node":
        return "fluid_node" if rel in NODE_FILES else "fluid_solver"
    if top == "dem_node":
        return "dem_node" if rel in NODE_FILES else "dem_solver"
    return top


def main():
    broken = []
    for top in PARTS:
        for dirpath, _, files in os.walk(os.path.join(ROOT, top)):
            for name in files:
                if not name.endswith((".cpp", ".hpp")):
                    continue
                path = os.path.join(dirpath, name)
                rel = os.path.relpath(path, ROOT).replace(os.sep, "/")
                part = part_of(rel)
                with open(path, encoding="utf-8") as f:
                    for n, line in enumerate(f, 1):
                        m = INCLUDE.match(line)
                        if not m:
                            continue
                        kind, target = m.groups()
                        if kind == "<" and (target.startswith("dds/") or target == "dds.h"):
                            if rel not in DDS_ALLOWED:
                                broken.append(f"{rel}:{n}: includes <{target}>: only the wire "
                                              "(msgs/bus.cpp) speaks DDS")
                            continue
                        if kind != '"':
                            continue
                        head = target.split("/", 1)[0]
                        if head not in PARTS:
                            continue  # a generated header or one beside the file
                        launch_tests = rel.startswith("tests/launch/")  # the launcher's own tests
                        if head == "launch" and part != "launch" and not launch_tests and not (
                                part in ("tests", "bench") and target in LAUNCH_SHARED):
                            broken.append(f"{rel}:{n}: includes {target}: only launch (and its "
                                          "own tests) reach the launcher")
                        elif part in MAY and head not in MAY[part]:
                            broken.append(f"{rel}:{n}: includes {target}: {part} may include "
                                          f"{', '.join(sorted(MAY[part]))}")
    for b in broken:
        print(b)
    print(f"{len(broken)} include(s) break the layering" if broken else "layering holds")
    return 1 if broken else 0


if __name__ == "__main__":
    sys.exit(main())
