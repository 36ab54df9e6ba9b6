"""The outputs as the tools people open them with read them: a short run of the 42.3 mm column,
its run.xdmf read back headless by ParaView's own Python (Debian's python3-paraview) and by
meshio's TimeSeriesReader (python3-meshio), and its VTK series (output.vtk_every, run.pvd) by
ParaView. Each reader's values are held against run.h5 read with h5py, so a view that points at
the wrong step, or a VTK array written from the wrong field, fails.

The fields carry the column's mask, open_share, which tells the wall from water of porosity 1:
zero outside the circle, where the beads' porosity is 1, and over a layer of cells it sums to the
column's true section pi R^2 (common/column_cells.hpp). The particles arrive as points with
velocity, diameter, id, spin and fluid force, each bead's id once.

    python3 output_readers_test.py BIN_DIR SOURCE_DIR
"""
import json
import math
import os
import shutil
import subprocess
import sys
import tempfile

import h5py
import meshio
import numpy as np
from paraview import servermanager, simple
from vtk.numpy_interface import dataset_adapter as dsa

bin_dir, source_dir = sys.argv[1], sys.argv[2]
out = tempfile.mkdtemp(prefix="coflux-output-readers-")
env = dict(os.environ,
           CYCLONEDDS_URI="file://" + os.path.join(source_dir, "launch/cyclonedds-loopback.xml"))
subprocess.run([os.path.join(bin_dir, "coflux"), "run",
                os.path.join(source_dir, "launch/scenes/fluidized_bed_42mm.toml"),
                "--set", "scene.duration=0.002", "--set", "output.average_from=0.0",
                "--set", "output.record_every=1", "--set", "output.snapshot_every=1",
                "--set", "output.vtk_every=5", "--out", out, "--quiet"],
               env=env, check=True)
assert json.load(open(os.path.join(out, "summary.json")))["status"] == "ok"

failures = []


def expect(ok, what):
    if not ok:
        failures.append(what)


h5 = h5py.File(os.path.join(out, "run.h5"), "r")
nx, ny, nz = 9, 9, 64
cells = nx * ny * nz
last = 9


def recorded(path, row):
    return np.asarray(h5[path][row])


def blocks_of(reader, time):
    reader.UpdatePipeline(time)
    data = servermanager.Fetch(reader)
    found = []
    it = data.NewIterator()
    it.InitTraversal()
    while not it.IsDoneWithTraversal():
        found.append(dsa.WrapDataObject(it.GetCurrentDataObject()))
        it.GoToNextItem()
    return found


def split(blocks):
    fields = particles = None
    for b in blocks:
        if "porosity" in b.CellData.keys():
            fields = b
        elif b.GetNumberOfPoints() > 1000:
            particles = b
    return fields, particles


def check_particles(particles, who):
    expect(particles is not None, f"{who}: a block of particles")
    if particles is None:
        return
    expect(particles.GetNumberOfPoints() == 20100,
           f"{who}: 20,100 beads, it has {particles.GetNumberOfPoints()}")
    d = particles.PointData["diameter"]
    expect(abs(min(d) - 2e-3) < 1e-9 and abs(max(d) - 2e-3) < 1e-9, f"{who}: every bead 2 mm")
    keys = particles.PointData.keys()
    for name in ("velocity", "id", "spin", "fluid_force"):
        expect(name in keys, f"{who}: the particles carry {name} (it has {keys})")
    if "id" in keys:
        ids = sorted(int(i) for i in particles.PointData["id"])
        expect(ids == list(range(20100)), f"{who}: each bead's id once, 0 to 20,099")


# ParaView, run.xdmf.
reader = simple.XDMFReader(FileNames=[os.path.join(out, "run.xdmf")])
reader.UpdatePipelineInformation()
times = list(reader.TimestepValues)
expect(len(times) == 10, f"ParaView: 10 recorded steps, it sees {len(times)}")
fields, particles = split(blocks_of(reader, times[-1]))
expect(fields is not None, "ParaView: a block of fields")
if fields is not None:
    share = fields.CellData["open_share"]
    eps = np.asarray(fields.CellData["porosity"])
    expect(len(share) == cells, f"ParaView: {cells} cells, it has {len(share)}")
    h = 0.0423 / 9
    area = sum(share[:nx * ny]) * h * h
    r = 0.02115
    expect(abs(area - math.pi * r * r) <= 1e-9 * math.pi * r * r,
           f"ParaView: a layer's open share times its cells' area is pi R^2 = "
           f"{math.pi * r * r:.9g} m^2, its data gives {area:.9g}")
    expect(share[0] == 0.0, f"ParaView: the corner cell is masked, open_share {share[0]}")
    # The exchanged porosity is the beads' alone (the fluid multiplies in the open share): no
    # bead lies in a masked cell, so there it is 1, and the mask is what tells the wall apart.
    expect(all(e == 1.0 for e, s in zip(eps, share) if s == 0.0),
           "ParaView: porosity 1 in every masked cell (no bead outside the column)")
    expect(min(eps) < 0.7, "ParaView: the bed is there (some porosity under 0.7)")
    expect(np.array_equal(eps, recorded("/fields/particles/porosity", last)),
           "ParaView: the last step's porosity is run.h5's row 9")
    expect(np.array_equal(np.asarray(fields.CellData["pressure"]),
                          recorded("/fields/fluid/pressure", last)),
           "ParaView: the last step's pressure is run.h5's row 9")
check_particles(particles, "ParaView (xdmf)")

# meshio, run.xdmf: the fields' time series (meshio reads one mesh and the last collection).
with meshio.xdmf.TimeSeriesReader(os.path.join(out, "run.xdmf")) as series:
    points, blocks = series.read_points_cells()
    expect(len(points) == (nx + 1) * (ny + 1) * (nz + 1),
           f"meshio: {(nx + 1) * (ny + 1) * (nz + 1)} points, it has {len(points)}")
    expect(len(blocks) == 1 and blocks[0].type == "hexahedron" and len(blocks[0].data) == cells,
           f"meshio: {cells} hexahedra")
    expect(series.num_steps == 10, f"meshio: 10 steps, it has {series.num_steps}")
    for k in (0, last):
        t, _, data = series.read_data(k)
        expect(t == h5["/steps/time"][k], f"meshio: step {k} at t = {h5['/steps/time'][k]}, not {t}")
        for name, path in (("porosity", "/fields/particles/porosity"),
                           ("fluid_velocity", "/fields/fluid/velocity"),
                           ("force_on_fluid", "/fields/particles/force_on_fluid"),
                           ("pressure", "/fields/fluid/pressure")):
            got = data.get(name, [None])[0]
            expect(got is not None and np.array_equal(got, recorded(path, k)),
                   f"meshio: {name} of step {k} is run.h5's row {k}")
        expect(np.array_equal(data["open_share"][0], np.asarray(h5["/grid/open_share"])),
               "meshio: open_share is /grid/open_share")
    # A hexahedron's corners are its cell's: cell 0 spans one cell width from the domain corner.
    corner = points[blocks[0].data[0]]
    expect(np.allclose(corner.max(axis=0) - corner.min(axis=0), [0.0423 / 9, 0.0423 / 9, 0.3 / 64]),
           f"meshio: the first hexahedron is one cell, its extent {corner.max(axis=0) - corner.min(axis=0)}")

# ParaView, run.pvd: the VTK files of steps 0 and 5.
pvd = simple.PVDReader(FileName=os.path.join(out, "run.pvd"))
pvd.UpdatePipelineInformation()
vtk_times = list(pvd.TimestepValues)
expect(vtk_times == [h5["/steps/time"][0], h5["/steps/time"][5]],
       f"ParaView: the VTK series holds steps 0 and 5, it has times {vtk_times}")
if len(vtk_times) == 2:
    fields, particles = split(blocks_of(pvd, vtk_times[-1]))
    expect(fields is not None, "ParaView (pvd): a block of fields")
    if fields is not None:
        expect(fields.GetNumberOfCells() == cells, f"ParaView (pvd): {cells} cells")
        for name, path in (("porosity", "/fields/particles/porosity"),
                           ("fluid_velocity", "/fields/fluid/velocity"),
                           ("pressure", "/fields/fluid/pressure")):
            expect(np.array_equal(np.asarray(fields.CellData[name]).reshape(-1),
                                  recorded(path, 5).reshape(-1)),
                   f"ParaView (pvd): {name} is run.h5's row 5")
        expect(np.array_equal(np.asarray(fields.CellData["open_share"]),
                              np.asarray(h5["/grid/open_share"])),
               "ParaView (pvd): open_share is /grid/open_share")
    check_particles(particles, "ParaView (pvd)")
    if particles is not None:
        order = np.argsort(np.asarray(particles.PointData["id"]))
        snap = list(h5["/particles/step"][:]).index(5)
        by_id = np.argsort(np.asarray(h5["/particles/id"][snap])[:20100])
        expect(np.array_equal(np.asarray(particles.Points)[order],
                              np.asarray(h5["/particles/position"][snap])[:20100][by_id]),
               "ParaView (pvd): the beads stand where run.h5's snapshot of step 5 puts them")

if failures:
    print("\n".join("FAIL: " + f for f in failures))
    sys.exit(1)
shutil.rmtree(out)
print(f"ParaView and meshio read {len(times)} steps of run.xdmf, ParaView {len(vtk_times)} of "
      f"run.pvd: the mask sums to pi R^2, {cells} cells, 20,100 beads, each value run.h5's")
