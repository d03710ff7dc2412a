"""Catalyst script (b): the simulation's volume rendered with Task Volume
and streamed live as H.264 to raysuite-video-client and the browser page.

Every step the simulation hands over ("input", scalars "jet"), the render
view is rendered again and its picture pushed to the video stream server of
the RaySuite VideoDelivery plugin (raysuite_video.stream_view): each rank
streams its tile on port PORT + rank, and the clients' mouse input turns the
camera (applied at the next step). Watch it with

    raysuite-video-client --connection-file CONNECTION_FILE      (a window)
    raysuite-video-client --connection-file CONNECTION_FILE --headless --seconds 30 --output frames/

or open the URL printed at the first step (rank 0's tile; with one rank the
whole view) in a browser.

Environment: RAYSUITE_PLUGIN_DIR (the build's lib/paraview-5.11/plugins),
RAYSUITE_VIDEO_PORT (rank 0's port, default 8765; 0: free ports, see the
connection file), RAYSUITE_VIDEO_CONNECTION_FILE (default
RAYSUITE_INSITU_OUTPUT/video.json), RAYSUITE_VIDEO_SIZE ("W H", default
"480 360"), RAYSUITE_VIDEO_WAIT_CLIENT (seconds to wait for a first client
before the first step, default 0), RAYSUITE_VIDEO_LINGER (seconds to keep
streaming the last picture, and taking input, after the last step, or
until no client is left; default 0),
RAYSUITE_INSITU_SCREENSHOT_STEPS ("10 19": the simulation's own render of
those steps saved as RAYSUITE_INSITU_OUTPUT/view_<step>.png).
"""
import os
import time

from paraview import catalyst
import paraview.simple as pvs

options = catalyst.Options()
options.GlobalTrigger = "TimeStep"

PLUGIN_DIR = os.environ.get("RAYSUITE_PLUGIN_DIR", "")
OUTPUT = os.environ.get("RAYSUITE_INSITU_OUTPUT", "insitu-output")
PORT = int(os.environ.get("RAYSUITE_VIDEO_PORT", "8765"))
CONNECTION_FILE = os.environ.get("RAYSUITE_VIDEO_CONNECTION_FILE", os.path.join(OUTPUT, "video.json"))
SIZE = [int(v) for v in os.environ.get("RAYSUITE_VIDEO_SIZE", "480 360").split()]
WAIT_CLIENT = float(os.environ.get("RAYSUITE_VIDEO_WAIT_CLIENT", "0"))
LINGER = float(os.environ.get("RAYSUITE_VIDEO_LINGER", "0"))
SCREENSHOT_STEPS = {int(s) for s in os.environ.get("RAYSUITE_INSITU_SCREENSHOT_STEPS", "").split()}

for name in ("RaySuiteTaskVolume", "RaySuiteVideoDelivery"):
    pvs.LoadPlugin(os.path.join(PLUGIN_DIR, name, name + ".so"), remote=False, ns=globals())
import raysuite_video  # noqa: E402 - comes with the VideoDelivery plugin

os.makedirs(OUTPUT, exist_ok=True)
producer = pvs.TrivialProducer(registrationName="input")
view = pvs.CreateRenderView(ViewSize=SIZE, OrientationAxesVisibility=0, UseFXAA=0, UseColorPaletteForBackground=0,
                            Background=[0.08, 0.09, 0.12])
display = pvs.Show(producer, view)
display.SetRepresentationType("Task Volume")
pvs.ColorBy(display, ("POINTS", "jet"))
lut = pvs.GetColorTransferFunction("jet")
lut.ApplyPreset("Inferno (matplotlib)", True)
lut.RescaleTransferFunction(0.0, 0.35)
opacity = pvs.GetOpacityTransferFunction("jet")
opacity.Points = [0.0, 0.0, 0.5, 0.0, 0.02, 0.0, 0.5, 0.0, 0.15, 0.8, 0.5, 0.0, 0.6, 1.0, 0.5, 0.0]
opacity.RescaleTransferFunction(0.0, 0.6)
display.ScalarOpacityUnitDistance = 0.02
# Looking at the jet from the side, the inflow at the bottom.
camera = view.GetActiveCamera()
camera.SetFocalPoint(0.5, 0.5, 0.45)
camera.SetPosition(0.5, -1.25, 0.75)
camera.SetViewUp(0.0, 0.0, 1.0)
stream = None


def rank0_says(flag):
    """Rank 0's flag on every rank (a push is collective over the ranks'
    tile servers, so all must leave a loop of pushes together)."""
    from vtkmodules.vtkCommonCore import vtkIntArray
    from vtkmodules.vtkParallelCore import vtkMultiProcessController
    controller = vtkMultiProcessController.GetGlobalController()
    if controller is None or controller.GetNumberOfProcesses() == 1:
        return flag
    value = vtkIntArray()
    value.InsertNextValue(1 if flag else 0)
    controller.Broadcast(value, 0)
    return value.GetValue(0) != 0


def wait_for_client(seconds):
    """Streams the first picture until a client is connected (rank 0 counts
    the clients of every tile server) or the time is up."""
    pvs.Render(view)
    end = time.time() + seconds
    while True:
        stream.push()
        if rank0_says(stream.counters()["clients"] > 0 or time.time() > end):
            return
        time.sleep(0.05)


def catalyst_execute(info):
    global stream
    if stream is None:
        stream = raysuite_video.stream_view(view, port=PORT, connection_file=CONNECTION_FILE)
        if WAIT_CLIENT > 0:
            wait_for_client(WAIT_CLIENT)
    stream.apply_input()  # the clients' drags since the last step
    pvs.Render(view)
    stream.push()
    if info.timestep in SCREENSHOT_STEPS:
        pvs.SaveScreenshot(os.path.join(OUTPUT, "view_%04d.png" % info.timestep), view, ImageResolution=SIZE)


def catalyst_finalize():
    global stream
    if stream is None:
        return
    if LINGER > 0:
        # The last step's picture, and the clients' input, for LINGER seconds
        # or until the last client left (rank 0 decides for all ranks).
        end = time.time() + LINGER
        stream.serve(until=lambda: rank0_says(time.time() > end or stream.counters()["clients"] == 0))
    stream.close()
    pvs.Delete(stream.proxy)
    stream = None
