"""pvpython client of a 2-rank pvserver: Task Volume renders on the server ranks, composites across them,
and the client gets the picture one pvbatch rank renders.

Usage: pvpython client_server_task_volume.py PORT - OUTPUT_DIR BASELINE.png
BASELINE.png: mpi_task_volume.py's picture on one rank.
"""
import json
import os
import sys

import paraview.simple as pvs
from paraview import servermanager

import raysuite_testing as rt
import task_volume_scene

sys.path.insert(0, os.path.join(rt.SOURCE_DIR, "Testing", "Tools"))
import compare_images  # noqa: E402


def main():
    port, out_dir, baseline = int(sys.argv[1]), sys.argv[3], sys.argv[4]
    pvs.Connect("localhost", port)
    rt.check(servermanager.ActiveConnection.GetNumberOfDataPartitions() == 2, "the server must run 2 ranks")
    # A representation: on both sides.
    pvs.LoadPlugin(rt.plugin_path("RaySuiteTaskVolume"), remote=True, ns=globals())
    pvs.LoadPlugin(rt.plugin_path("RaySuiteTaskVolume"), remote=False, ns=globals())
    # Render on the server ranks (IceT), whatever the data size.
    pvs.GetSettingsProxy("RenderViewSettings").RemoteRenderThreshold = 0.0
    view, display = task_volume_scene.build(pvs)
    if not view.GetClientSideObject().GetRemoteRenderingAvailable():
        # The server found no OpenGL: its ranks could not reach their X
        # server (Development.md); the driver runs the session again.
        raise RuntimeError("the server cannot render (bad X server connection on a server rank)")
    picture = os.path.join(out_dir, "client_server.png")
    pvs.SaveScreenshot(picture, view)
    work = task_volume_scene.counters(display)
    print("server counters", work)
    result = compare_images.compare(picture, baseline, **task_volume_scene.RANKS_TOLERANCE)
    print("2-rank pvserver vs 1-rank pvbatch:", result.message)
    rt.check(result.passed, "the client's picture differs from one rank's: %s" % result.message)
    compare_images.assert_rejects_wrong_pictures(baseline, **task_volume_scene.RANKS_TOLERANCE)
    rt.check(work["bytes_sent"] > 0 and work["composites"] > 0, "tiles composited across the server ranks: %s" % work)
    # Another view direction, traced: the server's ranks write one Chrome
    # trace (rank 0 gathers the others' events), one process per rank.
    trace = os.path.join(out_dir, "client_server_trace.json")
    if os.path.exists(trace):
        os.remove(trace)
    display.TraceFile = trace
    view.CameraPosition = [-120, 90, 60]
    pvs.Render(view)
    rt.check(task_volume_scene.counters(display)["render_tasks"] > 0, "a second frame")
    events = json.load(open(trace))["traceEvents"]
    pids = {e["pid"] for e in events}
    kinds = {(e["pid"], e["cat"]) for e in events}
    print("trace: %d events from ranks %s" % (len(events), sorted(pids)))
    rt.check(pids == {0, 1}, "both server ranks in the trace: %s" % pids)
    rt.check({(0, "render"), (1, "render"), (1, "send")} <= kinds, "renders on both ranks, sends from rank 1: %s" % kinds)
    rt.finish_views()


rt.run_test(main)
