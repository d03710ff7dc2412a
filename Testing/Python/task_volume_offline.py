"""Offline Task Volume under pvbatch on as many ranks as it runs on: a brick
file of a wavelet read on demand while rendering, against the same wavelet
rendered from memory.

Run: [mpirun -np N] xvfb-run -a pvbatch task_volume_offline.py WORKDIR [write]
With "write" (one rank): writes WORKDIR/wavelet.tvb, renders it and the
wavelet in memory, checks they agree and saves WORKDIR/one.png; and bricks of
a wavelet with a +Inf and a NaN voxel follow the guide's recipe
(RescaleTransferFunction(*ValueRange), Render) as in memory. Without: reads
WORKDIR/wavelet.tvb on N ranks and checks the picture equals one.png.
"""
import json
import os
import sys

import numpy as np
import paraview.simple as pvs
from paraview import servermanager as sm

import raysuite_testing as rt
import task_volume_scene

sys.path.insert(0, os.path.join(rt.SOURCE_DIR, "Testing", "Tools"))
import compare_images  # noqa: E402

EXTENT = [-40, 40, -32, 32, -24, 24]


def view_of(source, view=None, array="RTData"):
    view = view or pvs.CreateView("RenderView")
    view.ViewSize = [320, 240]
    view.OrientationAxesVisibility = 0
    view.UseFXAA = 0
    view.UseColorPaletteForBackground = 0
    view.Background = [0.1, 0.1, 0.15]
    display = pvs.Show(source, view)
    display.SetRepresentationType("Task Volume")
    pvs.ColorBy(display, ("POINTS", array))
    display.BlockSize = 16
    display.TileSize = 32
    # ParaView's default is the cell length of the data shown: the preview's
    # cells are bricks. The volume's own spacing:
    display.ScalarOpacityUnitDistance = 1.0
    view.CameraPosition, view.CameraFocalPoint, view.CameraViewUp = [130, -110, 80], [0, 0, 0], [0, 0, 1]
    return view, display


# Offline against in memory and N ranks against 1. Measured: RMSE 0.22-0.29,
# largest difference 1 level;
# compare_images.wrong_pictures of the reference fail it (checked next to
# each comparison).
OFFLINE_TOLERANCE = dict(rmse_tol=1.0, pixel_tol=4, max_bad_fraction=0.002)


def check_matches_with_controls(picture, reference, what):
    result = compare_images.compare(picture, reference, **OFFLINE_TOLERANCE)
    print(what + ":", result.message)
    rt.check(result.passed, "%s: the pictures differ: %s" % (what, result.message))
    rejected = compare_images.assert_rejects_wrong_pictures(reference, **OFFLINE_TOLERANCE)
    print("negative controls rejected:", "; ".join("%s %s" % kv for kv in rejected.items()))


def check_as_in_memory(offline, memory_view, in_memory, what=""):
    """The offline picture equals memory_view's (saved to in_memory) and shows the volume."""
    pvs.SaveScreenshot(in_memory, memory_view)
    check_matches_with_controls(offline, in_memory, " ".join(filter(None, ["offline", what, "vs in memory"])))
    rt.check(compare_images.image_stats(compare_images.load_png(offline))["foreground_fraction"] > 0.2,
             "the volume shows")


# One +Inf voxel in the middle, one NaN a third in: the volume's finite range
# is RTData's without them.
_NON_FINITE_SCRIPT = """
import numpy as np
values = np.array(inputs[0].PointData["RTData"], dtype=np.float32)
values[len(values) // 2] = np.inf
values[len(values) // 3] = np.nan
output.PointData.append(values, "Spiky")
"""


def check_non_finite_voxels(work):
    """Bricks of a volume with a +Inf and a NaN voxel: the reader's range is
    finite, the two are counted, and the guide's recipe renders as memory."""
    wavelet = pvs.Wavelet(WholeExtent=EXTENT)
    spiky = pvs.ProgrammableFilter(Input=wavelet, Script=_NON_FINITE_SCRIPT)
    spiky.UpdatePipeline()
    from vtkmodules.util.numpy_support import vtk_to_numpy
    values = vtk_to_numpy(sm.Fetch(spiky).GetPointData().GetArray("Spiky"))
    finite = values[np.isfinite(values)]
    path = os.path.join(work, "spiky.tvb")
    pvs.SaveData(path, proxy=spiky, BrickSize=16, Scalars=["POINTS", "Spiky"])
    reader = TaskVolumeBrickReader(FileName=path)  # noqa: F821 - from the plugin
    reader.UpdatePipelineInformation()
    lo, hi = reader.ValueRange  # as the guide's recipe reads it
    count = reader.NonFiniteValues
    print("offline non-finite: value range", [lo, hi], "non-finite voxels", count)
    rt.check(np.isfinite([lo, hi]).all() and (lo, hi) == (float(finite.min()), float(finite.max())),
             "the file's range is the finite range %s: %s" % ([finite.min(), finite.max()], [lo, hi]))
    rt.check(count == 2, "the +Inf and the NaN voxel are counted: %s" % count)
    # The guide's recipe (Documentation/TaskVolume.md, Offline: Show,
    # ColorBy, RescaleTransferFunction(*ValueRange), Render); it aborted
    # pvbatch with an infinite range. The same transfer function in memory.
    view, _ = view_of(reader, array="Spiky")
    memory_view, _ = view_of(spiky, array="Spiky")
    lut, opacity = pvs.GetColorTransferFunction("Spiky"), pvs.GetOpacityTransferFunction("Spiky")
    lut.AutomaticRescaleRangeMode = "Never"
    lut.RescaleTransferFunction(*reader.ValueRange)
    opacity.RescaleTransferFunction(*reader.ValueRange)
    opacity.Points = [lo, 0, 0.5, 0, hi, 0.6, 0.5, 0]
    offline = os.path.join(work, "spiky_offline.png")
    pvs.SaveScreenshot(offline, view)
    check_as_in_memory(offline, memory_view, os.path.join(work, "spiky_in_memory.png"), "non-finite")


def main():
    work = sys.argv[1]
    write = len(sys.argv) > 2 and sys.argv[2] == "write"
    bricks = os.path.join(work, "wavelet.tvb")
    pvs.LoadPlugin(rt.plugin_path("RaySuiteTaskVolume"), remote=False, ns=globals())
    lut = pvs.GetColorTransferFunction("RTData")
    opacity = pvs.GetOpacityTransferFunction("RTData")
    if write:
        wavelet = pvs.Wavelet(WholeExtent=EXTENT)
        pvs.SaveData(bricks, proxy=wavelet, BrickSize=16, Scalars=["POINTS", "RTData"])
        rt.check(os.path.exists(bricks), "the brick file was written")
    reader = TaskVolumeBrickReader(FileName=bricks)  # noqa: F821 - from the plugin
    reader.UpdatePipelineInformation()
    lo, hi = reader.GetProperty("ValueRange")
    rt.check(hi > lo, "the file's value range: %s" % [lo, hi])
    view, display = view_of(reader)
    if write:
        memory_view, memory = view_of(pvs.FindSource("Wavelet1"))
    # The volume's own range (the preview's is narrower), kept from now on.
    lut.AutomaticRescaleRangeMode = "Never"
    lut.RescaleTransferFunction(lo, hi)
    opacity.RescaleTransferFunction(lo, hi)
    opacity.Points = [lo, 0, 0.5, 0, hi, 0.6, 0.5, 0]
    picture = os.path.join(work, "one.png" if write else "ranks.png")
    pvs.SaveScreenshot(picture, view)
    first = task_volume_scene.counters(display)
    pvs.Render(view)
    second = task_volume_scene.counters(display)
    print("offline first frame", first, "second", second)
    rt.check(first["bricks_read"] > 0 and first["bytes_read"] > 0, "bricks read on demand: %s" % first)
    # Bricks read once are kept. Opacity culling depends on which tasks win
    # the race to the front, so a brick skipped as hidden in the first frame
    # may be needed in the second: only those may be read then.
    hidden = first["blocks_visible"] - first["bricks_read"]
    rt.check(second["bricks_read"] <= hidden,
             "kept for the next frame: %s (%d bricks were never read in the first)" % (second, hidden))
    ranks = sm.vtkProcessModule.GetProcessModule().GetNumberOfLocalPartitions()
    if write:
        # The same volume in memory, the same picture.
        check_as_in_memory(picture, memory_view, os.path.join(work, "in_memory.png"))
        # A file that is not a brick file: an error, no output.
        bad = os.path.join(work, "not_bricks.tvb")
        with open(bad, "w") as f:
            f.write("not HDF5\n")
        broken = TaskVolumeBrickReader(FileName=bad)  # noqa: F821
        broken.UpdatePipeline()
        rt.check(broken.GetDataInformation().GetNumberOfPoints() == 0, "nothing read from a bad file")
        check_non_finite_voxels(work)
        # A vector array: refused, no file (bricks hold one value per voxel).
        vectors = pvs.Calculator(Input=pvs.FindSource("Wavelet1"), ResultArrayName="V", Function="RTData*iHat")
        path = os.path.join(work, "vectors.tvb")
        pvs.SaveData(path, proxy=vectors, Scalars=["POINTS", "V"])
        rt.check(not os.path.exists(path), "a 3-component array is not written as bricks of its component 0")
    else:
        rt.check(ranks > 1, "on several ranks")
        rt.check(first["bytes_sent"] > 0, "tiles went between the ranks: %s" % first)
        check_matches_with_controls(picture, os.path.join(work, "one.png"), "%d ranks vs 1 rank, offline" % ranks)
    json.dump({"ranks": ranks, "first": first}, open(os.path.join(work, "ranks%d.json" % ranks), "w"))


rt.run_test(main)
