"""Contour Tree Segmentation + depth image bundle under pvbatch, on as many ranks as it runs on.

Run: [mpirun -np N] xvfb-run -a pvbatch mpi_contour_tree.py VOLUME.vti PREFIX [OTHER_PREFIX]
Writes PREFIX.npz (branch table, BranchId histogram, pieces) and PREFIX.ctdi; with
OTHER_PREFIX (a run on other ranks), checks that both are the same and prints PASSED.
"""
import sys

import numpy as np
import paraview.simple as pvs
from paraview import servermanager as sm
from vtkmodules.util.numpy_support import vtk_to_numpy

import raysuite_testing as rt

def main():
    volume, prefix = sys.argv[1], sys.argv[2]
    other = sys.argv[3] if len(sys.argv) > 3 else None
    pvs.LoadPlugin(rt.plugin_path("RaySuiteContourTreeDepthImages"), remote=False, ns=globals())
    reader = pvs.OpenDataFile(volume)
    seg = ContourTreeSegmentation(Input=reader, MaximumBranches=48)  # noqa: F821 - from the plugin
    seg.UpdatePipeline()
    t = sm.Fetch(seg, idx=1)
    columns = {t.GetColumnName(i): vtk_to_numpy(t.GetColumn(i)) for i in range(t.GetNumberOfColumns())}
    # How many ranks held a piece of the volume (the segmentation says).
    pieces = sm.Fetch(seg, idx=0).GetFieldData().GetArray("ContourTreeInputPieces").GetValue(0)
    pvs.SaveData(prefix + ".ctdi", proxy=seg, Resolution=[160, 90], MaximumLayers=16)
    np.savez(prefix + ".npz", pieces=pieces, **{k: v for k, v in columns.items() if v.ndim == 1})
    print("pieces", pieces, "branches", len(columns["BranchId"]))
    if other:
        mine, theirs = np.load(prefix + ".npz"), np.load(other + ".npz")
        rt.check(int(theirs["pieces"]) > 1, "the other run had the data on several ranks: %s" % theirs["pieces"])
        for name in mine.files:
            if name != "pieces":
                rt.check(np.array_equal(mine[name], theirs[name]), "column %s differs between the runs" % name)
        images = []
        for p in (prefix, other):
            r = LDIReader(FileName=p + ".ctdi")  # noqa: F821
            r.UpdatePipeline()
            fd = sm.Fetch(r).GetFieldData()
            images.append({n: vtk_to_numpy(fd.GetArray(n)) for n in ("FragmentDepth", "FragmentBranch", "FragmentNormal")})
        for name in images[0]:
            rt.check(np.array_equal(images[0][name], images[1][name]), "bundle %s differs between the runs" % name)
        print("same tree (%d branches) and same depth image (%d fragments) on 1 rank and %d ranks"
              % (len(mine["BranchId"]), len(images[0]["FragmentDepth"]), int(theirs["pieces"])))


rt.run_test(main)
