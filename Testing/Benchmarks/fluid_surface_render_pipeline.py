"""Whole-pipeline benchmark case: the dam break as a Fluid Surface at 960x540.

Usage: xvfb-run -a pvbatch fluid_surface_render_pipeline.py STEP BISECTIONS CULLING OFFSET [AO_SAMPLES [SEGMENT [FXAA]]]
Prints RAYSUITE_METRICS with the median frame time of 3 renders (after one
untimed render that preprocesses), the colour RMSE (0-255) against a
converged reference (step 0.0125 h, 16 bisection steps, no culling, the
whole ray gathered at once; rendered once into
$RAYSUITE_BENCH_DATA, with ParaView's default FXAA), the depth RMSE (in average h, over pixels that hit in
both) and the fraction of pixels whose hit/miss differs.
"""
import json
import os
import sys

import numpy as np
import paraview.simple as pvs
from vtkmodules.util.numpy_support import vtk_to_numpy
from vtkmodules.vtkRenderingCore import vtkWindowToImageFilter

SOURCE = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
sys.path.insert(0, os.path.join(SOURCE, "Testing", "Tools"))
import compare_images  # noqa: E402
from render_timing import median_frame_seconds  # noqa: E402

SIZE = [960, 540]


def render(step, bisections, culling, offset, png, ao=0, segment=4.0, fxaa=1):
    view = pvs.CreateView("RenderView")
    view.UseFXAA = fxaa  # ParaView's default is on: a full-screen pass, 16 ms here in Mesa's llvmpipe
    view.ViewSize = SIZE
    view.OrientationAxesVisibility = 0
    view.UseColorPaletteForBackground = 0
    view.Background = [1, 1, 1]
    display = pvs.Show(frame, view)
    display.SetRepresentationType("Fluid Surface")
    display.ColorArrayName = ["POINTS", ""]
    display.DiffuseColor = [0.3, 0.55, 0.9]
    display.SamplingStep = step
    display.BisectionSteps = bisections
    display.OffsetCulling = culling
    display.CullingOffset = offset
    display.AmbientOcclusionSamples = ao
    display.TraversalSegment = segment
    view.CameraPosition = [3.0, 2.5, 6.0]
    view.CameraFocalPoint = [0.0, 1.0, 0.0]
    view.CameraViewUp = [0.0, 1.0, 0.0]
    view.ResetCamera(False)
    pvs.Render(view)  # preprocessing and scene build
    seconds = median_frame_seconds(view, 3)
    pvs.SaveScreenshot(png, view, ImageResolution=SIZE)
    np.save(png + ".depth.npy", eye_depth(view))
    pvs.Delete(view)
    return seconds


def eye_depth(view):
    """Distance along the view direction of what each pixel shows (inf: background)."""
    pvs.Render(view)
    grab = vtkWindowToImageFilter()
    grab.SetInput(view.GetRenderWindow())
    grab.SetInputBufferTypeToZBuffer()
    grab.ReadFrontBufferOff()
    grab.Update()
    dims = grab.GetOutput().GetDimensions()
    d = vtk_to_numpy(grab.GetOutput().GetPointData().GetScalars()).reshape(dims[1], dims[0]).astype(float)
    near, far = view.GetActiveCamera().GetClippingRange()
    z = 2.0 * d - 1.0
    eye = 2.0 * near * far / (far + near - z * (far - near))
    eye[d >= 1.0] = np.inf
    return eye


step, bisections, culling, offset = float(sys.argv[1]), int(sys.argv[2]), int(sys.argv[3]), float(sys.argv[4])
ao = int(sys.argv[5]) if len(sys.argv) > 5 else 0
segment = float(sys.argv[6]) if len(sys.argv) > 6 else 4.0
fxaa = int(sys.argv[7]) if len(sys.argv) > 7 else 1
pvs.LoadPlugin(os.path.join(os.environ["RAYSUITE_PLUGIN_DIR"], "RaySuiteFluidSurface", "RaySuiteFluidSurface.so"),
               remote=False, ns=globals())
frame = pvs.LegacyVTKReader(FileNames=[os.path.join(SOURCE, "Data", "Particles", "dam_break_frame_23_24389_particles.vtk")])
# The average smoothing length, the unit of the step, the offset and the depth error.
kernels = AnisotropicKernels(Input=frame)  # noqa: F821 - from the plugin
kernels.UpdatePipeline()
h = vtk_to_numpy(pvs.servermanager.Fetch(kernels).GetPointData().GetArray("SmoothingLength"))
AVERAGE_H = float(np.mean(h[np.isfinite(h)]))
work = os.environ.get("RAYSUITE_BENCH_DATA", ".")
reference = os.path.join(work, "fluid_surface_reference.png")
if not os.path.exists(reference + ".depth.npy"):  # (references without depth are stale)
    render(0.0125, 16, 0, 0.5, reference, 0, 0.0)  # the thesis' whole-ray traversal
png = os.path.join(work, "fluid_surface_%g_%d_%d_%g_%d_%g%s.png" % (step, bisections, culling, offset, ao, segment,
                                                                     "" if fxaa else "_nofxaa"))
seconds = render(step, bisections, culling, offset, png, ao, segment, fxaa)
a = compare_images.load_png(png).astype(float)
b = compare_images.load_png(reference).astype(float)
hit_a, hit_b = np.any(a < 250, axis=2), np.any(b < 250, axis=2)
za, zb = np.load(png + ".depth.npy"), np.load(reference + ".depth.npy")
both = np.isfinite(za) & np.isfinite(zb)
print("RAYSUITE_METRICS " + json.dumps({
    "seconds": seconds,
    "rmse": float(np.sqrt(np.mean((a - b) ** 2))),
    "depth_rmse_h": float(np.sqrt(np.mean((za[both] - zb[both]) ** 2)) / AVERAGE_H),
    "hit_miss_fraction": float(np.mean(hit_a != hit_b)),
}))
