"""Time to the first Fluid Surface image of 2M real particles (issue 23).

Usage: xvfb-run -a pvbatch fluid_surface_first_image_pipeline.py COPIES ROUTE [WIDTH HEIGHT]
COPIES copies of the real dam-break frame (dam_break_copies.py; 86: 2.10M
particles), positions only: no velocity, no smoothing length, as a user who
just opens a file has. Written once to
$RAYSUITE_BENCH_DATA/dam_break_copies_COPIES_positions.vtp by a separate
pvbatch process, so the measured process only reads it.
ROUTE 'filter': Anisotropic Kernels (its defaults: h estimated, kinds
classified, no velocity) shown as Fluid Surface; the split is the filter's
time, the first Render of its kernels (Show included: the representation's
copy of the kernels, the ray caster's scene build (Embree's BVH, the tile
lists; the plugin reports no time of its own for these) and the frame), and
the following frame's time. ROUTE 'representation': the reader shown as Fluid
Surface directly (the representation preprocesses inside the first Render).
WIDTH x HEIGHT: the view (default 960x540).
Prints RAYSUITE_METRICS: 'seconds' is the time to the first image from the
file already read (filter + first render); 'read_seconds' the reader's; the
peak memory added per particle (ru_maxrss growth, the reader's output
already in memory) over the filter and over the whole first image; the
filter's own steps (PreprocessingSeconds).
"""
import json
import math
import os
import resource
import subprocess
import sys
import time

import numpy as np
import paraview.simple as pvs

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
sys.path.insert(0, os.path.join(os.path.dirname(HERE), "Tools"))
from dam_break_copies import tiled_polydata, write_polydata  # noqa: E402
from render_timing import median_frame_seconds  # noqa: E402

PLUGIN = os.path.join(os.environ["RAYSUITE_PLUGIN_DIR"], "RaySuiteFluidSurface", "RaySuiteFluidSurface.so")


def peak_bytes():
    return resource.getrusage(resource.RUSAGE_SELF).ru_maxrss * 1024


def data_file(copies):
    folder = os.environ.get("RAYSUITE_BENCH_DATA", "/tmp")
    path = os.path.join(folder, "dam_break_copies_%d_positions.vtp" % copies)
    if not os.path.exists(path):
        os.makedirs(folder, exist_ok=True)
        subprocess.run([sys.executable if "pvbatch" in sys.executable else "pvbatch", os.path.abspath(__file__),
                        str(copies), "make"], check=True)
    return path


def fit_camera(view, bounds):
    """From above the front corner, the whole tiled set in the picture (its
    bounding sphere inside the view angle), set from the data's bounds: the
    representation has none before its first render."""
    lo, hi = np.array(bounds[0::2]), np.array(bounds[1::2])
    centre, radius = (lo + hi) / 2, np.linalg.norm(hi - lo) / 2
    direction = np.array([3.0, 4.0, 6.0]) / np.linalg.norm([3.0, 4.0, 6.0])
    distance = radius / math.sin(math.radians(view.CameraViewAngle) / 2)
    view.CameraFocalPoint = list(centre)
    view.CameraPosition = list(centre + distance * direction)
    view.CameraViewUp = [0.0, 1.0, 0.0]


def step_metrics(kernels):
    steps = kernels.GetClientSideObject().GetOutput().GetFieldData().GetArray("PreprocessingSeconds")
    return {"step_" + steps.GetComponentName(c).replace(" ", "_"): steps.GetComponent(0, c)
            for c in range(steps.GetNumberOfComponents())}


def main():
    copies, route = int(sys.argv[1]), sys.argv[2]
    if route == "make":
        write_polydata(tiled_polydata(copies), os.path.join(os.environ.get("RAYSUITE_BENCH_DATA", "/tmp"),
                                                            "dam_break_copies_%d_positions.vtp" % copies))
        return
    if route not in ("filter", "representation"):
        raise SystemExit("ROUTE must be 'filter' or 'representation', not %r" % route)
    size = [int(sys.argv[3]), int(sys.argv[4])] if len(sys.argv) > 4 else [960, 540]
    path = data_file(copies)
    pvs.LoadPlugin(PLUGIN, remote=False, ns=globals())
    start = time.perf_counter()
    reader = pvs.XMLPolyDataReader(FileName=[path])
    reader.UpdatePipeline()
    metrics = {"read_seconds": time.perf_counter() - start}
    n = reader.GetDataInformation().GetNumberOfPoints()
    view = pvs.CreateView("RenderView")
    view.ViewSize = size
    view.OrientationAxesVisibility = 0
    pvs.Render(view)  # untimed: the window and its context, as a GUI has them before the file opens
    before = peak_bytes()
    source = reader
    filter_seconds = 0.0
    if route == "filter":
        source = AnisotropicKernels(Input=reader, UseVelocity=0)  # noqa: F821 - from the plugin
        start = time.perf_counter()
        source.UpdatePipeline()
        filter_seconds = time.perf_counter() - start
        metrics.update(step_metrics(source))
        metrics["filter_peak_bytes_per_particle"] = (peak_bytes() - before) / n
    start = time.perf_counter()
    display = pvs.Show(source, view)
    display.SetRepresentationType("Fluid Surface")
    display.ColorArrayName = ["POINTS", ""]
    fit_camera(view, reader.GetDataInformation().GetBounds())
    pvs.Render(view)
    first_render = time.perf_counter() - start
    added = peak_bytes() - before
    next_frame = median_frame_seconds(view, 3)
    metrics.update({
        "seconds": filter_seconds + first_render, "particles": n,
        "filter_seconds": filter_seconds, "first_render_seconds": first_render,
        "next_frame_seconds": next_frame, "first_render_over_next_frame": first_render / next_frame,
        "first_render_setup_seconds": first_render - next_frame,  # what the first render does once
        "peak_bytes_per_particle": added / n,
    })
    pvs.SaveScreenshot(os.path.join(os.environ.get("RAYSUITE_BENCH_DATA", "/tmp"),
                                    "first_image_%d_%s.png" % (copies, route)), view, ImageResolution=size)
    print("RAYSUITE_METRICS " + json.dumps(metrics))


main()
