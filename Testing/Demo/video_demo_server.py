"""pvbatch: the dam-break Fluid Surface, streamed as H.264 with raysuite_video
until STOP_FILE appears (the video part of ./raysuite.sh demo).

Usage: xvfb-run -a pvbatch video_demo_server.py FRAME CONNECTION_FILE STOP_FILE
"""
import glob
import os
import sys
import time

import paraview.simple as pvs

frame_path, connection, stop = sys.argv[1:4]
folder = os.environ["RAYSUITE_PLUGIN_DIR"]
for name in ("RaySuiteFluidSurface", "RaySuiteVideoDelivery"):
    pvs.LoadPlugin(os.path.join(folder, name, name + ".so"), remote=False, ns=globals())
import raysuite_video  # noqa: E402  (the VideoDelivery plugin's module)

view = pvs.CreateView("RenderView")
view.ViewSize = [960, 540]
view.OrientationAxesVisibility = 0
view.UseFXAA = 0
frame = pvs.OpenDataFile(frame_path)
surface = pvs.Show(frame, view)
surface.SetRepresentationType("Fluid Surface")
pvs.ColorBy(surface, ("POINTS", "velocity", "Magnitude"))
surface.RescaleTransferFunctionToDataRange(True, False)
pvs.Show(pvs.Outline(Input=frame), view)
pvs.ResetCamera(view)
camera = view.GetActiveCamera()
camera.Elevation(25)
camera.Azimuth(-30)
camera.Dolly(1.3)
pvs.Render(view)
stream = raysuite_video.stream_view(view, tile_per_rank=False, connection_file=connection, frame_rate=30)
deadline = time.time() + 240
stream.serve(until=lambda: os.path.exists(stop) or time.time() > deadline)
print("stream counters:", stream.counters(), "encoder:", stream.encoder())
stream.close()
for v in list(pvs.GetViews()):
    pvs.Delete(v)
