"""Task Volume against ParaView's "Ray Cast Only" volume mapper: the same volume, transfer function and view.

Usage: xvfb-run -a pvbatch task_volume_vs_paraview_pipeline.py RENDERER N WIDTH HEIGHT [FRAMES [FXAA [TERMINATION]]]
RENDERER: task, paraview or reference; N: the wavelet is N^3 points. Renders
FRAMES frames (camera rotated 1 degree each, so every frame is a full render)
and prints RAYSUITE_METRICS with the median seconds per frame; the last frame is
saved as <renderer>_<N>.png in $RAYSUITE_BENCH_DATA (or the temporary folder).
"reference" is the common reference of both: Task Volume at a sample distance
of 1/8 voxel without early termination (converged); when its picture of the
same view is there, task and paraview also report their RMSE (of 255) against it.
FXAA 0 switches off ParaView's default full-screen anti-aliasing pass in the
view (the same cost for both renderers: a pass over every pixel in Mesa's
llvmpipe); such frames are saved as <renderer>_<N>_nofxaa.png. TERMINATION sets
Task Volume's early termination (default: the representation's).
"""
import json
import os
import statistics
import sys
import time

import paraview.simple as pvs

renderer, n, width, height = sys.argv[1], int(sys.argv[2]), int(sys.argv[3]), int(sys.argv[4])
frames = int(sys.argv[5]) if len(sys.argv) > 5 else 5
fxaa = int(sys.argv[6]) if len(sys.argv) > 6 else 1
termination = float(sys.argv[7]) if len(sys.argv) > 7 else None
folder = os.environ.get("RAYSUITE_PLUGIN_DIR", "")
pvs.LoadPlugin(os.path.join(folder, "RaySuiteTaskVolume", "RaySuiteTaskVolume.so"), remote=False, ns=globals())
h = n // 2
wavelet = pvs.Wavelet(WholeExtent=[-h, n - 1 - h] * 3)
view = pvs.CreateView("RenderView")
view.ViewSize = [width, height]
view.OrientationAxesVisibility = 0
view.UseFXAA = fxaa
display = pvs.Show(wavelet, view)
display.SetRepresentationType("Volume")
pvs.ColorBy(display, ("POINTS", "RTData"))
display.RescaleTransferFunctionToDataRange(True, False)
if renderer == "paraview":
    display.VolumeRenderingMode = "Ray Cast Only"
else:
    display.SetRepresentationType("Task Volume")
if renderer == "reference":
    display.TaskSampleDistance = 0.125
    display.EarlyTermination = 1.0
elif renderer == "task" and termination is not None:
    display.EarlyTermination = termination
spacing = 1.0
display.ScalarOpacityUnitDistance = 4.0 * spacing
view.CameraPosition, view.CameraFocalPoint, view.CameraViewUp = [1.9 * n, -1.5 * n, 1.1 * n], [0, 0, 0], [0, 0, 1]
pvs.Render(view)  # first frame: data upload and set-up, not measured
times = []
for i in range(frames):
    pvs.GetActiveCamera().Azimuth(1.0)
    start = time.perf_counter()
    pvs.Render(view)
    times.append(time.perf_counter() - start)
import tempfile  # noqa: E402
folder = os.environ.get("RAYSUITE_BENCH_DATA", tempfile.gettempdir())
picture = os.path.join(folder, "%s_%d%s.png")
suffix = "" if fxaa else "_nofxaa"
pvs.SaveScreenshot(picture % (renderer, n, suffix), view)
metrics = {"seconds": statistics.median(times), "min_seconds": min(times)}
reference = picture % ("reference", n, suffix)
if renderer != "reference" and os.path.exists(reference):
    sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "Tools"))
    import numpy as np  # noqa: E402
    from compare_images import load_png  # noqa: E402
    a, b = load_png(picture % (renderer, n, suffix)), load_png(reference)
    metrics["rmse_vs_reference"] = float(np.sqrt(np.mean((a.astype(float) - b.astype(float)) ** 2)))
print("RAYSUITE_METRICS " + json.dumps(metrics))
for v in list(pvs.GetViews()):
    pvs.Delete(v)
