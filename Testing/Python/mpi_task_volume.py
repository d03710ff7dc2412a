"""Task Volume under pvbatch, on as many ranks as it runs on: a wavelet volume
with an opaque sphere in it, saved as a picture, with the frame's counters.

Run: [mpirun -np N] xvfb-run -a pvbatch mpi_task_volume.py PREFIX [OTHER_PREFIX]
Writes PREFIX.png and PREFIX.json; with OTHER_PREFIX (a run on another number
of ranks), checks that both pictures are the same and prints PASSED.
"""
import json
import os
import sys

import paraview.simple as pvs
from paraview import servermanager as sm

import raysuite_testing as rt
import task_volume_scene

sys.path.insert(0, os.path.join(rt.SOURCE_DIR, "Testing", "Tools"))
import compare_images  # noqa: E402

def main():
    prefix = sys.argv[1]
    other = sys.argv[2] if len(sys.argv) > 2 else None
    pvs.LoadPlugin(rt.plugin_path("RaySuiteTaskVolume"), remote=False, ns=globals())
    ranks = sm.vtkProcessModule.GetProcessModule().GetNumberOfLocalPartitions()
    view, display = task_volume_scene.build(pvs)
    pvs.SaveScreenshot(prefix + ".png", view)
    counters = task_volume_scene.counters(display)
    # Without culling and early termination the work is deterministic: every
    # sample taken once, whichever rank holds it, and blended in the same
    # order: the picture is the same bit for bit (the view's FXAA is off; on,
    # it smooths rank 0's picture before IceT composites by depth, which
    # changes pixels at the volume's outline: Documentation/TaskVolume.md).
    display.OpacityCulling = 0
    display.EarlyTermination = 1.0
    pvs.SaveScreenshot(prefix + "_exact.png", view)
    all_samples = task_volume_scene.counters(display)["samples"]
    json.dump({"ranks": ranks, "counters": counters, "all_samples": all_samples}, open(prefix + ".json", "w"))
    print("ranks", ranks, counters, "samples without culling", all_samples)
    if other:
        theirs = json.load(open(other + ".json"))
        rt.check(theirs["ranks"] > 1, "the other run was on several ranks: %s" % theirs)
        rt.check(theirs["counters"]["bytes_sent"] > 0, "tiles went between the ranks: %s" % theirs)
        rt.check(counters["bytes_sent"] == 0, "one rank sends nothing: %s" % counters)
        rt.check(theirs["all_samples"] == all_samples,
                 "the same samples on %d ranks and on one: %s vs %s" % (theirs["ranks"], theirs, all_samples))
        result = compare_images.compare(prefix + ".png", other + ".png", **task_volume_scene.RANKS_TOLERANCE)
        print("1 rank vs %d ranks:" % theirs["ranks"], result.message)
        rt.check(result.passed, "the picture on %d ranks differs from one rank's: %s" % (theirs["ranks"], result.message))
        compare_images.assert_rejects_wrong_pictures(prefix + ".png", **task_volume_scene.RANKS_TOLERANCE)
        exact = compare_images.compare(prefix + "_exact.png", other + "_exact.png", rmse_tol=0.0, pixel_tol=0,
                                       max_bad_fraction=0.0)
        print("1 rank vs %d ranks, no culling, no early termination:" % theirs["ranks"], exact.message)
        rt.check(exact.passed and exact.max_diff == 0, "not the same bit for bit: %s" % exact.message)
        image = compare_images.load_png(prefix + ".png")
        rt.check(compare_images.image_stats(image)["foreground_fraction"] > 0.2, "the volume shows")


rt.run_test(main)
