"""Whole-pipeline benchmark case: time to the first image of the dam break,
Fluid Surface against ParaView's own route (SPH Volume Interpolator onto a
grid, Contour, render).

Usage: xvfb-run -a pvbatch fluid_surface_vs_sph_pipeline.py ROUTE RESOLUTION
ROUTE 'fluid': the Fluid Surface representation (preprocessing included);
ROUTE 'sph': SPH Volume Interpolator (quintic kernel, spatial step = the
particle spacing 0.4 h, Shepard sum) on a RESOLUTION^3 bounded volume, then
Contour of the Shepard sum at half its maximum, shown as a surface.
Both start from the file already read and end when the 960x540 frame is on
screen. Prints RAYSUITE_METRICS; 'seconds' is the time to the first image.
"""
import json
import os
import sys
import time

import numpy as np
import paraview.simple as pvs
from vtkmodules.util.numpy_support import vtk_to_numpy

SOURCE = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
route, resolution = sys.argv[1], int(sys.argv[2])
pvs.LoadPlugin(os.path.join(os.environ["RAYSUITE_PLUGIN_DIR"], "RaySuiteFluidSurface", "RaySuiteFluidSurface.so"),
               remote=False, ns=globals())
frame = pvs.LegacyVTKReader(FileNames=[os.path.join(SOURCE, "Data", "Particles", "dam_break_frame_23_24389_particles.vtk")])
frame.UpdatePipeline()
view = pvs.CreateView("RenderView")
view.ViewSize = [960, 540]
view.OrientationAxesVisibility = 0
metrics = {"resolution": resolution}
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
metrics["seconds"] = time.perf_counter() - start
pvs.SaveScreenshot(os.path.join(os.environ.get("RAYSUITE_BENCH_DATA", "."), "first_image_%s_%d.png" % (route, resolution)),
                   view, ImageResolution=[960, 540])
print("RAYSUITE_METRICS " + json.dumps(metrics))
