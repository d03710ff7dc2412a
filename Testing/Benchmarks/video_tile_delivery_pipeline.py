"""Sort-first video delivery benchmark (issue 25): a turning surface streamed
from N pvbatch ranks, one tile each, to raysuite-video-client, on the tile
path (each rank's tile straight from IceT) or today's broadcast path.

Usage: mpirun -np N pvbatch video_tile_delivery_pipeline.py WIDTH HEIGHT tiles|broadcast FRAMES OUT_DIR

Every push follows a new render (the surface turns 2 degrees a frame). Rank 0
starts the native client (headless, all tiles), and prints RAYSUITE_METRICS
from the stream's per-rank counters: picture bytes each rank received from
other ranks per frame (the largest), IceT's bytes sent per frame (the
largest), pixels taken from the compositor per frame, peak resident memory
(the largest rank and rank 0), encode time per frame (the largest tile), and
the client's frame rate. The client binary: RAYSUITE_VIDEO_CLIENT, or
bin/raysuite-video-client beside RAYSUITE_PLUGIN_DIR's build tree.
"""
import builtins
import json
import os
import subprocess
import sys
import time

from paraview.simple import ColorBy, Contour, CreateRenderView, Elevation, LoadPlugin, ResetCamera, Show, Wavelet


def client_binary():
    given = os.environ.get("RAYSUITE_VIDEO_CLIENT")
    if given:
        return given
    build = os.path.dirname(os.path.dirname(os.path.dirname(os.environ["RAYSUITE_PLUGIN_DIR"].rstrip("/"))))
    return os.path.join(build, "bin", "raysuite-video-client")


def main():
    width, height, path, frames, out_dir = int(sys.argv[1]), int(sys.argv[2]), sys.argv[3], int(sys.argv[4]), sys.argv[5]
    os.makedirs(out_dir, exist_ok=True)
    plugins = os.environ["RAYSUITE_PLUGIN_DIR"]
    LoadPlugin(os.path.join(plugins, "RaySuiteVideoDelivery", "RaySuiteVideoDelivery.so"), remote=False, ns=globals())
    import raysuite_video
    view = CreateRenderView(ViewSize=[width, height])
    view.UseFXAA = 0
    view.OrientationAxesVisibility = 0
    surface = Elevation(Input=Contour(Input=Wavelet(), ContourBy=["POINTS", "RTData"], Isosurfaces=[150]),
                        LowPoint=[-10, -10, -10], HighPoint=[10, 10, 10])
    display = Show(surface, view)
    ColorBy(display, ("POINTS", "Elevation"))
    ResetCamera(view)
    connection = os.path.join(out_dir, "connection.json")
    stream = raysuite_video.stream_view(view, connection_file=connection, compositor_tiles=(path == "tiles"),
                                        quiet=True)
    stats = os.path.join(out_dir, "client_stats.json")
    # The client shows `frames` frames and leaves; its stats give the rate.
    client = subprocess.Popen([client_binary(), "--headless", "--connection-file", connection, "--stats", stats,
                               "--output", out_dir, "--frames", str(frames), "--seconds", str(builtins.max(60, frames))],
                              stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)

    def turn(_):
        display.Orientation = [0, (display.Orientation[1] + 2) % 360, 0]
        return True

    deadline = time.time() + builtins.max(60, frames) + 30
    stream.serve(until=lambda: client.poll() is not None or time.time() > deadline, on_frame=turn, frame_rate=1000)
    ranks = stream.rank_counters()
    stream.close()
    client.wait(timeout=60)
    if client.returncode != 0 or not os.path.exists(stats):
        raise RuntimeError("the client failed (exit %s)" % client.returncode)
    seen = json.load(open(stats))
    metrics = {"client_fps": seen["frames_per_second"], "client_frames": seen["frames"]}
    if ranks:
        pushed = [float(builtins.max(1, r["tiled_frames"] + r["broadcast_frames"])) for r in ranks]
        metrics.update({
            "picture_bytes_per_frame_max": builtins.max(r["picture_bytes_received"] / p for r, p in zip(ranks, pushed)),
            "icet_bytes_per_frame_max": builtins.max(r["compositor_bytes_sent"] / p for r, p in zip(ranks, pushed)),
            "compositor_pixels_per_frame_max": builtins.max(r["pixels_from_compositor"] / p
                                                           for r, p in zip(ranks, pushed)),
            "tile_pixels_max": builtins.max(r["tile"][2] * r["tile"][3] for r in ranks),
            "peak_rss_mib_max": builtins.max(r["peak_resident_bytes"] for r in ranks) / 2.0 ** 20,
            "peak_rss_mib_rank0": ranks[0]["peak_resident_bytes"] / 2.0 ** 20,
            "encode_ms_per_frame_max": builtins.max(r["encode_ms_per_frame"] for r in ranks),
            "tiled_frames_min": builtins.min(r["tiled_frames"] for r in ranks),
            "broadcast_frames_max": builtins.max(r["broadcast_frames"] for r in ranks),
        })
    else:  # one rank: the one-tile path, no multi-rank delivery
        with open("/proc/self/status") as f:
            peak = [int(line.split()[1]) * 1024 for line in f if line.startswith("VmHWM:")][0]
        metrics.update({"picture_bytes_per_frame_max": 0.0, "icet_bytes_per_frame_max": 0.0,
                        "compositor_pixels_per_frame_max": float(width * height), "tile_pixels_max": width * height,
                        "peak_rss_mib_max": peak / 2.0 ** 20, "peak_rss_mib_rank0": peak / 2.0 ** 20})
    print("RAYSUITE_METRICS " + json.dumps(metrics), flush=True)


main()
