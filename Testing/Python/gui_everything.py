"""Runs inside the ParaView GUI (paraview --script=... --exit), see test_gui_everything.py.

Every RaySuite filter, reader, writer, representation and view on valid data,
as a user would show them one after the other in one GUI session: Particle
Neighborhoods, Anisotropic Kernels and the Fluid Surface (opaque, transparent,
AO and shadows); Contour Tree Segmentation, the Contour Tree Depth Image
writer, the LDI Reader and the LDI Explorer; Task Volume, the Task Volume
Bricks writer and the Brick Reader; the Render View (Video Delivery). Saves a
screenshot of each and writes $RAYSUITE_WORK_DIR/gui_everything.json; the
driver checks the session's output for error messages.
"""
import json
import os
import subprocess
import traceback

import paraview.simple as pvs

import raysuite_testing as rt

SIZE = [400, 300]
shots = {}


def shot(name, view):
    path = os.path.join(rt.WORK_DIR, "gui_everything_%s.png" % name)
    pvs.Render(view)
    pvs.SaveScreenshot(path, view, ImageResolution=SIZE)
    shots[name] = path


def show_shot_hide(source, view, representation, array, name, reset=True):
    shown = pvs.Show(source, view)
    shown.SetRepresentationType(representation)
    pvs.ColorBy(shown, ("POINTS", array))
    if reset:
        pvs.ResetCamera(view)
    shot(name, view)
    pvs.Hide(source, view)


def fluid_surface(view):
    frame = pvs.OpenDataFile(os.path.join(rt.SOURCE_DIR, "Data", "Particles", "dam_break_frame_23_24389_particles.vtk"))
    hoods = ParticleNeighborhoods(Input=frame)  # noqa: F821 - from the plugin
    shown = pvs.Show(hoods, view)
    pvs.ColorBy(shown, ("POINTS", "BoundaryKind"))
    pvs.ResetCamera(view)
    shot("particle_neighborhoods", view)
    pvs.Hide(hoods, view)
    kernels = AnisotropicKernels(Input=frame)  # noqa: F821
    surface = pvs.Show(kernels, view)
    surface.SetRepresentationType("Fluid Surface")
    pvs.ColorBy(surface, ("POINTS", "velocity", "Magnitude"))
    shot("fluid_surface", view)
    surface.Opacity = 0.5
    surface.AmbientOcclusionSamples = 4
    surface.Shadows = 1
    shot("fluid_surface_transparent_ao_shadows", view)
    pvs.Hide(kernels, view)


def contour_tree(view):
    volume = os.path.join(rt.WORK_DIR, "jet32.vti")
    subprocess.run([rt.SYSTEM_PYTHON, os.path.join(rt.SOURCE_DIR, "Data", "generate_volume.py"), "--size", "32",
                    "--seed", "3", "--output", volume], check=True, stdout=subprocess.DEVNULL)
    seg = ContourTreeSegmentation(Input=pvs.OpenDataFile(volume), MaximumBranches=24)  # noqa: F821
    show_shot_hide(seg, view, "Surface", "BranchId", "contour_tree_segmentation")
    bundle = os.path.join(rt.WORK_DIR, "jet32.ctdi")
    pvs.SaveData(bundle, proxy=seg, Resolution=[160, 120])
    ldi = pvs.OpenDataFile(bundle)
    show_picture(ldi, view)
    shot("ldi_reader", view)
    pvs.Hide(ldi, view)
    explorer = LDIExplorer(Input=ldi, SelectionMode="Most Persistent", SelectionCount=6)  # noqa: F821
    show_picture(explorer, view)
    shot("ldi_explorer", view)
    pvs.Hide(explorer, view)


def show_picture(source, view):
    """An LDI picture as its own colours (the RGBA array, not mapped)."""
    shown = pvs.Show(source, view)
    pvs.ColorBy(shown, ("POINTS", "RGBA"))
    shown.MapScalars = 0
    pvs.ResetCamera(view)


def task_volume(view):
    wavelet = pvs.Wavelet(WholeExtent=[-16, 15] * 3)
    show_shot_hide(wavelet, view, "Task Volume", "RTData", "task_volume")
    bricks = os.path.join(rt.WORK_DIR, "wavelet.tvb")
    pvs.SaveData(bricks, proxy=wavelet, BrickSize=16, Scalars=["POINTS", "RTData"])
    reader = TaskVolumeBrickReader(FileName=bricks)  # noqa: F821
    show_shot_hide(reader, view, "Task Volume", "RTData", "task_volume_bricks", reset=False)
    return wavelet


def video_view(source, view):
    """The Task Volume of source in a Render View (Video Delivery) beside the
    render view, same camera: both pictures go to the driver."""
    video = pvs.CreateView("VideoRenderView")
    pvs.AssignViewToLayout(view=video)  # a GUI view outside any layout saves no picture
    for v in (view, video):
        shown = pvs.Show(source, v)
        shown.SetRepresentationType("Task Volume")
        pvs.ColorBy(shown, ("POINTS", "RTData"))
        v.OrientationAxesVisibility = 0
        v.CameraPosition, v.CameraFocalPoint, v.CameraViewUp = [60, -45, 40], [0, 0, 0], [0, 0, 1]
    shot("task_volume_render_view", view)
    shot("video_render_view", video)


result = {"ok": False}
try:
    for plugin in ("RaySuiteFluidSurface", "RaySuiteContourTreeDepthImages", "RaySuiteTaskVolume",
                   "RaySuiteVideoDelivery"):
        pvs.LoadPlugin(rt.plugin_path(plugin), remote=False, ns=globals())
    view = pvs.GetActiveViewOrCreate("RenderView")
    fluid_surface(view)
    contour_tree(view)
    video_view(task_volume(view), view)
    result = {"ok": True, "screenshots": shots}
except Exception:  # noqa: BLE001 - the driver reports it
    result["error"] = traceback.format_exc()
os.makedirs(rt.WORK_DIR, exist_ok=True)
with open(os.path.join(rt.WORK_DIR, "gui_everything.json"), "w") as f:
    json.dump(result, f)
