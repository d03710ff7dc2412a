"""The scene the Task Volume tests render on any number of ranks, builtin or
client-server: a wavelet volume as Task Volume with an opaque sphere in it."""

# N ranks (pvbatch or pvserver) against one rank's picture: measured RMSE
# 0.141, at most 1 level off (culling and early termination decide per
# rank; without them the pictures are equal to the bit). The tolerance is
# a few times that; the wrong pictures of compare_images fail it.
RANKS_TOLERANCE = dict(rmse_tol=0.5, pixel_tol=4, max_bad_fraction=0.002)
COUNTERS = ["blocks_visible", "blocks_empty", "render_tasks", "cancelled", "samples", "gradients", "composites",
            "bytes_sent", "bricks_read", "bytes_read"]


def plain_view(pvs, size):
    """A render view of size pixels for picture comparisons: no axes, no
    FXAA, a fixed dark background."""
    view = pvs.CreateView("RenderView")
    view.ViewSize = size
    view.OrientationAxesVisibility = 0
    # FXAA smooths each rank's image before IceT composites them, and the
    # one picture of a single rank after: edges would differ for that alone.
    view.UseFXAA = 0
    view.UseColorPaletteForBackground = 0
    view.Background = [0.1, 0.1, 0.15]
    return view


def build(pvs):
    """Returns (view, display) for the Task Volume display."""
    wavelet = pvs.Wavelet(WholeExtent=[-40, 40, -32, 32, -24, 24])
    # In front of part of the volume: the volume's depth hides it there. (A
    # translucent volume in front of geometry another rank holds would show
    # over the background instead: IceT composites by depth, not blending.)
    sphere = pvs.Sphere(Center=[62, -52, 30], Radius=11, ThetaResolution=48, PhiResolution=48)
    view = plain_view(pvs, [360, 270])
    pvs.Show(sphere, view).DiffuseColor = [0.2, 0.8, 0.3]
    display = pvs.Show(wavelet, view)
    display.SetRepresentationType("Task Volume")
    pvs.ColorBy(display, ("POINTS", "RTData"))
    display.RescaleTransferFunctionToDataRange(True, False)
    lo, hi = wavelet.PointData["RTData"].GetRange()
    pvs.GetOpacityTransferFunction("RTData").Points = [lo, 0, 0.5, 0, hi, 0.6, 0.5, 0]
    display.BlockSize = 12
    display.TileSize = 32
    view.CameraPosition, view.CameraFocalPoint, view.CameraViewUp = [130, -110, 80], [0, 0, 0], [0, 0, 1]
    return view, display


def counters(display):
    """The last frame's counters, read on the ranks that rendered it (the
    display's own property is read on the client)."""
    from paraview import servermanager as sm
    probe = sm.misc.TaskVolumeFrameCounters(Display=display)
    probe.UpdatePropertyInformation()
    values = list(probe.GetProperty("FrameCounters"))
    return dict(zip(COUNTERS, values))
