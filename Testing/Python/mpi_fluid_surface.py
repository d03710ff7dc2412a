"""The Fluid Surface of particles split over the pvbatch ranks, as a picture.

Usage: [mpirun -np N] pvbatch mpi_fluid_surface.py INPUT OUTPUT.png COUNTERS.json
           [--opacity O] [--split slab|random|one|empty-first] [--offset D]
           [--camera outside|inside-domain|inside-fluid|droplet] [--droplet X Y Z]
           [--times T ...] [--drift D]
           [--ao N] [--shadows] [--secondary all-kernels|own-box|own-box-grid] [--frames N]
Each rank reads its piece (raysuite_testing.piece_source_script); the view
is rendered and composited by ParaView (IceT); rank 0 writes the picture,
its frame counters and every rank's (the RankCounters property), and with
--frames N the median wall time of N more renders of the same view.
"""
import argparse
import json
import statistics
import time

import paraview.simple as pvs

import raysuite_testing as rt

SIZE = [400, 240]
DROPLET = """
from vtkmodules.vtkCommonCore import vtkPoints
from vtkmodules.vtkCommonExecutionModel import vtkStreamingDemandDrivenPipeline as sddp
out = self.GetPolyDataOutput()
points = vtkPoints()
points.SetDataTypeToDouble()
x, y, z, wanted = %r, %r, %r, %r
if wanted and self.GetOutputInformation(0).Get(sddp.UPDATE_PIECE_NUMBER()) == 0:
    points.InsertNextPoint(x, y, z)
out.SetPoints(points)
"""
SECONDARY = {"all-kernels": 0, "own-box": 1, "own-box-grid": 2}  # Secondary Rays Over Ranks


def arguments():
    p = argparse.ArgumentParser()
    p.add_argument("source")
    p.add_argument("png")
    p.add_argument("counters")
    p.add_argument("--opacity", type=float, default=1.0)
    p.add_argument("--split", default="slab")
    p.add_argument("--offset", type=float, default=0.0)
    p.add_argument("--camera", default="outside", choices=["outside", "inside-domain", "inside-fluid", "droplet"])
    p.add_argument("--droplet", type=float, nargs=3, help="an isolated particle there (rank 0 holds it)")
    p.add_argument("--no-droplet", action="store_true", help="leave the droplet out (still strip the arrays)")
    p.add_argument("--ao", type=int, default=0, help="ambient occlusion samples")
    p.add_argument("--shadows", action="store_true", help="the light kit's shadows")
    p.add_argument("--secondary", default="all-kernels", choices=list(SECONDARY))
    p.add_argument("--frames", type=int, default=0, help="renders to time after the first")
    p.add_argument("--grid-cells", type=int, default=128, help="Occluder Grid Cells")
    p.add_argument("--sampling-step", type=float, default=0.1, help="Sampling Step (h_avg)")
    p.add_argument("--times", type=float, nargs="+", help="time steps to render in turn (a drifting series)")
    p.add_argument("--drift", type=float, default=0.3, help="x drift per unit of time with --times")
    return p.parse_args()


def main():
    a = arguments()
    pvs.LoadPlugin(rt.plugin_path("RaySuiteFluidSurface"), remote=False, ns=globals())
    pieces = pvs.ProgrammableSource(OutputDataSetType="vtkPolyData",
                                    Script=rt.piece_source_script(a.source, a.split, a.offset, a.drift))
    if a.times:
        pieces.ScriptRequestInformation = rt.TIME_STEPS_SCRIPT
    if a.droplet:
        # One point on the first piece, appended to each rank's particles
        # without their arrays (the droplet has none; an append keeps only
        # the arrays of its non-empty inputs, which differ by rank).
        droplet = pvs.ProgrammableSource(OutputDataSetType="vtkPolyData",
                                         Script=DROPLET % (tuple(a.droplet) + (not a.no_droplet,)))
        bare = pvs.PassArrays(Input=pieces, PointDataArrays=[], CellDataArrays=[], FieldDataArrays=[])
        pieces = pvs.AppendGeometry(Input=[bare, droplet])
    view = pvs.CreateView("RenderView")
    view.ViewSize = SIZE
    view.OrientationAxesVisibility = 0
    view.UseColorPaletteForBackground = 0
    view.Background = [1, 1, 1]
    display = pvs.Show(pieces, view)
    display.SetRepresentationType("Fluid Surface")
    display.ColorArrayName = ["POINTS", ""]
    display.DiffuseColor = [0.3, 0.55, 0.9]
    display.Opacity = a.opacity
    display.AmbientOcclusionSamples = a.ao
    display.Shadows = int(a.shadows)
    if a.shadows:
        view.UseLight = 1  # the light kit: its key, fill and back lights cast the shadows
    display.SecondaryRaysOverRanks = SECONDARY[a.secondary]
    display.OccluderGridCells = a.grid_cells
    display.SamplingStep = a.sampling_step
    o = a.offset
    if a.camera != "outside":
        # The view's first render must keep the camera set here (ParaView
        # resets it there when the data's bounds were not known at Show, as
        # behind the droplet's append).
        pvs._DisableFirstRenderCameraReset()
    if a.camera == "droplet":
        # Close to the droplet (or where it would be), the fluid behind it.
        x, y, z = a.droplet
        view.CameraPosition = [x - 0.15, y + 0.1, z + 0.4]
        view.CameraFocalPoint = [x, y, z]
        view.CameraViewUp = [0.0, 1.0, 0.0]
        view.CameraViewAngle = 20
    elif a.camera == "inside-fluid":
        # Deep in the water at the dam's foot (three 0.1 cells of particles
        # all round), looking along the flow towards the splash.
        view.CameraPosition = [o - 0.95, o + 0.35, o + 0.05]
        view.CameraFocalPoint = [o + 0.5, o + 0.3, o + 0.0]
        view.CameraViewUp = [0.0, 1.0, 0.0]
        view.CameraViewAngle = 60
    elif a.camera == "inside-domain":
        # Among the splash above the dam break's front, inside the last
        # slab's box, looking back over the whole fluid.
        view.CameraPosition = [o + 0.75, o + 0.35, o + 0.3]
        view.CameraFocalPoint = [o + 0.0, o + 0.1, o + 0.0]
        view.CameraViewUp = [0.0, 1.0, 0.0]
        view.CameraViewAngle = 60
    else:
        view.CameraPosition = [o + 3.0, o + 2.5, o + 6.0]
        view.CameraFocalPoint = [o + 0.0, o + 1.0, o + 0.0]
        view.CameraViewUp = [0.0, 1.0, 0.0]
        view.ResetCamera(False)
    print("showing", flush=True)
    if a.times:
        render_times(a, view, display)
        return
    pvs.Render(view)
    print("rendered", flush=True)
    pvs.SaveScreenshot(a.png, view, ImageResolution=SIZE)
    seconds = []
    for _ in range(a.frames):
        start = time.perf_counter()
        pvs.Render(view)
        seconds.append(time.perf_counter() - start)
    display.SMProxy.UpdatePropertyInformation()
    with open(a.counters, "w") as f:
        json.dump({"counters": list(display.GetProperty("FrameCounters")),
                   "ranks": json.loads(display.GetProperty("RankCounters").GetData()),
                   "pixels": SIZE[0] * SIZE[1],
                   "frame_seconds": statistics.median(seconds) if seconds else None}, f)

def render_times(a, view, display):
    """Each of --times in turn: its picture (PNG-k.png) and, after it, the
    kernel cache's insertions so far on every rank."""
    scene = pvs.GetAnimationScene()
    scene.UpdateAnimationUsingDataTimeSteps()
    frames = []
    for k, t in enumerate(a.times):
        view.ViewTime = t
        pvs.Render(view)
        pvs.SaveScreenshot(a.png.replace(".png", "-%d.png" % k), view, ImageResolution=SIZE)
        display.SMProxy.UpdatePropertyInformation()
        frames.append({"time": t, "counters": list(display.GetProperty("FrameCounters")),
                       "ranks": json.loads(display.GetProperty("RankCounters").GetData())})
    with open(a.counters, "w") as f:
        json.dump({"frames": frames, "pixels": SIZE[0] * SIZE[1]}, f)


rt.run_test(main)
