"""Whole-pipeline benchmark case: time to the first image of a particle
frame, Fluid Surface against ParaView's own route (SPH Volume Interpolator
onto a grid, Contour, render).

Usage: xvfb-run -a pvbatch fluid_surface_vs_sph_pipeline.py ROUTE RESOLUTION [FRAME]
ROUTE 'fluid': the Fluid Surface representation (preprocessing included);
ROUTE 'sph': SPH Volume Interpolator (quintic kernel, spatial step = the
particle spacing 0.4 h, Shepard sum) on a RESOLUTION^3 bounded volume, then
Contour of the Shepard sum at half its maximum, shown as a surface;
ROUTE 'both': 'fluid', then 'sph' on the same frame in this process, each in
a view of its own (so each pays its own first render, as in a process of its
own; Fluid Surface goes first and pays whatever a process does once), and
also prints both times and 'ratio' = sph / fluid (issue 23's per-frame figure).
FRAME: 'dam_break' (default) or 'bunny', the real frames of Data/Particles/,
or SHAPE:COUNT, a frame of Data/generate_shapes.py (--seed 1), written once
to $RAYSUITE_BENCH_DATA/shape_SHAPE_COUNT.vtp before anything is timed.
Every route starts from the file already read and ends when the 960x540
frame is on screen. Prints RAYSUITE_METRICS; 'seconds' is the time to the
first image (of Fluid Surface for 'both').
"""
import json
import os
import sys
import time

import numpy as np
import paraview.simple as pvs
from vtkmodules.util.numpy_support import vtk_to_numpy

SOURCE = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
REAL_FRAMES = {"dam_break": "dam_break_frame_23_24389_particles.vtk", "bunny": "bunny_frame_14_7705_particles.vtk"}
DATA = os.environ.get("RAYSUITE_BENCH_DATA", ".")


def open_frame(frame):
    if frame in REAL_FRAMES:
        return pvs.LegacyVTKReader(FileNames=[os.path.join(SOURCE, "Data", "Particles", REAL_FRAMES[frame])])
    shape, count = frame.split(":")
    path = os.path.join(DATA, "shape_%s_%d.vtp" % (shape, int(count)))
    if not os.path.exists(path):
        sys.path.insert(0, os.path.join(SOURCE, "Data"))
        import generate_shapes
        os.makedirs(DATA, exist_ok=True)
        if generate_shapes.main(["--shape", shape, "--count", count, "--seed", "1", "--output", path + ".part"]):
            raise SystemExit("generate_shapes failed for %s" % frame)
        os.replace(path + ".part", path)
    return pvs.XMLPolyDataReader(FileName=[path])


def first_image(route, frame, resolution, png):
    """Seconds from the frame already read to its first 960x540 picture."""
    view = pvs.CreateView("RenderView")
    view.ViewSize = [960, 540]
    view.OrientationAxesVisibility = 0
    start = time.perf_counter()
    if route == "fluid":
        display = pvs.Show(frame, view)
        display.SetRepresentationType("Fluid Surface")
        display.ColorArrayName = ["POINTS", ""]
    else:
        # h as the Fluid Surface estimates it (not timed: the SPH route is given it).
        pause = time.perf_counter()
        hoods = ParticleNeighborhoods(Input=frame)  # noqa: F821 - from the plugin
        hoods.UpdatePipeline()
        h = vtk_to_numpy(pvs.servermanager.Fetch(hoods).GetPointData().GetArray("SmoothingLength"))
        pvs.Delete(hoods)
        start += time.perf_counter() - pause
        sph = pvs.SPHVolumeInterpolator(Input=frame, Source="Bounded Volume")
        sph.Source.Resolution = [resolution] * 3
        sph.Kernel = "SPHQuinticKernel"
        sph.Kernel.SpatialStep = 0.4 * float(np.median(h))
        sph.ComputeShepardSum = 1
        sph.UpdatePipeline()
        top = sph.PointData["Shepard Summation"].GetRange()[1]
        contour = pvs.Contour(Input=sph, ContourBy=["POINTS", "Shepard Summation"], Isosurfaces=[0.5 * top])
        display = pvs.Show(contour, view)
        display.ColorArrayName = ["POINTS", ""]
    view.CameraPosition = [3.0, 2.5, 6.0]
    view.CameraFocalPoint = [0.0, 1.0, 0.0]
    view.CameraViewUp = [0.0, 1.0, 0.0]
    view.ResetCamera(False)
    pvs.Render(view)
    seconds = time.perf_counter() - start
    pvs.SaveScreenshot(png, view, ImageResolution=[960, 540])
    return seconds


def main():
    route, resolution = sys.argv[1], int(sys.argv[2])
    frame_name = sys.argv[3] if len(sys.argv) > 3 else "dam_break"
    if route not in ("fluid", "sph", "both"):
        raise SystemExit("ROUTE must be fluid, sph or both, not %r" % route)
    pvs.LoadPlugin(os.path.join(os.environ["RAYSUITE_PLUGIN_DIR"], "RaySuiteFluidSurface", "RaySuiteFluidSurface.so"),
                   remote=False, ns=globals())
    frame = open_frame(frame_name)
    frame.UpdatePipeline()
    tag = "" if frame_name == "dam_break" else "_" + frame_name.replace(":", "_")
    png = lambda r, res: os.path.join(DATA, "first_image_%s_%d%s.png" % (r, res, tag))  # noqa: E731
    metrics = {"resolution": resolution, "particles": frame.GetDataInformation().GetNumberOfPoints()}
    if route == "both":
        fluid = first_image("fluid", frame, 0, png("fluid", 0))
        sph = first_image("sph", frame, resolution, png("sph", resolution))
        metrics.update({"seconds": fluid, "fluid_seconds": fluid, "sph_seconds": sph, "ratio": sph / fluid})
    else:
        metrics["seconds"] = first_image(route, frame, resolution, png(route, resolution))
    print("RAYSUITE_METRICS " + json.dumps(metrics))


main()
