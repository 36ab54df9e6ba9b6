#!/usr/bin/python3
"""The house's floors (docs/architecture.md): which part may include which. A solver library
never reaches the bus, the participant library and the launcher never reach a solver, and nothing
reaches the launcher. Reads every #include of the repository's C++ sources; exits 1 naming each include that
breaks a rule."""
import os
import re
import sys

ROOT = sys.argv[1] if len(sys.argv) > 1 else os.path.join(os.path.dirname(__file__), "..", "..")
PARTS = ("common", "msgs", "runtime", "participant", "fluid_node", "dem_node", "liggghts_node",
         "coupler",
         "launch", "examples", "bench", "tests")

# The parts a part's files may include (its own always). A node binds its solver to the bus.
MAY = {
    "common": {"common"},
    "msgs": {"common", "msgs"},
    "runtime": {"common", "msgs", "runtime"},
    "participant": {"common", "msgs", "runtime", "participant"},
    "fluid_node/solver": {"common", "fluid_node/solver"},
    "fluid_node/node": {"common", "msgs", "runtime", "participant", "fluid_node/solver",
                        "fluid_node/node"},
    "dem_node/solver": {"common", "dem_node/solver"},
    "dem_node/node": {"common", "msgs", "runtime", "participant", "dem_node/solver",
                      "dem_node/node"},
    # The LIGGGHTS side: coflux's coupling code (dem_node/solver) around LIGGGHTS; its node takes
    # dem_node's snapshot filler too.
    "liggghts_node/solver": {"common", "dem_node/solver", "liggghts_node/solver"},
    "liggghts_node/node": {"common", "msgs", "runtime", "participant", "dem_node/solver",
                           "dem_node/node", "liggghts_node/solver", "liggghts_node/node"},
    "coupler": {"common", "msgs", "runtime", "coupler"},
    "examples": {"common", "msgs", "runtime", "participant"},
    # The launcher reads the record the coupler writes, and asks the nodes to check a scene
    # (--check-scene) rather than linking a solver.
    "launch": {"common", "msgs", "runtime", "participant", "coupler", "launch"},
}
# Cyclone DDS's own headers: the wire's implementation only, and the stranger of the security
# tests, which is written against the IDL and Cyclone alone on purpose.
DDS_ALLOWED = {"msgs/bus.cpp", "msgs/wire_traits.hpp", "tests/cell_span_test.cpp",
               "tests/intruder/intruder.cpp"}
# Both solvers split in two: the library (solver/) and the node (node/), each its own part.
SPLIT = ("fluid_node", "dem_node", "liggghts_node")

INCLUDE = re.compile(r'^\s*#\s*include\s*([<"])([^>"]+)[>"]')


def part_of(rel):
    """The part a repository path belongs to: its top folder, or for a solver folder, its half."""
    pieces = rel.split("/")
    if pieces[0] in SPLIT:
        if len(pieces) < 3 or pieces[1] not in ("solver", "node"):
            return pieces[0] + "/<outside solver/ and node/>"
        return pieces[0] + "/" + pieces[1]
    return pieces[0]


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
                        if target.split("/", 1)[0] not in PARTS:
                            continue  # a generated header or one beside the file
                        head = part_of(target)
                        launch_tests = rel.startswith("tests/launch/")  # the launcher's own tests
                        if head == "launch" and part != "launch" and not launch_tests:
                            broken.append(f"{rel}:{n}: includes {target}: only launch (and its "
                                          "own tests) reach the launcher")
                        elif part in MAY and head not in MAY[part]:
                            broken.append(f"{rel}:{n}: includes {target}: {part} may include "
                                          f"{', '.join(sorted(MAY[part]))}")
    for top in SPLIT:  # nothing of a solver folder outside its two halves
        for dirpath, _, files in os.walk(os.path.join(ROOT, top)):
            for name in files:
                rel = os.path.relpath(os.path.join(dirpath, name), ROOT).replace(os.sep, "/")
                if name.endswith((".cpp", ".hpp")) and part_of(rel).endswith(">"):
                    broken.append(f"{rel}: a source outside {top}/solver and {top}/node")
    for b in broken:
        print(b)
    print(f"{len(broken)} include(s) break the layering" if broken else "layering holds")
    return 1 if broken else 0


if __name__ == "__main__":
    sys.exit(main())
