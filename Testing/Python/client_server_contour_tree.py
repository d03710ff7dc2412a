"""pvpython client of a 2-rank pvserver: Contour Tree Segmentation and the depth image writer on the server.

Usage: pvpython client_server_contour_tree.py PORT VOLUME.vti OUTPUT_DIR REFERENCE.json
REFERENCE.json: raysuite_contour_tree's result for the same values on one process.
"""
import json
import os
import sys

import numpy as np
import paraview.simple as pvs
from paraview import servermanager
from vtkmodules.util.numpy_support import vtk_to_numpy

import raysuite_testing as rt


def main():
    port, volume, out_dir, reference = int(sys.argv[1]), sys.argv[2], sys.argv[3], sys.argv[4]
    pvs.Connect("localhost", port)
    rt.check(servermanager.ActiveConnection.GetNumberOfDataPartitions() == 2, "the server must run 2 ranks")
    pvs.LoadPlugin(rt.plugin_path("RaySuiteContourTreeDepthImages"), remote=True, ns=globals())
    pvs.LoadPlugin(rt.plugin_path("RaySuiteContourTreeDepthImages"), remote=False, ns=globals())
    reader = pvs.OpenDataFile(volume)
    seg = ContourTreeSegmentation(Input=reader, MaximumBranches=48)  # noqa: F821 - from the plugin
    seg.UpdatePipeline()
    image = servermanager.Fetch(seg, idx=0)
    pieces = image.GetFieldData().GetArray("ContourTreeInputPieces").GetValue(0)
    rt.check(pieces == 2, "the volume must be split over both server ranks: %d" % pieces)
    t = servermanager.Fetch(seg, idx=1)
    b = {t.GetColumnName(i): vtk_to_numpy(t.GetColumn(i)) for i in range(t.GetNumberOfColumns())}
    ref = json.load(open(reference))
    pairs = sorted(zip(b["SaddleVertex"][1:].tolist(), b["ExtremumVertex"][1:].tolist()))
    rt.check(len(b["BranchId"]) == ref["branch_count"], "branch count %d vs %d" % (len(b["BranchId"]), ref["branch_count"]))
    rt.check(pairs == sorted(map(tuple, ref["branches"])), "the server's persistence pairs differ from one process'")
    rt.check([int(b["SaddleVertex"][0]), int(b["ExtremumVertex"][0])] == ref["root"], "root branch differs")
    tree = servermanager.Fetch(seg, idx=2)
    rt.check(tree.GetNumberOfPoints() == len(ref["supernodes"]), "critical points delivered once")
    bundle = os.path.join(out_dir, "server.ctdi")
    pvs.SaveData(bundle, proxy=seg, Resolution=[120, 80])
    ldi = LDIReader(FileName=bundle)  # noqa: F821
    ldi.UpdatePipeline()
    rt.check(servermanager.Fetch(ldi).GetFieldData().GetArray("FragmentDepth").GetNumberOfTuples() > 0,
             "the bundle written by the server reads back")
    print("2-rank pvserver: %d branches, same pairs as one process" % len(b["BranchId"]))
    rt.finish_views()


rt.run_test(main)
