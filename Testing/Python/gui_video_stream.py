"""Runs inside the ParaView GUI (paraview --script=... --exit), see test_gui_video_stream.py.

Drives the Video Streaming toolbar through its state proxy
(raysuite_panels/VideoStream: Request 1 presses Stream View, 3 runs one tick
of its timer, 2 releases it, 4 grabs the main window): streams the GUI's
render view to the native client ($RAYSUITE_VIDEO_CLIENT, headless), whose
drag turns the camera; checks the client's last frame against the view's
picture. Writes $RAYSUITE_WORK_DIR/gui_video_stream.json.
"""
import json
import os
import subprocess
import sys
import time
import traceback

import paraview.simple as pvs
from paraview import servermanager as sm

import raysuite_testing as rt
import video_ssim_controls

sys.path.insert(0, os.path.join(rt.SOURCE_DIR, "Testing", "Tools"))
import compare_images  # noqa: E402

START, STOP, TICK, GRAB = 1, 2, 3, 4
# Measured SSIM 0.9981 (the GUI's view, 16 Mb/s at 60 Hz: the codec's
# error 1.9e-3); the bound is 3 times that; background only (0.920) and
# mirrored (0.928) fail it.
SSIM_MIN = 0.994


def request(toolbar, what):
    toolbar.Request = what
    rt.check(toolbar.GetProperty("Request").GetElement(0) == 0, "the toolbar did not take request %d" % what)
    return toolbar.GetProperty("Status").GetElement(0)


def scene():
    view = pvs.GetActiveViewOrCreate("RenderView")
    view.OrientationAxesVisibility = 0
    view.UseFXAA = 0
    surface = pvs.Elevation(Input=pvs.Contour(Input=pvs.Wavelet(), ContourBy=["POINTS", "RTData"], Isosurfaces=[150]),
                            LowPoint=[-10, -10, -10], HighPoint=[10, 10, 10])
    pvs.ColorBy(pvs.Show(surface, view), ("POINTS", "Elevation"))
    pvs.ResetCamera(view)
    pvs.Render(view)
    return view


def stream_to_client(toolbar, out_dir):
    """Starts the stream, runs the client to its end with the toolbar's ticks; returns the status."""
    connection = os.path.join(out_dir, "connection.json")
    toolbar.ConnectionFile = connection
    status = request(toolbar, START)
    rt.check(toolbar.GetProperty("Streaming").GetElement(0) == 1, "Stream View did not start: %s" % status)
    info = json.load(open(connection))
    url = toolbar.GetProperty("Url").GetElement(0)
    rt.check(info["token"] and ("token=" + info["token"]) in url, "the toolbar's URL lacks the token: %r" % url)
    client = subprocess.Popen([os.environ["RAYSUITE_VIDEO_CLIENT"], "--headless", "--frames", "20", "--seconds", "40",
                               "--drag", "0.2,0", "--drag-after", "5", "--output", out_dir, "--connection-file",
                               connection], stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    while client.poll() is None:
        request(toolbar, TICK)
        time.sleep(0.015)
    log = client.stdout.read()
    rt.check(client.returncode == 0, "the native client failed:\n%s" % log[-2000:])
    return url


result = {"ok": False}
try:
    pvs.LoadPlugin(rt.plugin_path("RaySuiteVideoDelivery"), remote=False, ns=globals())
    toolbar = sm.ProxyManager().GetProxy("raysuite_panels", "VideoStream")
    rt.check(toolbar is not None, "loading the plugin in the GUI made no Video Streaming toolbar")
    # No render view active: a clear message, the button released, no stream.
    sheet = pvs.CreateView("SpreadSheetView")
    pvs.SetActiveView(sheet)
    refused = request(toolbar, START)
    rt.check(toolbar.GetProperty("Streaming").GetElement(0) == 0 and "could not start" in refused,
             "streaming a spreadsheet view: %s" % refused)
    pvs.Delete(sheet)
    view = scene()
    pvs.SetActiveView(view)
    start = list(view.CameraPosition)
    out_dir = os.path.join(rt.WORK_DIR, "client")
    os.makedirs(out_dir, exist_ok=True)
    url = stream_to_client(toolbar, out_dir)
    rt.check(list(view.CameraPosition) != start, "the client's drag did not turn the GUI's camera")
    shot = os.path.join(rt.WORK_DIR, "gui_view.png")
    frame = compare_images.load_png(os.path.join(out_dir, "last_frame.png"))
    pvs.SaveScreenshot(shot, view, ImageResolution=[frame.shape[1], frame.shape[0]])
    scores = video_ssim_controls.check_with_controls(frame, compare_images.load_png(shot), SSIM_MIN,
                                                     label="client frame vs GUI view")
    toolbar.GrabFile = os.path.join(rt.WORK_DIR, "gui_video_stream_window.png")
    grabbed = request(toolbar, GRAB)
    stopped = request(toolbar, STOP)
    rt.check(toolbar.GetProperty("Streaming").GetElement(0) == 0 and toolbar.GetProperty("Url").GetElement(0) == "",
             "Stream View did not stop: %s" % stopped)
    rt.check(sm.ProxyManager().GetProxy("raysuite_streams", "GUIStream") is None, "the stream's proxy is left behind")
    result = {"ok": True, "url": url, "ssim": scores, "grab": grabbed, "window": toolbar.GrabFile,
              "refused": refused}
except Exception:  # noqa: BLE001 - the driver reports it
    result["error"] = traceback.format_exc()
rt.write_report(result, "gui_video_stream.json")
