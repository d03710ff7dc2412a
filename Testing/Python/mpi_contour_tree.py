"""Contour Tree Segmentation + depth image bundle under pvbatch, on as many ranks as it runs on.

Run: [mpirun -np N] xvfb-run -a pvbatch mpi_contour_tree.py VOLUME.vti PREFIX [--bump] [--same OTHER] [--differs OTHER]
Writes PREFIX.npz (branch table, BranchId histogram, pieces) and PREFIX.ctdi.
--bump raises one voxel to a new, persistent maximum first (a negative
control's input). --same OTHER (a run on several ranks) checks that both are
exactly equal, --differs OTHER that the check sees a run on the bumped volume
as different (in the tree and in the bundle); then it prints PASSED.
"""
import argparse

import numpy as np
import paraview.simple as pvs
from paraview import servermanager as sm
from vtkmodules.util.numpy_support import vtk_to_numpy

import raysuite_testing as rt

# (5, 5, 5) of the 40^3 test volume, away from the jet's own maxima.
BUMP_SCRIPT = """
import numpy as np
from vtkmodules.numpy_interface import dataset_adapter as dsa
out = self.GetOutput()
out.ShallowCopy(self.GetInput())
name = out.GetPointData().GetScalars().GetName()
values = np.array(dsa.WrapDataObject(self.GetInput()).PointData[name], dtype=np.float64)
extent = out.GetExtent()
i, j, k = 5, 5, 5
if extent[0] <= i <= extent[1] and extent[2] <= j <= extent[3] and extent[4] <= k <= extent[5]:
    nx, ny = extent[1] - extent[0] + 1, extent[3] - extent[2] + 1
    at = (i - extent[0]) + nx * ((j - extent[2]) + ny * (k - extent[4]))
    values[at] = 2.0 * values.max() - values.min()
array = dsa.numpyTovtkDataArray(values.astype(np.float32), name)
out.GetPointData().AddArray(array)
out.GetPointData().SetActiveScalars(name)
"""


def segment_and_write(volume, prefix, bump):
    source = pvs.OpenDataFile(volume)
    if bump:
        source = pvs.ProgrammableFilter(Input=source, Script=BUMP_SCRIPT, CopyArrays=0)
    seg = ContourTreeSegmentation(Input=source, MaximumBranches=48)  # noqa: F821 - from the plugin
    seg.UpdatePipeline()
    t = sm.Fetch(seg, idx=1)
    columns = {t.GetColumnName(i): vtk_to_numpy(t.GetColumn(i)) for i in range(t.GetNumberOfColumns())}
    # How many ranks held a piece of the volume (the segmentation says).
    pieces = sm.Fetch(seg, idx=0).GetFieldData().GetArray("ContourTreeInputPieces").GetValue(0)
    pvs.SaveData(prefix + ".ctdi", proxy=seg, Resolution=[160, 90], MaximumLayers=16)
    np.savez(prefix + ".npz", pieces=pieces, **{k: v for k, v in columns.items() if v.ndim == 1})
    print("pieces", pieces, "branches", len(columns["BranchId"]))


def bundle_arrays(prefix):
    r = LDIReader(FileName=prefix + ".ctdi")  # noqa: F821
    r.UpdatePipeline()
    fd = sm.Fetch(r).GetFieldData()
    return {n: vtk_to_numpy(fd.GetArray(n)) for n in ("FragmentDepth", "FragmentBranch", "FragmentNormal")}


def differences(prefix, other):
    """Names of the tree columns and bundle arrays that are not exactly equal."""
    mine, theirs = np.load(prefix + ".npz"), np.load(other + ".npz")
    differ = ["column " + n for n in mine.files if n != "pieces"
              and (n not in theirs.files or not np.array_equal(mine[n], theirs[n]))]
    a, b = bundle_arrays(prefix), bundle_arrays(other)
    return differ + ["bundle " + n for n in a if not np.array_equal(a[n], b[n])]


def main():
    p = argparse.ArgumentParser()
    p.add_argument("volume")
    p.add_argument("prefix")
    p.add_argument("--bump", action="store_true")
    p.add_argument("--same")
    p.add_argument("--differs")
    args = p.parse_args()
    pvs.LoadPlugin(rt.plugin_path("RaySuiteContourTreeDepthImages"), remote=False, ns=globals())
    segment_and_write(args.volume, args.prefix, args.bump)
    if args.same:
        rt.check(int(np.load(args.same + ".npz")["pieces"]) > 1, "the other run had the data on several ranks")
        differ = differences(args.prefix, args.same)
        rt.check(not differ, "the runs differ: %s" % differ)
        mine = np.load(args.prefix + ".npz")
        print("same tree (%d branches) and same depth image (%d fragments) on 1 rank and %d ranks"
              % (len(mine["BranchId"]), len(bundle_arrays(args.prefix)["FragmentDepth"]),
                 int(np.load(args.same + ".npz")["pieces"])))
    if args.differs:
        differ = differences(args.prefix, args.differs)
        rt.check(any(d.startswith("column") for d in differ) and any(d.startswith("bundle") for d in differ),
                 "negative control: one voxel raised to a new maximum must change the tree and the bundle: %s"
                 % differ)
        print("negative control, one voxel raised: the check sees %s differ" % ", ".join(differ))


rt.run_test(main)
