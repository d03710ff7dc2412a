#!/usr/bin/env python3
"""What sort-last costs ambient occlusion and shadows: the picture of N
ranks against one rank's, for each Secondary Rays Over Ranks option.

Usage: python3 fluid_surface_secondary_rays.py [--ranks 2 4] [--out DIR] [--frames 3]
           [--grid-cells 64 128 256]
Runs Testing/Python/mpi_fluid_surface.py on the dam break (400x240, slabs)
with 16 AO samples, and with the light kit's shadows, at 1 rank and at each
N with "all-kernels" (exact: every rank holds every kernel), "own-box"
(sort-last: each rank's secondary rays see its own and ghost kernels only)
and, for shadows, "own-box-grid" (sort-last, shadow rays also test the
occluder grid of the whole fluid, at each --grid-cells), and prints
RAYSUITE_METRICS lines and a Markdown table: RMSE (0-255) and the share of
pixels off by more than 16 against one rank, the largest rank's share of
the kernels it held, its occluder grid's bytes, and the median wall time of
--frames renders after the first (oversubscribed ranks on a small machine:
compare within one run only).
"""
import argparse
import json
import os
import subprocess
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))
sys.path.insert(0, os.path.join(ROOT, "Testing", "Tools"))
sys.path.insert(0, os.path.join(ROOT, "Testing", "Python"))
import compare_images  # noqa: E402

DAM_BREAK = os.path.join(ROOT, "Data", "Particles", "dam_break_frame_23_24389_particles.vtk")
EFFECTS = {"ao16": ["--ao", "16"], "shadows": ["--shadows"]}


def render(out, ranks, effect, secondary, frames, cells=None):
    name = "%s_%s_%d%s" % (effect, secondary, ranks, "_%d" % cells if cells else "")
    png, counters = os.path.join(out, name + ".png"), os.path.join(out, name + ".json")
    mpi = ["mpirun", "--allow-run-as-root", "--oversubscribe", "-np", str(ranks)] if ranks > 1 else []
    cmd = ["xvfb-run", "-a", "-s", "-noreset"] + mpi + [
        "pvbatch", os.path.join(ROOT, "Testing", "Python", "mpi_fluid_surface.py"), DAM_BREAK, png, counters,
        "--secondary", secondary, "--frames", str(frames)] + EFFECTS[effect] + (
        ["--grid-cells", str(cells)] if cells else [])
    done = subprocess.run(cmd, capture_output=True, text=True, timeout=600)
    if "PASSED" not in done.stdout:
        raise SystemExit("%s failed:\n%s\n%s" % (" ".join(cmd), done.stdout[-2000:], done.stderr[-2000:]))
    with open(counters) as f:
        return png, json.load(f)


def row(effect, ranks, secondary, cells, png, reference, counters, total):
    r = compare_images.compare(png, reference, rmse_tol=None, pixel_tol=16, max_bad_fraction=None)
    held = max(x["own_kernels"] + x["ghost_kernels"] for x in counters["ranks"])
    metrics = {"effect": effect, "ranks": ranks, "secondary": secondary, "grid_cells": cells or 0,
               "grid_bytes": max(x["occluder_grid_bytes"] for x in counters["ranks"]),
               "rmse": r.rmse, "bad_fraction": r.bad_fraction, "largest_rank_kernels": held / total,
               "sort_last": counters["ranks"][0]["sort_last"], "frame_seconds": counters["frame_seconds"]}
    print("RAYSUITE_METRICS " + json.dumps(metrics), flush=True)
    return metrics


def main():
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--ranks", type=int, nargs="+", default=[2, 4])
    p.add_argument("--out", default="/tmp/raysuite_secondary_rays")
    p.add_argument("--frames", type=int, default=3, help="timed renders after the first")
    p.add_argument("--grid-cells", type=int, nargs="+", default=[64, 128, 256])
    a = p.parse_args()
    os.makedirs(a.out, exist_ok=True)
    rows = []
    for effect in EFFECTS:
        reference, one = render(a.out, 1, effect, "all-kernels", a.frames)
        total = one["ranks"][0]["own_kernels"]
        rows.append(row(effect, 1, "all-kernels", None, reference, reference, one, total))
        for ranks in a.ranks:
            runs = [("all-kernels", None), ("own-box", None)]
            if effect == "shadows":
                runs += [("own-box-grid", cells) for cells in a.grid_cells]
            for secondary, cells in runs:
                png, counters = render(a.out, ranks, effect, secondary, a.frames, cells)
                rows.append(row(effect, ranks, secondary, cells, png, reference, counters, total))
    print("| effect | ranks | Secondary Rays Over Ranks | RMSE vs 1 rank (0-255) | pixels off > 16 "
          "| kernels on the largest rank | occluder grid per rank | frame (median) |")
    print("| --- | --- | --- | --- | --- | --- | --- | --- |")
    for m in rows:
        grid = "%.0f KiB (%d cells)" % (m["grid_bytes"] / 1024, m["grid_cells"]) if m["grid_cells"] else "-"
        print("| %s | %d | %s | %.2f | %.3f%% | %.0f%% | %s | %.3f s |" % (
            m["effect"], m["ranks"], m["secondary"], m["rmse"], 100 * m["bad_fraction"],
            100 * m["largest_rank_kernels"], grid, m["frame_seconds"]))


if __name__ == "__main__":
    main()
