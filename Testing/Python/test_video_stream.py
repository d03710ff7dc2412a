"""A pvbatch view streamed to raysuite-video-client (headless), the way a
user starts both: the client's picture equals the server's, a drag turns the
server's camera, the raw .h264 plays in ffprobe; with two ranks each streams
its tile and the client assembles them; a server restart is survived; two
client processes (mpiexec) drive one tiled display and show the same frames.

    python3 test_video_stream.py CLIENT_BINARY single|mpi|restart|tiled
"""
import json
import os
import subprocess
import sys

import raysuite_testing as rt

sys.path.insert(0, os.path.join(rt.SOURCE_DIR, "Testing", "Tools"))
import compare_images  # noqa: E402
from video_ssim_controls import check_with_controls  # noqa: E402
from video_stream_runs import free_port, start_server  # noqa: E402

# SSIM of the client's picture against the server's at the same camera (its
# last frame, lossless-like after the view stood still). Measured: good
# 0.9994-0.9998 (single, mpi, restart, tiled; worst error 0.0006); negative
# controls background only 0.865, mirrored 0.967 (tiled 0.933), previous camera
# step 0.873-0.891. 0.997 allows 5x the worst measured error and rejects the
# closest control (mirrored) by 0.03.
SSIM_MIN = 0.997
# balanced: random colours per point at 720p in uneven tiles, the costliest
# picture to encode. Measured: good 0.981-0.989 (error up to 0.019); background only
# 0.83-0.84, mirrored 0.66-0.68. 0.97 allows 1.6x the worst measured error.
SSIM_MIN_BALANCED = 0.97

HERE = os.path.dirname(os.path.abspath(__file__))


def check_tiled_display(work, files):
    """Both client ranks showed the same frames, and their tiles together
    are the server's picture."""
    shown = [open(os.path.join(work, "stats.json.rank%d.frames" % r)).read().split() for r in (0, 1)]
    print("frames shown by rank 0 and 1: %d, %d" % (len(shown[0]), len(shown[1])))
    rt.check(len(shown[0]) >= 20 and shown[0] == shown[1], "the ranks showed different frames")
    left = compare_images.load_png(os.path.join(work, "last_frame.rank0.png"))
    right = compare_images.load_png(os.path.join(work, "last_frame.rank1.png"))
    server = compare_images.load_png(files["server.png"])
    half = server.shape[1] // 2
    rt.check(right[:, :half].max() == 0 and left[:, half:].max() == 0, "each rank shows only its own tile")
    wall = left.copy()
    wall[:, half:] = right[:, half:]
    check_with_controls(wall, server, SSIM_MIN, label="tiled display", out_dir=work)
    return 0


def main():
    client_binary, case = sys.argv[1], sys.argv[2]
    work = os.path.join(rt.WORK_DIR, case)
    os.makedirs(work, exist_ok=True)
    files = {k: os.path.join(work, k) for k in ("connection.json", "stop", "server.png", "camera.json",
                                                 "server.previous_step.png")}
    for path in files.values():
        if os.path.exists(path):
            os.remove(path)
    ranks = 2 if case in ("mpi", "tiled", "balanced") else 1
    port = free_port() if case == "restart" else 0
    scene = [os.path.join(HERE, "video_stream_scene.py"), "--connection-file", files["connection.json"],
             "--stop-file", files["stop"], "--screenshot", files["server.png"], "--camera-file", files["camera.json"],
             "--port", str(port)]
    if case == "restart":
        scene += ["--restart-after", "4"]
    if case == "balanced":
        # 720p: the encoders' cost follows the content more than their
        # fixed cost per frame.
        scene += ["--balance", "14", "--size", "1280", "720"]
    pvbatch = ["pvbatch"] + scene
    if ranks > 1:
        pvbatch = ["mpiexec", "--allow-run-as-root", "--oversubscribe", "-n", str(ranks)] + pvbatch
    # Two pvbatch ranks on one Xvfb now and then hang at start-up (or lose the
    # X server): start again, at most twice, as the other MPI picture tests do.
    server, log = start_server(pvbatch, os.path.join(work, "server.log"), files["connection.json"])
    try:
        info = json.load(open(files["connection.json"]))
        servers = info["servers"]
        rt.check(len(servers) == ranks, "expected %d tile servers, got %s" % (ranks, servers))
        rt.check(len(info["token"]) == 32 and "?token=" + info["token"] in info["url"],
                 "no token drawn by default: %s" % info)
        command = [client_binary, "--headless", "--output", work, "--stats", os.path.join(work, "stats.json"),
                   "--bitstream", os.path.join(work, "stream.h264")]
        if case != "balanced":
            command += ["--drag", "0.25,0", "--drag-after", "5"]
        command += ["--connection-file", files["connection.json"]]  # the servers and their token
        if case == "restart":
            command += ["--seconds", "14", "--reconnect"]
        elif case == "balanced":
            command += ["--seconds", "20"]  # 14 s turning, then a still picture
        else:
            command += ["--frames", "40", "--seconds", "30"]
        if case == "tiled":
            command = ["mpiexec", "--allow-run-as-root", "--oversubscribe", "-n", "2"] + \
                [c for c in command if c not in ("--drag", "0.25,0", "--drag-after", "5")] + ["--mpi"]
        client = subprocess.run(command, capture_output=True, text=True, timeout=90)
        print(client.stdout, client.stderr[-2000:])
        rt.check(client.returncode == 0, "client failed: %s" % client.stderr[-2000:])
    finally:
        open(files["stop"], "w").close()
        try:
            server.wait(timeout=60)
        except subprocess.TimeoutExpired:
            os.killpg(server.pid, 9)
        log.close()
    text = open(os.path.join(work, "server.log")).read()
    rt.check(server.returncode == 0 and "PASSED" in text, "server failed:\n" + text[-3000:])
    if case == "tiled":
        return check_tiled_display(work, files)
    stats = json.load(open(os.path.join(work, "stats.json")))
    camera = json.load(open(files["camera.json"]))
    print(json.dumps(stats, indent=1), json.dumps(camera["counters"]))
    rt.check(stats["frames"] >= 20, "too few frames shown: %d" % stats["frames"])
    rt.check(stats["decode_errors"] == 0, "decode errors")
    if case == "balanced":
        # The left tile holds the turning surface, the right one background:
        # the tuner moves the border left, so that both encode equally long.
        tiles = camera["tiles"]
        print("tiles after balancing:", tiles)
        rt.check(len(tiles) == 2 and tiles[0][2] + tiles[1][2] == 1280, "tiles: %s" % tiles)
        rt.check(tiles[0][2] < 0.85 * tiles[1][2], "the busy left tile was not narrowed: %s" % tiles)
    else:
        rt.check(camera["start"]["position"] != camera["end"]["position"],
                 "the drag did not move the server's camera")
    rt.check(camera["counters"]["frames_unchanged"] > 0, "an unchanged view was re-encoded")
    # The client's last frame is the server's last picture.
    client_png = os.path.join(work, "last_frame.png")
    a = compare_images.load_png(client_png)
    b = compare_images.load_png(files["server.png"])
    rt.check(a.shape == b.shape, "client frame %s, server picture %s" % (a.shape, b.shape))
    previous_png = os.path.splitext(files["server.png"])[0] + ".previous_step.png"
    previous = compare_images.load_png(previous_png) if case != "balanced" else None
    check_with_controls(a, b, SSIM_MIN_BALANCED if case == "balanced" else SSIM_MIN, previous, "client picture", work)
    if case == "restart":
        rt.check(stats["reconnections"] >= 1, "the client did not reconnect after the server restarted")
    if case == "balanced":
        return 0  # the tiles changed size mid-stream: ffprobe is checked by the other cases
    # The raw bitstream plays in FFmpeg's own tools.
    probe = subprocess.run(["ffprobe", "-v", "error", "-count_frames", "-select_streams", "v:0", "-show_entries",
                            "stream=codec_name,width,height,nb_read_frames", "-of", "json",
                            os.path.join(work, "stream.h264")], capture_output=True, text=True, timeout=60)
    rt.check(probe.returncode == 0, "ffprobe cannot read the stream: " + probe.stderr)
    info = json.loads(probe.stdout)["streams"][0]
    print("ffprobe:", info)
    width = b.shape[1] // (2 if ranks == 2 else 1)
    rt.check(info["codec_name"] == "h264" and int(info["width"]) == width, "ffprobe: %s" % info)
    if case != "restart":
        rt.check(int(info["nb_read_frames"]) >= 2, "ffprobe decoded too few frames: %s" % info)
    return 0


rt.run_driver(main)
