"""One case of the ContourTreeDepthImages pvbatch tests (see test_contour_tree_depth_images.py).

Run: xvfb-run -a pvbatch contour_tree_depth_images_case.py CASE WORKDIR
Prints PASSED when the case's checks hold; bad-input cases print what came out
(RAYSUITE_OUTPUT ...) so that the driver can check that nothing did.
"""
import json
import os
import subprocess
import sys

import numpy as np
import paraview.simple as pvs
from paraview import servermanager as sm
from vtkmodules.util.numpy_support import vtk_to_numpy

import raysuite_testing as rt

CASE, WORK = sys.argv[1], sys.argv[2]
os.makedirs(WORK, exist_ok=True)
pvs.LoadPlugin(rt.plugin_path("RaySuiteContourTreeDepthImages"), remote=False, ns=globals())
# The plugin's proxies (ContourTreeSegmentation, LDIReader, LDIExplorer) are now globals.
# noqa: F821 below.


def jet(n, seed=1, name=None):
    path = os.path.join(WORK, name or "jet%d_%d.vti" % (n, seed))
    if not os.path.isfile(path):
        subprocess.run([rt.SYSTEM_PYTHON, os.path.join(rt.SOURCE_DIR, "Data", "generate_volume.py"),
                        "--size", str(n), "--seed", str(seed), "--output", path], check=True,
                       stdout=subprocess.DEVNULL)
    return path


def image_source(script):
    """A Programmable Source making image data with numpy (script sets `values`, `dims`)."""
    src = pvs.ProgrammableSource(OutputDataSetType="vtkImageData")
    src.Script = """
import numpy as np
from vtkmodules.util.numpy_support import numpy_to_vtk
%s
out = self.GetImageDataOutput()
out.SetDimensions(*dims)
a = numpy_to_vtk(np.ascontiguousarray(values.reshape(-1, comps)), deep=True)
a.SetName("f")
out.GetPointData().SetScalars(a)
""" % script
    src.ScriptRequestInformation = """
from vtkmodules.vtkCommonExecutionModel import vtkStreamingDemandDrivenPipeline as sddp
%s
self.GetOutputInformation(0).Set(sddp.WHOLE_EXTENT(), 0, dims[0] - 1, 0, dims[1] - 1, 0, dims[2] - 1)
""" % script.split("\n")[0]
    return src


def arrays(data):
    pd = data.GetPointData()
    return {pd.GetArrayName(i): vtk_to_numpy(pd.GetArray(i)) for i in range(pd.GetNumberOfArrays())}


def table(t):
    return {t.GetColumnName(i): vtk_to_numpy(t.GetColumn(i)) for i in range(t.GetNumberOfColumns())}


def segmentation_case():
    reader = pvs.OpenDataFile(jet(40))
    seg = ContourTreeSegmentation(Input=reader, MaximumBranches=32)
    seg.UpdatePipeline()
    image, branches, tree = sm.Fetch(seg, idx=0), sm.Fetch(seg, idx=1), sm.Fetch(seg, idx=2)
    a, b = arrays(image), table(branches)
    n = image.GetNumberOfPoints()
    rt.check(a["BranchId"].dtype == np.uint8, "32 kept branches fit one byte: %s" % a["BranchId"].dtype)
    kept = set(np.unique(a["BranchId"]))
    rt.check(len(kept) <= 32, "at most 32 branches kept, %d used" % len(kept))
    rt.check(kept <= set(b["BranchId"][b["Kept"] == 1]), "every vertex carries a kept branch")
    counts = np.bincount(a["UnsimplifiedBranchId"].astype(np.int64), minlength=len(b["BranchId"]))
    rt.check(np.array_equal(counts, b["Volume"]), "branch volumes are vertex counts")
    rt.check(counts.sum() == n, "every vertex in one branch")
    rt.check(np.all(b["SimplifiedBranchId"][a["UnsimplifiedBranchId"]] == a["BranchId"]),
             "simplified = nearest kept ancestor of the unsimplified branch")
    rt.check(tree.GetNumberOfPoints() == tree.GetNumberOfCells() - tree.GetNumberOfPoints() + 1,
             "a tree: one superarc less than critical points")
    rt.check(np.all(np.diff(b["Persistence"][1:]) <= 0), "ids by decreasing persistence")
    # The command-line core gives the same tree on the same values.
    raw = os.path.join(WORK, "jet40.raw")
    scal = vtk_to_numpy(image.GetPointData().GetArray("scalar")).astype(np.float32)
    scal.tofile(raw)
    out = os.path.join(WORK, "jet40.json")
    tool = os.path.join(os.path.dirname(rt.PLUGIN_DIR), "..", "..", "bin", "raysuite_contour_tree")
    subprocess.run([os.path.normpath(tool), "--dims", "40", "40", "40", raw, out], check=True)
    cli = json.load(open(out))
    rt.check(cli["branch_count"] == len(b["BranchId"]), "filter and core agree on the branch count")
    pairs = sorted(zip(b["SaddleVertex"][1:].tolist(), b["ExtremumVertex"][1:].tolist()))
    rt.check(pairs == sorted(map(tuple, cli["branches"])), "filter and core agree on the persistence pairs")
    # Thresholds: relative to the range, or absolute.
    lo, hi = scal.min(), scal.max()
    seg.MaximumBranches = 0
    seg.PersistenceThresholdMode = "Relative to Range"
    seg.PersistenceThreshold = 0.1
    seg.UpdatePipeline()
    t = table(sm.Fetch(seg, idx=1))
    kept = t["Kept"] == 1
    rt.check(np.all(t["Persistence"][kept][1:] >= 0.1 * (hi - lo) - 1e-9), "relative threshold")
    rt.check(np.all(kept[t["Persistence"] >= 0.1 * (hi - lo)][1:] | (t["Kept"][t["Parent"][t["Persistence"] >= 0.1 * (hi - lo)][1:]] == 0)),
             "every branch above the threshold kept unless its parent went")
    seg.PersistenceThresholdMode = "Absolute"
    seg.PersistenceThreshold = 0.1 * (hi - lo)
    seg.UpdatePipeline()
    rt.check(np.array_equal(table(sm.Fetch(seg, idx=1))["Kept"], t["Kept"]), "absolute = relative x range")
    seg.PersistenceThreshold = 0
    seg.SortBy = "Volume"
    seg.MaximumBranches = 8
    seg.UpdatePipeline()
    t = table(sm.Fetch(seg, idx=1))
    chosen = np.argsort(-t["SubtreeVolume"][1:], kind="stable")[:7] + 1
    rt.check(set(np.flatnonzero(t["Kept"] == 1)) <= set(chosen) | {0}, "volume order")


def many_branches_case():
    src = image_source("dims = (80, 80, 80); comps = 1\nvalues = np.random.default_rng(5).random(80 ** 3).astype(np.float32)")
    seg = ContourTreeSegmentation(Input=src, Scalars=["POINTS", "f"], MaximumBranches=0)
    seg.UpdatePipeline()
    a, b = arrays(sm.Fetch(seg, idx=0)), table(sm.Fetch(seg, idx=1))
    rt.check(len(b["BranchId"]) > 65536, "noise: %d branches" % len(b["BranchId"]))
    rt.check(a["BranchId"].dtype == np.uint32, "more than 65536 branches widen the ids: %s" % a["BranchId"].dtype)
    rt.check(a["BranchId"].max() > 65535, "ids above 65535 stored")


def bundle_case():
    reader = pvs.OpenDataFile(jet(48))
    seg = ContourTreeSegmentation(Input=reader, MaximumBranches=64)
    bundle = os.path.join(WORK, "jet48.ctdi")
    pvs.SaveData(bundle, proxy=seg, Resolution=[320, 180], CameraMode="Orbit", OrbitCameras=3,
                 CameraPosition=[0, -4, 1], CameraFocalPoint=[0, 0, 1], CameraViewUp=[0, 0, 1])
    rt.check(os.path.isfile(bundle), "bundle written")
    csv = open(os.path.join(WORK, "data.csv")).read().splitlines()
    rt.check(len(csv) == 4 and csv[0].startswith("time,"), "Cinema index with 3 views: %s" % csv)
    ldi = pvs.OpenDataFile(bundle)
    rt.check(ldi.GetXMLName() == "LDIReader", "the .ctdi extension opens with the LDI Reader")
    ldi.UpdatePipelineInformation()
    rt.check(ldi.GetProperty("NumberOfViews").GetElement(0) == 3, "3 views")
    ldi.ViewIndex = 2
    ldi.UpdatePipeline()
    img = sm.Fetch(ldi)
    a = arrays(img)
    fd = img.GetFieldData()
    rt.check(img.GetDimensions()[:2] == (320, 180), "view size")
    rt.check(a["FragmentCount"].sum() == fd.GetArray("FragmentDepth").GetNumberOfTuples(), "counts add up")
    rt.check(fd.GetArray("LdiBranchId").GetNumberOfTuples() <= 64, "at most 64 branches stored")
    rt.check(np.count_nonzero(a["FragmentCount"]) > 0.2 * 320 * 180, "the volume fills the view")
    e1 = LDIExplorer(Input=ldi, Opacity=0.6)
    e2 = LDIExplorer(Input=e1, SelectionMode="Most Persistent", SelectionCount=8,
                         Action="Simplify to Selected", PickPixel=[160, 90])
    e2.UpdatePipeline()
    one, two = sm.Fetch(e1), sm.Fetch(e2)
    n1 = one.GetFieldData().GetArray("FragmentDepth").GetNumberOfTuples()
    n2 = two.GetFieldData().GetArray("FragmentDepth").GetNumberOfTuples()
    rt.check(two.GetFieldData().GetArray("LdiBranchId").GetNumberOfTuples() <= 8, "simplified to 8 branches")
    rt.check(n2 < n1, "merged regions drop fragments: %d -> %d" % (n1, n2))
    rgba1, rgba2 = arrays(one)["RGBA"], arrays(two)["RGBA"]
    rt.check(rgba1.shape == (320 * 180, 4) and np.any(rgba1 != rgba2), "pictures differ")
    picked = table(sm.Fetch(e2, idx=1))
    rt.check(len(picked["Depth"]) == arrays(two)["FragmentCount"][90 * 320 + 160], "picked ray lists its fragments")
    rt.check(np.all(np.diff(picked["Depth"]) > 0), "front to back")
    # Corrupt copies are refused with a message, never read.
    data = open(bundle, "rb").read()
    for name, blob in (("truncated.ctdi", data[: len(data) // 2]), ("garbage.ctdi", b"\x89HDF\r\n" + bytes(4000))):
        path = os.path.join(WORK, name)
        open(path, "wb").write(blob)
        bad = LDIReader(FileName=path)
        bad.UpdatePipeline()
        rt.check(sm.Fetch(bad).GetNumberOfPoints() == 0, "%s gives no output" % name)


def time_series_case():
    files = [jet(24, seed, "series_%d.vti" % i) for i, seed in enumerate((1, 2, 3))]
    reader = pvs.OpenDataFile(files)
    seg = ContourTreeSegmentation(Input=reader, MaximumBranches=16)
    bundle = os.path.join(WORK, "series.ctdi")
    pvs.SaveData(bundle, proxy=seg, Resolution=[64, 48])
    ldi = LDIReader(FileName=bundle)
    ldi.UpdatePipelineInformation()
    rt.check(list(ldi.TimestepValues) == [0.0, 1.0, 2.0], "3 time steps: %s" % list(ldi.TimestepValues))
    depths = []
    for t in (0.0, 1.0, 2.0):
        ldi.UpdatePipeline(t)
        depths.append(sm.Fetch(ldi).GetFieldData().GetArray("FragmentDepth").GetNumberOfTuples())
    rt.check(len(set(depths)) > 1, "each step its own fragments: %s" % depths)
    # The in-situ style script: one bundle per time step.
    out = os.path.join(WORK, "per_step")
    subprocess.run(["pvbatch", os.path.join(rt.SOURCE_DIR, "Testing", "Demo", "ctdi_bundle_per_time_step.py"),
                    "--output", out, "--max-branches", "16", "--resolution", "64", "48"] + files, check=True)
    per_step = []
    for i in range(3):
        one = LDIReader(FileName=os.path.join(out, "step_%06d.ctdi" % i))
        one.UpdatePipeline()
        per_step.append(sm.Fetch(one).GetFieldData().GetArray("FragmentDepth").GetNumberOfTuples())
    rt.check(per_step == depths, "one bundle per step holds what the series bundle holds: %s vs %s" % (per_step, depths))


def bad_input(case):
    """Bad input: the filter/writer fails, nothing comes out."""
    if case == "bad_components":
        src = image_source("dims = (6, 5, 4); comps = 3\nvalues = np.ones((120, 3))")
        f = ContourTreeSegmentation(Input=src, Scalars=["POINTS", "f"])
    elif case == "bad_nan":
        src = image_source("dims = (6, 5, 4); comps = 1\nvalues = np.ones(120)\nvalues[[3, 7]] = np.nan")
        f = ContourTreeSegmentation(Input=src, Scalars=["POINTS", "f"])
    elif case == "bad_writer_input":
        src = image_source("dims = (6, 5, 4); comps = 1\nvalues = np.arange(120.0)")
        path = os.path.join(WORK, "not_segmented.ctdi")
        pvs.SaveData(path, proxy=src)
        print("RAYSUITE_OUTPUT file", int(os.path.exists(path)))
        return
    f.UpdatePipeline()
    out = sm.Fetch(f)
    print("RAYSUITE_OUTPUT points", out.GetNumberOfPoints(), "arrays", out.GetPointData().GetNumberOfArrays())


CASES = {"segmentation": segmentation_case, "many_branches": many_branches_case,
         "bundle": bundle_case, "time_series": time_series_case}
if CASE in CASES:
    CASES[CASE]()
else:
    bad_input(CASE)
print("PASSED")
rt.finish(0)
