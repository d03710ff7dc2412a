"""`mpirun -np 2 pvbatch`: the Fluid Surface of particles split over two
ranks is the single-rank picture, without seams where the pieces meet, and
each rank cast only its share of the rays.

Run: /usr/bin/python3 test_mpi_fluid_surface.py INPUT [OPACITY]
"""
import json
import os
import sys

import raysuite_testing as rt

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(rt.SOURCE_DIR, "Testing", "Tools"))
import compare_images  # noqa: E402


def run(ranks, source, opacity):
    png = os.path.join(rt.WORK_DIR, "fluid_surface_%d_ranks.png" % ranks)
    counters = os.path.join(rt.WORK_DIR, "counters_%d_ranks.json" % ranks)
    mpi = ["mpirun", "--allow-run-as-root", "--oversubscribe", "-np", str(ranks)] if ranks > 1 else []
    cmd = rt.XVFB + mpi + ["pvbatch", os.path.join(HERE, "mpi_fluid_surface.py"),
                                      source, png, counters, str(opacity)]
    text = rt.run_logged(cmd, os.path.join(rt.WORK_DIR, "pvbatch_%d_ranks.log" % ranks))
    rt.check("PASSED" in text, "%s did not pass:\n%s" % (" ".join(cmd), text[-4000:]))
    with open(counters) as f:
        return png, json.load(f)


def main():
    source = sys.argv[1]
    opacity = float(sys.argv[2]) if len(sys.argv) > 2 else 1.0
    os.makedirs(rt.WORK_DIR, exist_ok=True)
    one_png, one = run(1, source, opacity)
    two_png, two = run(2, source, opacity)
    stats = compare_images.image_stats(compare_images.load_png(one_png))
    rt.check(stats["foreground_fraction"] > 0.05, "the single-rank picture is empty: %s" % stats)
    # Same kernels, summed in another order: differences are rounding-level.
    compare_images.assert_image_matches(two_png, one_png, rmse_tol=1.0, pixel_tol=16,
                                        max_bad_fraction=0.0005, shift=0)
    pixels = one["pixels"]
    rt.check(one["counters"][0] == pixels, "one rank casts every pixel: %s" % one)
    # Rank 0 reports its own work: every other row.
    rt.check(two["counters"][0] == pixels // 2, "rank 0 of 2 casts half the rows: %s" % two)
    print("2 ranks == 1 rank (opacity %.2f); rank 0 cast %d of %d primary rays"
          % (opacity, two["counters"][0], pixels))


if __name__ == "__main__":
    rt.run_driver(main)
