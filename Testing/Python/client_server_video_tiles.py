"""pvpython client of a 4-rank pvserver (issue 25): the server's view streamed
by its ranks, each rank's tile straight from IceT, to raysuite-video-client;
then the same view on today's broadcast path (the stream stopped and started
again), then on the tile path with the balanced tiling. The client's frames
of the two paths agree and each rank's counters show its tile and no more
(video_tile_checks).

Usage: pvpython client_server_video_tiles.py PORT CLIENT_BINARY OUTPUT_DIR -
"""
import os
import shutil
import subprocess
import sys

import paraview.simple as pvs
from paraview import servermanager

import raysuite_testing as rt
import video_stream_runs
import video_tile_checks as checks

RANKS = 4
SIZE = [384, 216]


def stream_once(raysuite_video, view, client_binary, out_dir, name, **settings):
    """One stream of the view to one native client (20 frames); returns the
    ranks' counters; the client's last frame is OUTPUT_DIR/<name>.png."""
    connection = os.path.join(out_dir, "connection.json")
    if os.path.exists(connection):
        os.remove(connection)
    stream = raysuite_video.stream_view(view, connection_file=connection, **settings)
    pvs.Render(view)
    stream.push()
    command = [client_binary, "--headless", "--frames", "20", "--seconds", "40", "--output", out_dir,
               "--stats", os.path.join(out_dir, "stats.json"), "--connection-file", connection]
    client = subprocess.Popen(command, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    stream.serve(until=lambda: client.poll() is not None)
    print(client.stdout.read()[-1500:])
    rt.check(client.returncode == 0, "the native client failed (%s)" % name)
    ranks = stream.rank_counters()
    tiles = stream.tile_layout()
    stream.close()
    shutil.copy(os.path.join(out_dir, "last_frame.png"), os.path.join(out_dir, name + ".png"))
    return ranks, tiles


def main():
    port, client_binary, out_dir = int(sys.argv[1]), sys.argv[2], sys.argv[3]
    os.makedirs(out_dir, exist_ok=True)
    pvs.Connect("localhost", port)
    rt.check(servermanager.ActiveConnection.GetNumberOfDataPartitions() == RANKS,
             "the server must run %d ranks" % RANKS)
    plugin = rt.plugin_path("RaySuiteVideoDelivery")
    pvs.LoadPlugin(plugin, remote=True, ns=globals())
    pvs.LoadPlugin(plugin, remote=False, ns=globals())
    import raysuite_video
    view = video_stream_runs.surface_view(SIZE)
    tile_ranks, tiles = stream_once(raysuite_video, view, client_binary, out_dir, "tiles")
    broadcast_ranks, _ = stream_once(raysuite_video, view, client_binary, out_dir, "broadcast",
                                     compositor_tiles=False)
    balanced_ranks, _ = stream_once(raysuite_video, view, client_binary, out_dir, "balanced", balance_tiles=True)
    # The previous camera step's picture (a negative control), on the server.
    previous = os.path.join(out_dir, "previous_step.png")
    view.GetActiveCamera().Azimuth(-3)
    pvs.SaveScreenshot(previous, view, ImageResolution=SIZE)
    view.GetActiveCamera().Azimuth(3)
    checks.check_frames_agree(os.path.join(out_dir, "tiles.png"), os.path.join(out_dir, "broadcast.png"), tiles,
                              previous, out_dir)
    checks.check_rank_counters(tile_ranks, broadcast_ranks, SIZE, RANKS)
    # After a restart, with the balanced tiling (a still view: the tuner may
    # keep the regular tiles), every rank still gets its tile from IceT.
    checks.check_frames_agree(os.path.join(out_dir, "balanced.png"), os.path.join(out_dir, "broadcast.png"), tiles,
                              previous, out_dir)
    checks.check_rank_counters(balanced_ranks, broadcast_ranks, SIZE, RANKS)
    rt.finish_views()


rt.run_test(main)
