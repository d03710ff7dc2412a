"""Runs inside the ParaView GUI (paraview --script=... --exit), see test_gui_task_volume.py.

Loads the Task Volume plugin as Tools > Manage Plugins does, shows a wavelet
in the GUI's own render view as Task Volume (offered in the display's
Representation list), saves the view, reads the frame's counters, then does
the same offline: the wavelet saved as bricks and opened with the brick
reader. Writes what it saw to $RAYSUITE_WORK_DIR/gui_task_volume.json.
"""
import json
import os
import traceback

import paraview.simple as pvs
from paraview import servermanager as sm

import raysuite_testing as rt
import task_volume_scene

result = {"ok": False}
try:
    pvs.LoadPlugin(rt.plugin_path("RaySuiteTaskVolume"), remote=False, ns=globals())
    view = pvs.GetActiveViewOrCreate("RenderView")
    wavelet = pvs.Wavelet(WholeExtent=[-32, 32, -32, 32, -32, 32])
    display = pvs.Show(wavelet, view)
    representations = list(display.GetProperty("Representation").Available)
    pvs.ColorBy(display, ("POINTS", "RTData"))
    display.SetRepresentationType("Task Volume")
    view.CameraPosition, view.CameraFocalPoint, view.CameraViewUp = [120, -95, 70], [0, 0, 0], [0, 0, 1]
    png = os.path.join(rt.WORK_DIR, "gui_task_volume.png")
    pvs.SaveScreenshot(png, view, ImageResolution=[400, 300])
    counters = task_volume_scene.counters(display)
    # Offline: bricks written and read back in the GUI session.
    bricks = os.path.join(rt.WORK_DIR, "gui_wavelet.tvb")
    pvs.SaveData(bricks, proxy=wavelet, BrickSize=16, Scalars=["POINTS", "RTData"])
    reader = TaskVolumeBrickReader(FileName=bricks)  # noqa: F821 - from the plugin
    pvs.Hide(wavelet, view)
    offline = pvs.Show(reader, view)
    pvs.ColorBy(offline, ("POINTS", "RTData"))
    offline.SetRepresentationType("Task Volume")
    offline.ScalarOpacityUnitDistance = display.ScalarOpacityUnitDistance
    offline_png = os.path.join(rt.WORK_DIR, "gui_task_volume_offline.png")
    pvs.SaveScreenshot(offline_png, view, ImageResolution=[400, 300])
    result = {
        "ok": True,
        "representations": representations,
        "screenshot": png,
        "counters": counters,
        "offline_screenshot": offline_png,
        "offline_counters": task_volume_scene.counters(offline),
    }
except Exception:  # noqa: BLE001 - the driver reports it
    result["error"] = traceback.format_exc()
with open(os.path.join(rt.WORK_DIR, "gui_task_volume.json"), "w") as f:
    json.dump(result, f)
