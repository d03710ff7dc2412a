"""Runs inside the ParaView GUI (paraview --script=... --exit), see test_gui_video_view.py.

Loads the VideoDelivery plugin as Tools > Manage Plugins does, opens a
"Render View (Video Delivery)" next to the GUI's own render view, shows the
same surface in both and saves both views. Writes what it saw to
$RAYSUITE_WORK_DIR/gui_video_view.json.
"""
import os
import traceback

import paraview.simple as pvs
from paraview import servermanager as sm

import raysuite_testing as rt

result = {"ok": False}
try:
    pvs.LoadPlugin(rt.plugin_path("RaySuiteVideoDelivery"), remote=False, ns=globals())
    prototype = sm.ProxyManager().GetPrototypeProxy("views", "VideoRenderView")
    label = prototype.GetXMLLabel() if prototype else None
    plain = pvs.GetActiveViewOrCreate("RenderView")
    video = pvs.CreateView("VideoRenderView")
    pvs.AssignViewToLayout(view=video)
    surface = pvs.Contour(Input=pvs.Wavelet(), ContourBy=["POINTS", "RTData"], Isosurfaces=[150])
    shots = {}
    for name, view in (("plain", plain), ("video", video)):
        view.OrientationAxesVisibility = 0
        pvs.Show(surface, view)
        view.CameraPosition, view.CameraFocalPoint, view.CameraViewUp = [40, -30, 25], [0, 0, 0], [0, 0, 1]
        shots[name] = os.path.join(rt.WORK_DIR, "gui_video_%s.png" % name)
        pvs.SaveScreenshot(shots[name], view, ImageResolution=[400, 300])
    result = {"ok": True, "label": label, "screenshots": shots, "codec": video.GetProperty("VideoCodec").GetElement(0),
              "bit_rate": video.GetProperty("VideoBitRate").GetElement(0), "views": [v.GetXMLName() for v in pvs.GetViews()]}
except Exception:  # noqa: BLE001 - the driver reports it
    result["error"] = traceback.format_exc()
rt.write_report(result, "gui_video_view.json")
