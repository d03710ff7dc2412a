"""Contour Tree Segmentation + the depth image writer on as many ranks as it runs on
(`mpirun -np N pvbatch --symmetric`), each rank rendering its own block.

Run: [mpirun -np N] xvfb-run -a pvbatch --symmetric mpi_ldi_ranks.py VOLUME.vti PREFIX [--keep KEEP] [--bad BAD]
Writes PREFIX.ctdi (three orbit views crossing every block border) and, on
rank 0, PREFIX.json: every rank's counters (fragments rendered, bytes sent
and received) With --keep also KEEP.ctdi, the negative control: the
merge keeps every block-entry fragment. With --bad, BAD.ctdi from a bad piece
on rank 1 (its ArcId array removed): every rank must report the error and no
file may appear.
"""
import json
import os
import re
import sys

import paraview.simple as pvs
from paraview import servermanager as sm

import raysuite_testing as rt


def main():
    volume, prefix = sys.argv[1], sys.argv[2]
    options = dict(zip(sys.argv[3::2], sys.argv[4::2]))
    keep, bad = options.get("--keep"), options.get("--bad")
    pvs.LoadPlugin(rt.plugin_path("RaySuiteContourTreeDepthImages"), remote=False, ns=globals())
    reader = pvs.XMLImageDataReader(FileName=[volume])
    seg = ContourTreeSegmentation(Input=reader, MaximumBranches=32)  # noqa: F821 - from the plugin
    seg.UpdatePipeline()
    # The whole volume's box from the file (a rank's data information is its piece's).
    head = open(volume, "rb").read(1000).decode("latin-1")
    field = lambda name: [float(v) for v in re.search(name + '="([^"]*)"', head).group(1).split()]  # noqa: E731
    extent, origin, spacing = field("WholeExtent"), field("Origin"), field("Spacing")
    b = [origin[i // 2] + spacing[i // 2] * extent[i] for i in range(6)]
    center = [0.5 * (b[2 * a] + b[2 * a + 1]) for a in range(3)]
    size = max(b[2 * a + 1] - b[2 * a] for a in range(3))
    # What pvs.SaveData(prefix + ".ctdi", proxy=seg, ...) does, keeping the
    # writer to read its counters.
    def write(path, keep_entries, source=seg):
        writer = pvs.CreateWriter(path, source)
        writer.Resolution = [120, 80]
        writer.MaximumLayers = 12
        writer.CameraMode = "Orbit"
        writer.OrbitCameras = 3
        writer.CameraFocalPoint = center
        writer.CameraPosition = [center[0] + 1.3 * size, center[1] - 1.9 * size, center[2] + 1.1 * size]
        writer.CameraViewUp = [0, 0, 1]
        writer.KeepBlockEntryFragments = 1 if keep_entries else 0
        writer.UpdatePipeline()
        # The writer's per-rank counters, as pvpython reads them.
        writer.UpdatePropertyInformation()
        rows = json.loads(writer.GetProperty("RankCounters").GetData())
        pvs.Delete(writer)
        return rows

    rows = write(prefix + ".ctdi", False)
    if keep:
        write(keep + ".ctdi", True)
    controller = sm.vtkProcessModule.GetProcessModule().GetGlobalController()
    rank, ranks = controller.GetLocalProcessId(), controller.GetNumberOfProcesses()
    if bad:
        # Rank 1's piece lacks ArcId; the others' are fine.
        source = pvs.PassArrays(Input=seg, PointDataArrays=["BranchId", "scalar"]) if rank == 1 else seg
        write(bad + ".ctdi", False, source)
        print("RAYSUITE_BAD_FILE", int(os.path.exists(bad + ".ctdi")))
    rt.check([r["rank"] for r in rows] == list(range(ranks)), "one row of counters per rank: %s" % rows)
    counters = [[r["fragments_rendered"], r["bytes_sent"], r["bytes_received"]] for r in rows]
    if rank == 0:
        with open(prefix + ".json", "w") as f:
            json.dump({"ranks": ranks, "counters": counters, "views": 3, "pixels": 120 * 80}, f)


rt.run_test(main)
