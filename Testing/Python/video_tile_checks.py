"""Checks of sort-first video delivery (issue 25), shared by the pvbatch
driver (test_video_tile_delivery.py) and the pvpython client of a 4-rank
pvserver (client_server_video_tiles.py).

A frame the client assembled from tiles each rank got from the compositor
must equal the frame of today's broadcast path at the same bit rate; the
per-rank counters must show that no rank received more than its tile.
"""
import os
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.dirname(os.path.abspath(__file__))), "Tools"))
import compare_images  # noqa: E402

import raysuite_testing as rt  # noqa: E402

# SSIM of the client's frame on the tile path against its frame on the
# broadcast path (same scene, camera and bit rate). Measured (384x216, still
# view, 16 Mb/s): 0.99999998 at 2 ranks, 1.0 at 4 (the same pixels but for
# rounding in IceT's per-tile projection: at most 2 levels apart). Controls:
# a tile missing 0.900, two tiles swapped 0.607, the previous camera step
# (3 degrees) 0.891. 0.999 allows 1e-3 (the codec alone, client against
# server, is 2-6e-4 in video.StreamView) and rejects the closest control
# (a tile missing) by 0.1.
SSIM_MIN = 0.999
# The target: bytes moved per rank per frame at most 1.25 x the
# pixels of its tile (4 bytes each).
BYTES_PER_TILE_PIXEL_MAX = 1.25 * 4


def tile_controls(picture, tiles):
    """Wrong assemblies of `picture` (tiles: (x, y, width, height) per rank; one
    tile: its halves): the last tile missing (background), the first and the
    last tile swapped (cropped to the smaller)."""
    if len(tiles) < 2:
        h, w = picture.shape[:2]
        tiles = [(0, 0, w // 2, h), (w // 2, 0, w - w // 2, h)]
    background = picture[0, 0].copy()
    missing = picture.copy()
    x, y, w, h = tiles[-1]
    missing[y:y + h, x:x + w] = background
    swapped = picture.copy()
    (ax, ay, aw, ah), (bx, by, bw, bh) = tiles[0], tiles[-1]
    w, h = min(aw, bw), min(ah, bh)
    swapped[ay:ay + h, ax:ax + w] = picture[by:by + h, bx:bx + w]
    swapped[by:by + h, bx:bx + w] = picture[ay:ay + h, ax:ax + w]
    return {"a tile missing": missing, "tiles swapped": swapped}


def check_frames_agree(tiles_png, broadcast_png, tiles, previous_png, out_dir=None, threshold=SSIM_MIN):
    """The tile path's client frame against the broadcast path's: SSIM at
    least `threshold`; each control (a tile missing, tiles swapped, the
    previous camera step) below it. Returns the scores."""
    picture = compare_images.load_png(tiles_png)
    reference = compare_images.load_png(broadcast_png)
    rt.check(picture.shape == reference.shape, "frames of %s and %s" % (picture.shape, reference.shape))
    controls = tile_controls(picture, tiles)
    controls["previous camera step"] = compare_images.load_png(previous_png)
    scores = {"good": float(compare_images.ssim(picture, reference))}
    for name, control in controls.items():
        scores[name] = float(compare_images.ssim(control, reference))
    print("SSIM tile path against broadcast path: %s (threshold %.4f)" %
          (", ".join("%s %.6f" % kv for kv in scores.items()), threshold), flush=True)
    if scores["good"] < threshold and out_dir:
        compare_images.write_png(os.path.join(out_dir, "tile_path.png"), picture)
    rt.check(scores["good"] >= threshold, "the tile path's frame differs from the broadcast path's: SSIM %.6f < %.4f"
             % (scores["good"], threshold))
    for name in controls:
        rt.check(scores[name] < threshold, "negative control '%s' passes: SSIM %.6f >= %.4f" %
                 (name, scores[name], threshold))
    return scores


def _tile_pixels(rank):
    x, y, w, h = rank["tile"]
    return w * h


def check_rank_counters(tile_ranks, broadcast_ranks, size, ranks):
    """Per-rank counters of the tile path (tile_ranks) and, as the control
    that the same bound sees a broadcast, of the broadcast path."""
    width, height = size
    if ranks == 1:
        # One rank streams the whole view on the one-tile path, as before: no
        # multi-rank delivery, nothing gathered.
        rt.check(tile_ranks == [] and broadcast_ranks == [], "one rank gathered delivery counters: %s" % tile_ranks)
        return
    rt.check(len(tile_ranks) == ranks and len(broadcast_ranks) == ranks, "counters of %d and %d ranks" %
             (len(tile_ranks), len(broadcast_ranks)))
    for r in tile_ranks:
        frames = r["tiled_frames"] + r["broadcast_frames"]
        pixels = _tile_pixels(r)
        print("rank %d (tile %s): %d frames tiled, %d broadcast; %d pixels from the compositor, %.0f picture bytes "
              "per frame (bound %.0f), IceT sent %d bytes, encode %.2f ms per frame, peak %.0f MiB" %
              (r["rank"], r["tile"], r["tiled_frames"], r["broadcast_frames"], r["pixels_from_compositor"],
               r["picture_bytes_per_frame"], BYTES_PER_TILE_PIXEL_MAX * pixels, r["compositor_bytes_sent"],
               r["encode_ms_per_frame"], r["peak_resident_bytes"] / 2.0 ** 20), flush=True)
        rt.check(frames >= 10 and r["broadcast_frames"] == 0, "rank %d: not every frame came as its tile: %s" %
                 (r["rank"], r))
        # Every picture taken from the compositor is exactly its tile.
        rt.check(r["pixels_from_compositor"] > 0 and r["pixels_from_compositor"] % pixels == 0,
                 "rank %d took %d pixels from the compositor, not a multiple of its tile's %d" %
                 (r["rank"], r["pixels_from_compositor"], pixels))
        rt.check(r["picture_bytes_per_frame"] <= BYTES_PER_TILE_PIXEL_MAX * pixels,
                 "rank %d received %.0f picture bytes per frame, more than %.2f x its tile's %d pixels" %
                 (r["rank"], r["picture_bytes_per_frame"], BYTES_PER_TILE_PIXEL_MAX, pixels))
        rt.check(r["frames_encoded"] > 0, "rank %d encoded nothing" % r["rank"])
    # Control: on the broadcast path every rank but 0 receives the whole frame
    # each frame, which the same bound rejects.
    for r in broadcast_ranks[1:]:
        print("broadcast path, rank %d: %.0f picture bytes per frame" % (r["rank"], r["picture_bytes_per_frame"]))
        rt.check(r["picture_bytes_per_frame"] == width * height * 4,
                 "broadcast path: rank %d received %.0f bytes per frame, not the whole %dx%d frame" %
                 (r["rank"], r["picture_bytes_per_frame"], width, height))
        rt.check(r["picture_bytes_per_frame"] > BYTES_PER_TILE_PIXEL_MAX * _tile_pixels(r),
                 "the bound does not see the broadcast of the whole frame to rank %d" % r["rank"])
