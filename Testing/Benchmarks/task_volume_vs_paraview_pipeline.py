"""Task Volume against ParaView's "Ray Cast Only" volume mapper: the same volume, transfer function and view.

Usage: xvfb-run -a pvbatch task_volume_vs_paraview_pipeline.py RENDERER N WIDTH HEIGHT [FRAMES [FXAA [TERMINATION]]]
RENDERER: plain, task, task_noleap (Task Volume without space leaping inside
blocks: RAYSUITE_TASK_VOLUME_SPACE_LEAPING=0), paraview or reference; N: the
wavelet is N^3 points, or head:X,Y,Z the head phantom of Data/generate_volume.py
(--scene head --seed 1, uint8, X x Y x Z voxels; generated once into
$RAYSUITE_BENCH_DATA), a sparse scan's proxy, with issue 23's transfer
function: opacity zero over the lower third of the range, ramping to 1 over
the rest (ParaView's default colour map and unit distance). Task Volume
frames also report the mapper's frame breakdown (RAYSUITE_TASK_VOLUME_TIMES:
input, table, render, convert, quad seconds, medians over the frames) and
the frame's samples. Renders
FRAMES frames (camera rotated 1 degree each, so every frame is a full render)
and prints RAYSUITE_METRICS with the median seconds per frame; the last frame is
saved as <renderer>_<N>.png in $RAYSUITE_BENCH_DATA (or the temporary folder).
"reference" is the common reference of both: Task Volume at a sample distance
of 1/8 voxel without early termination (converged); when its picture of the
same view is there, task and paraview also report their RMSE (of 255) against it.
"plain" is the independent reference of issue 22: the plain ray caster of
Testing/Core/TaskVolumePlainReference.h (written from the equations, double
precision, no blocks, tiles or early termination; run by the command
raysuite_task_volume_plain_render of the build) at a sample distance of 1/4
voxel with ParaView's colour and opacity functions sampled at 4096 entries,
composited over the view's background; task and paraview report
rmse_vs_plain against its picture. It renders once per scene (cached).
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

renderer, scene, width, height = sys.argv[1], sys.argv[2], int(sys.argv[3]), int(sys.argv[4])
frames = int(sys.argv[5]) if len(sys.argv) > 5 else 5
fxaa = int(sys.argv[6]) if len(sys.argv) > 6 else 1
termination = float(sys.argv[7]) if len(sys.argv) > 7 else None
import tempfile  # noqa: E402
data_folder = os.environ.get("RAYSUITE_BENCH_DATA", tempfile.gettempdir())
here = os.path.dirname(os.path.abspath(__file__))
times_file = None
if renderer == "task_noleap":
    os.environ["RAYSUITE_TASK_VOLUME_SPACE_LEAPING"] = "0"  # read by the mapper at its first frame
if renderer in ("task", "task_noleap"):
    times_file = os.path.join(data_folder, "task_volume_times_%d.jsonl" % os.getpid())
    os.environ["RAYSUITE_TASK_VOLUME_TIMES"] = times_file
folder = os.environ.get("RAYSUITE_PLUGIN_DIR", "")
pvs.LoadPlugin(os.path.join(folder, "RaySuiteTaskVolume", "RaySuiteTaskVolume.so"), remote=False, ns=globals())
head = scene.startswith("head:")
if head:
    dims = [int(v) for v in scene[5:].split(",")]
    n = max(dims)
    name = "head%dx%dx%d" % tuple(dims)
    path = os.path.join(data_folder, name + ".vti")
    if not os.path.exists(path):
        import subprocess  # noqa: E402
        subprocess.run(["/usr/bin/python3", os.path.join(here, "..", "..", "Data", "generate_volume.py"), "--scene",
                        "head", "--dims", *map(str, dims), "--seed", "1", "--type", "uint8", "--output",
                        path + ".new.vti"], check=True, stdout=subprocess.DEVNULL)
        os.replace(path + ".new.vti", path)
    source = pvs.XMLImageDataReader(FileName=[path])
    array = "scalar"
else:
    n = int(scene)
    name = "%d" % n
    h = n // 2
    source = pvs.Wavelet(WholeExtent=[-h, n - 1 - h] * 3)
    array = "RTData"
view = pvs.CreateView("RenderView")
view.ViewSize = [width, height]
view.OrientationAxesVisibility = 0
view.UseFXAA = fxaa
display = pvs.Show(source, view)
display.SetRepresentationType("Volume")
pvs.ColorBy(display, ("POINTS", array))
display.RescaleTransferFunctionToDataRange(True, False)
if renderer == "paraview":
    display.VolumeRenderingMode = "Ray Cast Only"
else:
    display.SetRepresentationType("Task Volume")
if renderer == "reference":
    display.SampleDistance = 0.125
    display.EarlyTermination = 1.0
elif renderer.startswith("task") and termination is not None:
    display.EarlyTermination = termination
if head:
    # Issue 23's transfer function: transparent over the lower third of the
    # range, opacity ramping to 1 over the rest.
    low, high = display.LookupTable.RGBPoints[0], display.LookupTable.RGBPoints[-4]
    third = low + (high - low) / 3.0
    display.ScalarOpacityFunction.Points = [low, 0.0, 0.5, 0.0, third, 0.0, 0.5, 0.0, high, 1.0, 0.5, 0.0]
    centre = [0.5 * (d - 1) for d in dims]
    view.CameraFocalPoint = centre
    view.CameraPosition = [centre[0] + 1.6 * n, centre[1] + 1.9 * n, centre[2] + 0.9 * n]
    view.CameraViewUp = [0, 0, 1]
    # ParaView's default view of new data: the camera reset to the volume's
    # bounding sphere along this direction (what ParaView's first render does
    # anyway: the head 52% of the picture's height, 11% of its pixels).
    pvs.ResetCamera(view)
else:
    spacing = 1.0
    display.ScalarOpacityUnitDistance = 4.0 * spacing
    view.CameraPosition, view.CameraFocalPoint, view.CameraViewUp = [1.9 * n, -1.5 * n, 1.1 * n], [0, 0, 0], [0, 0, 1]
picture = os.path.join(data_folder, "%s_%s%s.png")
suffix = "" if fxaa else "_nofxaa"
sys.path.insert(0, os.path.join(here, "..", "Tools"))
import numpy as np  # noqa: E402
from compare_images import load_png, write_png  # noqa: E402


def plain_scene_text():
    """The scene for raysuite_task_volume_plain_render: grid, camera, transfer function."""
    image = pvs.servermanager.Fetch(source)
    ext, origin, spacing = image.GetExtent(), image.GetOrigin(), image.GetSpacing()
    lut = display.LookupTable.GetClientSideObject()
    opacity = display.ScalarOpacityFunction.GetClientSideObject()
    low, high = lut.GetRange()
    entries = 4096
    rows = []
    for i in range(entries):
        x = low + (high - low) * i / (entries - 1)
        rgb = [0.0, 0.0, 0.0]
        lut.GetColor(x, rgb)
        rows.append("%.9g %.9g %.9g %.9g" % (tuple(rgb) + (opacity.GetValue(x),)))
    lines = ["dims %d %d %d" % tuple(ext[2 * a + 1] - ext[2 * a] + 1 for a in range(3)),
             "origin %r %r %r" % tuple(origin[a] + spacing[a] * ext[2 * a] for a in range(3)),
             "spacing %r %r %r" % tuple(spacing),
             "eye %r %r %r" % tuple(view.CameraPosition), "focus %r %r %r" % tuple(view.CameraFocalPoint),
             "up %r %r %r" % tuple(view.CameraViewUp), "angle %r" % view.CameraViewAngle,
             "parallel %d" % int(view.CameraParallelProjection), "scale %r" % view.CameraParallelScale,
             "size %d %d" % (width, height), "step 0.25", "threads %d" % (os.cpu_count() or 1),
             "tf %r %r %r %d" % (low, high, display.ScalarOpacityUnitDistance, entries)] + rows
    return "\n".join(lines) + "\n", image


def render_plain():
    """The plain reference's picture over the view's background (cached per scene)."""
    import subprocess  # noqa: E402
    from vtkmodules.util.numpy_support import vtk_to_numpy  # noqa: E402
    pvs.Render(view)  # ParaView's first render resets the camera: the others' start
    for _ in range(frames):
        pvs.GetActiveCamera().Azimuth(1.0)  # the camera the other renderers end at
    text, image = plain_scene_text()
    scene_path = os.path.join(data_folder, "plain_%s_%dx%d.txt" % (name, width, height))
    out_png = picture % ("plain", name, "")
    if os.path.exists(out_png) and os.path.exists(scene_path) and open(scene_path).read() == text:
        return {"cached": 1}
    volume_path = os.path.join(data_folder, "plain_%s.f32" % name)
    vtk_to_numpy(image.GetPointData().GetArray(array)).astype(np.float32).tofile(volume_path)
    rgba_path = os.path.join(data_folder, "plain_%s.rgba.f32" % name)
    with open(scene_path + ".new", "w") as f:
        f.write(text)
    tool = os.path.join(folder, "..", "..", "..", "bin", "raysuite_task_volume_plain_render")
    start = time.perf_counter()
    subprocess.run([tool, scene_path + ".new", volume_path, rgba_path], check=True)
    seconds = time.perf_counter() - start
    rgba = np.fromfile(rgba_path, np.float32).reshape(height, width, 4)[::-1]  # row 0 at the bottom
    background = np.asarray(view.Background, np.float64)
    rgb = rgba[..., :3] + (1.0 - rgba[..., 3:4]) * background
    write_png(out_png, np.clip(np.rint(rgb * 255.0), 0, 255).astype(np.uint8))
    os.replace(scene_path + ".new", scene_path)
    os.unlink(volume_path)
    os.unlink(rgba_path)
    return {"plain_seconds": seconds}


def rmse(a_png, b_png):
    a, b = load_png(a_png), load_png(b_png)
    return float(np.sqrt(np.mean((a.astype(float) - b.astype(float)) ** 2)))


view.UseColorPaletteForBackground = 0
view.Background = [0.32, 0.34, 0.43]


def timed_frames():
    """Median seconds per frame; the last frame saved, and scored against the references."""
    pvs.Render(view)  # first frame: data upload and set-up, not measured
    times = []
    for _ in range(frames):
        pvs.GetActiveCamera().Azimuth(1.0)
        start = time.perf_counter()
        pvs.Render(view)
        times.append(time.perf_counter() - start)
    pvs.SaveScreenshot(picture % (renderer, name, suffix), view)
    metrics = {"seconds": statistics.median(times), "min_seconds": min(times)}
    reference = picture % ("reference", name, suffix)
    if renderer != "reference" and os.path.exists(reference):
        metrics["rmse_vs_reference"] = rmse(picture % (renderer, name, suffix), reference)
    if os.path.exists(picture % ("plain", name, "")):
        metrics["rmse_vs_plain"] = rmse(picture % (renderer, name, suffix), picture % ("plain", name, ""))
    if times_file and os.path.exists(times_file):
        # The mapper's breakdown of the measured frames (the last `frames`
        # lines; the screenshot's frame is left out), and what ParaView spends
        # around it (view, FXAA, the window) as the rest of the frame.
        rows = [json.loads(line) for line in open(times_file)][1:1 + frames]
        os.unlink(times_file)
        for key in ("input", "table", "render", "convert", "quad", "frame"):
            metrics["mapper_%s_seconds" % key] = statistics.median(r[key] for r in rows)
        metrics["outside_mapper_seconds"] = statistics.median(t - r["frame"] for t, r in zip(times, rows))
        metrics["samples"] = statistics.median(r["samples"] for r in rows)
    return metrics


print("RAYSUITE_METRICS " + json.dumps(render_plain() if renderer == "plain" else timed_frames()))
for v in list(pvs.GetViews()):
    pvs.Delete(v)
