"""Frame timing shared by the pvbatch benchmark pipelines."""
import statistics
import time

import paraview.simple as pvs


def median_frame_seconds(view, renders=3):
    """Median wall time of `renders` re-renders of view (each one forced by
    touching the camera, so none is served from ParaView's cache)."""
    times = []
    for _ in range(renders):
        view.CameraPosition = list(view.CameraPosition)
        start = time.perf_counter()
        pvs.Render(view)
        times.append(time.perf_counter() - start)
    return statistics.median(times)
