"""The record as ParaView opens it: a short run of the 42.3 mm column, its run.xdmf read back
headless by ParaView's own Python (Debian's python3-paraview). The fields carry the column's mask,
open_share, which tells the wall from water of porosity 1: zero outside the circle, where the
beads' porosity is 1, and over a layer of cells it sums to the column's true section pi R^2
(common/column_cells.hpp). The particles arrive as points with velocity, diameter, id, spin and
fluid force, each bead's id once.

    python3 xdmf_paraview_test.py BIN_DIR SOURCE_DIR
"""
import json
import math
import os
import shutil
import subprocess
import sys
import tempfile

from paraview import servermanager, simple
from vtk.numpy_interface import dataset_adapter as dsa

bin_dir, source_dir = sys.argv[1], sys.argv[2]
out = tempfile.mkdtemp(prefix="coflux-xdmf-paraview-")
env = dict(os.environ,
           CYCLONEDDS_URI="file://" + os.path.join(source_dir, "launch/cyclonedds-loopback.xml"))
subprocess.run([os.path.join(bin_dir, "coflux"), "run",
                os.path.join(source_dir, "launch/scenes/fluidized_bed_42mm.toml"),
                "--set", "scene.duration=0.002", "--set", "output.average_from=0.0",
                "--set", "output.record_every=1",
                "--set", "output.snapshot_every=1", "--out", out, "--quiet"],
               env=env, check=True)
assert json.load(open(os.path.join(out, "summary.json")))["status"] == "ok"

failures = []


def expect(ok, what):
    if not ok:
        failures.append(what)


reader = simple.XDMFReader(FileNames=[os.path.join(out, "run.xdmf")])
reader.UpdatePipelineInformation()
times = list(reader.TimestepValues)
expect(len(times) == 10, f"10 recorded steps, ParaView sees {len(times)}")
reader.UpdatePipeline(times[-1])
blocks = dsa.WrapDataObject(servermanager.Fetch(reader))

fields = particles = None
for i in range(blocks.VTKObject.GetNumberOfBlocks()):
    b = dsa.WrapDataObject(blocks.VTKObject.GetBlock(i))
    if "open_share" in b.CellData.keys():
        fields = b
    elif b.GetNumberOfPoints() > 1000:
        particles = b
expect(fields is not None, "a block of fields with open_share")
expect(particles is not None, "a block of particles")

if fields is not None:
    nx, ny, nz = 9, 9, 64
    share = fields.CellData["open_share"]
    eps = fields.CellData["porosity"]
    expect(len(share) == nx * ny * nz, f"{nx * ny * nz} cells, ParaView has {len(share)}")
    h = 0.0423 / 9
    area = sum(share[:nx * ny]) * h * h
    r = 0.02115
    expect(abs(area - math.pi * r * r) <= 1e-9 * math.pi * r * r,
           f"a layer's open share times its cells' area is pi R^2 = {math.pi * r * r:.9g} m^2, "
           f"ParaView's data gives {area:.9g}")
    # The corner cell of the square grid lies outside the circle: masked.
    expect(share[0] == 0.0, f"the corner cell is masked, open_share {share[0]}")
    # The exchanged porosity is the beads' alone (the fluid multiplies in the open share): no bead
    # lies in a masked cell, so there it is 1, and the mask is what tells the wall apart.
    expect(all(e == 1.0 for e, s in zip(eps, share) if s == 0.0),
           "porosity 1 in every masked cell (no bead outside the column)")
    expect(min(eps) < 0.7, "the bed is there (some porosity under 0.7)")

if particles is not None:
    expect(particles.GetNumberOfPoints() == 20100,
           f"20,100 beads, ParaView has {particles.GetNumberOfPoints()}")
    d = particles.PointData["diameter"]
    expect(abs(min(d) - 2e-3) < 1e-9 and abs(max(d) - 2e-3) < 1e-9, "every bead 2 mm")
    keys = particles.PointData.keys()
    for name in ("velocity", "id", "spin", "fluid_force"):
        expect(name in keys, f"the particles carry {name} (ParaView has {keys})")
    if "id" in keys:
        ids = sorted(int(i) for i in particles.PointData["id"])
        expect(ids == list(range(20100)), "each bead's id once, 0 to 20,099")

if failures:
    print("\n".join("FAIL: " + f for f in failures))
    sys.exit(1)
shutil.rmtree(out)
print(f"ParaView read {len(times)} steps of {out}/run.xdmf: the mask sums to pi R^2, "
      f"{particles.GetNumberOfPoints()} beads")
