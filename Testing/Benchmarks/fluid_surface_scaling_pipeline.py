"""Whole-pipeline benchmark case: generated particles as a Fluid Surface.

Usage: xvfb-run -a pvbatch fluid_surface_scaling_pipeline.py COUNT [SEGMENT [frame]]
reads $RAYSUITE_BENCH_DATA/particles_COUNT.vtp (made by ./raysuite.sh bench)
and prints RAYSUITE_METRICS with: time to the first image (preprocessing,
scene build and one frame at 960x540), the median opaque frame at 960x540
and at 3840x2160 (also without ParaView's default FXAA), the median frame with 16 AO samples + shadows at 960x540,
and the peak memory the Fluid Surface added, per particle (ru_maxrss after
the first image minus before it). SEGMENT sets the Traversal Segment
(default: the representation's); "frame" stops after the 960x540 frame.
"""
import json
import os
import resource
import sys
import time

import paraview.simple as pvs

sys.path.insert(0, os.path.join(os.path.dirname(os.path.dirname(os.path.abspath(__file__))), "Tools"))
from render_timing import median_frame_seconds  # noqa: E402


def peak_bytes():
    return resource.getrusage(resource.RUSAGE_SELF).ru_maxrss * 1024


count = sys.argv[1]
segment = float(sys.argv[2]) if len(sys.argv) > 2 else None
frame_only = len(sys.argv) > 3 and sys.argv[3] == "frame"
pvs.LoadPlugin(os.path.join(os.environ["RAYSUITE_PLUGIN_DIR"], "RaySuiteFluidSurface", "RaySuiteFluidSurface.so"),
               remote=False, ns=globals())
reader = pvs.XMLPolyDataReader(FileName=[os.path.join(os.environ["RAYSUITE_BENCH_DATA"], "particles_%s.vtp" % count)])
reader.UpdatePipeline()
n = reader.GetDataInformation().GetNumberOfPoints()
view = pvs.CreateView("RenderView")
view.ViewSize = [960, 540]
view.OrientationAxesVisibility = 0
display = pvs.Show(reader, view)
display.SetRepresentationType("Fluid Surface")
display.ColorArrayName = ["POINTS", ""]
if segment is not None:
    display.TraversalSegment = segment
view.CameraPosition = [2.0, 1.5, 3.0]
view.CameraFocalPoint = [0.0, 0.0, 0.0]
view.CameraViewUp = [0.0, 1.0, 0.0]
view.ResetCamera(False)
before = peak_bytes()
start = time.perf_counter()
pvs.Render(view)
first_image = time.perf_counter() - start
added = peak_bytes() - before
opaque = median_frame_seconds(view)
if frame_only:
    print("RAYSUITE_METRICS " + json.dumps({"seconds": opaque, "particles": n}))
else:
    view.ViewSize = [3840, 2160]
    pvs.Render(view)  # untimed: the window's buffers grow
    opaque_4k = median_frame_seconds(view, 2)
    view.UseFXAA = 0  # ParaView's default full-screen FXAA pass, costly in Mesa's llvmpipe
    pvs.Render(view)
    opaque_4k_no_fxaa = median_frame_seconds(view, 2)
    view.UseFXAA = 1
    view.ViewSize = [960, 540]
    pvs.Render(view)
    display.AmbientOcclusionSamples = 16
    display.Shadows = 1
    effects = median_frame_seconds(view, 2)
    print("RAYSUITE_METRICS " + json.dumps({
        "seconds": opaque, "particles": n, "first_image_seconds": first_image,
        "frame_4k_seconds": opaque_4k, "frame_4k_no_fxaa_seconds": opaque_4k_no_fxaa,
        "ao16_shadows_seconds": effects,
        "peak_bytes_per_particle": added / n,
    }))
