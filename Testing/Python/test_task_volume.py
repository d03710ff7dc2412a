"""Task Volume in a builtin pvbatch session, next to ParaView's own volume rendering.

Run: xvfb-run -a pvbatch test_task_volume.py
"""
import json
import os
import sys

import numpy as np
import paraview.simple as pvs

import raysuite_testing as rt

sys.path.insert(0, os.path.join(rt.SOURCE_DIR, "Testing", "Tools"))
import compare_images  # noqa: E402


def counters(display):
    display.SMProxy.UpdatePropertyInformation()
    return dict(zip(["blocks_visible", "blocks_empty", "render_tasks", "cancelled", "samples", "gradients",
                     "composites"], display.GetProperty("FrameCounters")))


# Measured: RMSE 1.34, 0.0025% of pixels off by more than 24 (the two
# mappers sample differently); ParaView's picture 10% darker, mirrored,
# background only, shifted or flat fails it.
AGAINST_PARAVIEW = dict(rmse_tol=4.0, pixel_tol=24, max_bad_fraction=0.01)


# A screenshot twice the view's size (rendered in tiles) against the same
# view rendered at that size: measured RMSE 0.12, largest difference 1.
MAGNIFIED_TOLERANCE = dict(rmse_tol=0.5, pixel_tol=4, max_bad_fraction=0.001)


def check_magnified_screenshot(view):
    """ParaView renders a screenshot larger than the view in tiles (a shifted
    window per tile): the picture must equal the view rendered at that size."""
    direct_png = os.path.join(rt.WORK_DIR, "task_volume_direct.png")
    pvs.SaveScreenshot(direct_png, view, ImageResolution=[400, 300])
    view.ViewSize = [200, 150]
    magnified = os.path.join(rt.WORK_DIR, "task_volume_magnified.png")
    pvs.SaveScreenshot(magnified, view, ImageResolution=[400, 300])
    view.ViewSize = [400, 300]
    result = compare_images.compare(magnified, direct_png, **MAGNIFIED_TOLERANCE)
    print("screenshot at twice the view's size vs the view at that size:", result.message)
    rt.check(result.passed, "a magnified screenshot differs (each tile the middle of the picture?): %s"
             % result.message)
    compare_images.assert_rejects_wrong_pictures(direct_png, **MAGNIFIED_TOLERANCE)


def main():
    os.makedirs(rt.WORK_DIR, exist_ok=True)
    pvs.LoadPlugin(rt.plugin_path("RaySuiteTaskVolume"), remote=False, ns=globals())
    wavelet = pvs.Wavelet(WholeExtent=[-32, 32, -32, 32, -32, 32])
    view = pvs.CreateView("RenderView")
    view.ViewSize = [400, 300]
    view.OrientationAxesVisibility = 0
    display = pvs.Show(wavelet, view)
    display.SetRepresentationType("Volume")
    pvs.ColorBy(display, ("POINTS", "RTData"))
    display.RescaleTransferFunctionToDataRange(True, False)
    view.CameraPosition, view.CameraFocalPoint, view.CameraViewUp = [120, -95, 70], [0, 0, 0], [0, 0, 1]
    ours, theirs = (os.path.join(rt.WORK_DIR, n) for n in ("task_volume.png", "paraview_volume.png"))
    pvs.SaveScreenshot(theirs, view)
    display.SetRepresentationType("Task Volume")
    display.BlockSize = 16
    display.TileSize = 32
    pvs.SaveScreenshot(ours, view)
    c = counters(display)
    result = compare_images.compare(ours, theirs, **AGAINST_PARAVIEW)
    print("Task Volume vs ParaView's volume mapper:", result.message, c)
    rt.check(result.passed, "Task Volume differs from ParaView's Volume representation: %s" % result.message)
    compare_images.assert_rejects_wrong_pictures(theirs, **AGAINST_PARAVIEW)
    rt.check(c["render_tasks"] > 0 and c["samples"] > 0 and c["composites"] > 0, "work done: %s" % c)
    rt.check(c["gradients"] == 0, "shading off: no gradients (%s)" % c)

    # Shading on: gradients, and a different picture.
    display.Shade = 1
    pvs.Render(view)
    shaded = counters(display)
    rt.check(shaded["gradients"] > 0, "shading on computes gradients: %s" % shaded)
    display.Shade = 0
    check_magnified_screenshot(view)

    # A transfer function transparent below 80% of the range: the
    # blocks holding only such values are never rendered.
    opacity = pvs.GetOpacityTransferFunction("RTData")
    lo, hi = wavelet.PointData["RTData"].GetRange()
    mid = lo + 0.8 * (hi - lo)  # only the core of the wavelet stays visible
    opacity.Points = [lo, 0, 0.5, 0, mid, 0, 0.5, 0, hi, 1, 0.5, 0]
    pvs.Render(view)
    half = counters(display)
    rt.check(half["blocks_empty"] > 0, "transparent range skips blocks: %s" % half)
    rt.check(half["render_tasks"] < c["render_tasks"], "fewer render tasks: %s vs %s" % (half, c))

    # Opaque everywhere: the front blocks hide the rest, tasks are cancelled.
    opacity.Points = [lo, 1, 0.5, 0, hi, 1, 0.5, 0]
    display.ScalarOpacityUnitDistance = 0.05
    trace = os.path.join(rt.WORK_DIR, "task_trace.json")
    display.TraceFile = trace
    pvs.Render(view)
    opaque = counters(display)
    rt.check(opaque["cancelled"] > 0, "opaque front blocks cancel those behind: %s" % opaque)
    events = json.load(open(trace))["traceEvents"]
    rt.check(sum(e["cat"] == "render" for e in events) == opaque["render_tasks"], "the trace lists every render task")
    pvs.SaveScreenshot(os.path.join(rt.WORK_DIR, "task_volume_opaque.png"), view)
    image = compare_images.load_png(os.path.join(rt.WORK_DIR, "task_volume_opaque.png"))
    rt.check(compare_images.image_stats(image)["foreground_fraction"] > 0.2, "the opaque volume shows")
    rt.finish_views()


rt.run_test(main)
