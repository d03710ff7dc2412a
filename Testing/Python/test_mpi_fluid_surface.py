"""`mpirun -np N pvbatch`: the Fluid Surface of particles split over N ranks
is the single-rank picture.

Both are rendered sort-last: each rank casts only through its own box of
space, from its own kernels and the ghosts that reach in. IceT composites
opaque boxes by depth; transparent ones are first blended band by band in
visibility order (each rank gets its rows' fragments from all ranks), and
IceT joins the bands.

Run: /usr/bin/python3 test_mpi_fluid_surface.py INPUT MODE
MODE: opaque (slab splits at 2-4 ranks; random, block (columns cut along
z), one rank holding all and an empty rank at 3 or 4), transparent (slabs at 2-4 ranks, random), far (1e6 from the
origin) and inside (the camera inside one rank's box), each at 2, 3 and 4
ranks; shadows (4 ranks, Own Box Only against Own Box + Occluder Grid);
droplet (an isolated particle on the face between two boxes; -corner:
on the edge of three boxes of a 4-rank block split),
inside-fluid (the eye in the water) and time-series (3 steps and the first
again: pictures and each rank's kernel cache), each at 2, 3 and 4 ranks.
"""
import json
import os
import sys

import numpy as np

import raysuite_testing as rt

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(rt.SOURCE_DIR, "Testing", "Tools"))
import compare_images  # noqa: E402

# Measured on the dam break at 400x240: RMSE 0.25, 0.003% of pixels off by
# more than 16 levels at 2 ranks (a thin film sampled from a box face
# instead of from the first kernel entry). The bound is RMSE 1/255
# of full scale. Transparent (opacity 0.5, blended in bands): RMSE 0.09,
# 0.14 and 0.30 at 2-4 slab ranks, 0.32 at 3 random ones, at most 0.005% of
# pixels off by more than 16 (a layer more or less where a thin film is
# sampled from a box face); the bound there is RMSE 2/255, the
# opaque one is kept.
TOLERANCE = dict(rmse_tol=1.0, pixel_tol=16, max_bad_fraction=0.0005, shift=0)


def run(ranks, source, name, *options):
    png = os.path.join(rt.WORK_DIR, "fluid_surface_%s_%d_ranks.png" % (name, ranks))
    counters = os.path.join(rt.WORK_DIR, "counters_%s_%d_ranks.json" % (name, ranks))
    mpi = ["mpirun", "--allow-run-as-root", "--oversubscribe", "-np", str(ranks)] if ranks > 1 else []
    cmd = rt.XVFB + mpi + ["pvbatch", os.path.join(HERE, "mpi_fluid_surface.py"),
                           source, png, counters] + list(options)
    text = rt.run_logged(cmd, os.path.join(rt.WORK_DIR, "pvbatch_%s_%d_ranks.log" % (name, ranks)))
    rt.check("PASSED" in text, "%s did not pass:\n%s" % (" ".join(cmd), text[-4000:]))
    rt.check_no_vtk_errors(text, " ".join(cmd))
    with open(counters) as f:
        return png, json.load(f)


def check_negative_controls(reference_png):
    """Plausible wrong pictures fail the tolerance the ranks pass."""
    compare_images.assert_rejects_wrong_pictures(reference_png, **TOLERANCE)


def check_sort_last(name, ranks, counters, reference, eye_in_a_box=False):
    """Each rank holds its share plus ghosts, never all kernels, and casts
    only the rays through its box (the box holding the eye casts them all)."""
    total = reference["ranks"][0]["own_kernels"]
    mine = counters["ranks"]
    rt.check(len(mine) == ranks and all(r["sort_last"] == 1 for r in mine), "%s: not sort-last: %s" % (name, mine))
    own = [r["own_kernels"] for r in mine]
    # A kernel centred exactly on a face counts for both boxes.
    rt.check(total <= sum(own) <= total * 1.001, "%s: own kernels %s vs %d in all" % (name, own, total))
    for r in mine:
        held = r["own_kernels"] + r["ghost_kernels"]
        rt.check(held < 0.8 * total, "%s: rank %d holds %d of %d kernels" % (name, r["rank"], held, total))
        rt.check(r["own_kernels"] <= 1.6 * total / ranks, "%s: rank %d owns %d of %d (unbalanced)"
                 % (name, r["rank"], r["own_kernels"], total))
        rt.check(r["primary_rays"] < counters["pixels"] or eye_in_a_box,
                 "%s: rank %d cast every pixel" % (name, r["rank"]))
        rt.check(r["bytes_exchanged"] > 0, "%s: rank %d exchanged nothing" % (name, r["rank"]))


def check_transparent_bands(name, counters):
    """Every rank sent and received fragments of the bands it does not own."""
    for r in counters["ranks"]:
        rt.check(r["composite_bytes"] > 0, "%s: rank %d composited nothing: %s" % (name, r["rank"], r))


def compare_runs(source, name, runs, *options, transparent=False, eye_in_fluid=False, eye_in_box=False):
    """The 1-rank picture against each (ranks, split) run."""
    ref_png, ref = run(1, source, name + "_reference", *options)
    if eye_in_fluid:
        check_eye_in_fluid(name + " on one rank", ref)
    stats = compare_images.image_stats(compare_images.load_png(ref_png))
    rt.check(stats["foreground_fraction"] > 0.05, "the single-rank picture is empty: %s" % stats)
    check_negative_controls(ref_png)
    if transparent:
        # Transparency lost (each rank's nearest layer only, or an opaque
        # surface) must fail too.
        opaque_png, _ = run(1, source, name + "_opaque_control")
        rt.check(not compare_images.check(opaque_png, ref_png, **TOLERANCE).passed,
                 "the opaque picture passes for the transparent one")
    for ranks, split in runs:
        label = "%s_%s" % (name, split)
        png, counters = run(ranks, source, label, "--split", split, *options)
        result = compare_images.assert_image_matches(png, ref_png, **TOLERANCE)
        check_sort_last("%s at %d ranks" % (label, ranks), ranks, counters, ref,
                        eye_in_a_box=eye_in_fluid or eye_in_box)
        if transparent:
            check_transparent_bands("%s at %d ranks" % (label, ranks), counters)
        if eye_in_fluid:
            check_eye_in_fluid("%s at %d ranks" % (label, ranks), counters)
        print("%d ranks, %s split == 1 rank: %s; own+ghost kernels per rank %s of %d"
              % (ranks, split, result.message, [r["own_kernels"] + r["ghost_kernels"] for r in counters["ranks"]],
                 ref["ranks"][0]["own_kernels"]), flush=True)


def check_eye_in_fluid(name, counters):
    """Every rank knows the view starts inside the fluid."""
    rt.check(all(r["eye_in_fluid"] == 1 for r in counters["ranks"]),
             "%s: the eye inside the fluid was not seen: %s" % (name, counters["ranks"]))


# The droplet is looked at from close by and sampled finely (0.005 h): at
# the default 0.1 h the silhouette of a lone sphere depends on where the
# samples fall, on one rank as on N (RMSE 6.66 and 6.40 against 0.005 h on
# one and two ranks), while at 0.005 h two ranks equal one to the bit.
DROPLET_VIEW = ["--camera", "droplet", "--sampling-step", "0.005"]


def boxes_touching(point, boxes):
    """How many of the ranks' boxes hold the point (on a face counts)."""
    return sum(all(b[2 * a] <= point[a] <= b[2 * a + 1] for a in range(3)) for b in boxes)


def droplet_on_border(source, corner=False):
    """An isolated particle centred on the face between the first two
    ranks' boxes (corner: on the edge where three boxes of a block split
    meet, a kernel straddling three ranks): held by each, drawn as one rank
    draws it."""
    runs = [(4, "block")] if corner else [(2, "slab"), (3, "slab"), (4, "slab")]
    for ranks, split in runs:
        # The faces move a hair when the droplet joins the partition: place
        # it where the partition with it puts them.
        at, where = None, [-1.0, 2.0, 0.0]
        for attempt in range(4):
            png, counters = run(ranks, source, "droplet_%d" % attempt, "--split", split,
                                "--droplet", *map(repr, where), *DROPLET_VIEW)
            box = counters["ranks"][0]["box"]
            face = [box[1], 2.0, box[5] if corner else 0.0]
            if at is not None and max(abs(face[a] - at[a]) for a in (0, 2)) <= 1e-6:
                break
            at = where = face
        label = "%d ranks (%s)" % (ranks, split)
        rt.check(max(abs(face[a] - at[a]) for a in (0, 2)) <= 1e-6,
                 "%s: the droplet at %r is not on the face %r" % (label, at, face))
        touching = boxes_touching(at, [r["box"] for r in counters["ranks"]])
        rt.check(touching >= (3 if corner else 2), "%s: the droplet touches %d boxes" % (label, touching))
        options = ["--droplet"] + [repr(c) for c in at] + DROPLET_VIEW
        ref_png, ref = run(1, source, "droplet_reference", *options)
        bare_png, _ = run(1, source, "droplet_left_out", *(options + ["--no-droplet"]))
        rt.check(not compare_images.check(bare_png, ref_png, **TOLERANCE).passed,
                 "the picture without the droplet passes for the one with it")
        result = compare_images.assert_image_matches(png, ref_png, **TOLERANCE)
        check_sort_last("droplet at %s" % label, ranks, counters, ref, eye_in_a_box=True)
        print("droplet at %r, in %d boxes, %s == 1 rank: %s" % (at, touching, label, result.message), flush=True)


TIMES = ["0", "1", "2", "0"]  # back to the first step: found in the kernel cache


def time_series(source):
    """A drifting series of 3 steps shown in turn, then the first again:
    each step's picture at N ranks is one rank's, each rank preprocesses
    each new step once and finds the first step in its kernel cache."""
    def frames(ranks, split):
        png = os.path.join(rt.WORK_DIR, "series_%s_%d_ranks.png" % (split, ranks))
        counters = os.path.join(rt.WORK_DIR, "series_%s_%d_ranks.json" % (split, ranks))
        mpi = ["mpirun", "--allow-run-as-root", "--oversubscribe", "-np", str(ranks)] if ranks > 1 else []
        cmd = rt.XVFB + mpi + ["pvbatch", os.path.join(HERE, "mpi_fluid_surface.py"), source, png, counters,
                               "--split", split, "--times"] + TIMES
        text = rt.run_logged(cmd, os.path.join(rt.WORK_DIR, "pvbatch_series_%s_%d_ranks.log" % (split, ranks)))
        rt.check("PASSED" in text, "%s did not pass:\n%s" % (" ".join(cmd), text[-4000:]))
        rt.check_no_vtk_errors(text, " ".join(cmd))
        with open(counters) as f:
            return [png.replace(".png", "-%d.png" % k) for k in range(len(TIMES))], json.load(f)["frames"]

    one_pngs, one = frames(1, "slab")
    rt.check(not compare_images.check(one_pngs[1], one_pngs[0], **TOLERANCE).passed,
             "the steps of the series look the same: the test would not see a stale step")
    for ranks, split in ((2, "slab"), (3, "slab"), (4, "block")):
        pngs, mine = frames(ranks, split)
        for k, t in enumerate(TIMES):
            compare_images.assert_image_matches(pngs[k], one_pngs[k], **TOLERANCE)
            rt.check(all(r["sort_last"] == 1 for r in mine[k]["ranks"]), "step %s not sort-last" % t)
            inserted = [r["kernel_cache_insertions"] for r in mine[k]["ranks"]]
            expected = min(k + 1, 3)  # the last step is the first again
            rt.check(all(i == expected for i in inserted),
                     "%d ranks, step %s: kernel cache insertions %s, expected %d on every rank"
                     % (ranks, t, inserted, expected))
        print("time series at %d ranks (%s): every step == 1 rank, the first step found in each rank's cache"
              % (ranks, split), flush=True)


def shadows(source):
    """Shadows over 4 ranks in sort-last: with the occluder grid the far
    occluders of other boxes shadow again, closer to one rank's picture than
    each box alone."""
    ref_png, ref = run(1, source, "shadows_reference", "--shadows")
    rmse = {}
    for secondary in ("own-box", "own-box-grid"):
        png, counters = run(4, source, "shadows_" + secondary, "--shadows", "--secondary", secondary)
        check_sort_last("shadows %s at 4 ranks" % secondary, 4, counters, ref)
        grid = [r["occluder_grid_bytes"] for r in counters["ranks"]]
        rt.check(all(g > 0 for g in grid) == (secondary == "own-box-grid"), "occluder grid bytes %s" % grid)
        rmse[secondary] = compare_images.compare(png, ref_png, rmse_tol=None, pixel_tol=16,
                                                 max_bad_fraction=None).rmse
    # Measured at 400x240: own box 2.99, with the grid (128 cells, cubes of
    # h/2) 1.66.
    rt.check(rmse["own-box-grid"] < 0.75 * rmse["own-box"] and rmse["own-box-grid"] < 2.0,
             "the occluder grid does not bring the shadows closer to one rank's: %s" % rmse)
    print("shadows at 4 ranks, RMSE against one rank: %s" % rmse)


def main():
    source, mode = sys.argv[1], sys.argv[2]
    os.makedirs(rt.WORK_DIR, exist_ok=True)
    if mode == "opaque":
        compare_runs(source, "opaque", [(2, "slab"), (3, "slab"), (4, "slab"), (2, "random"), (3, "random"),
                                        (4, "random"), (3, "block"), (4, "block"), (2, "one"), (3, "one"),
                                        (4, "one"), (2, "empty-first"), (3, "empty-first"), (4, "empty-first")])
    elif mode == "far":
        compare_runs(source, "far", [(2, "slab"), (3, "slab"), (4, "slab")], "--offset", "1e6")
    elif mode == "inside":
        compare_runs(source, "inside", [(2, "slab"), (3, "slab"), (4, "slab")], "--camera", "inside-domain",
                     eye_in_box=True)
    elif mode == "transparent":
        compare_runs(source, "transparent", [(2, "slab"), (3, "slab"), (4, "slab"), (3, "random")],
                     "--opacity", "0.5", transparent=True)
    elif mode == "shadows":
        shadows(source)
    elif mode == "time-series":
        time_series(source)
    elif mode == "droplet":
        droplet_on_border(source)
    elif mode == "droplet-corner":
        droplet_on_border(source, corner=True)
    elif mode == "inside-fluid":
        compare_runs(source, "inside_fluid", [(2, "slab"), (3, "slab"), (4, "slab")], "--camera", "inside-fluid",
                     eye_in_fluid=True)
    else:
        raise SystemExit("unknown mode %s" % mode)


if __name__ == "__main__":
    rt.run_driver(main)
