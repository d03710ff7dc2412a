#!/usr/bin/env python3
"""What sort-last costs ambient occlusion and shadows: the picture of N
ranks against one rank's, for each Secondary Rays Over Ranks option.

Usage: python3 fluid_surface_secondary_rays.py [--ranks 2 4] [--out DIR]
Runs Testing/Python/mpi_fluid_surface.py on the dam break (400x240, slabs)
with 16 AO samples, and with the light kit's shadows, at 1 rank and at each
N with "all-kernels" (exact: every rank holds every kernel) and "own-box"
(sort-last: each rank's secondary rays see its own and ghost kernels only),
and prints RAYSUITE_METRICS lines and a Markdown table: RMSE (0-255) and
the share of pixels off by more than 16 against one rank, and the largest
rank's share of the kernels it held.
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


def render(out, ranks, effect, secondary):
    name = "%s_%s_%d" % (effect, secondary, ranks)
    png, counters = os.path.join(out, name + ".png"), os.path.join(out, name + ".json")
    mpi = ["mpirun", "--allow-run-as-root", "--oversubscribe", "-np", str(ranks)] if ranks > 1 else []
    cmd = ["xvfb-run", "-a", "-s", "-noreset"] + mpi + [
        "pvbatch", os.path.join(ROOT, "Testing", "Python", "mpi_fluid_surface.py"), DAM_BREAK, png, counters,
        "--secondary", secondary] + EFFECTS[effect]
    done = subprocess.run(cmd, capture_output=True, text=True, timeout=600)
    if "PASSED" not in done.stdout:
        raise SystemExit("%s failed:\n%s\n%s" % (" ".join(cmd), done.stdout[-2000:], done.stderr[-2000:]))
    with open(counters) as f:
        return png, json.load(f)


def main():
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--ranks", type=int, nargs="+", default=[2, 4])
    p.add_argument("--out", default="/tmp/raysuite_secondary_rays")
    a = p.parse_args()
    os.makedirs(a.out, exist_ok=True)
    rows = []
    for effect in EFFECTS:
        reference, one = render(a.out, 1, effect, "all-kernels")
        total = one["ranks"][0]["own_kernels"]
        for ranks in a.ranks:
            for secondary in ("all-kernels", "own-box"):
                png, counters = render(a.out, ranks, effect, secondary)
                r = compare_images.compare(png, reference, rmse_tol=None, pixel_tol=16, max_bad_fraction=None)
                held = max(x["own_kernels"] + x["ghost_kernels"] for x in counters["ranks"])
                metrics = {"effect": effect, "ranks": ranks, "secondary": secondary, "rmse": r.rmse,
                           "bad_fraction": r.bad_fraction, "largest_rank_kernels": held / total,
                           "sort_last": counters["ranks"][0]["sort_last"]}
                print("RAYSUITE_METRICS " + json.dumps(metrics), flush=True)
                rows.append(metrics)
    print("| effect | ranks | Secondary Rays Over Ranks | RMSE vs 1 rank (0-255) | pixels off > 16 | kernels on the largest rank |")
    print("| --- | --- | --- | --- | --- | --- |")
    for m in rows:
        print("| %s | %d | %s | %.2f | %.3f%% | %.0f%% |" % (m["effect"], m["ranks"], m["secondary"], m["rmse"],
                                                         100 * m["bad_fraction"], 100 * m["largest_rank_kernels"]))


if __name__ == "__main__":
    main()
