"""What the client of a Render View (Video Delivery) sees and counts: shared
by the pvpython and the GUI client-server tests."""
import paraview.simple as pvs
from vtkmodules.util.numpy_support import vtk_to_numpy
from vtkmodules.vtkRenderingCore import vtkWindowToImageFilter

SIZE = [640, 360]
# SSIM of an interactive (H.264) frame against the lossless still at the same
# camera. Measured (clientserver.VideoRenderView, 640x360, x264): good frame
# 0.9847 (GUI: 0.9827; error 0.015-0.017); controls background only 0.933, mirrored
# 0.936, 7 camera steps earlier 0.925. 0.97 allows twice the measured error
# and rejects every control by 0.034 or more. (The previous camera step,
# 0.980, is closer than the codec's error: checked relatively.)
VIDEO_SSIM_MIN = 0.97


def client_picture(view):
    """What the client's window shows now (no new render), uint8 RGB."""
    grab = vtkWindowToImageFilter()
    grab.SetInput(view.GetRenderWindow())
    grab.ShouldRerenderOff()
    grab.ReadFrontBufferOff()
    grab.Update()
    image = grab.GetOutput()
    w, h, _ = image.GetDimensions()
    rgb = vtk_to_numpy(image.GetPointData().GetScalars()).reshape(h, w, -1)[::-1, :, :3]
    return rgb.copy()  # uint8, as compare_images expects of 0-255 pictures


def counters(view):
    """The client-side compressor's counters of a VideoRenderView."""
    view.UpdatePropertyInformation()
    names = ("video_frames", "lossless_frames", "key_frames", "bytes", "decode_us")
    return dict(zip(names, [int(v) for v in view.GetProperty("VideoFrameCounters")]))


def scene(view):
    """An elevation-coloured wavelet contour, seen from a fixed camera."""
    surface = pvs.Elevation(Input=pvs.Contour(Input=pvs.Wavelet(), ContourBy=["POINTS", "RTData"],
                                              Isosurfaces=[150]), LowPoint=[-10, -10, -10], HighPoint=[10, 10, 10])
    display = pvs.Show(surface, view)
    pvs.ColorBy(display, ("POINTS", "Elevation"))
    view.UseFXAA = 0
    view.OrientationAxesVisibility = 0
    view.CameraPosition = [30, 40, 60]
    view.CameraFocalPoint = [0, 0, 0]
    view.CameraViewUp = [0, 1, 0]
    view.ViewSize = SIZE


def require_server_rendering(view):
    if not view.GetClientSideObject().GetRemoteRenderingAvailable():
        raise RuntimeError("the server cannot render (bad X server connection on a server rank)")
