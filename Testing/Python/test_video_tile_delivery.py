"""Sort-first video delivery (issue 25) in pvbatch on 1, 2 and 4 ranks: each
rank gets only its own tile from the compositor (IceT), grabs and encodes it.

    python3 test_video_tile_delivery.py CLIENT_BINARY ranks N      # tile path against broadcast path
    python3 test_video_tile_delivery.py CLIENT_BINARY balanced N   # the tuner's uneven tiles, composited
    python3 test_video_tile_delivery.py CLIENT_BINARY restart N    # the stream stopped and started again
    python3 test_video_tile_delivery.py CLIENT_BINARY fallback 2   # a view IceT cannot tile: one warning

ranks: the same still scene streamed on the tile path and on today's
broadcast path; the client's assembled frames agree (video_tile_checks:
SSIM with a tile missing, tiles swapped and the previous camera step as
controls), and each rank's counters show its tile and no more (the
broadcast run as control). With 2 or more ranks MPI runs over TCP, so that
the kernel's count of the bytes each rank process reads (/proc/PID/io
rchar) measures the picture's traffic independently of the counters, over 2
seconds of pushes without renders (the issue's own way of measuring).
"""
import json
import os
import sys
import time

import raysuite_testing as rt
import video_stream_runs as runs
import video_tile_checks as checks

sys.path.insert(0, os.path.join(rt.SOURCE_DIR, "Testing", "Tools"))
import compare_images  # noqa: E402
from video_ssim_controls import check_with_controls  # noqa: E402

SIZE = [384, 216]
# What the stream says once where the compositor cannot give tiles.
FALLBACK = "the compositor cannot give each rank its own tile"
# Client frame against the server's own picture: as video.StreamView (0.997,
# measured 0.9994-0.9998) and, for the random colours of the balanced scene,
# 0.97 (measured 0.981-0.989 there).
SSIM_SERVER = 0.997
SSIM_SERVER_BALANCED = 0.97


def fallback_lines(text):
    return [line for line in text.splitlines() if FALLBACK in line]


def read_probe(count_file, window, found):
    """Bytes each rank process read, and pushes made, over `window` seconds
    of the still view's pushes (no renders: only the picture's delivery)."""
    def probe(server):
        first, pushes = runs.rank_read_bytes(server.pid), int(open(count_file).read())
        time.sleep(window)
        last = runs.rank_read_bytes(server.pid)
        found["pushes"] = int(open(count_file).read()) - pushes
        found["read"] = {r: last[r] - first[r] for r in first if r in last}
    return probe


def check_read_bytes(reads, ranks):
    """The kernel's read counts: on the tile path at most 1.25 x a tile's
    pixels x 4 per push and rank; on the broadcast path (the control) the
    whole frame, which that bound rejects."""
    frame = SIZE[0] * SIZE[1] * 4
    bound = checks.BYTES_PER_TILE_PIXEL_MAX * SIZE[0] * SIZE[1] / ranks
    for path in ("tiles", "broadcast"):
        found = reads[path]
        rt.check(found.get("pushes", 0) >= 10 and sorted(found["read"]) == list(range(ranks)),
                 "%s path: no read counts of every rank over 10 pushes: %s" % (path, found))
        for r in range(1, ranks):
            per_push = found["read"][r] / float(found["pushes"])
            print("%s path, rank %d: the process read %.0f bytes per push (%d pushes; bound %.0f, frame %d)" %
                  (path, r, per_push, found["pushes"], bound, frame))
            if path == "tiles":
                rt.check(per_push <= bound, "rank %d read %.0f bytes per push on the tile path, above %.0f" %
                         (r, per_push, bound))
            else:
                rt.check(0.9 * frame <= per_push and per_push > bound,
                         "rank %d read %.0f bytes per push on the broadcast path: not the whole frame %d above "
                         "the bound %.0f (the control)" % (r, per_push, frame, bound))


def tile_against_broadcast(client, work, ranks):
    runs_, reads = {}, {}
    if ranks > 1:
        os.environ["OMPI_MCA_btl"] = "self,tcp"  # reads of MPI messages are then read() calls
    for path in ("tiles", "broadcast"):
        count_file = os.path.join(work, path, "pushes")
        extra = ["--size"] + [str(v) for v in SIZE] + ["--control-azimuth", "3", "--push-count-file", count_file]
        extra += ["--broadcast"] if path == "broadcast" else []
        reads[path] = {}
        probe = read_probe(count_file, 2.0, reads[path]) if ranks > 1 else None
        camera, stats, text = runs.stream_scene(client, os.path.join(work, path), ranks, extra, probe=probe)
        rt.check(stats["frames"] >= 20 and stats["decode_errors"] == 0, "%s path: client stats %s" % (path, stats))
        rt.check(not fallback_lines(text), "%s path fell back:\n%s" % (path, "\n".join(fallback_lines(text))))
        runs_[path] = camera
    tiles = runs_["tiles"]["tiles"]
    checks.check_frames_agree(os.path.join(work, "tiles", "last_frame.png"),
                              os.path.join(work, "broadcast", "last_frame.png"), tiles,
                              os.path.join(work, "broadcast", "server.previous_step.png"), work)
    checks.check_rank_counters(runs_["tiles"]["ranks"], runs_["broadcast"]["ranks"], SIZE, ranks)
    if ranks > 1:
        check_read_bytes(reads, ranks)
    return 0


def against_server(work, camera, threshold, previous=True):
    """The client's last frame against the server's own picture, with controls."""
    picture = compare_images.load_png(os.path.join(work, "last_frame.png"))
    server = compare_images.load_png(os.path.join(work, "server.png"))
    step = compare_images.load_png(os.path.join(work, "server.previous_step.png")) if previous else None
    check_with_controls(picture, server, threshold, step, "client frame", work)


def check_all_tiled(camera, ranks):
    rt.check(len(camera["ranks"]) == ranks, "counters of %d ranks" % len(camera["ranks"]))
    for r in camera["ranks"]:
        print("rank %d: tile %s, %d frames tiled, %d broadcast, %d pixels from the compositor" %
              (r["rank"], r["tile"], r["tiled_frames"], r["broadcast_frames"], r["pixels_from_compositor"]))
        rt.check(r["tiled_frames"] >= 10 and r["broadcast_frames"] == 0, "rank %d: %s" % (r["rank"], r))
        rt.check(r["picture_bytes_received"] == 0, "rank %d received picture bytes: %s" % (r["rank"], r))


def regular_tiles(count, width, height):
    """The stream's regular tiling (vtkVideoStreamServer.cxx, Layout and TileOf)."""
    rows = int(count ** 0.5)
    while rows > 1 and count % rows:
        rows -= 1
    columns = count // rows
    return [[c * width // columns, r * height // rows, (c + 1) * width // columns - c * width // columns,
             (r + 1) * height // rows - r * height // rows] for r in range(rows) for c in range(columns)]


def balanced(client, work, ranks):
    # 512x288: the tuner's smallest tiles (16 pixels) fit; the detail sits in
    # the left third, so the tuner narrows the left tiles.
    size = ["512", "288"]
    camera, stats, text = runs.stream_scene(client, work, ranks, ["--balance", "12", "--size"] + size,
                                            ["--seconds", "18"])
    rt.check(not fallback_lines(text), "fell back:\n%s" % "\n".join(fallback_lines(text)))
    tiles = camera["tiles"]
    print("tiles after balancing:", tiles)
    rt.check(len(tiles) == ranks and [list(t) for t in tiles] != regular_tiles(ranks, int(size[0]), int(size[1])),
             "the tuner did not move the tile borders: %s" % tiles)
    check_all_tiled(camera, ranks)
    # The counters' tiles are the tuner's: what the compositor composited.
    rt.check([list(r["tile"]) for r in camera["ranks"]] == [list(t) for t in tiles],
             "counters' tiles %s, stream's %s" % ([r["tile"] for r in camera["ranks"]], tiles))
    against_server(work, camera, SSIM_SERVER_BALANCED, previous=False)
    return 0


def restart(client, work, ranks):
    port = runs.free_port()
    camera, stats, text = runs.stream_scene(
        client, work, ranks, ["--size"] + [str(v) for v in SIZE] + ["--restart-after", "4", "--control-azimuth", "3"],
        ["--seconds", "14", "--reconnect"], port=port)
    rt.check(stats["reconnections"] >= 1, "the client did not reconnect after the stream restarted")
    rt.check(not fallback_lines(text), "fell back:\n%s" % "\n".join(fallback_lines(text)))
    check_all_tiled(camera, ranks)  # the restarted stream's counters
    against_server(work, camera, SSIM_SERVER)
    return 0


def fallback(work, ranks):
    """A view one pixel wide on 2 ranks: tile 0 has no pixels, which IceT
    refuses; the stream says so once and broadcasts every frame."""
    os.makedirs(work, exist_ok=True)
    files = runs.scene_files(work)
    command = runs.mpi(ranks, ["pvbatch"] + runs.scene_command(files, 0, ["--size", "1", "48", "--frames", "12"]))
    log = os.path.join(work, "server.log")
    text = rt.run_logged(rt.XVFB + command, log, timeout=120)
    rt.check("PASSED" in text, "the scene failed:\n" + text[-3000:])
    lines = fallback_lines(text)
    print("fallback messages:", lines)
    rt.check(len(lines) == 1, "the fallback was said %d times, not once:\n%s" % (len(lines), "\n".join(lines)))
    rt.check("has no pixels" in lines[0], "the message does not say why: %s" % lines[0])
    camera = json.load(open(files["camera.json"]))
    for r in camera["ranks"]:
        print("rank %d: %d tiled, %d broadcast" % (r["rank"], r["tiled_frames"], r["broadcast_frames"]))
        rt.check(r["tiled_frames"] == 0 and r["broadcast_frames"] >= 10, "rank %d: %s" % (r["rank"], r))
    rt.check(camera["ranks"][1]["picture_bytes_per_frame"] == 1 * 48 * 4, "rank 1 did not get the whole frame")
    return 0


def main():
    client, case, ranks = sys.argv[1], sys.argv[2], int(sys.argv[3])
    work = os.path.join(rt.WORK_DIR, "%s%d" % (case, ranks))
    if case == "ranks":
        return tile_against_broadcast(client, work, ranks)
    if case == "balanced":
        return balanced(client, work, ranks)
    if case == "restart":
        return restart(client, work, ranks)
    if case == "fallback":
        return fallback(work, ranks)
    raise AssertionError("unknown case %s" % case)


rt.run_driver(main)
